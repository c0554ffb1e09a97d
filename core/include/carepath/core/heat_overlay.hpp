// A per-directed-edge override of the outcome triples on top of an Environment (the paper's Section 2.2
// "heat map" of the human's predicted path). The base map is never mutated; reads are O(1).
#pragma once

#include <carepath/core/environment.hpp>

#include <cstdint>
#include <span>
#include <vector>

namespace carepath::core {

/// Outcome triples as the robot sees them: the base map's, except where heated.
/// Sized once at construction; set() and clear() never allocate, so an overlay can be reused per step.
class HeatOverlay {
 public:
  explicit HeatOverlay(const Environment& environment);

  /// Overrides the triple of one directed edge. Returns false (and changes nothing) when the id is out
  /// of range or the triple is not a distribution (see is_valid_outcome).
  bool set(EdgeId edge, const OutcomeTriple& outcome) noexcept { return set(edge, outcome, kOutcomeSumTolerance); }
  /// The same with a looser sum check, for triples rounded as the original code rounds them (their sum
  /// may be off by about 1e-5); each component must still lie in [0, 1].
  bool set(EdgeId edge, const OutcomeTriple& outcome, double sum_tolerance) noexcept;
  /// Restores the base triples of every heated edge. Cost proportional to the number heated.
  void clear() noexcept;

  [[nodiscard]] const OutcomeTriple& outcome(EdgeId edge) const noexcept { return outcome_[edge]; }
  [[nodiscard]] bool is_heated(EdgeId edge) const noexcept { return heated_[edge] != 0; }
  [[nodiscard]] std::span<const EdgeId> heated_edges() const noexcept { return touched_; }
  [[nodiscard]] const Environment& environment() const noexcept { return *environment_; }

 private:
  const Environment* environment_;
  std::vector<OutcomeTriple> outcome_;
  std::vector<std::uint8_t> heated_;
  std::vector<EdgeId> touched_;
};

/// The triple of a directed edge as the robot sees it: the overlay's when one is given, else the base map's.
[[nodiscard]] inline const OutcomeTriple& outcome_of(const Environment& environment, const HeatOverlay* overlay,
                                                     EdgeId edge) noexcept {
  return overlay != nullptr ? overlay->outcome(edge) : environment.edge(edge).outcome;
}

}  // namespace carepath::core
