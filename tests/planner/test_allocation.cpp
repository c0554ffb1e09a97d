// A simulation step allocates nothing once the executive's workspaces have their size: episodes replayed
// after warm-up passes (mission plans cached, paths and validation models at their lengths) allocate nothing.
// Global operator new is counted, so this file is its own test program.
#include "../common/count_allocations.hpp"
#include "../common/fixtures.hpp"

#include <carepath/planner/executive.hpp>
#include <carepath/planner/heat_map.hpp>
#include <carepath/planner/mission.hpp>
#include <carepath/planner/planner.hpp>

#include <gtest/gtest.h>

using namespace carepath;

TEST(Allocation, ReplayedEpisodesAllocateNothing) {
  const auto env = test::example_environment();
  const auto* m = env.find_mission("code_mission_one");
  ASSERT_NE(m, nullptr);
  for (auto profile : {planner::Profile::kPaper, planner::Profile::kYork2022}) {
    auto options = planner::executive_options(profile);
    options.validate = true;  // the heavier path: Algorithm 1 at every step, in both profiles
    planner::Executive executive(env, m->unordered_tasks, *m->end, options);
    auto pass = [&] {
      std::uint64_t steps = 0;
      for (std::uint64_t e = 0; e < 60; ++e) {
        planner::PhiloxStream stream(4, 0.5, e);
        steps += executive.run(0.5, stream).steps;
      }
      return steps;
    };
    // Two warm-up passes: the validator's builder and model trade buffers, so each must meet the longest path.
    const std::uint64_t first = pass();
    (void)pass();
    const std::size_t before = test::allocations();
    const std::uint64_t second = pass();
    EXPECT_EQ(test::allocations() - before, 0u) << planner::profile_name(profile);
    EXPECT_EQ(first, second);  // the same episodes
    EXPECT_GT(second, 60u * 10u);
  }
}

// Issue 21: a multi-phase mission with human tasks and waits (no task events, the paper's redirects) allocates
// nothing after warm-up either; events and re-planning re-order through the mission planner, which allocates.
TEST(Allocation, PhasedEpisodesWithoutEventsAllocateNothing) {
  const auto env = test::example_environment();
  planner::MissionSpec mission;
  mission.phases = {core::MissionPhase{{3, 6, 9}, {20}, 12, core::WaitAt::kStart},
                    core::MissionPhase{{16, 24}, {13}, 22, core::WaitAt::kEnd}};
  planner::Executive executive(env, mission, planner::executive_options(planner::Profile::kPaper));
  auto pass = [&] {
    std::uint64_t waits = 0;
    for (std::uint64_t e = 0; e < 60; ++e) {
      planner::PhiloxStream stream(4, 0.5, e);
      waits += executive.run(0.5, stream).waits;
    }
    return waits;
  };
  const std::uint64_t first = pass();
  (void)pass();
  const std::size_t before = test::allocations();
  const std::uint64_t second = pass();
  EXPECT_EQ(test::allocations() - before, 0u);
  EXPECT_EQ(first, second);
  EXPECT_GT(second, 0u);  // the episodes did wait for the human
}

TEST(Allocation, PlannerAndValidatorAllocateNothingAfterWarmUp) {
  // The contract in planner.hpp and validation.hpp: after the calls that size the storage, plan() and
  // validate() allocate nothing — valid pairs, heated maps and refused input (unknown nodes, non-walks) alike.
  const auto env = test::example_environment();
  const core::NodeId n = static_cast<core::NodeId>(env.node_count());
  core::HeatOverlay heat(env);
  planner::HumanModel human(env);
  const planner::Path human_path =
      planner::heat_from_human(env, human, 15, 6, planner::heat_options(planner::Profile::kPaper), heat);
  for (auto profile : {planner::Profile::kPaper, planner::Profile::kYork2022}) {
    planner::Planner p(env, {planner::profile_rules(profile)});
    planner::Validator v;
    std::uint64_t valid = 0, refused = 0;
    auto pass = [&] {
      for (core::NodeId a = 1; a <= n; ++a) {
        for (core::NodeId b = 1; b <= n; ++b) {
          const planner::Plan& plan = p.plan(a, b, (a + b) % 2 == 0 ? &heat : nullptr);
          valid += plan.status == planner::PlanStatus::kPlanned ? 1u : 0u;
          refused += v.validate(env, nullptr, plan.chosen().path.nodes).valid() ? 0u : 1u;
        }
      }
      refused += p.plan(25, 99, nullptr).status == planner::PlanStatus::kUnknownGoal ? 1u : 0u;
      refused += p.plan(0, 3, nullptr).status == planner::PlanStatus::kUnknownStart ? 1u : 0u;
      const core::NodeId not_a_walk[] = {25, 17};
      const core::NodeId unknown[] = {25, 10, 99};
      refused += v.validate(env, nullptr, not_a_walk).status == planner::ValidationStatus::kNotAWalk ? 1u : 0u;
      refused += v.validate(env, nullptr, unknown).status == planner::ValidationStatus::kUnknownNode ? 1u : 0u;
      refused += v.validate(env, nullptr, {}).status == planner::ValidationStatus::kEmptyPath ? 1u : 0u;
    };
    pass();
    pass();
    valid = refused = 0;
    const std::size_t before = test::allocations();
    pass();
    EXPECT_EQ(test::allocations() - before, 0u) << planner::profile_name(profile);
    EXPECT_EQ(valid, n * n);
    EXPECT_EQ(refused, 5u);  // the five refusals, and every chosen path validated
  }
  EXPECT_GE(human_path.nodes.size(), 2u);
}
