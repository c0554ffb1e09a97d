// Heat map: framework-spec §2.3's heated golden path (york2022), rules 1-4 on single edges, the symmetric
// rule 4 of the paper profile, and the base map left untouched.
#include <carepath/core/environment_io.hpp>
#include <carepath/planner/heat_map.hpp>
#include <carepath/planner/path_finding.hpp>

#include "../common/fixtures.hpp"

#include <gtest/gtest.h>

using namespace carepath;
using core::NodeId;

namespace {
core::Environment bungalow() {
  return carepath::test::example_environment();
}
}  // namespace

TEST(HeatMap, GoldenHeatedPathOfTheOriginalCode) {
  const auto env = bungalow();
  planner::PathFinder finder(env);
  planner::Path human;
  finder.shortest_distance(15, 6, human);
  ASSERT_EQ(human.nodes, (std::vector<NodeId>{15, 11, 8, 4, 6}));
  core::HeatOverlay heat(env);
  planner::apply_heat(env, human.nodes, 15, planner::heat_options(planner::Profile::kYork2022), heat);
  planner::Path robot;
  finder.max_probability(25, 17, &heat, planner::Profile::kYork2022, robot);
  EXPECT_EQ(robot.nodes, (std::vector<NodeId>{25, 24, 22, 21, 19, 18, 14, 17}));
  EXPECT_DOUBLE_EQ(robot.success_product, 0.9131658633417842);
  // The old path now runs through the blocked edge 8 -> 11 (rule 4: into the human's next node).
  EXPECT_EQ(heat.outcome(env.find_edge(8, 11)).success, 0.0);
  EXPECT_GT(heat.outcome(env.find_edge(11, 8)).success, 0.0);  // york2022: leaving it is not blocked
}

TEST(HeatMap, RulesOnSingleEdges) {
  const auto env = bungalow();
  core::HeatOverlay heat(env);
  const std::vector<NodeId> predicted{15, 11, 8, 4, 6};
  planner::apply_heat(env, predicted, 15, planner::heat_options(planner::Profile::kYork2022), heat);
  // Rule 1: both ends on the path (4 -> 6, not touching 15 or entering 11): S' = round(0.5 S, 5).
  const auto e46 = env.find_edge(4, 6);
  const double s46 = env.edge(e46).outcome.success;
  EXPECT_DOUBLE_EQ(heat.outcome(e46).success, std::nearbyint(0.5 * s46 * 1e5) / 1e5);
  const double third = std::nearbyint(std::nearbyint(0.5 * s46 * 1e5) / 1e5 / 3.0 * 1e5) / 1e5;
  EXPECT_DOUBLE_EQ(heat.outcome(e46).fail, third);
  // Rule 3: every edge at the human's node is blocked.
  for (const auto& e : env.out_edges(15)) {
    EXPECT_EQ(heat.outcome(env.find_edge(e.from, e.to)), (core::OutcomeTriple{0.0, 1.0, 0.0}));
    EXPECT_EQ(heat.outcome(env.find_edge(e.to, e.from)), (core::OutcomeTriple{0.0, 1.0, 0.0}));
  }
  // An edge far away keeps its base triple; the base map itself is never changed.
  const auto far = env.find_edge(29, env.out_edges(29)[0].to);
  EXPECT_FALSE(heat.is_heated(far));
  EXPECT_EQ(env.edge(e46).outcome.success, s46);
}

TEST(HeatMap, PaperProfileBlocksBothDirectionsAtTheNextNodeAndKeepsTriplesExact) {
  const auto env = bungalow();
  core::HeatOverlay heat(env);
  const std::vector<NodeId> predicted{15, 11, 8, 4, 6};
  planner::apply_heat(env, predicted, 15, planner::heat_options(planner::Profile::kPaper), heat);
  EXPECT_EQ(heat.outcome(env.find_edge(8, 11)).success, 0.0);
  EXPECT_EQ(heat.outcome(env.find_edge(11, 8)).success, 0.0);
  for (core::EdgeId e : heat.heated_edges()) {
    const auto& t = heat.outcome(e);
    EXPECT_NEAR(t.success + t.retry + t.fail, 1.0, 1e-15);
    EXPECT_GE(t.fail, 0.0);
  }
  // Rule 2 with the default 0.90: an edge touching the path at one end keeps 90% of its success.
  const auto e = env.find_edge(4, 1);
  ASSERT_NE(e, core::kNoEdge);
  EXPECT_NEAR(heat.outcome(e).success, 0.9 * env.edge(e).outcome.success, 1e-15);
}
