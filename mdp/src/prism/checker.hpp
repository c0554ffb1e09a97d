// Internal: evaluates PRISM property expressions over every state of a built model, as PRISM's explicit
// StateModelChecker does (checkExpression -> StateValues): model expressions state by state, labels as
// sets, property operators by the engine (probabilistic, reward and steady-state operators, filters).
#pragma once

#include <carepath/mdp/analysis.hpp>
#include <carepath/mdp/prism_properties.hpp>

#include "property_file.hpp"

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace carepath::mdp::prism::detail {

/// One value per state, of one type (booleans and integers in `integer`, doubles in `real`).
struct StateValues {
  ValueType type = ValueType::kBool;
  std::vector<std::int64_t> integer;
  std::vector<double> real;
  bool single = false;                             ///< the same value everywhere (a filter's result)
  std::optional<std::pair<double, double>> range;  ///< filter(range, ...): the interval

  [[nodiscard]] std::size_t size() const noexcept { return type == ValueType::kDouble ? real.size() : integer.size(); }
  [[nodiscard]] Value at(std::size_t s) const {
    switch (type) {
      case ValueType::kDouble:
        return Value::of_double(real[s]);
      case ValueType::kBool:
        return Value::of_bool(integer[s] != 0);
      default:
        return Value::of_int(integer[s]);
    }
  }
  [[nodiscard]] double number(std::size_t s) const {
    return type == ValueType::kDouble ? real[s] : static_cast<double>(integer[s]);
  }
};

class Checker {
 public:
  /// `options` and `solver` may be null when only model expressions and labels are evaluated.
  /// `analysis`, when given, is of built.model and kept across properties (ModelAnalysis).
  Checker(const PropertyFile& file, const BuiltModel& built, std::vector<Value> constants, const SolverOptions* options,
          Solver* solver, ModelAnalysis* analysis = nullptr);

  [[nodiscard]] StateValues values(const Expression& e);
  [[nodiscard]] BitSet states(const Expression& e);
  /// A whole property: its values, then PRISM's default filter (forall / state / range over "init").
  [[nodiscard]] PropertyResult check_property(const Expression& e);
  /// The same in rational arithmetic (PropertySource::check_exact's scope).
  [[nodiscard]] PropertyResult check_property_exact(const Expression& e);

 private:
  struct Bounds {
    bool has_lower = false, has_upper = false;
    double lower = 0.0, upper = 0.0;  ///< time (CTMC) or steps (as doubles), strictness applied for steps
  };

  StateValues plain(const Expression& e);
  StateValues elementwise(const Expression& e);
  StateValues check_operator(const Expression& e);
  StateValues filter(const OperatorNode& n, const Expression& e);
  std::vector<double> probabilities(const OperatorNode& n, const Expression& e, Objective objective, bool top);
  std::vector<double> until(const BitSet* phi, const BitSet& psi, const Bounds& bounds, Objective objective, bool top);
  std::vector<double> rewards(const OperatorNode& n, const Expression& e, Objective objective, bool top);
  std::vector<double> total_rewards(const RewardStructure& reward, Objective objective, bool top);
  const RewardStructure& reward_structure(const OperatorNode& n, const Expression& e);
  std::vector<double> steady_state(const OperatorNode& n, const Expression& e);
  BitSet path_quantifier(const OperatorNode& n, const Expression& e);
  Bounds bounds_of(const OperatorNode& n, const Expression& e);
  Value constant(const Expression& e);
  const BitSet& label(const Expression& e);
  const BitSet& initial_states();
  void record(const Result& r, bool top);
  // A step-bounded or iterative analysis (its steps, `method`, and a status that is not kConverged) and a
  // transient one (also its error bound): both estimates when cut short.
  void record(const StepsTaken& taken, MethodUsed method);
  void record(const TransientResult& t);
  [[noreturn]] void fail(Position at, const std::string& problem) const;
  [[noreturn]] void refuse(Position at, const std::string& problem) const;  ///< throws Unsupported

  const PropertyFile& file_;
  const BuiltModel& built_;
  std::vector<Value> constants_;
  const SolverOptions* options_;
  Solver* solver_;
  ModelAnalysis* analysis_;
  // The solver's two entry points on built_.model, through analysis_ when there is one.
  void reachability(const BitSet* avoid, const BitSet& target, Objective objective, const SolverOptions& options,
                    Result& r);
  void total_reward(const RewardStructure& reward, const BitSet& target, Objective objective,
                    const SolverOptions& options, Result& r);
  std::map<std::string, std::shared_ptr<BitSet>, std::less<>> file_labels_;
  std::vector<std::string> labels_in_progress_;
  int depth_ = 0;  ///< nesting of operators being checked (0: the property's own)
  PropertyResult report_;
};

}  // namespace carepath::mdp::prism::detail
