// Mission ordering (paper Section 2; framework-spec §6): visit unordered tasks from a start and finish at
// an end node, in the order that maximises the product of the legs' success probabilities — exactly, by
// dynamic programming over subsets (Held–Karp) instead of the original's brute force over permutations.
#pragma once

#include <carepath/core/environment.hpp>
#include <carepath/planner/path_finding.hpp>
#include <carepath/planner/profile.hpp>

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace carepath::planner {

struct MissionPlan {
  std::vector<core::NodeId> order;           ///< start, the tasks in visiting order, end (when given)
  double success_product = 0.0;              ///< product of the legs' success values (see MissionPlanner)
  double distance = 0.0;                     ///< sum of the legs' lengths
  std::vector<core::NodeId> shortest_order;  ///< the minimum-distance order (same form)
  double shortest_distance = 0.0;
};

/// Leg values, by profile (legs are max-probability paths on the base map):
/// - york2022: success = round(prod Ps, 6), distance = round(length, 2), as Mission.py (numpy's rounding: the
///   products are numpy floats); a leg between equal nodes is skipped; the plan is the first permutation in
///   itertools.permutations order whose left-to-right product equals the maximum exactly, as Mission.py's
///   brute force keeps (Held–Karp gives the maximum, a search in permutation order pruned by a backward
///   Held–Karp bound finds that permutation: ProfileRules::first_maximum_in_permutation_order).
/// - paper: success = the leg's reach probability prod Ps/(Ps+Pf), with prod Ps as a tie-break; no rounding;
///   among equal orders Held–Karp keeps, state by state, the predecessor task of the smallest position.
/// At most 20 tasks (2^20 x 20 subset states).
/// The mission an executive or a campaign runs: one phase (unordered `tasks`, then `end`: the paper's and
/// Table 1's form), or carepath-mission/1's phases with human tasks, plus timed task events.
struct MissionSpec {
  std::string name;
  std::vector<core::NodeId> tasks;  ///< one-phase form: the unordered tasks ...
  core::NodeId end = 0;             ///< ... and the end (both unused when `phases` is given)
  std::vector<core::MissionPhase> phases;
  std::vector<core::TaskEvent> events;
  /// `phases`, or the one phase {tasks, no human tasks, end}.
  [[nodiscard]] std::vector<core::MissionPhase> all_phases() const;
  /// True for the one-phase form without events (what Table 1 and the paper run).
  [[nodiscard]] bool single_phase() const noexcept { return phases.empty() && events.empty(); }
};

/// The MissionSpec of an environment's mission (its phases and events, or its tasks and end). Throws
/// std::invalid_argument when it has neither phases nor an end.
[[nodiscard]] MissionSpec mission_spec(const core::Mission& mission);

/// The mission a campaign runs (what `carepath simulate --mission NAME` and the Python `simulate` pick): the
/// environment's mission `name`, or without a name the profile's own (the bungalow's `code_mission_one` for
/// york2022, `paper_evaluation` for paper), else the first with tasks and an end or with phases. Throws
/// std::invalid_argument naming `source` (the file) for an unknown name or a mission it cannot run.
[[nodiscard]] MissionSpec choose_mission(const core::Environment& environment, std::string_view source,
                                         std::string_view name, Profile profile);

class MissionPlanner {
 public:
  static constexpr std::size_t kMaxTasks = 20;
  MissionPlanner(const core::Environment& environment, const ProfileRules& rules);
  MissionPlanner(const core::Environment& environment, Profile profile)
      : MissionPlanner(environment, profile_rules(profile)) {}
  /// Throws std::invalid_argument for an unknown node or more than kMaxTasks tasks. With `heat`, the legs are
  /// the max-probability paths on that map instead of the base map (re-planning around a human).
  [[nodiscard]] MissionPlan plan(core::NodeId start, std::span<const core::NodeId> tasks,
                                 std::optional<core::NodeId> end, const core::HeatOverlay* heat = nullptr);
  /// The value a leg of `path` has in this profile's product (york2022: round(prod Ps, 6); paper: the reach
  /// probability prod Ps/(Ps+Pf)), 0 when no path was found.
  [[nodiscard]] double leg_success(const Path& path) const noexcept;

 private:
  const core::Environment* env_;
  ProfileRules rules_;
  PathFinder finder_;
  std::vector<double> value_, tie_;
  std::vector<std::uint8_t> parent_, reached_;
};

}  // namespace carepath::planner
