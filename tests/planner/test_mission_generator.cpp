// Seeded random missions (the original's Random_Mission rule, issue 21): deterministic, valid, and shaped by
// their options.
#include "../common/fixtures.hpp"

#include <carepath/planner/executive.hpp>
#include <carepath/planner/mission_generator.hpp>

#include <gtest/gtest.h>

#include <set>

namespace carepath::planner {
namespace {

TEST(RandomMission, DeterministicDistinctAndClosedByItsLastTask) {
  const auto env = test::example_environment();
  RandomMissionOptions o;
  o.tasks = 12;
  o.human_rate = 0.3;
  o.max_human = 2;
  o.max_unordered = 4;
  for (std::uint64_t i = 0; i < 200; ++i) {
    const core::Mission m = random_mission(env, o, 9, i);
    EXPECT_EQ(m, random_mission(env, o, 9, i));
    EXPECT_EQ(m.name, "random_9_" + std::to_string(i));
    ASSERT_FALSE(m.phases.empty());
    std::set<core::NodeId> seen{*m.start};
    std::size_t drawn = 0;
    for (const auto& p : m.phases) {
      EXPECT_LE(p.unordered.size(), o.max_unordered);
      EXPECT_LE(p.human.size(), o.max_human);
      for (auto v : p.unordered) EXPECT_TRUE(seen.insert(v).second);
      for (auto v : p.human) EXPECT_TRUE(seen.insert(v).second);
      EXPECT_TRUE(seen.insert(p.end).second);
      drawn += p.unordered.size() + p.human.size() + 1;
    }
    EXPECT_EQ(drawn, o.tasks);
    // It runs: an executive accepts it.
    MissionSpec spec = mission_spec(m);
    EXPECT_NO_THROW(Executive(env, spec, executive_options(Profile::kPaper)));
  }
  EXPECT_NE(random_mission(env, o, 9, 0), random_mission(env, o, 10, 0));
}

TEST(RandomMission, RatesShapeThePhases) {
  const auto env = test::example_environment();
  RandomMissionOptions all_unordered;
  all_unordered.tasks = 9;
  all_unordered.unordered_rate = 1.0;
  all_unordered.max_unordered = 20;
  const auto one = random_mission(env, all_unordered, 1, 0);
  ASSERT_EQ(one.phases.size(), 1u);  // everything unordered but the last, which closes the only phase
  EXPECT_EQ(one.phases[0].unordered.size(), 8u);
  EXPECT_TRUE(one.phases[0].human.empty());
  RandomMissionOptions all_ordered = all_unordered;
  all_ordered.unordered_rate = 0.0;
  EXPECT_EQ(random_mission(env, all_ordered, 1, 0).phases.size(), 9u);  // every task closes a phase
}

TEST(RandomMission, RefusesImpossibleOptions) {
  const auto env = test::example_environment();
  RandomMissionOptions o;
  o.tasks = 30;  // 30 distinct tasks and a start in 30 nodes
  EXPECT_THROW((void)random_mission(env, o, 1, 0), std::invalid_argument);
  o.distinct = false;
  EXPECT_NO_THROW((void)random_mission(env, o, 1, 0));
  o.tasks = 0;
  EXPECT_THROW((void)random_mission(env, o, 1, 0), std::invalid_argument);
  o.tasks = 5;
  o.human_rate = 1.5;
  EXPECT_THROW((void)random_mission(env, o, 1, 0), std::invalid_argument);
  o.human_rate = 0.0;
  o.max_unordered = 21;
  EXPECT_THROW((void)random_mission(env, o, 1, 0), std::invalid_argument);
}

}  // namespace
}  // namespace carepath::planner
