// Human model: prediction, the three kinds of step, and the frequency of creative steps.
#include <carepath/core/environment_io.hpp>
#include <carepath/planner/human.hpp>

#include "../common/fixtures.hpp"

#include <gtest/gtest.h>

#include <random>

using namespace carepath;
using core::NodeId;

namespace {
core::Environment bungalow() {
  return carepath::test::example_environment();
}
}  // namespace

TEST(Human, PredictionIsTheShortestPathOrAStay) {
  const auto env = bungalow();
  planner::HumanModel human(env);
  EXPECT_EQ(human.predict(15, NodeId{6}).nodes, (std::vector<NodeId>{15, 11, 8, 4, 6}));
  EXPECT_EQ(human.predict(15, std::nullopt).nodes, (std::vector<NodeId>{15, 15}));
}

TEST(Human, StepKinds) {
  const auto env = bungalow();
  planner::HumanModel human(env);
  // Certain (u = 0): follow the prediction; the last predicted step completes the task.
  auto m = human.step(15, NodeId{6}, 0.0, 0.5, 0.5);
  EXPECT_EQ(m.kind, planner::HumanMoveKind::kPredicted);
  EXPECT_EQ(m.to, 11u);
  EXPECT_FALSE(m.task_done);
  m = human.step(4, NodeId{6}, 0.0, 0.5, 0.5);
  EXPECT_EQ(m.to, 6u);
  EXPECT_TRUE(m.task_done);
  // No task: hold.
  m = human.step(15, std::nullopt, 0.0, 0.5, 0.5);
  EXPECT_EQ(m.kind, planner::HumanMoveKind::kHold);
  EXPECT_EQ(m.to, 15u);
  // u = 1: always a random neighbour, picked from the ascending list; onto the task does not complete it.
  const auto out = env.out_edges(4);
  for (std::size_t k = 0; k < out.size(); ++k) {
    m = human.step(4, NodeId{6}, 1.0, 0.3, (static_cast<double>(k) + 0.5) / static_cast<double>(out.size()));
    EXPECT_EQ(m.kind, planner::HumanMoveKind::kCreative);
    EXPECT_EQ(m.to, out[k].to);
    EXPECT_FALSE(m.task_done);
  }
}

TEST(Human, CreativeStepsHappenWithProbabilityUncertainty) {
  const auto env = bungalow();
  planner::HumanModel human(env);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const int n = 200000;
  int creative = 0;
  for (int i = 0; i < n; ++i) {
    if (human.step(8, NodeId{6}, 0.3, u01(rng), u01(rng)).kind == planner::HumanMoveKind::kCreative) ++creative;
  }
  // Binomial(200000, 0.3): standard deviation ~205; 5 sigma.
  EXPECT_NEAR(creative, 0.3 * n, 5 * std::sqrt(n * 0.3 * 0.7));
}
