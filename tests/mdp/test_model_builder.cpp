// ModelBuilder: CSR layout, backward graph, and each rejection naming state and choice.
#include <carepath/mdp/model.hpp>

#include <gtest/gtest.h>

#include <algorithm>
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
  EXPECT_EQ(std::vector<std::uint32_t>(m.group_start().begin(), m.group_start().end()),
            (std::vector<std::uint32_t>{0, 2, 3, 4}));
  EXPECT_EQ(std::vector<std::uint32_t>(m.row_start().begin(), m.row_start().end()),
            (std::vector<std::uint32_t>{0, 2, 3, 4, 5}));
  ASSERT_TRUE(m.has_action_names());
  EXPECT_EQ(m.action_ids().size(), 4u);
  EXPECT_EQ(m.action_name(1), "b");
  EXPECT_EQ(m.action_name(2), "");
  EXPECT_EQ(m.action_name(3), "a");
  EXPECT_EQ(m.action_table().size(), 3u);  // "", "a", "b": each name stored once
  // Predecessors of state 2: states 0, 1, 2 (each once).
  std::vector<StateIndex> pred2(m.predecessors().begin() + m.pred_start()[2],
                                m.predecessors().begin() + m.pred_start()[3]);
  EXPECT_EQ(pred2, (std::vector<StateIndex>{0, 1, 2}));
  EXPECT_EQ(m.state_of_choice(2), 1u);
}

TEST(ModelBuilder, RejectsProbabilityOutsideUnitInterval) {
  expect_model_error(
      [] {
        ModelBuilder b;
        b.add_state();
        b.add_choice();
        b.add_transition(0, 1.5);
      },
      "state 0, choice 0: probability 1.5");
  expect_model_error(
      [] {
        ModelBuilder b;
        b.add_state();
        b.add_choice();
        b.add_transition(0, 0.0);
      },
      "outside (0, 1]");
  expect_model_error(
      [] {
        ModelBuilder b;
        b.add_state();
        b.add_choice();
        b.add_transition(0, std::nan(""));
      },
      "outside (0, 1]");
}

TEST(ModelBuilder, RejectsDistributionNotSummingToOne) {
  expect_model_error(
      [] {
        ModelBuilder b;
        b.add_state();
        b.add_choice();
        b.add_transition(0, 0.5);
        b.add_choice();
        b.add_transition(0, 1.0);
      },
      "state 0, choice 0: probabilities sum to 0.5");
}

TEST(ModelBuilder, RejectsTargetOutOfRange) {
  expect_model_error(
      [] {
        ModelBuilder b;
        b.add_state();
        b.add_choice();
        b.add_transition(3, 1.0);
        (void)b.finish();
      },
      "state 0, choice 0: target state 3 is out of range");
}

