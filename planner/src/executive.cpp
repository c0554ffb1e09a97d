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

std::string_view hold_strategy_name(HoldStrategy s) noexcept {
  switch (s) {
    case HoldStrategy::kRedirect:
      return "redirect";
    case HoldStrategy::kReplan:
      return "replan";
    case HoldStrategy::kReplanThenRedirect:
      return "replan-then-redirect";
  }
  return "?";
}

std::optional<HoldStrategy> parse_hold_strategy(std::string_view name) noexcept {
  for (auto h : {HoldStrategy::kRedirect, HoldStrategy::kReplan, HoldStrategy::kReplanThenRedirect}) {
    if (hold_strategy_name(h) == name) return h;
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
    case EpisodeOutcome::kWaitLimit:
      return "wait-limit";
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
    case RobotAction::kWait:
      return "wait";
    case RobotAction::kReplan:
      return "replan";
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
    : Executive(environment, MissionSpec{"", std::move(tasks), end, {}, {}}, options) {}

Executive::Executive(const core::Environment& environment, const MissionSpec& mission, ExecutiveOptions options)
    : env_(&environment),
      phases_(mission.all_phases()),
      events_(mission.events),
      options_(options),
      planner_(environment, PlannerOptions{options.rules, false, false}),
      finder_(environment),
      human_(environment),
      mission_planner_(environment, options.rules),
      heat_(environment),
      plans_(environment.node_count() + 1),
      forbidden_(environment.node_count() + 1, 0),
      safe_left_(environment.node_count() + 1, 0) {
  for (std::size_t p = 0; p < phases_.size(); ++p) {
    const std::string where = phases_.size() == 1 ? std::string("mission") : fmt::format("mission phase {}", p);
    for (core::NodeId t : phases_[p].unordered) {
      if (!env_->has_node(t)) throw std::invalid_argument(fmt::format("{} task {} is not a node", where, t));
    }
    for (core::NodeId t : phases_[p].human) {
      if (!env_->has_node(t)) throw std::invalid_argument(fmt::format("{} human task {} is not a node", where, t));
    }
    if (!env_->has_node(phases_[p].end)) {
      throw std::invalid_argument(fmt::format("{} end {} is not a node", where, phases_[p].end));
    }
    if (phases_[p].unordered.size() > MissionPlanner::kMaxTasks) {
      throw std::invalid_argument(fmt::format("a mission has at most {} tasks", MissionPlanner::kMaxTasks));
    }
  }
  if (phases_.empty()) throw std::invalid_argument("a mission needs at least one phase");
  for (const core::TaskEvent& e : events_) {
    if (!env_->has_node(e.task))
      throw std::invalid_argument(fmt::format("mission event task {} is not a node", e.task));
    const std::uint32_t phase = e.trigger == core::TaskEvent::Trigger::kPhaseStart ? e.at : e.phase.value_or(0);
    if (phase >= phases_.size()) {
      throw std::invalid_argument(
          fmt::format("mission event names phase {}; the mission has {} (numbered from 0)", phase, phases_.size()));
    }
  }
  if (!(options_.move_threshold >= 0.0 && options_.move_threshold <= 1.0)) {
    throw std::invalid_argument("the move threshold must be in [0, 1]");
  }
  if (options_.hold_limit == 0) throw std::invalid_argument("the hold limit must be at least 1");
  if (options_.wait_limit == 0) throw std::invalid_argument("the wait limit must be at least 1");
  candidates_.reserve(env_->node_count());
  later_plans_.resize(phases_.size());
  phase_tasks_.resize(phases_.size());
  phase_changed_.resize(phases_.size());
  event_fired_.resize(events_.size());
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
  if (!slot) slot = mission_planner_.plan(start, phases_.front().unordered, phases_.front().end);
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

struct Executive::EpisodeState {
  std::size_t phase = 0;
  std::size_t waypoint = 1;  // index into order_; order_[0] is where the phase (or the last re-ordering) began
  std::span<const core::NodeId> human_tasks;  // the current phase's H tasks, done in this order
  std::size_t human_next = 0;
  std::optional<core::NodeId> redirect_goal;
  /// The human's goal: a redirect first, then its next task of the phase.
  [[nodiscard]] std::optional<core::NodeId> human_task() const noexcept {
    if (redirect_goal) return redirect_goal;
    if (human_next < human_tasks.size()) return human_tasks[human_next];
    return std::nullopt;
  }
  [[nodiscard]] bool human_tasks_left() const noexcept { return human_next < human_tasks.size(); }
};

namespace {
bool erase_one(std::vector<core::NodeId>& list, core::NodeId v) {
  auto it = std::find(list.begin(), list.end(), v);
  if (it == list.end()) return false;
  list.erase(it);
  return true;
}
bool erase_all(std::vector<core::NodeId>& list, core::NodeId v) {
  const auto size = list.size();
  list.erase(std::remove(list.begin(), list.end(), v), list.end());
  return list.size() != size;
}
}  // namespace

void Executive::start_phase(std::size_t phase, core::NodeId robot, EpisodeState& state, EpisodeResult& result) {
  const core::MissionPhase& ph = phases_[phase];
  state.phase = phase;
  state.waypoint = 1;
  state.human_tasks = ph.human;
  state.human_next = 0;
  priority_.clear();
  if (phase_changed_[phase] == 0) {
    // Unchanged tasks: the cached plan (the first phase's by start node; a later one starts at the previous end).
    const MissionPlan* plan = nullptr;
    if (phase == 0) {
      plan = &mission_plan(robot);
    } else {
      auto& slot = later_plans_[phase];
      if (!slot) slot = mission_planner_.plan(robot, ph.unordered, ph.end);
      plan = &*slot;
    }
    order_.assign(plan->order.begin(), plan->order.end());
  } else {
    reorder(robot, state);
  }
  fire_events(core::TaskEvent::Trigger::kPhaseStart, static_cast<std::uint32_t>(phase), robot, state, result);
}

void Executive::fire_events(core::TaskEvent::Trigger trigger, std::uint32_t now, core::NodeId robot,
                            EpisodeState& state, EpisodeResult& result) {
  // Each event once, at the first step (or phase start) at or after its own; phases start in order, so for
  // phase-start events "at or after" is "at".
  for (std::size_t e = 0; e < events_.size(); ++e) {
    const core::TaskEvent& event = events_[e];
    if (event_fired_[e] == 0 && event.trigger == trigger && event.at <= now) {
      event_fired_[e] = 1;
      apply_event(event, robot, state, result);
    }
  }
}

void Executive::reorder(core::NodeId robot, EpisodeState& state) {
  const std::vector<core::NodeId>& tasks = phase_tasks_[state.phase];
  // Prioritised tasks first (the latest prioritised first), then the rest in the profile's mission order.
  std::erase_if(priority_, [&](core::NodeId v) { return std::find(tasks.begin(), tasks.end(), v) == tasks.end(); });
  remaining_.assign(tasks.begin(), tasks.end());
  for (core::NodeId v : priority_) erase_one(remaining_, v);
  const core::NodeId from = priority_.empty() ? robot : priority_.back();
  const MissionPlan plan = mission_planner_.plan(from, remaining_, phases_[state.phase].end);
  order_.assign(1, robot);
  order_.insert(order_.end(), priority_.begin(), priority_.end());
  order_.insert(order_.end(), plan.order.begin() + 1, plan.order.end());
  state.waypoint = 1;
}

void Executive::apply_event(const core::TaskEvent& event, core::NodeId robot, EpisodeState& state,
                            EpisodeResult& result) {
  const std::size_t current = state.phase;
  bool changed_current = false;
  switch (event.change) {
    case core::TaskEvent::Change::kAdd: {
      const std::size_t p = event.phase.value_or(static_cast<std::uint32_t>(current));
      if (p < current || phase_tasks_[p].size() >= MissionPlanner::kMaxTasks) return;  // too late, or full
      phase_tasks_[p].push_back(event.task);
      phase_changed_[p] = 1;
      changed_current = p == current;
      break;
    }
    case core::TaskEvent::Change::kCancel: {
      bool any = false;
      for (std::size_t q = current; q < phases_.size(); ++q) {
        if (erase_all(phase_tasks_[q], event.task)) {
          phase_changed_[q] = 1;
          any = true;
          changed_current = changed_current || q == current;
        }
      }
      erase_all(priority_, event.task);
      if (!any) return;  // nothing left to cancel
      break;
    }
    case core::TaskEvent::Change::kPrioritise: {
      for (std::size_t q = current + 1; q < phases_.size(); ++q) {
        if (erase_all(phase_tasks_[q], event.task)) phase_changed_[q] = 1;
      }
      std::vector<core::NodeId>& tasks = phase_tasks_[current];
      if (std::find(tasks.begin(), tasks.end(), event.task) == tasks.end()) {
        if (tasks.size() >= MissionPlanner::kMaxTasks) return;
        tasks.push_back(event.task);
      }
      erase_all(priority_, event.task);
      priority_.insert(priority_.begin(), event.task);
      phase_changed_[current] = 1;
      changed_current = true;
      break;
    }
  }
  ++result.events;
  if (changed_current) reorder(robot, state);
}

bool Executive::replan(core::NodeId robot, EpisodeState& state) {
  // Exact rule (docs/future-work.md): among the phase's remaining unordered tasks other than the current target,
  // those whose max-probability path on this step's heat map starts with a move the robot may take (Ps at least
  // the move threshold; a task the robot stands on qualifies) are candidates; each is valued by its leg on the
  // heat map times the best order of the other remaining tasks and the end on the heat map (MissionPlanner with
  // the heat overlay); the largest value wins, ties to the earlier task in the current order. No candidate, a
  // prioritised task still to do, or the end as target: no re-ordering helps.
  if (!priority_.empty() || state.waypoint + 1 >= order_.size()) return false;
  const std::vector<core::NodeId>& tasks = phase_tasks_[state.phase];
  if (tasks.size() < 2) return false;
  const core::NodeId target = order_[state.waypoint];
  const core::NodeId end = phases_[state.phase].end;
  double best = -1.0;
  for (std::size_t i = state.waypoint; i + 1 < order_.size(); ++i) {
    const core::NodeId candidate = order_[i];
    if (candidate == target) continue;
    double leg = 1.0;
    if (candidate != robot) {
      finder_.max_probability(robot, candidate, &heat_, options_.rules.probability_search, replan_path_);
      if (!replan_path_.found || replan_path_.nodes.size() < 2) continue;
      const core::OutcomeTriple first = core::outcome_of(*env_, &heat_, env_->find_edge(robot, replan_path_.nodes[1]));
      if (first.success < options_.move_threshold) continue;
      leg = mission_planner_.leg_success(replan_path_);
    }
    remaining_.assign(tasks.begin(), tasks.end());
    erase_one(remaining_, candidate);
    const MissionPlan rest = mission_planner_.plan(candidate, remaining_, end, &heat_);
    const double value = leg * rest.success_product;
    if (value > best) {
      best = value;
      best_order_.assign(rest.order.begin(), rest.order.end());
    }
  }
  if (best < 0.0) return false;
  order_.assign(1, robot);
  order_.insert(order_.end(), best_order_.begin(), best_order_.end());
  state.waypoint = 1;
  return true;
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
  rule_ = redirect_targets_at(options_.redirect_targets, uncertainty);
  if (rule_ == RedirectTargets::kSafeListPerEpisode) reset_safe_list();
  if (trace != nullptr) trace->clear();
  for (std::size_t p = 0; p < phases_.size(); ++p)
    phase_tasks_[p].assign(phases_[p].unordered.begin(), phases_[p].unordered.end());
  std::fill(phase_changed_.begin(), phase_changed_.end(), std::uint8_t{0});
  std::fill(event_fired_.begin(), event_fired_.end(), std::uint8_t{0});

  EpisodeState state;
  start_phase(0, robot_start, state, result);
  core::NodeId robot = robot_start, human = human_start;
  std::uint32_t consecutive_holds = 0, consecutive_returns = 0, consecutive_waits = 0;
  bool previous_was_redirect = false;
  const bool replans = options_.strategy != HoldStrategy::kRedirect;
  const bool redirects = options_.strategy != HoldStrategy::kReplan;

  // The phase is over when the robot has passed its last waypoint and the human has done its tasks; the next
  // starts where it ended. Returns true when the whole mission is done.
  auto phase_complete = [&]() {
    while (state.waypoint >= order_.size() && !state.human_tasks_left()) {
      ++result.phases_done;
      if (state.phase + 1 == phases_.size()) return true;
      start_phase(state.phase + 1, robot, state, result);
    }
    return false;
  };
  if (state.waypoint >= order_.size() && phases_.size() == 1 && !state.human_tasks_left()) return result;

  auto move_human = [&](TraceStep& t) {
    const double wander = random.next();
    const double pick = wander < uncertainty ? random.next() : 0.0;
    const std::optional<core::NodeId> goal = state.human_task();
    const HumanMove hm = human_.step(human, goal, uncertainty, wander, pick);
    t.human_from = human;
    t.human_to = hm.to;
    t.human_move = hm.kind;
    human = hm.to;
    if (goal && (hm.task_done || (options_.task_done_on_any_arrival && human == *goal))) {
      if (state.redirect_goal)
        state.redirect_goal.reset();
      else
        ++state.human_next;
    }
  };
  auto finish_step = [&](TraceStep& t) {
    t.consecutive_holds = consecutive_holds;
    t.human_task = state.human_task();
    t.waypoint = static_cast<std::uint32_t>(state.waypoint);
    t.phase = static_cast<std::uint32_t>(state.phase);
    if (trace != nullptr) trace->push_back(t);
  };

  const bool validate = options_.validate;
  for (std::uint32_t step = 1;; ++step) {
    if (step > options_.max_steps) {
      result.outcome = EpisodeOutcome::kStepLimit;
      break;
    }
    result.steps = step;
    fire_events(core::TaskEvent::Trigger::kStep, step, robot, state, result);
    TraceStep t;
    t.step = step;

    // Waiting for the human's tasks: at the phase's start (before the robot's own tasks) or at its end.
    const bool waiting = state.human_tasks_left() &&
                         (phases_[state.phase].wait_at == core::WaitAt::kStart || state.waypoint >= order_.size());
    if (waiting) {
      move_human(t);
      t.robot_from = t.robot_to = t.next_node = robot;
      t.robot_target = state.waypoint < order_.size() ? order_[state.waypoint] : robot;
      t.action = RobotAction::kWait;
      ++result.waits;
      consecutive_holds = 0;
      bool done = phase_complete();
      if (!done && state.human_tasks_left() && ++consecutive_waits >= options_.wait_limit) {
        result.outcome = EpisodeOutcome::kWaitLimit;
        done = true;
      }
      finish_step(t);
      if (done) break;
      continue;
    }
    consecutive_waits = 0;
    if (!options_.plan_before_human_moves) move_human(t);

    // Heat map from the human's prediction, then the robot's path to its current waypoint.
    heat_from_human(*env_, human_, human, state.human_task(), options_.heat, heat_);
    const core::NodeId target = order_[state.waypoint];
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
      // A task reached is done; the end closes the robot's part of the phase.
      if (state.waypoint + 1 < order_.size()) {
        erase_one(phase_tasks_[state.phase], target);
        if (!priority_.empty() && priority_.front() == target) priority_.erase(priority_.begin());
      }
      ++state.waypoint;
      if (t.action == RobotAction::kMove) t.action = RobotAction::kArrive;
      if (state.waypoint == order_.size()) done = phase_complete();
    }
    if (!done) {
      // Held: re-plan around the human (kReplan*), or redirect an idle human (not twice in a row).
      bool redirected = false;
      if (consecutive_holds >= options_.redirect_after_holds) {
        if (replans && replan(robot, state)) {
          ++result.replans;
          t.action = RobotAction::kReplan;
        } else if (redirects && !state.human_task() && !previous_was_redirect) {
          const core::NodeId goal = redirect_target(order_, state.waypoint, path->nodes, human, random);
          if (goal != 0) {
            state.redirect_goal = goal;
            ++result.redirects;
            redirected = true;
            t.action = RobotAction::kRedirect;
          }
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
    finish_step(t);
    if (done) break;
  }
  return result;
}

}  // namespace carepath::planner
