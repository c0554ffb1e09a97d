// PRISM properties over PRISM-language models (PRISM manual, "Property Specification"): properties files
// (constants, formulas, labels, named properties), full PRISM expressions with nested P, R and S operators
// (=?, min/max, bounds), path formulas X F G U W R with step or time bounds, reward formulas F C<=t C I=t S,
// filters, and PRISM's default filter over the initial states. What is outside (LTL, multi-objective,
// games, POMDPs, PTAs) is refused by name.
#pragma once

#include <carepath/mdp/prism_language.hpp>
#include <carepath/mdp/property.hpp>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace carepath::mdp::prism {

namespace detail {
struct PropertyFile;
}

/// A property's result as PRISM gives it: a bool, an int or a double (the range when several initial states
/// give different values), what it is worth, and how it was computed.
struct PropertyResult {
  Value value;
  std::optional<std::pair<double, double>> range;  ///< a range over several initial states (or filter(range))
  Guarantee guarantee = Guarantee::kDirect;        ///< the weakest of the numerical steps that went into it
  SolveStatus status = SolveStatus::kConverged;    ///< the worst of them
  std::uint64_t iterations = 0;                    ///< summed over the steps
  std::uint32_t methods = 0;                       ///< MethodUsed bits of every step
  double error_bound = 0.0;  ///< truncation error of CTMC uniformisation sums (summed), 0 without them
  /// The solver's result when the property is one P or R operator solved by it (bounds, policy, times);
  /// its value is then the value at the model's initial state.
  std::optional<Result> solve;
  std::vector<std::string> printed;  ///< what filter(print, ...) and filter(printall, ...) print
  /// With exact arithmetic: the value as a fraction ("98023046875/99837566668", "Infinity"); `value` is then
  /// its nearest double.
  std::optional<std::string> exact;
  std::uint64_t exact_policy_rounds = 0;  ///< policy iteration rounds of the exact solve
};

class PropertySource {
 public:
  /// Reads a properties file for `model`. Throws LanguageError (file:line:column) for a syntax, name or
  /// type error, or for an operator carepath does not check.
  [[nodiscard]] static PropertySource read(const std::filesystem::path& path, const ModelSource& model);
  /// Parses properties-file text (properties separated by ';', labels, constants).
  [[nodiscard]] static PropertySource parse(std::string_view text, const ModelSource& model,
                                            std::string name = "<properties>");
  /// A property alone, as given to -p (appended after the file's properties, if any).
  void add(std::string_view text, std::string name = "-p");

  [[nodiscard]] std::size_t size() const noexcept;
  [[nodiscard]] const std::string& text(std::size_t i) const;           ///< as written
  [[nodiscard]] const std::string& property_name(std::size_t i) const;  ///< "name" of "name": ..., else empty
  /// The index of the property named `name`, or of the 1-based number `name`; -1 when there is none.
  [[nodiscard]] std::ptrdiff_t find(std::string_view name) const noexcept;
  /// The file's constants declared without a value (given by --const, ranges included).
  [[nodiscard]] const std::vector<UndefinedConstant>& undefined_constants() const noexcept;

  /// Adds the file's labels to the built model (replacing any of the same name): PRISM's :proplabels.
  /// `constants` gives the properties' undefined constants (extra names are ignored).
  void define_labels(BuiltModel& built, const ConstantValues& constants) const;
  /// Property i on the built model, its state formulas evaluated to sets of the model's states (so the
  /// result only applies to that model). Throws LanguageError or ModelError (an unknown label, ...).
  /// Only for properties that are one P or R operator of F or U (step-bounded) over state formulas; others
  /// throw LanguageError (use check()).
  [[nodiscard]] Property instantiate(std::size_t i, const BuiltModel& built, const ConstantValues& constants) const;

  /// Checks property i on the built model (every operator, filters, PRISM's default filter). Throws
  /// LanguageError or ModelError for a fault (an unknown label, P=? on an MDP, a constant missing, ...).
  /// `analysis`, when given, is of built.model: what it kept from the properties checked before is reused.
  [[nodiscard]] PropertyResult check(std::size_t i, const BuiltModel& built, const ConstantValues& constants,
                                     const SolverOptions& options, Solver& solver,
                                     ModelAnalysis* analysis = nullptr) const;
  /// The same in exact rational arithmetic (PRISM's -exact): P and R operators of F and U, unbounded, alone
  /// and over state formulas without operators, on DTMCs and MDPs; anything else is Unsupported.
  [[nodiscard]] PropertyResult check_exact(std::size_t i, const BuiltModel& built, const ConstantValues& constants,
                                           const SolverOptions& options, Solver& solver) const;
  /// The line where property i starts, and where the item before it ended (its comment lies between: what
  /// PRISM's test mode reads RESULT specifications from).
  [[nodiscard]] std::pair<std::uint32_t, std::uint32_t> lines(std::size_t i) const;
  /// The text between the item before property i and the property (comments, where RESULT lines live).
  [[nodiscard]] std::string comment(std::size_t i) const;
  /// Why property i is not checked (a construct carepath does not check), or empty.
  [[nodiscard]] const std::string& refusal(std::size_t i) const;
  /// The values of the file's own constants (defined, or given; those left without one are left out).
  [[nodiscard]] ConstantValues constant_values(const BuiltModel& built, const ConstantValues& given) const;
  /// The model's type (from the model file the properties were read for).
  [[nodiscard]] ModelType model_type() const noexcept;

 private:
  std::shared_ptr<detail::PropertyFile> file_;
};

}  // namespace carepath::mdp::prism
