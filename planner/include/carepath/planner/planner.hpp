// Algorithm 1 of Hamilton et al. (FMAS 2022): find the shortest-distance and the highest-probability paths,
// validate each in process, keep the better one; optionally a third candidate, the optimal policy's path.
#pragma once

#include <carepath/planner/path_finding.hpp>
#include <carepath/planner/profile.hpp>
#include <carepath/planner/synthesis.hpp>
#include <carepath/planner/validation.hpp>

#include <cstdint>
#include <optional>
#include <string_view>

namespace carepath::planner {

enum class Selection { kDistance, kProbability, kOptimal };
[[nodiscard]] constexpr std::string_view selection_name(Selection s) noexcept {
  return s == Selection::kDistance ? "distance" : s == Selection::kProbability ? "probability" : "optimal";
}

struct PlannerOptions {
  ProfileRules rules{};         ///< the profile's rules (profile_rules); the paper's by default
  bool synthesise = false;      ///< also compute the optimal policy's path (a third candidate)
  bool select_optimal = false;  ///< choose the optimal path instead of Algorithm 1's choice (implies synthesise)
};

struct Candidate {
  Path path;
  Validation validation;
};

/// Whether plan() could plan at all. Not kPlanned: the candidates are refused (their validations say why,
/// Validation::valid() is false) and chosen() is an empty path — hold, do not move.
enum class PlanStatus : std::uint8_t {
  kPlanned,       ///< both searches ran; a candidate may still be unreachable (path.found false, kNoPath)
  kUnknownStart,  ///< `from` is not a node of the environment
  kUnknownGoal,   ///< `to` is not a node of the environment
};
[[nodiscard]] constexpr std::string_view plan_status_name(PlanStatus s) noexcept {
  return s == PlanStatus::kPlanned ? "planned" : s == PlanStatus::kUnknownStart ? "unknown-start" : "unknown-goal";
}

struct Plan {
  PlanStatus status = PlanStatus::kPlanned;
  Candidate distance;
  Candidate probability;
  std::optional<Candidate> optimal;
  double optimal_value = 0.0;  ///< Pmax over all policies, when synthesised
  Selection selected = Selection::kDistance;
  [[nodiscard]] const Candidate& chosen() const noexcept {
    return selected == Selection::kDistance ? distance : selected == Selection::kProbability ? probability : *optimal;
  }
  /// A path to follow: planned, the chosen candidate found and validated.
  [[nodiscard]] bool has_path() const noexcept {
    return status == PlanStatus::kPlanned && chosen().path.found && chosen().validation.valid();
  }
};

/// Thread-compatible: one per thread; it keeps a pointer to the environment, which must outlive it and may be
/// shared (const) by every thread's planner. The robot's view of the map is the overlay (heat map) passed to
/// plan(), or the base map.
class Planner {
 public:
  Planner(const core::Environment& environment, PlannerOptions options = {});

  /// Algorithm 1, lines 3-14. `paper`: both paths validated on the map they were found on (the heated one);
  /// the higher validated probability wins, and on equal probabilities the shorter path (carepath's reading
  /// of the paper: the distance path, found by distance, is the shorter one). `york2022`: validated on the
  /// base map, values rounded to 5 decimals, the distance path kept on ties (`>=`), as the original
  /// __Validate. Unknown nodes give a plan with status kUnknownStart/kUnknownGoal (no exception).
  /// The returned reference is the planner's own storage: valid until the next plan() call or the planner's
  /// end, and overwritten by the next call. Without synthesis, after the first calls have sized the paths'
  /// storage (the longest path so far), plan() allocates nothing and never throws.
  const Plan& plan(core::NodeId from, core::NodeId to, const core::HeatOverlay* heat);

  [[nodiscard]] const PlannerOptions& options() const noexcept { return options_; }

 private:
  const core::Environment* env_;
  PlannerOptions options_;
  PathFinder finder_;
  Validator validator_;
  Synthesiser synthesiser_;
  Plan plan_;
};

}  // namespace carepath::planner
