// ModelBuilder: CSR layout, backward graph, and each rejection naming state and choice.
#include <carepath/mdp/model.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

using namespace carepath::mdp;

namespace {
void expect_model_error(const std::function<void()>& f, const std::string& text) {
  try {
    f();
    FAIL() << "expected ModelError containing: " << text;
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(ModelBuilder, BuildsRowGroupedCsrAndBackwardGraph) {
  ModelBuilder b;
  b.add_state();
  b.add_choice("a");
  b.add_transition(1, 0.5);
  b.add_transition(2, 0.5);
  b.add_choice("b");
  b.add_transition(0, 1.0);
  b.add_state();
  b.add_choice();
  b.add_transition(2, 1.0);
  b.add_state();
  b.add_choice("a");
  b.add_transition(2, 1.0);
  const Model m = b.finish();
  EXPECT_EQ(m.state_count(), 3u);
  EXPECT_EQ(m.choice_count(), 4u);
  EXPECT_EQ(m.transition_count(), 5u);
  EXPECT_FALSE(m.is_dtmc());
  EXPECT_EQ(std::vector<std::uint32_t>(m.group_start().begin(), m.group_start().end()), (std::vector<std::uint32_t>{0, 2, 3, 4}));
  EXPECT_EQ(std::vector<std::uint32_t>(m.row_start().begin(), m.row_start().end()), (std::vector<std::uint32_t>{0, 2, 3, 4, 5}));
  ASSERT_TRUE(m.has_action_names());
  EXPECT_EQ(m.action_ids().size(), 4u);
  EXPECT_EQ(m.action_name(1), "b");
  EXPECT_EQ(m.action_name(2), "");
  EXPECT_EQ(m.action_name(3), "a");
  EXPECT_EQ(m.action_table().size(), 3u);  // "", "a", "b": each name stored once
  // Predecessors of state 2: states 0, 1, 2 (each once).
  std::vector<StateIndex> pred2(m.predecessors().begin() + m.pred_start()[2], m.predecessors().begin() + m.pred_start()[3]);
  EXPECT_EQ(pred2, (std::vector<StateIndex>{0, 1, 2}));
  EXPECT_EQ(m.state_of_choice(2), 1u);
}

TEST(ModelBuilder, RejectsProbabilityOutsideUnitInterval) {
  expect_model_error([] {
    ModelBuilder b;
    b.add_state();
    b.add_choice();
    b.add_transition(0, 1.5);
  }, "state 0, choice 0: probability 1.5");
  expect_model_error([] {
    ModelBuilder b;
    b.add_state();
    b.add_choice();
    b.add_transition(0, 0.0);
  }, "outside (0, 1]");
  expect_model_error([] {
    ModelBuilder b;
    b.add_state();
    b.add_choice();
    b.add_transition(0, std::nan(""));
  }, "outside (0, 1]");
}

TEST(ModelBuilder, RejectsDistributionNotSummingToOne) {
  expect_model_error([] {
    ModelBuilder b;
    b.add_state();
    b.add_choice();
    b.add_transition(0, 0.5);
    b.add_choice();
    b.add_transition(0, 1.0);
  }, "state 0, choice 0: probabilities sum to 0.5");
}

TEST(ModelBuilder, RejectsTargetOutOfRange) {
  expect_model_error([] {
    ModelBuilder b;
    b.add_state();
    b.add_choice();
    b.add_transition(3, 1.0);
    (void)b.finish();
  }, "state 0, choice 0: target state 3 is out of range");
}

TEST(ModelBuilder, RejectsStateWithoutChoices) {
  expect_model_error([] {
    ModelBuilder b;
    b.add_state();
    b.add_choice();
    b.add_transition(0, 1.0);
    b.add_state();
    (void)b.finish();
  }, "state 1, choice 0: state has no choices");
}

TEST(ModelBuilder, ReuseKeepsResultsIdentical) {
  ModelBuilder b;
  Model m;
  for (int round = 0; round < 3; ++round) {
    b.add_state();
    b.add_choice();
    b.add_transition(1, 0.25);
    b.add_transition(0, 0.75);
    b.add_state();
    b.add_choice();
    b.add_transition(1, 1.0);
    b.finish_into(m);
    EXPECT_EQ(m.state_count(), 2u);
    EXPECT_EQ(m.transition_count(), 3u);
    EXPECT_DOUBLE_EQ(m.values()[0], 0.25);
    EXPECT_TRUE(m.is_dtmc());
  }
}
