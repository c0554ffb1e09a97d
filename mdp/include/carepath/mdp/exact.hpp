// Exact rational model checking, as PRISM's -exact and Storm's --exact: reachability probabilities and
// expected total rewards of DTMCs and MDPs in GMP rationals, by graph precomputation and policy iteration
// with exact linear solves. Each probability and reward of the model is read as the simplest fraction within
// 8 units in the last place of its double: the decimal written in a file (0.95 is 19/20), a small fraction
// (1/3), or one computed in floating point (1-0.7 is 3/10); each distribution must then sum to exactly 1.
#pragma once

#include <carepath/mdp/bit_set.hpp>
#include <carepath/mdp/model.hpp>
#include <carepath/mdp/solver.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace carepath::mdp {

/// A rational as PRISM -exact prints it: "98023046875/99837566668", "0", "1", "Infinity".
struct ExactValue {
  std::string text = "0";
  double approximate = 0.0;  ///< the nearest double (infinity for "Infinity")
  bool infinite = false;
  friend bool operator==(const ExactValue&, const ExactValue&) = default;
};

struct ExactResult {
  std::vector<ExactValue> values;   ///< every state's value
  std::uint64_t policy_rounds = 0;  ///< policy iteration rounds (0 for a DTMC)
  std::uint64_t linear_solves = 0;  ///< exact linear systems solved
  std::size_t largest_system = 0;   ///< unknowns of the largest one
};

struct ExactOptions {
  /// A policy to start policy iteration from (one choice index within each state), e.g. the floating-point
  /// solver's optimal one, so that rounds are few; empty: the first choice (or, for rewards, a proper one).
  std::vector<std::uint32_t> initial_policy{};
  /// Refuse systems above this many unknowns (dense rational elimination is cubic): a clear error.
  std::size_t max_unknowns = 4000;
};

/// P{max,min}(!avoid U target) exactly. Throws ModelError for a model too large for exact elimination.
[[nodiscard]] ExactResult exact_reachability(const Model& model, const BitSet* avoid, const BitSet& target,
                                             Objective objective, const ExactOptions& options = {});
/// R{max,min}[F target] exactly (infinite where the target is missed with positive probability, as PRISM).
[[nodiscard]] ExactResult exact_total_reward(const Model& model, const RewardStructure& reward, const BitSet& target,
                                             Objective objective, const ExactOptions& options = {});

/// The simplest fraction (smallest denominator) within 8 units in the last place of x, as text ("19/20").
[[nodiscard]] std::string simplest_fraction(double x);

}  // namespace carepath::mdp
