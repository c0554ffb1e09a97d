// Executive: the step loop of framework-spec §7 on small graphs with scripted draws (closed-form outcomes),
// and its documented consequences on the bungalow (no catastrophic failure with the 0.90 heat factor, one
// redirect at most at uncertainty 1 in york2022, redirect targets never a remaining waypoint).
#include "../common/fixtures.hpp"

#include <carepath/core/environment.hpp>
#include <carepath/planner/executive.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>

namespace carepath::planner {
namespace {

/// Draws from a list, then a constant.
class Scripted final : public UniformSource {
 public:
  Scripted(std::deque<double> draws, double then) : draws_(std::move(draws)), then_(then) {}
  double next() noexcept override {
    ++count;
    if (draws_.empty()) return then_;
    const double d = draws_.front();
    draws_.pop_front();
    return d;
  }
  int count = 0;

 private:
  std::deque<double> draws_;
  double then_;
};

/// A path graph 1 - 2 - ... - n with one triple on every edge.
core::Environment line(core::NodeId n, core::OutcomeTriple triple, std::vector<core::NodeId> safe = {}) {
  core::EnvironmentBuilder b;
  b.set_name("line");
  b.add_risk_level("R", triple);
  for (core::NodeId v = 1; v <= n; ++v) b.add_node(v);
  for (core::NodeId v = 1; v < n; ++v) b.add_edge(v, v + 1, 1.0, "R");
  for (auto s : safe) b.add_safe_node(s);
  return b.build();
}

TEST(Executive, RobotAloneWalksThePlanOneMovePerStep) {
  const auto env = line(6, core::outcome_from_success(0.95));
  for (auto profile : {Profile::kPaper, Profile::kYork2022}) {
    Executive ex(env, {4}, 6, executive_options(profile));
    // The human stays at 1 (never wanders at uncertainty 0, never redirected); every draw 0 succeeds.
    Scripted draws({}, 0.0);
    std::vector<TraceStep> trace;
    const EpisodeResult r = ex.run(3, 1, 0.0, draws, &trace);
    EXPECT_TRUE(r.success());
    // 3 -> 4 (1 move), 4 -> 6 (2 moves): 3 steps.
    EXPECT_EQ(r.steps, 3u);
    EXPECT_EQ(r.holds, 0u);
    ASSERT_EQ(trace.size(), 3u);
    EXPECT_EQ(trace.back().robot_to, 6u);
    EXPECT_EQ(r.validations, profile == Profile::kPaper ? 6u : 0u);
  }
}

TEST(Executive, AWaypointTheRobotStandsOnCostsOneStep) {
  const auto env = line(4, core::outcome_from_success(0.95));
  Executive ex(env, {2}, 4, executive_options(Profile::kYork2022));
  Scripted draws({}, 0.0);
  const EpisodeResult r = ex.run(2, 1, 0.0, draws);
  EXPECT_TRUE(r.success());
  EXPECT_EQ(r.steps, 3u);  // [2, 2], then 2 -> 3 -> 4
}

TEST(Executive, DrawsAboveSuccessStayAndAboveSuccessPlusRetryFail) {
  const auto env = line(3, core::OutcomeTriple{0.95, 0.03, 0.02});
  ExecutiveOptions o = executive_options(Profile::kPaper);
  {
    Executive ex(env, {}, 3, o);
    // Human at 1 is never in the way of 2 -> 3; draws: the human's (0.5 each step: no wander at u = 0) and
    // the robot's. The robot starts at 2: a stay (0.96 in (0.95, 0.98]), then a move.
    Scripted draws({0.5, 0.96, 0.5, 0.0}, 0.0);
    std::vector<TraceStep> trace;
    const EpisodeResult r = ex.run(2, 1, 0.0, draws, &trace);
    EXPECT_TRUE(r.success());
    ASSERT_EQ(trace.size(), 2u);
    EXPECT_EQ(trace[0].action, RobotAction::kStay);
    EXPECT_EQ(trace[1].action, RobotAction::kArrive);
  }
  {
    Executive ex(env, {}, 3, o);
    Scripted draws({0.5, 0.99}, 0.0);
    const EpisodeResult r = ex.run(2, 1, 0.0, draws);
    EXPECT_EQ(r.outcome, EpisodeOutcome::kCatastrophic);
    EXPECT_EQ(r.steps, 1u);
  }
}

TEST(Executive, AHumanOnTheOnlyWayWithNowhereToGoMakesTheRobotStuckAfterTheHoldLimit) {
  // 1 - 2 - 3: robot 1 -> 3 must pass the human at 2; every node is a waypoint or on the robot's path, so no
  // redirect target exists.
  const auto env = line(3, core::outcome_from_success(0.99));
  for (auto profile : {Profile::kPaper, Profile::kYork2022}) {
    ExecutiveOptions o = executive_options(profile);
    o.hold_limit = 7;
    Executive ex(env, {}, 3, o);
    Scripted draws({}, 0.5);
    const EpisodeResult r = ex.run(1, 2, 0.0, draws);
    EXPECT_EQ(r.outcome, EpisodeOutcome::kStuck);
    EXPECT_EQ(r.steps, 7u);
    EXPECT_EQ(r.holds, 7u);
    EXPECT_EQ(r.redirects, 0u);
  }
}

TEST(Executive, ARedirectedHumanClearsTheWay) {
  // 1 - 2 - 3 - 4 with a spur 3 - 5 (safe): the human at 3 blocks the robot going 1 -> 4 until redirected to 5.
  core::EnvironmentBuilder b;
  b.set_name("spur");
  b.add_risk_level("R", core::outcome_from_success(0.99));
  for (core::NodeId v = 1; v <= 5; ++v) b.add_node(v);
  b.add_edge(1, 2, 1.0, "R");
  b.add_edge(2, 3, 1.0, "R");
  b.add_edge(3, 4, 1.0, "R");
  b.add_edge(3, 5, 1.0, "R");
  b.add_safe_node(5);
  const auto env = b.build();
  Executive ex(env, {}, 4, executive_options(Profile::kPaper));
  Scripted draws({}, 0.5);  // no wandering at u = 0; robot draws 0.5 < 0.99 succeed; the one safe node picked
  std::vector<TraceStep> trace;
  const EpisodeResult r = ex.run(1, 3, 0.0, draws, &trace);
  EXPECT_TRUE(r.success());
  EXPECT_EQ(r.redirects, 1u);
  bool sent_to_5 = false;
  for (const auto& t : trace) {
    if (t.action == RobotAction::kRedirect) sent_to_5 = t.human_task == core::NodeId{5};
  }
  EXPECT_TRUE(sent_to_5);
  EXPECT_EQ(trace.back().human_to, 5u);
}

TEST(Executive, StepsUntilArrivalAreGeometricWithTheEdgesSuccess) {
  // One edge of success 0.8 and a human far away: steps ~ Geometric(0.8), mean 1.25, variance 0.3125.
  const auto env = line(4, core::outcome_from_success(0.8));
  ExecutiveOptions o = executive_options(Profile::kPaper);
  o.move_threshold = 0.5;  // 0.8 would be held at the default 0.9
  Executive ex(env, {}, 2, o);
  constexpr int kEpisodes = 20000;
  double sum = 0.0;
  for (int e = 0; e < kEpisodes; ++e) {
    PhiloxStream s(7, 0.0, static_cast<std::uint64_t>(e));
    const auto r = ex.run(1, 4, 0.0, s);
    ASSERT_TRUE(r.success());
    sum += r.steps;
  }
  const double mean = sum / kEpisodes, se = std::sqrt(0.3125 / kEpisodes);
  EXPECT_NEAR(mean, 1.25, 4 * se);
}

TEST(Executive, ThresholdOneHoldsOnEveryMove) {
  const auto env = test::example_environment();
  ExecutiveOptions o = executive_options(Profile::kYork2022);
  o.move_threshold = 1.0;
  Executive ex(env, {3, 6}, 22, o);
  PhiloxStream s(1, 0.0, 0);
  const auto r = ex.run(25, 1, 0.0, s);
  EXPECT_EQ(r.outcome, EpisodeOutcome::kStuck);
  EXPECT_EQ(r.steps, o.hold_limit);
}

TEST(Executive, ConsecutiveReturnLimitFailsWhenEnabled) {
  const auto env = line(3, core::OutcomeTriple{0.95, 0.05, 0.0});
  ExecutiveOptions o = executive_options(Profile::kPaper);
  o.consecutive_return_limit = 5;
  Executive ex(env, {}, 3, o);
  Scripted draws({}, 0.99);  // human: no wander at u = 0; robot: always a stay
  const auto r = ex.run(1, 3, 0.0, draws);
  EXPECT_EQ(r.outcome, EpisodeOutcome::kReturns);
  EXPECT_EQ(r.steps, 5u);
  // Dead, as in the original, when 0: the episode runs to the step limit instead.
  o.consecutive_return_limit = 0;
  o.max_steps = 50;
  Executive dead(env, {}, 3, o);
  Scripted again({}, 0.99);
  EXPECT_EQ(dead.run(1, 3, 0.0, again).outcome, EpisodeOutcome::kStepLimit);
}

TEST(Executive, TraceIsAConsistentStoryOfTheEpisode) {
  const auto env = test::example_environment();
  const auto* m = env.find_mission("code_mission_one");
  ASSERT_NE(m, nullptr);
  for (auto profile : {Profile::kPaper, Profile::kYork2022}) {
    Executive ex(env, m->unordered_tasks, *m->end, executive_options(profile));
    for (std::uint64_t e = 0; e < 200; ++e) {
      PhiloxStream s(11, 0.4, e);
      std::vector<TraceStep> trace;
      const auto r = ex.run(0.4, s, &trace);
      ASSERT_EQ(trace.size(), r.steps);
      std::uint32_t holds = 0, redirects = 0;
      for (std::size_t i = 0; i < trace.size(); ++i) {
        const auto& t = trace[i];
        if (t.action == RobotAction::kHold || t.action == RobotAction::kRedirect) ++holds;
        if (t.action == RobotAction::kRedirect) ++redirects;
        if (t.action == RobotAction::kHold || t.action == RobotAction::kRedirect) {
          EXPECT_LT(t.move.success, 0.9);
          EXPECT_EQ(t.robot_to, t.robot_from);
        }
        if (i + 1 < trace.size()) {
          EXPECT_EQ(trace[i + 1].robot_from, t.robot_to);
          EXPECT_EQ(trace[i + 1].human_from, t.human_to);
        }
        // A redirect never sends the human to one of the robot's remaining waypoints.
        if (t.action == RobotAction::kRedirect) {
          const auto& plan = ex.mission_plan(r.robot_start).order;
          ASSERT_TRUE(t.human_task.has_value());
          EXPECT_EQ(std::find(plan.begin() + t.waypoint, plan.end(), *t.human_task), plan.end());
        }
      }
      EXPECT_EQ(holds, r.holds);
      EXPECT_EQ(redirects, r.redirects);
      if (r.success()) {
        EXPECT_EQ(trace.back().robot_to, 22u);
      }
    }
  }
}

TEST(Executive, Touch090MeansNoCatastrophicFailureAndCommitted095AllowsThem) {
  // framework-spec §4: with the 0.90 factor every heated edge is below the 0.9 threshold; with 0.95 the
  // passable heated edges carry fail mass (10.2 A: catastrophic failures at every level).
  const auto env = test::example_environment();
  const auto* m = env.find_mission("code_mission_one");
  ExecutiveOptions o = executive_options(Profile::kYork2022);
  std::uint32_t catastrophic_090 = 0, catastrophic_095 = 0;
  Executive ex090(env, m->unordered_tasks, *m->end, o);
  o.heat.touch_scale = 0.95;
  Executive ex095(env, m->unordered_tasks, *m->end, o);
  for (std::uint64_t e = 0; e < 3000; ++e) {
    PhiloxStream a(5, 0.5, e), b(5, 0.5, e);
    catastrophic_090 += ex090.run(0.5, a).outcome == EpisodeOutcome::kCatastrophic;
    catastrophic_095 += ex095.run(0.5, b).outcome == EpisodeOutcome::kCatastrophic;
  }
  EXPECT_EQ(catastrophic_090, 0u);
  EXPECT_GT(catastrophic_095, 0u);
}

TEST(Executive, York2022HumanAtUncertaintyOneIsRedirectedAtMostOnce) {
  // §5: at uncertainty 1 the human never makes a predicted step, so never completes a redirect.
  const auto env = test::example_environment();
  const auto* m = env.find_mission("code_mission_one");
  Executive ex(env, m->unordered_tasks, *m->end, executive_options(Profile::kYork2022));
  std::uint32_t max_redirects = 0, redirected = 0;
  for (std::uint64_t e = 0; e < 2000; ++e) {
    PhiloxStream s(3, 1.0, e);
    const auto r = ex.run(1.0, s);
    max_redirects = std::max(max_redirects, r.redirects);
    redirected += r.redirects > 0;
  }
  EXPECT_EQ(max_redirects, 1u);
  EXPECT_GT(redirected, 300u);  // about a quarter of the episodes (Table 1: 24%)
}

TEST(Executive, PreMayRuleSendsTheHumanOnlyToSafeNodesOutsideThePlan) {
  const auto env = test::example_environment();
  const auto* m = env.find_mission("code_mission_one");
  ExecutiveOptions o = executive_options(Profile::kYork2022);
  o.redirect_targets = RedirectTargets::kSafeNodesNotInPlan;
  Executive ex(env, m->unordered_tasks, *m->end, o);
  int redirects = 0;
  for (std::uint64_t e = 0; e < 300; ++e) {
    PhiloxStream s(9, 0.0, e);
    std::vector<TraceStep> trace;
    const auto r = ex.run(0.0, s, &trace);
    for (const auto& t : trace) {
      if (t.action != RobotAction::kRedirect) continue;
      ++redirects;
      const core::NodeId target = *t.human_task;
      EXPECT_TRUE(target == 13 || target == 14 || target == 20) << target;  // 24 is a task
      EXPECT_NE(target, r.robot_start);
    }
  }
  EXPECT_GT(redirects, 50);
}

TEST(Executive, RejectsNodesThatDoNotExist) {
  const auto env = line(3, core::outcome_from_success(0.99));
  EXPECT_THROW(Executive(env, {7}, 3), std::invalid_argument);
  EXPECT_THROW(Executive(env, {}, 0), std::invalid_argument);
  Executive ex(env, {}, 3);
  Scripted draws({}, 0.5);
  EXPECT_THROW((void)ex.run(9, 1, 0.0, draws), std::invalid_argument);
}

TEST(Executive, RedirectRuleNamesRoundTrip) {
  for (auto r :
       {RedirectTargets::kSafeNodes, RedirectTargets::kSafeListPerRun, RedirectTargets::kSafeListExhausted,
        RedirectTargets::kSafeListPerEpisode, RedirectTargets::kSafeNodesNotInPlan, RedirectTargets::kTable1AsRun}) {
    EXPECT_EQ(parse_redirect_targets(redirect_targets_name(r)), r);
  }
  EXPECT_FALSE(parse_redirect_targets("nowhere").has_value());
  EXPECT_EQ(redirect_targets_at(RedirectTargets::kTable1AsRun, 0.0), RedirectTargets::kSafeNodesNotInPlan);
  EXPECT_EQ(redirect_targets_at(RedirectTargets::kTable1AsRun, 0.1), RedirectTargets::kSafeListPerRun);
}

}  // namespace
}  // namespace carepath::planner
