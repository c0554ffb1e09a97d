// Algorithm 1 of Hamilton et al. (FMAS 2022): find the shortest-distance and the highest-probability paths,
// validate each in process, keep the better one; optionally a third candidate, the optimal policy's path.
#pragma once

#include <carepath/planner/path_finding.hpp>
#include <carepath/planner/profile.hpp>
#include <carepath/planner/synthesis.hpp>
#include <carepath/planner/validation.hpp>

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

struct Plan {
  Candidate distance;
  Candidate probability;
  std::optional<Candidate> optimal;
  double optimal_value = 0.0;  ///< Pmax over all policies, when synthesised
  Selection selected = Selection::kDistance;
  [[nodiscard]] const Candidate& chosen() const noexcept {
    return selected == Selection::kDistance ? distance : selected == Selection::kProbability ? probability : *optimal;
  }
};

/// One per thread. The robot's view of the map is the overlay (heat map) passed to plan(), or the base map.
class Planner {
 public:
  Planner(const core::Environment& environment, PlannerOptions options = {});

  /// Algorithm 1, lines 3-14. `paper`: both paths validated on the map they were found on (the heated
  /// one), the distance path kept only if strictly better. `york2022`: validated on the base map, values
  /// rounded to 5 decimals, the distance path kept on ties (`>=`), as the original __Validate.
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