TEST(ModelBuilder, RejectsStateWithoutChoices) {
  expect_model_error(
      [] {
        ModelBuilder b;
        b.add_state();
        b.add_choice();
        b.add_transition(0, 1.0);
        b.add_state();
        (void)b.finish();
      },
      "state 1, choice 0: state has no choices");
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

namespace {
// The model of BuildsRowGroupedCsrAndBackwardGraph without action names, written by index.
ModelBuilder::Arrays fill_three_states(ModelBuilder& b) {
  const ModelBuilder::Arrays a = b.fill(3, 4, 5);
  const std::uint32_t gs[] = {0, 2, 3}, rs[] = {0, 2, 3, 4};
  const StateIndex cols[] = {1, 2, 0, 2, 2};
  const double vals[] = {0.5, 0.5, 1.0, 1.0, 1.0};
  std::copy(std::begin(gs), std::end(gs), a.group_start.begin());
  std::copy(std::begin(rs), std::end(rs), a.row_start.begin());
  std::copy(std::begin(cols), std::end(cols), a.columns.begin());
  std::copy(std::begin(vals), std::end(vals), a.values.begin());
  return a;
}
}  // namespace

TEST(ModelBuilderFill, GivesTheModelTheCallsBuild) {
  ModelBuilder b;
  fill_three_states(b);
  const Model m = b.finish();
  EXPECT_EQ(m.state_count(), 3u);
  EXPECT_EQ(m.choice_count(), 4u);
  EXPECT_EQ(m.transition_count(), 5u);
  EXPECT_EQ(std::vector<std::uint32_t>(m.group_start().begin(), m.group_start().end()),
            (std::vector<std::uint32_t>{0, 2, 3, 4}));
  EXPECT_EQ(std::vector<std::uint32_t>(m.row_start().begin(), m.row_start().end()),
            (std::vector<std::uint32_t>{0, 2, 3, 4, 5}));
  EXPECT_EQ(m.state_of_choice(2), 1u);
  std::vector<StateIndex> pred2(m.predecessors().begin() + m.pred_start()[2],
                                m.predecessors().begin() + m.pred_start()[3]);
  EXPECT_EQ(pred2, (std::vector<StateIndex>{0, 1, 2}));
  // Reused, after an incremental model and after a rejected fill, the builder gives the same model again.
  b.add_state();
  b.add_choice();
  b.add_transition(0, 1.0);
  Model other = b.finish();
  EXPECT_EQ(other.state_count(), 1u);
  fill_three_states(b);
  (void)b.fill(1, 1, 1);  // a zero probability: rejected
  EXPECT_THROW(b.finish_into(other), ModelError);
  fill_three_states(b);
  b.finish_into(other);
  EXPECT_EQ(std::vector<double>(other.values().begin(), other.values().end()),
            (std::vector<double>{0.5, 0.5, 1.0, 1.0, 1.0}));
}

TEST(ModelBuilderFill, RejectsEachMalformedEntryNamingStateAndChoice) {
  struct Case {
    const char* what;
    std::function<void(const ModelBuilder::Arrays&)> spoil;
    const char* message;
  };
  const Case cases[] = {
      {"probability above 1", [](const auto& a) { a.values[2] = 1.5; },
       "state 0, choice 1: probability 1.5 to state 0 is outside (0, 1]"},
      {"probability NaN", [](const auto& a) { a.values[3] = std::nan(""); },
       "state 1, choice 0: probability nan to state 2 is outside"},
      {"sum below 1", [](const auto& a) { a.values[1] = 0.25; }, "state 0, choice 0: probabilities sum to 0.75, not 1"},
      {"target out of range", [](const auto& a) { a.columns[4] = 3; },
       "state 2, choice 0: target state 3 is out of range (3 states)"},
      {"state without choices", [](const auto& a) { a.group_start[1] = 0; }, "state 0, choice 0: state has no choices"},
      {"choice without transitions", [](const auto& a) { a.row_start[1] = 0; },
       "state 0, choice 0: choice has no transitions"},
      {"descending choices", [](const auto& a) { a.group_start[2] = 1; },
       "state 1: choices [2, 1) are not an ascending range"},
      {"descending transitions", [](const auto& a) { a.row_start[2] = 1; },
       "state 0, choice 1: transitions [2, 1) are not an ascending range"},
      {"offsets not from 0", [](const auto& a) { a.group_start[0] = 1; }, "group_start[0] is 1, not 0"},
      {"transitions not from 0", [](const auto& a) { a.row_start[0] = 1; }, "row_start[0] is 1, not 0"},
      {"choices past the end", [](const auto& a) { a.group_start[2] = 5; },
       "state 1: choices [2, 5) are not an ascending range within 4 choices"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    ModelBuilder b;
    c.spoil(fill_three_states(b));
    expect_model_error([&] { (void)b.finish(); }, c.message);
  }
}

// State valuations keep each variable in the narrowest width holding its values, widening as values come.
TEST(IntegerColumn, WidensToHoldEveryValueAndKeepsThoseBefore) {
  IntegerColumn c;
  const std::vector<std::int64_t> values{0,         1,         -128,  127,           -129,         300,
                                         32767,     -32768,    32768, -2147483648LL, 2147483647LL, 2147483648LL,
                                         INT64_MIN, INT64_MAX, 5};
  const std::vector<unsigned> widths{1, 1, 1, 1, 2, 2, 2, 2, 4, 4, 4, 8, 8, 8, 8};
  for (std::size_t i = 0; i < values.size(); ++i) {
    c.push_back(values[i]);
    EXPECT_EQ(c.width(), widths[i]) << "after " << values[i];
    for (std::size_t j = 0; j <= i; ++j) ASSERT_EQ(c[j], values[j]) << "value " << j << " after " << i;
  }
  EXPECT_EQ(c.size(), values.size());
  IntegerColumn small;
  for (const std::int64_t v : values) small.push_back(v);
  EXPECT_EQ(small, c);
  small.push_back(0);
  EXPECT_FALSE(small == c);
}

TEST(IntegerColumn, ModelRefusesColumnsOfTheWrongLength) {
  ModelBuilder b;
  for (int s = 0; s < 2; ++s) {
    b.add_state();
    b.add_choice();
    b.add_transition(static_cast<StateIndex>(s), 1.0);
  }
  Model m = b.finish();
  StateValuations v;
  v.variables = {"x"};
  v.is_boolean = {0};
  v.columns.resize(1);
  v.columns[0].push_back(3);
  expect_model_error([&] { m.set_state_valuations(v); }, "do not each give the 2 states a value");
  v.columns[0].push_back(-4);
  m.set_state_valuations(v);
  EXPECT_EQ(m.state_valuations()->value(1, 0), -4);
}
