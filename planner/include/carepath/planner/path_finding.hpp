// The paper's two path finders (Section 2, Algorithm 1 lines 3-4): Dijkstra by distance, and the search for
// the path of highest success probability — in the `york2022` profile exactly as the original code's
// Graph.Dijkstra (framework-spec §2), in the `paper` profile a proper max-probability Dijkstra.
#pragma once

#include <carepath/core/environment.hpp>
#include <carepath/core/heat_overlay.hpp>
#include <carepath/planner/profile.hpp>

#include <cstdint>
#include <utility>
#include <vector>

namespace carepath::planner {

/// A path and what it is worth on the map it was found on.
struct Path {
  std::vector<core::NodeId> nodes;  ///< from start to goal; [start] when start == goal
  bool found = false;
  double length = 0.0;             ///< sum of distances, accumulated start to goal
  double success_product = 1.0;    ///< prod Ps over the edges (the original code's "probability")
  double reach_probability = 1.0;  ///< prod Ps / (Ps + Pf): the chance of arriving when stays are retried

  /// Back to a default Path, keeping the node list's capacity (no allocation on reuse).
  void reset() noexcept {
    nodes.clear();
    found = false;
    length = 0.0;
    success_product = 1.0;
    reach_probability = 1.0;
  }
};

/// Sets path.found and recomputes length, success_product and reach_probability of path.nodes (edges taken
/// in order from the start, triples through the overlay when given). Every consecutive pair must be an edge.
void measure_path(const core::Environment& environment, const core::HeatOverlay* overlay, Path& path);

/// Path searches over one environment. Holds its own workspace (labels, heap), sized once: reuse one
/// PathFinder per thread and the searches allocate nothing but the result's node list growth.
class PathFinder {
 public:
  explicit PathFinder(const core::Environment& environment);

  /// Dijkstra on distance; `overlay` (optional) is ignored for distances but kept for symmetry of use.
  /// york2022 and paper agree here: binary heap of (distance, node), neighbours ascending, strict `<`.
  void shortest_distance(core::NodeId from, core::NodeId to, Path& out);

  /// Highest success probability on the (optionally heated) map.
  /// - york2022: label-correcting search on prod Ps with the original's min-heap of (probability, node),
  ///   strict `>`, and an edge of Ps = 0 counted as 0.05 (so a path always exists).
  /// - paper: Dijkstra maximising prod Ps/(Ps+Pf) — the probability validation computes — with the shorter
  ///   length, then the higher prod Ps, as tie-breaks (exact ties: equal in floating point); blocked edges
  ///   (Ps = 0) are not used, so the goal may be unreachable (found = false).
  void max_probability(core::NodeId from, core::NodeId to, const core::HeatOverlay* overlay, ProbabilitySearch search,
                       Path& out);
  /// The same with the profile's search (profile_rules(profile).probability_search).
  void max_probability(core::NodeId from, core::NodeId to, const core::HeatOverlay* overlay, Profile profile,
                       Path& out) {
    max_probability(from, to, overlay, profile_rules(profile).probability_search, out);
  }

  [[nodiscard]] const core::Environment& environment() const noexcept { return *env_; }

 private:
  void reconstruct(core::NodeId from, core::NodeId to, const core::HeatOverlay* overlay, Path& out) const;
  const core::Environment* env_;
  std::vector<double> label_, tie_, length_;
  std::vector<core::NodeId> previous_;
  std::vector<std::pair<double, core::NodeId>> heap_;
  struct Entry {
    double reach, length, success;
    core::NodeId node;
  };
  std::vector<Entry> heap2_;
  std::vector<std::uint8_t> done_;
};

}  // namespace carepath::planner
