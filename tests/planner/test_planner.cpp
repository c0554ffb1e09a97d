// Algorithm 1: the selection rules of both profiles, and optimal synthesis — over every start/goal pair of
// the bungalow, on a map with failure risk, never worse than either Dijkstra path, and its own path
// validates to the synthesised value.
#include <carepath/core/environment_io.hpp>
#include <carepath/planner/heat_map.hpp>
#include <carepath/planner/planner.hpp>

#include "../common/fixtures.hpp"

#include <gtest/gtest.h>

using namespace carepath;
using core::NodeId;

namespace {
core::Environment bungalow() {
  return carepath::test::example_environment();
}
}  // namespace

TEST(Algorithm1, York2022KeepsTheDistancePathOnTheBaseMap) {
  const auto env = bungalow();
  planner::Planner p(env, {planner::profile_rules(planner::Profile::kYork2022)});
  const auto& plan = p.plan(25, 17, nullptr);
  EXPECT_EQ(plan.distance.validation.success_probability, 1.0);
  EXPECT_EQ(plan.probability.validation.success_probability, 1.0);
  EXPECT_EQ(plan.selected, planner::Selection::kDistance);  // ties go to the distance path (>=)
  EXPECT_EQ(plan.chosen().path.nodes, (std::vector<NodeId>{25, 10, 11, 14, 17}));
}

TEST(Algorithm1, York2022RulesAreRulesOneCanChange) {
  // The same tie as above under york2022's rules but without keep_distance_on_ties: strictly better only.
  const auto env = bungalow();
  planner::ProfileRules rules = planner::profile_rules(planner::Profile::kYork2022);
  rules.keep_distance_on_ties = false;
  planner::Planner p(env, {rules});
  const auto& plan = p.plan(25, 17, nullptr);
  EXPECT_EQ(plan.distance.validation.success_probability, plan.probability.validation.success_probability);
  EXPECT_EQ(plan.selected, planner::Selection::kProbability);
}

TEST(Algorithm1, ProfileRulesOfEachProfile) {
  const planner::ProfileRules paper = planner::profile_rules(planner::Profile::kPaper);
  EXPECT_FALSE(paper.validate_on_base_map);
  EXPECT_LT(paper.selection_rounding_digits, 0);
  EXPECT_FALSE(paper.keep_distance_on_ties);
  EXPECT_FALSE(paper.later_leg_write_wins);
  EXPECT_FALSE(paper.legs_by_rounded_product);
  EXPECT_EQ(paper.probability_search, planner::ProbabilitySearch::kDijkstra);
  const planner::ProfileRules york = planner::profile_rules(planner::Profile::kYork2022);
  EXPECT_TRUE(york.validate_on_base_map);
  EXPECT_EQ(york.selection_rounding_digits, 5);
  EXPECT_TRUE(york.keep_distance_on_ties);
  EXPECT_TRUE(york.later_leg_write_wins);
  EXPECT_TRUE(york.legs_by_rounded_product);
  EXPECT_EQ(york.leg_success_digits, 6);
  EXPECT_EQ(york.leg_distance_digits, 2);
  EXPECT_EQ(york.probability_search, planner::ProbabilitySearch::kLabelCorrecting);
}

TEST(Algorithm1, PaperValidatesOnTheHeatedMapAndDropsABlockedPath) {
  const auto env = bungalow();
  planner::PathFinder finder(env);
  planner::Path human;
  finder.shortest_distance(15, 6, human);
  core::HeatOverlay heat(env);
  planner::apply_heat(env, human.nodes, 15, planner::heat_options(planner::Profile::kPaper), heat);
  planner::Planner p(env, {planner::profile_rules(planner::Profile::kPaper)});
  const auto& plan = p.plan(25, 17, &heat);
  // The distance path crosses the human's next node 11, blocked both ways in this profile.
  EXPECT_EQ(plan.distance.path.nodes, (std::vector<NodeId>{25, 10, 11, 14, 17}));
  EXPECT_EQ(plan.distance.validation.success_probability, 0.0);
  EXPECT_EQ(plan.selected, planner::Selection::kProbability);
  EXPECT_GT(plan.chosen().validation.success_probability, 0.9);
  for (NodeId v : plan.chosen().path.nodes) EXPECT_NE(v, 11u);
}

