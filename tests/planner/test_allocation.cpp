// A simulation step allocates nothing once the executive's workspaces have their size: episodes replayed
// after warm-up passes (mission plans cached, paths and validation models at their lengths) allocate nothing.
// Global operator new is counted, so this file is its own test program.
#include "../common/count_allocations.hpp"
#include "../common/fixtures.hpp"

#include <carepath/planner/executive.hpp>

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
