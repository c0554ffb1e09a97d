// Environment and builder: storage invariants (two directed records per edge, ascending neighbours,
// O(1) lookup), and the builder's rejections.
#include <carepath/core/environment.hpp>
#include <carepath/core/error.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace carepath::core;

namespace {
EnvironmentBuilder triangle_builder() {
  EnvironmentBuilder b;
  b.add_risk_level_from_success("L", 0.999);
  b.add_risk_level("X", OutcomeTriple{0.9, 0.07, 0.03});
  b.add_node(1).add_node(3).add_node(2);
  b.add_edge(1, 3, 2.0, "L").add_edge(2, 1, 1.5, "X").add_edge(3, 2, 0.5, "L");
  return b;
}
}  // namespace

TEST(Environment, StoresEachUndirectedEdgeAsTwoDirectedRecords) {
  const Environment env = triangle_builder().build();
  EXPECT_EQ(env.node_count(), 3u);
  EXPECT_EQ(env.edge_count(), 3u);
  EXPECT_EQ(env.directed_edge_count(), 6u);
  for (const auto& e : env.edges()) {
    const EdgeId back = env.find_edge(e.to, e.from);
    ASSERT_NE(back, kNoEdge);
    EXPECT_EQ(env.edge(back).distance, e.distance);
    EXPECT_EQ(env.edge(back).risk, e.risk);
  }
}

TEST(Environment, NeighboursAreInAscendingOrder) {
  const Environment env = triangle_builder().build();
  for (NodeId u = 1; u <= env.node_count(); ++u) {
    NodeId previous = 0;
    for (const auto& e : env.out_edges(u)) {
      EXPECT_EQ(e.from, u);
      EXPECT_GT(e.to, previous);
      previous = e.to;
    }
  }
  ASSERT_EQ(env.out_edges(1).size(), 2u);
  EXPECT_EQ(env.out_edges(1)[0].to, 2u);
  EXPECT_EQ(env.out_edges(1)[1].to, 3u);
}

TEST(Environment, FindEdgeIsExactAndRejectsNonEdges) {
  const Environment env = triangle_builder().build();
  const EdgeId e = env.find_edge(2, 1);
  ASSERT_NE(e, kNoEdge);
  EXPECT_EQ(env.edge(e).from, 2u);
  EXPECT_EQ(env.edge(e).to, 1u);
  EXPECT_DOUBLE_EQ(env.edge(e).outcome.fail, 0.03);
  EXPECT_EQ(env.find_edge(1, 1), kNoEdge);
  EXPECT_EQ(env.find_edge(0, 1), kNoEdge);
  EXPECT_EQ(env.find_edge(1, 4), kNoEdge);
  EXPECT_EQ(env.reverse_edge(e), env.find_edge(1, 2));
}

TEST(Environment, OriginalRuleDerivesRetryAndNoFailure) {
  const Environment env = triangle_builder().build();
  const auto& level = env.risk_levels()[*env.find_risk_level("L")];
  EXPECT_FALSE(level.explicit_triple);
  EXPECT_DOUBLE_EQ(level.outcome.success, 0.999);
  EXPECT_NEAR(level.outcome.retry, 0.001, 1e-15);
  EXPECT_EQ(level.outcome.fail, 0.0);
}

TEST(Environment, LargeGraphUsesHashedLookupWithSameAnswers) {
  EnvironmentBuilder b;
  b.add_risk_level_from_success("L", 0.99);
  const NodeId n = 3000;  // above the dense-table limit
  for (NodeId i = 1; i <= n; ++i) b.add_node(i);
  for (NodeId i = 1; i < n; ++i) b.add_edge(i, i + 1, 1.0, "L");
  const Environment env = b.build();
  EXPECT_EQ(env.connected_component_count(), 1u);
  EXPECT_NE(env.find_edge(1500, 1501), kNoEdge);
  EXPECT_EQ(env.edge(env.find_edge(1501, 1500)).to, 1500u);
  EXPECT_EQ(env.find_edge(1, 3), kNoEdge);
}

TEST(Environment, DirectedGraphKeepsOneRecordPerEdge) {
  EnvironmentBuilder b;
  b.set_directed(true);
  b.add_risk_level_from_success("L", 0.99);
  b.add_node(1).add_node(2);
  b.add_edge(1, 2, 1.0, "L").add_edge(2, 1, 3.0, "L");
  const Environment env = b.build();
  EXPECT_EQ(env.directed_edge_count(), 2u);
  EXPECT_EQ(env.edge(env.find_edge(2, 1)).distance, 3.0);
}

TEST(EnvironmentBuilder, RejectsTripleNotSummingToOne) {
  EnvironmentBuilder b;
  EXPECT_THROW(b.add_risk_level("X", OutcomeTriple{0.9, 0.05, 0.04}), EnvironmentError);
}

TEST(EnvironmentBuilder, AcceptsTripleWithinTolerance) {
  EnvironmentBuilder b;
  EXPECT_NO_THROW(b.add_risk_level("X", OutcomeTriple{0.9, 0.07, 0.03 + 5e-13}));
}

TEST(EnvironmentBuilder, RejectsEdgeBeforeItsNodes) {
  EnvironmentBuilder b;
  b.add_risk_level_from_success("L", 0.99);
  b.add_node(1);
  try {
    b.add_edge(1, 2, 1.0, "L");
    FAIL() << "expected an error";
  } catch (const EnvironmentError& e) {
    EXPECT_NE(std::string(e.what()).find("edge end 2 is not a node"), std::string::npos) << e.what();
  }
}

TEST(EnvironmentBuilder, RejectsDistancesOutsideTheValidRange) {
  // NaN, infinity, 0, negatives and anything past kMaxEdgeDistance (where path lengths could overflow).
  for (const double d : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 0.0, -1.0,
                         std::nextafter(kMaxEdgeDistance, 2 * kMaxEdgeDistance), 1e308}) {
    EnvironmentBuilder b;
    b.add_risk_level_from_success("L", 0.99);
    b.add_node(1).add_node(2);
    EXPECT_THROW(b.add_edge(1, 2, d, "L"), EnvironmentError) << d;
  }
  EnvironmentBuilder b;
  b.add_risk_level_from_success("L", 0.99);
  b.add_node(1).add_node(2);
  EXPECT_NO_THROW(b.add_edge(1, 2, kMaxEdgeDistance, "L"));
}

TEST(EnvironmentBuilder, RejectsNonContiguousIdsAtBuild) {
  EnvironmentBuilder b;
  b.add_risk_level_from_success("L", 0.99);
  b.add_node(1).add_node(3);
  try {
    (void)b.build();
    FAIL() << "expected an error";
  } catch (const EnvironmentError& e) {
    EXPECT_NE(std::string(e.what()).find("id 2 is missing"), std::string::npos) << e.what();
  }
}