TEST(Algorithm1, York2022ValidatesOnTheBaseMapEvenWhenHeated) {
  const auto env = bungalow();
  planner::PathFinder finder(env);
  planner::Path human;
  finder.shortest_distance(15, 6, human);
  core::HeatOverlay heat(env);
  planner::apply_heat(env, human.nodes, 15, planner::heat_options(planner::Profile::kYork2022), heat);
  planner::Planner p(env, {planner::profile_rules(planner::Profile::kYork2022)});
  const auto& plan = p.plan(25, 17, &heat);
  EXPECT_EQ(plan.probability.path.nodes, (std::vector<NodeId>{25, 24, 22, 21, 19, 18, 14, 17}));
  EXPECT_EQ(plan.distance.validation.success_probability, 1.0);  // base map: the quirk of §3.4 (b)
  EXPECT_EQ(plan.selected, planner::Selection::kDistance);
}

TEST(Synthesis, NeverWorseThanEitherDijkstraPathOnAnyPair) {
  const auto env = bungalow();
  // A map with failure risk everywhere: a third of each move's 1 - Ps fails; plus a human at 15.
  core::HeatOverlay risky(env);
  for (core::EdgeId e = 0; e < env.directed_edge_count(); ++e) {
    const auto& t = env.edge(e).outcome;
    const double fail = (1.0 - t.success) / 3.0;
    risky.set(e, core::OutcomeTriple{t.success, 1.0 - t.success - fail, fail});
  }
  planner::Planner p(env, {planner::profile_rules(planner::Profile::kPaper), true});
  planner::Validator check;
  std::size_t strictly_better = 0;
  for (NodeId a = 1; a <= env.node_count(); ++a) {
    for (NodeId b = 1; b <= env.node_count(); ++b) {
      const auto& plan = p.plan(a, b, &risky);
      ASSERT_TRUE(plan.optimal.has_value());
      const double best =
          std::max(plan.distance.validation.success_probability, plan.probability.validation.success_probability);
      EXPECT_GE(plan.optimal_value, best - 1e-12) << a << "->" << b;
      ASSERT_TRUE(plan.optimal->path.found) << a << "->" << b;
      EXPECT_EQ(plan.optimal->path.nodes.front(), a);
      EXPECT_EQ(plan.optimal->path.nodes.back(), b);
      // The policy's path achieves the optimum (memoryless, retries stay in place).
      EXPECT_NEAR(check.validate(env, &risky, plan.optimal->path.nodes).success_probability, plan.optimal_value, 1e-12);
      if (plan.optimal_value > best + 1e-12) ++strictly_better;
    }
  }
  // The paper profile's probability path already maximises prod Ps/(Ps+Pf), which is what validation
  // computes, so synthesis cannot beat it here.
  EXPECT_EQ(strictly_better, 0u);
}

TEST(Synthesis, ThePolicyInducesThePath) {
  const auto env = bungalow();
  planner::Synthesiser synth(env);
  const auto s = synth.synthesise(25, 17, nullptr);
  ASSERT_TRUE(s.path.found);
  ASSERT_EQ(s.policy.size(), env.node_count() + 1);
  EXPECT_EQ(s.policy[17], 0u);
  for (std::size_t i = 0; i + 1 < s.path.nodes.size(); ++i) EXPECT_EQ(s.policy[s.path.nodes[i]], s.path.nodes[i + 1]);
  for (NodeId u = 1; u <= env.node_count(); ++u) {
    if (u != 17) {
      EXPECT_NE(env.find_edge(u, s.policy[u]), core::kNoEdge) << u;
    }
  }
}

