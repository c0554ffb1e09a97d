// Outcome triples of a move: success, stay-and-retry, catastrophic failure (the paper's Ps, Pr, Pf).
// Also the original code's rule for files that give only Ps: Pr = 1 - Ps, Pf = 0.
#pragma once

#include <cmath>

namespace carepath::core {

/// Probabilities of the three outcomes of attempting one move along a directed edge.
struct OutcomeTriple {
  double success = 1.0;  ///< Ps: the robot arrives at the edge's head.
  double retry = 0.0;    ///< Pr: the robot stays where it is and may try again.
  double fail = 0.0;     ///< Pf: catastrophic failure (the failure state 0 of the validation models).

  friend bool operator==(const OutcomeTriple&, const OutcomeTriple&) = default;
};

/// How far from 1 a triple's sum may be.
inline constexpr double kOutcomeSumTolerance = 1e-12;

/// The original code's rule for a level given only by its success probability (Pr = 1 - Ps, Pf = 0).
[[nodiscard]] inline OutcomeTriple outcome_from_success(double success) noexcept {
  return OutcomeTriple{success, 1.0 - success, 0.0};
}

/// True when every component is a finite number in [0, 1] and the three sum to 1 within 1e-12.
[[nodiscard]] inline bool is_valid_outcome(const OutcomeTriple& t) noexcept {
  auto in_unit = [](double p) { return std::isfinite(p) && p >= 0.0 && p <= 1.0; };
  return in_unit(t.success) && in_unit(t.retry) && in_unit(t.fail) &&
         std::abs(t.success + t.retry + t.fail - 1.0) <= kOutcomeSumTolerance;
}

/// The triple scaled to sum to 1 when it misses by more than 1e-12 (york2022's rounded heat-map triples miss
/// by ~1e-5; the original samples against their actual sum, which is what scaling does). A zero triple stays.
[[nodiscard]] inline OutcomeTriple normalised(const OutcomeTriple& t) noexcept {
  const double sum = t.success + t.retry + t.fail;
  if (std::abs(sum - 1.0) <= kOutcomeSumTolerance || !(sum > 0.0)) return t;
  return OutcomeTriple{t.success / sum, t.retry / sum, t.fail / sum};
}

}  // namespace carepath::core
