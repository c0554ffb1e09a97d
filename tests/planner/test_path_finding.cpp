// Path finding: the golden paths of framework-spec §2.3 (york2022), and over every ordered pair of the
// bungalow: distances equal Floyd–Warshall's, probability products equal the maximum found by an
// independent Floyd–Warshall on products, in both profiles.
#include <carepath/core/environment_io.hpp>
#include <carepath/planner/path_finding.hpp>

#include "../common/fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace carepath;
using core::NodeId;

namespace {
core::Environment bungalow() {
  return carepath::test::example_environment();
}
}  // namespace

TEST(PathFinding, GoldenPathsOfTheOriginalCode) {
  const auto env = bungalow();
  planner::PathFinder finder(env);
  planner::Path p;
  finder.shortest_distance(25, 17, p);
  EXPECT_EQ(p.nodes, (std::vector<NodeId>{25, 10, 11, 14, 17}));
  EXPECT_NEAR(p.length, 3.1, 1e-12);
  finder.max_probability(25, 17, nullptr, planner::Profile::kYork2022, p);
  EXPECT_EQ(p.nodes, (std::vector<NodeId>{25, 26, 9, 8, 11, 14, 17}));
  EXPECT_DOUBLE_EQ(p.success_product, 0.9366774125352189);
  EXPECT_NEAR(p.length, 5.1, 1e-12);
  finder.shortest_distance(15, 6, p);
  EXPECT_EQ(p.nodes, (std::vector<NodeId>{15, 11, 8, 4, 6}));
  EXPECT_NEAR(p.length, 4.2, 1e-12);
}

TEST(PathFinding, StartEqualsGoal) {
  const auto env = bungalow();
  planner::PathFinder finder(env);
  planner::Path p;
  finder.shortest_distance(7, 7, p);
  EXPECT_TRUE(p.found);
  EXPECT_EQ(p.nodes, (std::vector<NodeId>{7}));
  EXPECT_EQ(p.length, 0.0);
  finder.max_probability(7, 7, nullptr, planner::Profile::kPaper, p);
  EXPECT_EQ(p.nodes, (std::vector<NodeId>{7}));
  EXPECT_EQ(p.success_product, 1.0);
}

TEST(PathFinding, EveryPairAgreesWithFloydWarshall) {
  const auto env = bungalow();
  const std::size_t n = env.node_count();
  std::vector<std::vector<double>> dist(n + 1, std::vector<double>(n + 1, INFINITY));
  std::vector<std::vector<double>> prob(n + 1, std::vector<double>(n + 1, 0.0));
  for (NodeId u = 1; u <= n; ++u) {
    dist[u][u] = 0.0;
    prob[u][u] = 1.0;
    for (const auto& e : env.out_edges(u)) {
      dist[u][e.to] = e.distance;
      prob[u][e.to] = e.outcome.success;
    }
  }
  for (NodeId k = 1; k <= n; ++k) {
    for (NodeId i = 1; i <= n; ++i) {
      for (NodeId j = 1; j <= n; ++j) {
        dist[i][j] = std::min(dist[i][j], dist[i][k] + dist[k][j]);
        prob[i][j] = std::max(prob[i][j], prob[i][k] * prob[k][j]);
      }
    }
  }
  planner::PathFinder finder(env);
  planner::Path p;
  for (NodeId a = 1; a <= n; ++a) {
    for (NodeId b = 1; b <= n; ++b) {
      finder.shortest_distance(a, b, p);
      ASSERT_TRUE(p.found);
      EXPECT_NEAR(p.length, dist[a][b], 1e-9) << a << "->" << b;
      EXPECT_EQ(p.nodes.front(), a);
      EXPECT_EQ(p.nodes.back(), b);
      // york2022 maximises prod Ps. paper maximises reach, which is 1 on every path of the base map (Pf = 0: arriving
      // is certain once stays are retried), so its tie-break, the shorter path, decides: a shortest path.
      finder.max_probability(a, b, nullptr, planner::Profile::kYork2022, p);
      ASSERT_TRUE(p.found);
      EXPECT_NEAR(p.success_product, prob[a][b], 1e-15) << a << "->" << b << " york2022";
      EXPECT_EQ(p.reach_probability, 1.0);
      finder.max_probability(a, b, nullptr, planner::Profile::kPaper, p);
      ASSERT_TRUE(p.found);
      EXPECT_NEAR(p.length, dist[a][b], 1e-9) << a << "->" << b << " paper";
      EXPECT_EQ(p.reach_probability, 1.0);
    }
  }
}

TEST(PathFinding, PaperProfileMaximisesTheReachProbabilityAndAvoidsBlockedEdges) {
  // 1 -2- 3 direct edge is risky in the sense of failure; 1 -> 2 -> 3 is slower but safe.
  core::EnvironmentBuilder b;
  b.add_risk_level("direct", core::OutcomeTriple{0.95, 0.0, 0.05});
  b.add_risk_level("safe", core::OutcomeTriple{0.9, 0.1, 0.0});
  b.add_risk_level("blocked", core::OutcomeTriple{0.0, 1.0, 0.0});
  b.add_node(1).add_node(2).add_node(3).add_node(4);
  b.add_edge(1, 3, 1.0, "direct")
      .add_edge(1, 2, 1.0, "safe")
      .add_edge(2, 3, 1.0, "safe")
      .add_edge(3, 4, 1.0, "blocked");
  const auto env = b.build();
  planner::PathFinder finder(env);
  planner::Path p;
  finder.max_probability(1, 3, nullptr, planner::Profile::kPaper, p);
  EXPECT_EQ(p.nodes, (std::vector<NodeId>{1, 2, 3}));  // reach 1.0 beats 0.95
  EXPECT_DOUBLE_EQ(p.reach_probability, 1.0);
  finder.max_probability(1, 3, nullptr, planner::Profile::kYork2022, p);
  EXPECT_EQ(p.nodes, (std::vector<NodeId>{1, 3}));  // prod Ps: 0.95 beats 0.81
  finder.max_probability(1, 4, nullptr, planner::Profile::kPaper, p);
  EXPECT_FALSE(p.found);  // only through the blocked edge
  finder.max_probability(1, 4, nullptr, planner::Profile::kYork2022, p);
  ASSERT_TRUE(p.found);  // the original counts a blocked edge as 0.05 and returns a path through it
  EXPECT_EQ(p.nodes.back(), 4u);
  EXPECT_EQ(p.success_product, 0.0);
}