TEST(Synthesis, SelectOptimalChoosesTheThirdCandidate) {
  const auto env = bungalow();
  planner::Planner p(env, {planner::profile_rules(planner::Profile::kPaper), true, true});
  const auto& plan = p.plan(25, 17, nullptr);
  EXPECT_EQ(plan.selected, planner::Selection::kOptimal);
  EXPECT_EQ(plan.optimal_value, 1.0);
  EXPECT_EQ(plan.chosen().path.nodes.front(), 25u);
  EXPECT_EQ(plan.chosen().path.nodes.back(), 17u);
}

// Issue 20 §3: in the paper profile equal validated probabilities go to the shorter path — the search's
// tie-break and Algorithm 1's selection. Both pairs validate to P = 1 on every candidate (no failure risk on
// the base map), so the shortest path (Dijkstra by distance, checked against the edge lengths) must be chosen.
TEST(Algorithm1, PaperBreaksTiesOnDistance) {
  struct Case {
    const char* file;
    NodeId from, to;
    double shortest;  // the shortest length, summed from the file's edges along the distance path
  };
  for (const Case& c : {Case{"bungalow.json", 25, 17, 3.1}, Case{"csi_cobot.json", 1, 30, 5.5}}) {
    const auto env = carepath::test::example_environment(c.file);
    planner::Planner p(env, {planner::profile_rules(planner::Profile::kPaper)});
    const auto& plan = p.plan(c.from, c.to, nullptr);
    ASSERT_EQ(plan.status, planner::PlanStatus::kPlanned);
    EXPECT_EQ(plan.distance.validation.success_probability, plan.probability.validation.success_probability) << c.file;
    EXPECT_NEAR(plan.chosen().path.length, c.shortest, 1e-9) << c.file;
    EXPECT_NEAR(plan.probability.path.length, c.shortest, 1e-9) << c.file << ": the search's tie-break";
    EXPECT_EQ(plan.selected, planner::Selection::kDistance) << c.file;
  }
}

// Issue 20 §2: unknown nodes and paths that are not walks are refused with their own status, not "0, converged".
TEST(Algorithm1, InvalidInputIsRefusedWithItsOwnStatus) {
  const auto env = bungalow();
  planner::Validator v;
  const NodeId not_a_walk[] = {25, 17};
  const auto a = v.validate(env, nullptr, not_a_walk);
  EXPECT_FALSE(a.valid());
  EXPECT_EQ(a.status, planner::ValidationStatus::kNotAWalk);
  EXPECT_EQ(a.invalid_at, 0u);
  EXPECT_EQ(planner::describe_refusal(a, not_a_walk), "25 -> 17 (path[0..1]) is not an edge of the environment");
  const NodeId unknown[] = {25, 10, 99};
  const auto b = v.validate(env, nullptr, unknown);
  EXPECT_EQ(b.status, planner::ValidationStatus::kUnknownNode);
  EXPECT_EQ(b.invalid_at, 2u);
  EXPECT_EQ(planner::describe_refusal(b, unknown), "node 99 (path[2]) is not in the environment");
  EXPECT_EQ(v.validate(env, nullptr, {}).status, planner::ValidationStatus::kEmptyPath);
  const NodeId here[] = {7};
  const auto c = v.validate(env, nullptr, here);
  EXPECT_TRUE(c.valid());
  EXPECT_EQ(c.success_probability, 1.0);
  EXPECT_EQ(c.expected_distance, 0.0);

  planner::Planner p(env);
  EXPECT_EQ(p.plan(25, 99, nullptr).status, planner::PlanStatus::kUnknownGoal);
  EXPECT_FALSE(p.plan(25, 99, nullptr).has_path());
  EXPECT_FALSE(p.plan(25, 99, nullptr).chosen().validation.valid());
  EXPECT_EQ(p.plan(0, 17, nullptr).status, planner::PlanStatus::kUnknownStart);
  EXPECT_TRUE(p.plan(25, 17, nullptr).has_path());
}
