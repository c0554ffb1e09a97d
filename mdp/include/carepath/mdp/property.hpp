// The PRISM property forms carepath checks: P{max,min}=? [ F φ ], P{max,min}=? [ φ U ψ ], P=? on DTMCs,
// (each also step-bounded, F<=k / U<=k), and R{"name"}{max,min}=? [ F φ ], where φ, ψ are label expressions ("a", !, &, |, parentheses, true, false).
#pragma once

#include <carepath/mdp/bit_set.hpp>
#include <carepath/mdp/model.hpp>
#include <carepath/mdp/solver.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace carepath::mdp {

/// A label expression over the model's labels.
struct StateFormula {
  enum class Kind { kTrue, kFalse, kLabel, kNot, kAnd, kOr } kind = Kind::kTrue;
  std::string label;
  std::vector<StateFormula> operands;
};

struct Property {
  enum class Kind { kProbability, kReward } kind = Kind::kProbability;
  std::optional<Objective> objective;  ///< empty for P=? / R=? (DTMCs only)
  std::string reward_name;             ///< R{"name"}; empty means the first structure
  std::optional<StateFormula> left;    ///< φ of φ U ψ; empty for F ψ
  std::optional<std::uint64_t> step_bound;  ///< k of F<=k / U<=k (probabilities only)
  StateFormula target;                 ///< ψ
  std::string text;                    ///< as given
};

/// Parses one property; throws std::invalid_argument naming the position and what was expected.
[[nodiscard]] Property parse_property(const std::string& text);

/// The properties of a PRISM properties file: one per statement, `label` definitions, comments and
/// blank lines skipped. Throws ModelError if the file cannot be read.
[[nodiscard]] std::vector<std::string> read_properties_file(const std::string& path);

/// The states satisfying a formula; throws ModelError for an unknown label.
[[nodiscard]] BitSet evaluate(const Model& model, const StateFormula& formula);

/// Checks the property on the model: picks reachability or reward, builds target and avoid sets.
/// Throws ModelError when the property does not fit the model (P=? on an MDP, unknown reward structure).
[[nodiscard]] Result check(const Model& model, const Property& property, const SolverOptions& options, Solver& solver);
/// The same into `result`, whose vectors are reused (no allocation when it held a result for this model).
void check(const Model& model, const Property& property, const SolverOptions& options, Solver& solver, Result& result);

}  // namespace carepath::mdp
