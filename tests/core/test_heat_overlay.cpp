// HeatOverlay: overrides one direction of one edge, never mutates the base map, and resets cleanly.
#include <carepath/core/environment_io.hpp>
#include <carepath/core/heat_overlay.hpp>

#include <gtest/gtest.h>

using namespace carepath::core;

namespace {
Environment bungalow() {
  return read_environment(std::string(CAREPATH_SOURCE_DIR) + "/examples/environments/bungalow.json").environment;
}
}  // namespace

TEST(HeatOverlay, StartsAsTheBaseMap) {
  const Environment env = bungalow();
  HeatOverlay overlay(env);
  for (EdgeId e = 0; e < env.directed_edge_count(); ++e) {
    EXPECT_EQ(overlay.outcome(e), env.edge(e).outcome);
    EXPECT_FALSE(overlay.is_heated(e));
  }
}

TEST(HeatOverlay, OverridesOneDirectionOnlyAndLeavesTheBaseAlone) {
  const Environment env = bungalow();
  HeatOverlay overlay(env);
  const EdgeId e = env.find_edge(11, 14);
  ASSERT_NE(e, kNoEdge);
  const OutcomeTriple base = env.edge(e).outcome;
  const OutcomeTriple heated{base.success * 0.5, 1.0 - base.success * 0.5 - 0.1, 0.1};
  ASSERT_TRUE(overlay.set(e, heated));
  EXPECT_EQ(overlay.outcome(e), heated);
  EXPECT_TRUE(overlay.is_heated(e));
  EXPECT_EQ(overlay.outcome(env.reverse_edge(e)), base);
  EXPECT_EQ(env.edge(e).outcome, base);  // the base map is untouched
  EXPECT_EQ(overlay.heated_edges().size(), 1u);
}

TEST(HeatOverlay, RejectsInvalidTriplesAndIds) {
  const Environment env = bungalow();
  HeatOverlay overlay(env);
  EXPECT_FALSE(overlay.set(0, OutcomeTriple{0.5, 0.6, 0.0}));
  EXPECT_FALSE(overlay.set(static_cast<EdgeId>(env.directed_edge_count()), OutcomeTriple{1.0, 0.0, 0.0}));
  EXPECT_FALSE(overlay.is_heated(0));
}

TEST(HeatOverlay, ClearRestoresEveryHeatedEdge) {
  const Environment env = bungalow();
  HeatOverlay overlay(env);
  for (EdgeId e = 0; e < env.directed_edge_count(); e += 3) overlay.set(e, OutcomeTriple{0.0, 1.0, 0.0});
  overlay.set(0, OutcomeTriple{0.2, 0.8, 0.0});  // set twice: still one entry
  EXPECT_EQ(overlay.heated_edges().size(), (env.directed_edge_count() + 2) / 3);
  overlay.clear();
  EXPECT_TRUE(overlay.heated_edges().empty());
  for (EdgeId e = 0; e < env.directed_edge_count(); ++e) EXPECT_EQ(overlay.outcome(e), env.edge(e).outcome);
}
