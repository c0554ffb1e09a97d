// Multi-phase missions, task events and hold strategies (issue 21) on small graphs with scripted draws: step
// counts in closed form (one move per step, every draw a success), and the strategies' documented rules.
#include <carepath/core/environment.hpp>
#include <carepath/planner/executive.hpp>
#include <carepath/planner/mission.hpp>

#include <gtest/gtest.h>

#include <algorithm>

namespace carepath::planner {
namespace {

using core::MissionPhase;
using core::NodeId;
using core::TaskEvent;
using core::WaitAt;

/// Always the same draw: 0.5 moves on every edge of Ps 0.99 and never wanders (uncertainty 0).
class Constant final : public UniformSource {
 public:
  double next() noexcept override { return 0.5; }
};

/// A path graph 1 - 2 - ... - n, Ps 0.99 on every edge.
core::Environment line(NodeId n) {
  core::EnvironmentBuilder b;
  b.set_name("line");
  b.add_risk_level("R", core::outcome_from_success(0.99));
  for (NodeId v = 1; v <= n; ++v) b.add_node(v);
  for (NodeId v = 1; v < n; ++v) b.add_edge(v, v + 1, 1.0, "R");
  return b.build();
}

MissionSpec phased(std::vector<MissionPhase> phases, std::vector<TaskEvent> events = {}) {
  MissionSpec m;
  m.name = "test";
  m.phases = std::move(phases);
  m.events = std::move(events);
  return m;
}

TaskEvent at_step(std::uint32_t step, TaskEvent::Change change, NodeId task) {
  TaskEvent e;
  e.trigger = TaskEvent::Trigger::kStep;
  e.at = step;
  e.change = change;
  e.task = task;
  return e;
}

EpisodeResult run(const core::Environment& env, const MissionSpec& m, NodeId robot, NodeId human,
                  std::vector<TraceStep>* trace = nullptr, ExecutiveOptions o = executive_options(Profile::kPaper)) {
  Executive ex(env, m, o);
  Constant draws;
  return ex.run(robot, human, 0.0, draws, trace);
}

TEST(Phases, TheNextPhaseStartsWhereTheLastEnded) {
  // The human stays at 8, far away. Phase 0: 1 -> 3 (2 moves) -> 4 (1); phase 1 from 4: -> 2 (2) -> 1 (1).
  const auto env = line(8);
  for (auto profile : {Profile::kPaper, Profile::kYork2022}) {
    const auto r = run(env, phased({{{3}, {}, 4, WaitAt::kStart}, {{2}, {}, 1, WaitAt::kStart}}), 1, 8, nullptr,
                       executive_options(profile));
    EXPECT_TRUE(r.success());
    EXPECT_EQ(r.steps, 6u);
    EXPECT_EQ(r.phases_done, 2u);
    EXPECT_EQ(r.waits, 0u);
  }
}

TEST(Phases, TheRobotWaitsAtTheStartForTheHumansTasks) {
  // Robot at 5, human at 3 with the task 1: the human walks 3 -> 2 -> 1 (done in step 2) while the robot waits;
  // then the robot moves 5 -> 4.
  const auto env = line(5);
  std::vector<TraceStep> trace;
  const auto r = run(env, phased({{{}, {1}, 4, WaitAt::kStart}}), 5, 3, &trace);
  EXPECT_TRUE(r.success());
  EXPECT_EQ(r.waits, 2u);
  EXPECT_EQ(r.steps, 3u);
  ASSERT_EQ(trace.size(), 3u);
  EXPECT_EQ(trace[0].action, RobotAction::kWait);
  EXPECT_EQ(trace[1].action, RobotAction::kWait);
  EXPECT_EQ(trace[1].human_to, 1u);
  EXPECT_EQ(trace[2].robot_to, 4u);
}

TEST(Phases, TheRobotWaitsAtTheEndAfterItsOwnTasks) {
  // wait_at end: the robot moves 5 -> 4 in step 1 while the human goes 3 -> 2, then waits one step at 4.
  const auto env = line(5);
  const auto r = run(env, phased({{{}, {1}, 4, WaitAt::kEnd}}), 5, 3);
  EXPECT_TRUE(r.success());
  EXPECT_EQ(r.steps, 2u);
  EXPECT_EQ(r.waits, 1u);
}

TEST(Phases, TheHumanDoesEveryHumanTaskInOrder) {
  // The original completes only the first H task of a phase; here the human does 2 then 4 (3 -> 2 -> 3 -> 4: 3
  // steps) while the robot waits at 6, then the robot moves 6 -> 5.
  const auto env = line(6);
  const auto r = run(env, phased({{{}, {2, 4}, 5, WaitAt::kStart}}), 6, 3);
  EXPECT_TRUE(r.success());
  EXPECT_EQ(r.waits, 3u);
  EXPECT_EQ(r.steps, 4u);
}

TEST(Phases, AHumanWhoNeverFinishesEndsTheEpisodeAtTheWaitLimit) {
  // 1 - 2 and a separate 3: the human at 3 cannot reach its task 1.
  core::EnvironmentBuilder b;
  b.set_name("apart");
  b.add_risk_level("R", core::outcome_from_success(0.99));
  for (NodeId v = 1; v <= 3; ++v) b.add_node(v);
  b.add_edge(1, 2, 1.0, "R");
  const auto env = b.build();
  ExecutiveOptions o = executive_options(Profile::kPaper);
  o.wait_limit = 5;
  const auto r = run(env, phased({{{}, {1}, 2, WaitAt::kStart}}), 1, 3, nullptr, o);
  EXPECT_EQ(r.outcome, EpisodeOutcome::kWaitLimit);
  EXPECT_EQ(r.steps, 5u);
  EXPECT_EQ(r.waits, 5u);
}

TEST(TaskEvents, AnAddedTaskIsVisitedBeforeTheEnd) {
  // 1 -> 3 alone is 2 steps. Task 5 added at step 2 (robot at 2): 2 -> 3 -> 4 -> 5 -> 4 -> 3: 6 steps in all;
  // passing 3 on the way does not end the mission.
  const auto env = line(6);
  const auto m = phased({{{}, {}, 3, WaitAt::kStart}}, {at_step(2, TaskEvent::Change::kAdd, 5)});
  const auto r = run(env, m, 1, 6);
  EXPECT_TRUE(r.success());
  EXPECT_EQ(r.steps, 6u);
  EXPECT_EQ(r.events, 1u);
}

TEST(TaskEvents, ACancelledTaskIsNotVisited) {
  const auto env = line(6);
  const auto r = run(env, phased({{{5}, {}, 3, WaitAt::kStart}}, {at_step(2, TaskEvent::Change::kCancel, 5)}), 1, 6);
  EXPECT_TRUE(r.success());
  EXPECT_EQ(r.steps, 2u);  // 1 -> 2, then straight on to 3
  EXPECT_EQ(r.events, 1u);
  // Cancelling a task that is not (or no longer) to do changes nothing and is not counted.
  // Task 2 is done in step 1; cancelling it in step 3 finds nothing (the human idles at 8, off the way).
  const auto none =
      run(line(8), phased({{{2}, {}, 6, WaitAt::kStart}}, {at_step(3, TaskEvent::Change::kCancel, 2)}), 1, 8);
  EXPECT_TRUE(none.success());
  EXPECT_EQ(none.steps, 5u);
  EXPECT_EQ(none.events, 0u);
}

TEST(TaskEvents, APrioritisedTaskIsVisitedNext) {
  // Robot at 4, tasks 3 and 6, end 7: the best order is 4 3 6 7 (5 moves, every leg reaches with
  // certainty and prod Ps decides). Prioritising 6 before the first step makes it 4 6 3 7 (2 + 3 + 4 = 9 moves).
  const auto env = line(7);
  const auto plain = run(env, phased({{{3, 6}, {}, 7, WaitAt::kStart}}), 4, 1);
  EXPECT_EQ(plain.steps, 5u);
  const auto prioritised =
      run(env, phased({{{3, 6}, {}, 7, WaitAt::kStart}}, {at_step(0, TaskEvent::Change::kPrioritise, 6)}), 4, 1);
  EXPECT_TRUE(prioritised.success());
  EXPECT_EQ(prioritised.steps, 9u);
}

TEST(TaskEvents, APhaseStartEventChangesThatPhase) {
  // Phase 1 starts at 3 (after 1 -> 3); adding 5 when it starts: 3 -> 5 -> 1 = 2 + 4 moves; 8 steps in all.
  TaskEvent e;
  e.trigger = TaskEvent::Trigger::kPhaseStart;
  e.at = 1;
  e.change = TaskEvent::Change::kAdd;
  e.task = 5;
  const auto env = line(6);
  const auto r = run(env, phased({{{}, {}, 3, WaitAt::kStart}, {{}, {}, 1, WaitAt::kStart}}, {e}), 1, 6);
  EXPECT_TRUE(r.success());
  EXPECT_EQ(r.steps, 8u);
  EXPECT_EQ(r.phases_done, 2u);
}

/// 5 - 4 - 1 - 2 - 3 - 6 (ids by position along the line): robot at 1, tasks 5 and 3, end 6. The best order is
/// 1 5 3 6 (7 moves against 11); the human idles at 4, on the way to 5, and nothing is safe.
core::Environment corridor() {
  core::EnvironmentBuilder b;
  b.set_name("corridor");
  b.add_risk_level("R", core::outcome_from_success(0.99));
  for (NodeId v = 1; v <= 6; ++v) b.add_node(v);
  b.add_edge(5, 4, 1.0, "R");
  b.add_edge(4, 1, 1.0, "R");
  b.add_edge(1, 2, 1.0, "R");
  b.add_edge(2, 3, 1.0, "R");
  b.add_edge(3, 6, 1.0, "R");
  return b.build();
}

std::vector<TraceStep> corridor_trace(HoldStrategy strategy, EpisodeResult& r) {
  ExecutiveOptions o = executive_options(Profile::kPaper);
  o.strategy = strategy;
  MissionSpec m;
  m.tasks = {5, 3};
  m.end = 6;
  std::vector<TraceStep> trace;
  r = run(corridor(), m, 1, 4, &trace, o);
  return trace;
}

TEST(HoldStrategy, RedirectAsksTheHumanAndKeepsTheOrder) {
  EpisodeResult r;
  const auto trace = corridor_trace(HoldStrategy::kRedirect, r);
  EXPECT_EQ(r.replans, 0u);
  EXPECT_GE(r.redirects, 1u);
  ASSERT_GE(trace.size(), 2u);
  EXPECT_EQ(trace[0].robot_target, 5u);
  EXPECT_EQ(trace[0].action, RobotAction::kHold);
  EXPECT_EQ(trace[1].action, RobotAction::kRedirect);  // after redirect_after_holds = 2 holds
}

TEST(HoldStrategy, ReplanGoesToAnotherTaskFirstAndNeverAsksTheHuman) {
  EpisodeResult r;
  const auto trace = corridor_trace(HoldStrategy::kReplan, r);
  EXPECT_EQ(r.redirects, 0u);
  EXPECT_GE(r.replans, 1u);
  ASSERT_GE(trace.size(), 3u);
  EXPECT_EQ(trace[1].action, RobotAction::kReplan);
  // The rule: 3 is the only other task and the move 1 -> 2 towards it clears the threshold.
  EXPECT_EQ(trace[2].robot_target, 3u);
  EXPECT_EQ(trace[2].robot_to, 2u);
  for (const auto& t : trace) EXPECT_NE(t.action, RobotAction::kRedirect);
  // Once 3 is done only 5 is left: no re-ordering helps, and the human is never asked, so the robot is stuck.
  EXPECT_EQ(r.outcome, EpisodeOutcome::kStuck);
}

TEST(HoldStrategy, ReplanThenRedirectAsksOnlyWhenNoReorderingHelps) {
  EpisodeResult r;
  const auto trace = corridor_trace(HoldStrategy::kReplanThenRedirect, r);
  EXPECT_GE(r.replans, 1u);
  EXPECT_GE(r.redirects, 1u);
  EXPECT_TRUE(r.success());
  const auto first_redirect =
      std::find_if(trace.begin(), trace.end(), [](const TraceStep& t) { return t.action == RobotAction::kRedirect; });
  const auto first_replan =
      std::find_if(trace.begin(), trace.end(), [](const TraceStep& t) { return t.action == RobotAction::kReplan; });
  ASSERT_NE(first_redirect, trace.end());
  EXPECT_LT(first_replan, first_redirect);
  // When it asks, the robot has no other task left: 3 was done (waypoint index past it).
  EXPECT_NE(first_redirect->robot_target, 3u);
}

TEST(HoldStrategy, NamesRoundTrip) {
  for (auto s : {HoldStrategy::kRedirect, HoldStrategy::kReplan, HoldStrategy::kReplanThenRedirect}) {
    EXPECT_EQ(parse_hold_strategy(hold_strategy_name(s)), s);
  }
  EXPECT_FALSE(parse_hold_strategy("ask-nicely").has_value());
}

TEST(Phases, AnEventNamingAMissingPhaseIsRefused) {
  const auto env = line(4);
  TaskEvent e = at_step(1, TaskEvent::Change::kAdd, 2);
  e.phase = 3;
  EXPECT_THROW(Executive(env, phased({{{}, {}, 4, WaitAt::kStart}}, {e})), std::invalid_argument);
  EXPECT_THROW(Executive(env, phased({{{9}, {}, 4, WaitAt::kStart}})), std::invalid_argument);
  ExecutiveOptions no_waiting = executive_options(Profile::kPaper);
  no_waiting.wait_limit = 0;
  EXPECT_THROW(Executive(env, phased({{{2}, {3}, 4, WaitAt::kStart}}), no_waiting), std::invalid_argument);
}

}  // namespace
}  // namespace carepath::planner
