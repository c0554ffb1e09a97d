// The executive: one episode of the paper's evaluation (Section 3) as the step loop of framework-spec §7 —
// human prediction, heat map, re-plan (Algorithm 1 when validation is on), human move, robot move or hold,
// waypoints, redirects and failure. Both profiles; each quirk of the original code is a named option.
#pragma once

#include <carepath/core/environment.hpp>
#include <carepath/core/heat_overlay.hpp>
#include <carepath/planner/heat_map.hpp>
#include <carepath/planner/human.hpp>
#include <carepath/planner/mission.hpp>
#include <carepath/planner/path_finding.hpp>
#include <carepath/planner/planner.hpp>
#include <carepath/planner/profile.hpp>
#include <carepath/planner/random.hpp>

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace carepath::planner {

/// Where a redirected human is sent (framework-spec §7.4, §9.8). Forbidden are the robot's remaining waypoints
/// and the nodes of its current path.
enum class RedirectTargets {
  /// paper: a uniform choice among the safe nodes that are neither forbidden nor the human's own node; among
  /// all such nodes when no safe node qualifies. The safe list never changes.
  kSafeNodes,
  /// york2022, as the original: one safe list per run (per uncertainty level) loses every forbidden node for
  /// good; while it has entries the human goes to one of them, once it is empty to any node not forbidden.
  /// Episodes depend on earlier ones only until the list is empty (a few hundred to a few thousand episodes);
  /// run_campaign plays that prefix in episode order, so results stay independent of threads and shards.
  kSafeListPerRun,
  /// york2022's steady state: every episode starts with the list already empty.
  kSafeListExhausted,
  /// Every episode starts with the full list and consumes it for the rest of the episode only.
  kSafeListPerEpisode,
  /// york2022 before 2022-05-17 (commit d83ace8): a uniform choice among the safe nodes that are nowhere in
  /// the robot's mission plan (start and visited waypoints included); the list never changes. (The original
  /// redraws for ever when every safe node is in the plan; here the fallback of kSafeNodes applies.)
  kSafeNodesNotInPlan,
  /// york2022's default, Table 1 as it was run: kSafeNodesNotInPlan at uncertainty 0 and kSafeListPerRun at
  /// every other level. The runs spanned 2022-05-16..19 and the rule changed on 05-17; only this mix matches all
  /// eleven rows at the 99% level (docs/reproduction.md has the evidence: each rule alone misses rows).
  kTable1AsRun,
};

/// The rule an uncertainty level actually uses (kTable1AsRun resolved; any other rule unchanged).
[[nodiscard]] RedirectTargets redirect_targets_at(RedirectTargets rule, double uncertainty) noexcept;
[[nodiscard]] std::string_view redirect_targets_name(RedirectTargets r) noexcept;
[[nodiscard]] std::optional<RedirectTargets> parse_redirect_targets(std::string_view name) noexcept;

/// What the robot does when the human's heat holds it (issue 21; the paper's future work). The decision is
/// taken where the paper redirects: after `redirect_after_holds` consecutive holds.
enum class HoldStrategy : std::uint8_t {
  /// The paper's: ask an idle human to move to a safe location (a redirect); the robot keeps its order.
  kRedirect,
  /// Re-plan instead: go to another remaining unordered task of the phase first (Executive::replan has the exact
  /// rule); never asks the human. When no re-ordering helps the robot keeps holding.
  kReplan,
  /// Re-plan when a re-ordering helps, otherwise redirect as the paper does.
  kReplanThenRedirect,
};
[[nodiscard]] std::string_view hold_strategy_name(HoldStrategy s) noexcept;
[[nodiscard]] std::optional<HoldStrategy> parse_hold_strategy(std::string_view name) noexcept;

/// Everything that defines the behaviour of an episode. Defaults are the paper's; executive_options(kYork2022)
/// gives the original code's. All plain values: copy freely, one per planner.
struct ExecutiveOptions {
  Profile profile = Profile::kPaper;
  /// Algorithm 1 at every step: validate the distance and the probability path, keep the better. Off: the
  /// robot follows the max-probability path, as the original's evaluation (its PRISM call was switched off).
  bool validate = true;
  double move_threshold = 0.9;             ///< hold when the next move's success probability is below this
  std::uint32_t hold_limit = 10;           ///< this many consecutive holds fail the episode ("stuck")
  std::uint32_t redirect_after_holds = 2;  ///< ask an idle human to move after this many consecutive holds
  HeatOptions heat;                        ///< rules 1-4 of the heat map (profile-dependent, see heat_options)
  ProfileRules rules{};                    ///< the planner's profile rules (profile_rules): selection, legs, search
  RedirectTargets redirect_targets = RedirectTargets::kSafeNodes;
  /// Quirk §9.13 (york2022: true): the robot moves on the heat map made from the human's position before the
  /// human's move in the same step. paper: false — the human moves, then the robot perceives it and plans.
  bool plan_before_human_moves = false;
  /// Quirk §9.12 (york2022: false): a human completes its task only by a predicted step onto it, so at
  /// uncertainty 1 it never does and no second redirect is ever issued. paper: true — arriving is arriving.
  bool task_done_on_any_arrival = true;
  /// Quirk §7.2.6 / §9.9: the original's "five consecutive returns fail the mission" can never fire. 0 keeps
  /// it dead (both profiles); k > 0 makes k consecutive stays (the "return" outcome) a failure.
  std::uint32_t consecutive_return_limit = 0;
  /// Quirk §7.2.6 (york2022: true): the draw is round(U(0, S+R+F), 5), numpy's rounding, against the
  /// rounded heat-map triple; paper: an unrounded U(0, S+R+F).
  bool round_draw = false;
  /// Not in the original (it has no limit): an episode that has not ended after this many steps stops as
  /// failed with cause kStepLimit, so a pathological input cannot loop for ever.
  std::uint32_t max_steps = 10000;
  /// Held by the human's heat: redirect the human (the paper), or re-order the remaining tasks (HoldStrategy).
  HoldStrategy strategy = HoldStrategy::kRedirect;
  /// Multi-phase missions: a robot that has waited this many consecutive steps for the human's tasks of a
  /// phase fails the episode (cause kWaitLimit); the human may never finish (york2022 at uncertainty 1).
  std::uint32_t wait_limit = 200;
};

/// The options of a profile: paper (validate on, symmetric heat, any arrival completes a task, ...) or
/// york2022 (validate off, numpy rounding, pre-move heat map, predicted steps only, one safe list per run).
[[nodiscard]] ExecutiveOptions executive_options(Profile profile);

enum class EpisodeOutcome : std::uint8_t { kSuccess, kCatastrophic, kStuck, kReturns, kStepLimit, kWaitLimit };
[[nodiscard]] std::string_view episode_outcome_name(EpisodeOutcome o) noexcept;

/// What happened in one episode.
struct EpisodeResult {
  EpisodeOutcome outcome = EpisodeOutcome::kSuccess;
  [[nodiscard]] bool success() const noexcept { return outcome == EpisodeOutcome::kSuccess; }
  core::NodeId robot_start = 0;
  core::NodeId human_start = 0;
  std::uint32_t steps = 0;
  std::uint32_t holds = 0;
  std::uint32_t redirects = 0;
  std::uint32_t validations = 0;      ///< validation models built and solved (2 per step with validation on)
  std::uint32_t distance_chosen = 0;  ///< steps on which Algorithm 1 kept the distance path
  std::uint32_t replans = 0;          ///< re-orderings around the human (HoldStrategy kReplan*)
  std::uint32_t waits = 0;            ///< steps the robot waited for the human's tasks of a phase
  std::uint32_t events = 0;           ///< task events that changed the mission (added, cancelled, prioritised)
  std::uint32_t phases_done = 0;      ///< phases completed (all of them on success)
};

enum class RobotAction : std::uint8_t { kMove, kStay, kFail, kHold, kRedirect, kArrive, kWait, kReplan };
[[nodiscard]] std::string_view robot_action_name(RobotAction a) noexcept;

/// One step of a traced episode.
struct TraceStep {
  std::uint32_t step = 0;
  core::NodeId robot_from = 0, robot_to = 0, robot_target = 0, next_node = 0;
  core::OutcomeTriple move;   ///< the triple of the move attempted (or held at)
  double path_success = 0.0;  ///< the chosen path's validated Pmax (validation on), else prod Ps
  Selection selected = Selection::kProbability;
  RobotAction action = RobotAction::kHold;
  std::uint32_t consecutive_holds = 0;
  core::NodeId human_from = 0, human_to = 0;
  HumanMoveKind human_move = HumanMoveKind::kHold;
  std::optional<core::NodeId> human_task;  ///< the human's task after this step (a redirect target)
  std::uint32_t waypoint = 0;              ///< index of the robot's current waypoint in the plan after the step
  std::uint32_t phase = 0;                 ///< the mission phase after the step (0-based)
};

/// Runs episodes of one mission on one environment. One per thread: it owns the planner, the path finders,
/// the human model, the heat overlay and a per-start cache of mission plans; after the first episode from
/// each start node a step allocates nothing (the trace, when asked for, grows) — except a step that applies a
/// task event or re-plans around the human, which re-orders through the mission planner.
class Executive {
 public:
  /// `tasks` are the unordered task nodes, `end` the final node (framework-spec §6: one phase, start fixed).
  /// Throws std::invalid_argument for a task or end that is not a node, more than MissionPlanner::kMaxTasks
  /// tasks, a threshold outside [0, 1], or a hold or wait limit of 0.
  Executive(const core::Environment& environment, std::vector<core::NodeId> tasks, core::NodeId end,
            ExecutiveOptions options = {});
  /// A mission of phases (each: unordered robot tasks, human tasks done in the listed order, the end that
  /// closes it, where the robot waits for the human) and timed task events. Throws as above, also for an
  /// event naming a phase the mission does not have.
  Executive(const core::Environment& environment, const MissionSpec& mission, ExecutiveOptions options = {});

  /// One episode at `uncertainty` from given starts, drawing from `random` in the original's order: per step
  /// the human's U[0,1) [and neighbour], the robot's outcome draw (not on a hold) [and a redirect target].
  EpisodeResult run(core::NodeId robot_start, core::NodeId human_start, double uncertainty, UniformSource& random,
                    std::vector<TraceStep>* trace = nullptr);

  /// One episode with random starts (human first, then robot, uniform over the nodes, as §7.1).
  EpisodeResult run(double uncertainty, UniformSource& random, std::vector<TraceStep>* trace = nullptr);

  /// The safe list of kSafeListPerRun, carried from one run() to the next: full again, empty, or asked after.
  void reset_safe_list() noexcept;
  void exhaust_safe_list() noexcept;
  [[nodiscard]] bool safe_list_empty() const noexcept { return safe_list_size() == 0; }
  [[nodiscard]] std::size_t safe_list_size() const noexcept;

  /// The first phase's plan from a start node (cached): start, tasks in order, end.
  const MissionPlan& mission_plan(core::NodeId start);
  [[nodiscard]] std::size_t phase_count() const noexcept { return phases_.size(); }

  [[nodiscard]] const ExecutiveOptions& options() const noexcept { return options_; }
  [[nodiscard]] const core::Environment& environment() const noexcept { return *env_; }

 private:
  core::NodeId redirect_target(std::span<const core::NodeId> plan, std::size_t waypoint,
                               std::span<const core::NodeId> robot_path, core::NodeId human, UniformSource& random);

  struct EpisodeState;
  void start_phase(std::size_t phase, core::NodeId robot, EpisodeState& state, EpisodeResult& result);
  void fire_events(core::TaskEvent::Trigger trigger, std::uint32_t now, core::NodeId robot, EpisodeState& state,
                   EpisodeResult& result);
  void apply_event(const core::TaskEvent& event, core::NodeId robot, EpisodeState& state, EpisodeResult& result);
  void reorder(core::NodeId robot, EpisodeState& state);
  bool replan(core::NodeId robot, EpisodeState& state);

  const core::Environment* env_;
  std::vector<core::MissionPhase> phases_;
  std::vector<core::TaskEvent> events_;
  ExecutiveOptions options_;
  Planner planner_;
  PathFinder finder_;
  HumanModel human_;
  MissionPlanner mission_planner_;
  core::HeatOverlay heat_;
  Path path_;
  std::vector<std::optional<MissionPlan>> plans_;        // the first phase's, by start node
  std::vector<std::optional<MissionPlan>> later_plans_;  // phase p >= 1 from the previous end, unchanged tasks
  // Per episode (capacity kept between episodes):
  std::vector<core::NodeId> order_;                     // the current phase's waypoints: start, tasks, end
  std::vector<std::vector<core::NodeId>> phase_tasks_;  // each phase's unordered tasks after events
  std::vector<std::uint8_t> phase_changed_;             // by phase: an event changed its tasks
  std::vector<std::uint8_t> event_fired_;               // by event
  std::vector<core::NodeId> priority_;                  // prioritised tasks of the current phase, first = next
  std::vector<core::NodeId> remaining_, best_order_;    // scratch
  Path replan_path_;                                    // scratch of replan()
  std::vector<std::uint8_t> forbidden_;                 // by node, scratch
  std::vector<std::uint8_t> safe_left_;                 // by node: still in the episode's safe list
  std::vector<core::NodeId> candidates_;                // scratch
  RedirectTargets rule_ = RedirectTargets::kSafeNodes;  // options_.redirect_targets at this run's level
};

}  // namespace carepath::planner
