// The PRISM property forms carepath checks: P{max,min}=? [ F φ ], P{max,min}=? [ φ U ψ ], P=? on DTMCs,
// (each also step-bounded, F<=k / U<=k), and R{"name"}{max,min}=? [ F φ ], where φ, ψ are state formulas
// as in PRISM: labels ("a"), boolean variables (end), comparisons of variables, integers and constants
// (s=final, x<=3, coin1=coin2), !, &, |, parentheses, true, false. Variables need the model's .sta file.
#pragma once

#include <carepath/mdp/bit_set.hpp>
#include <carepath/mdp/model.hpp>
#include <carepath/mdp/solver.hpp>

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace carepath::mdp {

/// Integer constants of a property (PRISM's `const int final = 8;`, `carepath check --const final=8`).
using PropertyConstants = std::map<std::string, std::int64_t, std::less<>>;

/// One side of a comparison: an integer, true/false, or a name (a variable of the model's state
/// valuations; names given as constants are replaced by their values when parsed).
struct Operand {
  enum class Kind { kInteger, kBoolean, kName } kind = Kind::kInteger;
  std::int64_t value = 0;  ///< kInteger; kBoolean as 0 / 1
  std::string name;        ///< kName
};

/// A state formula: labels, boolean variables, comparisons, and their boolean combinations; or a set of
/// states computed beforehand (kStates: what the PRISM-language front end gives for a full PRISM expression).
struct StateFormula {
  enum class Kind { kTrue, kFalse, kLabel, kNot, kAnd, kOr, kVariable, kCompare, kStates } kind = Kind::kTrue;
  enum class Comparison { kEqual, kNotEqual, kLess, kLessEqual, kGreater, kGreaterEqual };
  std::string label;                           ///< kLabel: the label; kVariable: the boolean variable
  std::vector<StateFormula> operands;          ///< kNot: one; kAnd, kOr: two or more
  Comparison comparison = Comparison::kEqual;  ///< kCompare
  std::vector<Operand> sides;                  ///< kCompare: left and right
  std::shared_ptr<const BitSet> states{};      ///< kStates: one bit per state of the model it was computed on
};

struct Property {
  enum class Kind { kProbability, kReward } kind = Kind::kProbability;
  std::optional<Objective> objective;       ///< empty for P=? / R=? (DTMCs only)
  std::string reward_name;                  ///< R{"name"}; empty means the first structure
  std::optional<std::size_t> reward_index;  ///< R{k}: the k-th structure (0-based here), instead of a name
  std::optional<StateFormula> left;         ///< φ of φ U ψ; empty for F ψ
  std::optional<std::uint64_t> step_bound;  ///< k of F<=k / U<=k (probabilities only)
  StateFormula target;                      ///< ψ
  std::string text;                         ///< as given
};

/// The deepest nesting of parentheses and ! that parse_property and parse_state_formula accept; deeper
/// input is an error naming the column (a chain a & b & c ... is one level, however long).
inline constexpr int kMaxPropertyNesting = 1000;

/// One constant given as "NAME=VALUE" (carepath check --const final=24); throws std::invalid_argument
/// unless NAME is an identifier and VALUE a 64-bit integer.
[[nodiscard]] std::pair<std::string, std::int64_t> parse_constant(std::string_view definition);
/// A comma-separated list of them ("final=24,start=8") added to `constants`; throws std::invalid_argument for
/// an entry parse_constant refuses or a name already in `constants` ("'final' is given twice").
void add_constants(std::string_view list, PropertyConstants& constants);

/// Parses one property; throws std::invalid_argument naming the position and what was expected. Names in
/// `constants` stand for their values wherever they appear in a comparison.
[[nodiscard]] Property parse_property(const std::string& text, const PropertyConstants& constants = {});
/// Parses a state formula alone (e.g. the right side of a properties file's `label "a" = ...;`).
[[nodiscard]] StateFormula parse_state_formula(const std::string& text, const PropertyConstants& constants = {});

/// A PRISM properties file, a statement per line: properties, `label "name" = formula;` definitions and
/// integer constants (`const int final = 24;`, or `const int final;` to be given by the caller).
struct PropertiesFile {
  std::vector<std::string> properties;
  std::vector<std::size_t> property_lines;                  ///< the line of each property (1-based), for messages
  std::vector<std::pair<std::string, std::string>> labels;  ///< name, formula text, in file order
  PropertyConstants constants;                              ///< those the file gives a value
  std::vector<std::string> undefined_constants;             ///< `const int name;`
};

/// Reads a properties file; `//` comments and blank lines are skipped. Throws ModelError("file:line: ...")
/// for a file that cannot be read, a malformed label or constant, or a constant that is not an integer.
[[nodiscard]] PropertiesFile read_properties(const std::string& path);
/// The properties of a properties file alone (read_properties(path).properties).
[[nodiscard]] std::vector<std::string> read_properties_file(const std::string& path);

/// Adds a properties file's labels to the model (replacing any of the same name, e.g. from its .lab):
/// each formula is evaluated with `constants`. Throws what parse_state_formula and evaluate throw, with
/// the label's name.
void define_labels(Model& model, const PropertiesFile& file, const PropertyConstants& constants);

/// Whether a formula (or a property's formulas) reads the model's variables — a boolean variable or a
/// comparison — and so needs its state valuations (.sta); labels, true and false do not.
[[nodiscard]] bool uses_variables(const StateFormula& formula) noexcept;
[[nodiscard]] bool uses_variables(const Property& property) noexcept;

/// The states satisfying a formula; throws ModelError for an unknown label or variable, a variable without
/// state valuations, or a comparison of a boolean with an integer.
[[nodiscard]] BitSet evaluate(const Model& model, const StateFormula& formula);

/// Checks the property on the model: picks reachability or reward, builds target and avoid sets.
/// Throws ModelError when the property does not fit the model (P=? on an MDP, unknown reward structure).
[[nodiscard]] Result check(const Model& model, const Property& property, const SolverOptions& options, Solver& solver);
/// The same into `result`, whose vectors are reused (no allocation when it held a result for this model).
void check(const Model& model, const Property& property, const SolverOptions& options, Solver& solver, Result& result);
/// The same on analysis.model(), reusing what the analysis kept from earlier checks on that model (and
/// keeping what this one computes): for a properties file's properties, one analysis for all of them.
[[nodiscard]] Result check(ModelAnalysis& analysis, const Property& property, const SolverOptions& options,
                           Solver& solver);
void check(ModelAnalysis& analysis, const Property& property, const SolverOptions& options, Solver& solver,
           Result& result);

}  // namespace carepath::mdp
