// Executive::run: the step loop of framework-spec §7 with the profile options of executive.hpp.
#include <carepath/planner/executive.hpp>

#include <fmt/core.h>

#include <algorithm>

#include <stdexcept>

namespace carepath::planner {

std::string_view redirect_targets_name(RedirectTargets r) noexcept {
  switch (r) {
    case RedirectTargets::kSafeNodes:
      return "safe-nodes";
    case RedirectTargets::kSafeListPerRun:
      return "safe-list-per-run";
    case RedirectTargets::kSafeListExhausted:
      return "safe-list-exhausted";
    case RedirectTargets::kSafeListPerEpisode:
      return "safe-list-per-episode";
    case RedirectTargets::kSafeNodesNotInPlan:
      return "safe-nodes-not-in-plan";
    case RedirectTargets::kTable1AsRun:
      return "table1-as-run";
  }
  return "?";
}

std::optional<RedirectTargets> parse_redirect_targets(std::string_view name) noexcept {
  for (auto r :
       {RedirectTargets::kSafeNodes, RedirectTargets::kSafeListPerRun, RedirectTargets::kSafeListExhausted,
        RedirectTargets::kSafeListPerEpisode, RedirectTargets::kSafeNodesNotInPlan, RedirectTargets::kTable1AsRun}) {
    if (redirect_targets_name(r) == name) return r;
  }
  return std::nullopt;
}

RedirectTargets redirect_targets_at(RedirectTargets rule, double uncertainty) noexcept {
  if (rule != RedirectTargets::kTable1AsRun) return rule;
  return uncertainty == 0.0 ? RedirectTargets::kSafeNodesNotInPlan : RedirectTargets::kSafeListPerRun;
}

std::string_view episode_outcome_name(EpisodeOutcome o) noexcept {
  switch (o) {
    case EpisodeOutcome::kSuccess:
      return "success";
    case EpisodeOutcome::kCatastrophic:
      return "catastrophic";
    case EpisodeOutcome::kStuck:
      return "stuck";
    case EpisodeOutcome::kReturns:
      return "returns";
    case EpisodeOutcome::kStepLimit:
      return "step-limit";
  }
  return "?";
}

std::string_view robot_action_name(RobotAction a) noexcept {
  switch (a) {
    case RobotAction::kMove:
      return "move";
    case RobotAction::kStay:
      return "stay";
    case RobotAction::kFail:
      return "fail";
    case RobotAction::kHold:
      return "hold";
    case RobotAction::kRedirect:
      return "redirect";
    case RobotAction::kArrive:
      return "arrive";
  }
  return "?";
}

ExecutiveOptions executive_options(Profile profile) {
  ExecutiveOptions o;
  o.profile = profile;
  o.heat = heat_options(profile);
  o.rules = profile_rules(profile);
  if (profile == Profile::kYork2022) {
    o.validate = false;
    o.redirect_targets = RedirectTargets::kTable1AsRun;
    o.plan_before_human_moves = true;
    o.task_done_on_any_arrival = false;
    o.round_draw = true;
  }
  return o;
}

Executive::Executive(const core::Environment& environment, std::vector<core::NodeId> tasks, core::NodeId end,
                     ExecutiveOptions options)
    : env_(&environment),
      tasks_(std::move(tasks)),
      end_(end),
      options_(options),
      planner_(environment, PlannerOptions{options.rules, false, false}),
      finder_(environment),
      human_(environment),
      mission_planner_(environment, options.rules),
      heat_(environment),
      plans_(environment.node_count() + 1),
      forbidden_(environment.node_count() + 1, 0),
      safe_left_(environment.node_count() + 1, 0) {
  for (core::NodeId t : tasks_) {
    if (!env_->has_node(t)) throw std::invalid_argument(fmt::format("mission task {} is not a node", t));
  }
  if (!env_->has_node(end_)) throw std::invalid_argument(fmt::format("mission end {} is not a node", end_));
  if (tasks_.size() > MissionPlanner::kMaxTasks) {
    throw std::invalid_argument(fmt::format("a mission has at most {} tasks", MissionPlanner::kMaxTasks));
  }
  if (!(options_.move_threshold >= 0.0 && options_.move_threshold <= 1.0)) {
    throw std::invalid_argument("the move threshold must be in [0, 1]");
  }
  if (options_.hold_limit == 0) throw std::invalid_argument("the hold limit must be at least 1");
  candidates_.reserve(env_->node_count());
}

void Executive::reset_safe_list() noexcept {
  for (core::NodeId v : env_->safe_nodes()) safe_left_[v] = 1;
}
void Executive::exhaust_safe_list() noexcept {
  std::fill(safe_left_.begin(), safe_left_.end(), std::uint8_t{0});
}
std::size_t Executive::safe_list_size() const noexcept {
  std::size_t n = 0;
  for (core::NodeId v : env_->safe_nodes()) n += safe_left_[v];
  return n;
}

const MissionPlan& Executive::mission_plan(core::NodeId start) {
  auto& slot = plans_.at(start);
  if (!slot) slot = mission_planner_.plan(start, tasks_, end_);
  return *slot;
}

core::NodeId Executive::redirect_target(std::span<const core::NodeId> plan, std::size_t waypoint,
                                        std::span<const core::NodeId> robot_path, core::NodeId human,
                                        UniformSource& random) {
  std::fill(forbidden_.begin(), forbidden_.end(), std::uint8_t{0});
  for (core::NodeId v : plan.subspan(waypoint)) forbidden_[v] = 1;
  for (core::NodeId v : robot_path) forbidden_[v] = 1;
  candidates_.clear();
  switch (rule_) {
    case RedirectTargets::kSafeNodes:
      // A redirect that leaves the human where it stands moves nobody.
      forbidden_[human] = 1;
      for (core::NodeId v : env_->safe_nodes()) {
        if (forbidden_[v] == 0) candidates_.push_back(v);
      }
      break;
    case RedirectTargets::kSafeListPerRun:
    case RedirectTargets::kSafeListPerEpisode:
      for (core::NodeId v : env_->safe_nodes()) {
        if (forbidden_[v] != 0) safe_left_[v] = 0;  // removed from the list for good
        if (safe_left_[v] != 0) candidates_.push_back(v);
      }
      break;
    case RedirectTargets::kSafeListExhausted:
    case RedirectTargets::kTable1AsRun:
      break;
    case RedirectTargets::kSafeNodesNotInPlan:
      for (core::NodeId v : env_->safe_nodes()) {
        if (std::find(plan.begin(), plan.end(), v) == plan.end()) candidates_.push_back(v);
      }
      break;
  }
  if (candidates_.empty()) {
    for (core::NodeId v = 1; v <= env_->node_count(); ++v) {
      if (forbidden_[v] == 0) candidates_.push_back(v);
    }
  }
  if (candidates_.empty()) return 0;
  return candidates_[uniform_index(random.next(), candidates_.size())];
}

EpisodeResult Executive::run(double uncertainty, UniformSource& random, std::vector<TraceStep>* trace) {
  const std::size_t n = env_->node_count();
  const auto human_start = static_cast<core::NodeId>(1 + uniform_index(random.next(), n));
  const auto robot_start = static_cast<core::NodeId>(1 + uniform_index(random.next(), n));
  return run(robot_start, human_start, uncertainty, random, trace);
}

EpisodeResult Executive::run(core::NodeId robot_start, core::NodeId human_start, double uncertainty,
                             UniformSource& random, std::vector<TraceStep>* trace) {
  EpisodeResult result;
  result.robot_start = robot_start;
  result.human_start = human_start;
  if (!env_->has_node(robot_start) || !env_->has_node(human_start)) {
    throw std::invalid_argument(fmt::format("start nodes {} (robot) and {} (human) must be nodes of the environment",
                                            robot_start, human_start));
  }
  const std::vector<core::NodeId>& plan = mission_plan(robot_start).order;
  rule_ = redirect_targets_at(options_.redirect_targets, uncertainty);
  if (rule_ == RedirectTargets::kSafeListPerEpisode) reset_safe_list();
  if (trace != nullptr) trace->clear();

  std::size_t waypoint = 1;  // plan[0] is the start
  core::NodeId robot = robot_start, human = human_start;
  std::optional<core::NodeId> human_task;
  std::uint32_t consecutive_holds = 0, consecutive_returns = 0;
  bool previous_was_redirect = false;
  if (waypoint >= plan.size()) return result;  // nothing to do

  auto move_human = [&](TraceStep& t) {
    const double wander = random.next();
    const double pick = wander < uncertainty ? random.next() : 0.0;
    const HumanMove hm = human_.step(human, human_task, uncertainty, wander, pick);
    t.human_from = human;
    t.human_to = hm.to;
    t.human_move = hm.kind;
    human = hm.to;
    if (human_task && (hm.task_done || (options_.task_done_on_any_arrival && human == *human_task))) human_task.reset();
  };

  const bool validate = options_.validate;
  for (std::uint32_t step = 1;; ++step) {
    if (step > options_.max_steps) {
      result.outcome = EpisodeOutcome::kStepLimit;
      break;
    }
    result.steps = step;
    TraceStep t;
    t.step = step;
    if (!options_.plan_before_human_moves) move_human(t);

    // Heat map from the human's prediction, then the robot's path to its current waypoint.
    heat_from_human(*env_, human_, human, human_task, options_.heat, heat_);
    const core::NodeId target = plan[waypoint];
    const Path* path = &path_;
    t.robot_from = robot;
    t.robot_target = target;
    if (robot == target) {
      path_.nodes.assign(1, robot);
      path_.found = true;
      t.path_success = 1.0;
    } else if (validate) {
      const Plan& p = planner_.plan(robot, target, &heat_);
      result.validations += 2;
      t.selected = p.selected;
      if (p.selected == Selection::kDistance) ++result.distance_chosen;
      path = &p.chosen().path;
      t.path_success = p.chosen().validation.success_probability;
    } else {
      finder_.max_probability(robot, target, &heat_, options_.rules.probability_search, path_);
      t.path_success = path_.success_product;
    }

    if (options_.plan_before_human_moves) move_human(t);

    // The robot's move along the first edge of its path (heat map of this step).
    core::OutcomeTriple move{1.0, 0.0, 0.0};
    core::NodeId next = robot;
    if (robot != target) {
      if (path->found && path->nodes.size() >= 2) {
        next = path->nodes[1];
        move = core::outcome_of(*env_, &heat_, env_->find_edge(robot, next));
      } else {
        move = core::OutcomeTriple{0.0, 1.0, 0.0};  // no path: as blocked
      }
    }
    t.next_node = next;
    t.move = move;
    if (move.success < options_.move_threshold) {
      ++consecutive_holds;
      ++result.holds;
      consecutive_returns = 0;
      t.action = RobotAction::kHold;
    } else {
      consecutive_holds = 0;
      const double total = move.success + move.retry + move.fail;
      double draw = random.next() * total;
      if (options_.round_draw) draw = numpy_round(draw, 5);
      if (draw <= move.success) {
        robot = next;
        consecutive_returns = 0;
        t.action = RobotAction::kMove;
      } else if (draw <= move.success + move.retry) {
        ++consecutive_returns;
        t.action = RobotAction::kStay;
      } else {
        t.action = RobotAction::kFail;
        result.outcome = EpisodeOutcome::kCatastrophic;
      }
    }
    t.robot_to = robot;
    bool done = result.outcome != EpisodeOutcome::kSuccess;
    if (!done && robot == target) {
      ++waypoint;
      if (t.action == RobotAction::kMove) t.action = RobotAction::kArrive;
      if (waypoint == plan.size()) done = true;
    }
    if (!done) {
      // Redirect an idle human after enough consecutive holds (not twice in a row).
      bool redirected = false;
      if (consecutive_holds >= options_.redirect_after_holds && !human_task && !previous_was_redirect) {
        const core::NodeId goal = redirect_target(plan, waypoint, path->nodes, human, random);
        if (goal != 0) {
          human_task = goal;
          ++result.redirects;
          redirected = true;
          t.action = RobotAction::kRedirect;
        }
      }
      previous_was_redirect = redirected;
      if (consecutive_holds >= options_.hold_limit) {
        result.outcome = EpisodeOutcome::kStuck;
        done = true;
      } else if (options_.consecutive_return_limit > 0 && consecutive_returns >= options_.consecutive_return_limit) {
        result.outcome = EpisodeOutcome::kReturns;
        done = true;
      }
    }
    t.consecutive_holds = consecutive_holds;
    t.human_task = human_task;
    t.waypoint = static_cast<std::uint32_t>(waypoint);
    if (trace != nullptr) trace->push_back(t);
    if (done) break;
  }
  return result;
}

}  // namespace carepath::planner
