// The PRISM modelling language, construct by construct, against PRISM's manual and closed forms: types and
// precedence of expressions, the built-in functions, composition (synchronisation, interleaving, system
// blocks), CTMC rates, rewards, initial states, deadlocks, PRISM's state order, and every error kind by name.
#include <carepath/mdp/prism_language.hpp>
#include <carepath/mdp/prism_properties.hpp>
#include <carepath/mdp/property.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

using namespace carepath::mdp;
using prism::Value;
using prism::ValueType;

namespace {

prism::BuildOptions one_thread() {
  prism::BuildOptions o;
  o.threads = 1;
  return o;
}

prism::BuiltModel build_text(const std::string& text, const prism::ConstantValues& constants = {},
                             prism::BuildOptions options = one_thread()) {
  return prism::build(prism::ModelSource::parse(text, "t.prism"), constants, options);
}

// The error that reading or building the text raises (a test failure if it builds).
prism::LanguageError error_of(const std::string& text, const prism::ConstantValues& constants = {},
                              prism::BuildOptions options = one_thread()) {
  try {
    (void)build_text(text, constants, options);
  } catch (const prism::LanguageError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return prism::LanguageError("", 0, 0, "");
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A one-module DTMC whose constants are what a test inspects.
std::string with_constants(const std::string& declarations) {
  return "dtmc\n" + declarations + "\nmodule m x : [0..1] init 0; [] true -> (x'=x); endmodule\n";
}

Value constant(const std::string& declarations, const std::string& name) {
  const auto built = build_text(with_constants(declarations));
  const auto it = built.constants.find(name);
  if (it == built.constants.end()) {
    ADD_FAILURE() << "no constant " << name;
    return {};
  }
  return it->second;
}

// The value of property `text` on the model, at its initial state.
double value_of(const std::string& model, const std::string& text, const prism::ConstantValues& constants = {}) {
  const auto source = prism::ModelSource::parse(model, "t.prism");
  const auto built = prism::build(source, constants, one_thread());
  const auto props = prism::PropertySource::parse(text, source, "t.props");
  Solver solver;
  return check(built.model, props.instantiate(0, built, constants), {}, solver).value;
}

}  // namespace

// ---- Expressions: PRISM's types, precedence and functions ------------------------------------------------

TEST(PrismExpressions, IntegerDivisionGivesADouble) {
  EXPECT_EQ(constant("const double a = 7/2;", "a"), Value::of_double(3.5));
  EXPECT_EQ(constant("const double a = 1/3;", "a"), Value::of_double(1.0 / 3.0));
}

TEST(PrismExpressions, ArithmeticPrecedenceAndAssociativity) {
  EXPECT_EQ(constant("const int a = 2+3*4;", "a"), Value::of_int(14));
  EXPECT_EQ(constant("const int a = 1-2-3;", "a"), Value::of_int(-4));
  EXPECT_EQ(constant("const int a = -2*3;", "a"), Value::of_int(-6));
  EXPECT_EQ(constant("const double a = 2*3/4;", "a"), Value::of_double(1.5));
  EXPECT_EQ(constant("const double a = 8/2/2;", "a"), Value::of_double(2.0));
  EXPECT_EQ(constant("const int a = (2+3)*4;", "a"), Value::of_int(20));
}

TEST(PrismExpressions, BooleanPrecedence) {
  // PRISM, tightest first: ! then & then | then <=> then => then ?: (manual, "Expressions"; PrismParser.jj).
  EXPECT_EQ(constant("const bool a = true | false & false;", "a"), Value::of_bool(true));
  EXPECT_EQ(constant("const bool a = !false & false;", "a"), Value::of_bool(false));
  EXPECT_EQ(constant("const bool a = false => false <=> false;", "a"), Value::of_bool(true));  // f => (f<=>f)
  EXPECT_EQ(constant("const bool a = true <=> false => false;", "a"), Value::of_bool(true));   // (t<=>f) => f
  EXPECT_EQ(constant("const bool a = false | true => false;", "a"), Value::of_bool(false));    // (f|t) => f
  EXPECT_EQ(constant("const bool a = 1 < 2 & 3 >= 3;", "a"), Value::of_bool(true));
  EXPECT_EQ(constant("const bool a = 1 + 1 = 2;", "a"), Value::of_bool(true));
  EXPECT_EQ(constant("const bool a = 2 != 2 | 1 <= 0;", "a"), Value::of_bool(false));
}

TEST(PrismExpressions, ConditionalIsRightAssociativeAndLowest) {
  EXPECT_EQ(constant("const int a = false ? 1 : true ? 2 : 3;", "a"), Value::of_int(2));
  EXPECT_EQ(constant("const int a = true ? 1 : 2 + 10;", "a"), Value::of_int(1));
  // Mixed int and double branches give a double.
  EXPECT_EQ(constant("const double a = true ? 1 : 0.5;", "a"), Value::of_double(1.0));
}

TEST(PrismExpressions, BuiltInFunctions) {
  EXPECT_EQ(constant("const double a = min(3, 2.5);", "a"), Value::of_double(2.5));
  EXPECT_EQ(constant("const int a = max(1, 2, 7, 3);", "a"), Value::of_int(7));
  EXPECT_EQ(constant("const int a = floor(2.7);", "a"), Value::of_int(2));
  EXPECT_EQ(constant("const int a = floor(-2.5);", "a"), Value::of_int(-3));
  EXPECT_EQ(constant("const int a = ceil(2.1);", "a"), Value::of_int(3));
  EXPECT_EQ(constant("const int a = round(2.5);", "a"), Value::of_int(3));
  EXPECT_EQ(constant("const int a = round(-2.5);", "a"), Value::of_int(-2));  // Java's Math.round
  EXPECT_EQ(constant("const int a = pow(2, 10);", "a"), Value::of_int(1024));
  EXPECT_EQ(constant("const double a = pow(2.0, 0.5);", "a"), Value::of_double(std::sqrt(2.0)));
  EXPECT_EQ(constant("const int a = mod(7, 3);", "a"), Value::of_int(1));
  EXPECT_EQ(constant("const int a = mod(-7, 3);", "a"), Value::of_int(2));  // a modulus, not Java's remainder
  EXPECT_EQ(constant("const double a = log(8, 2);", "a"), Value::of_double(3.0));
  EXPECT_EQ(constant("const int a = floor(pow(2, 3)) - 1;", "a"), Value::of_int(7));  // csma's M
}

TEST(PrismExpressions, ConstantsMayReferToLaterOnes) {
  EXPECT_EQ(constant("const int a = b + 1; const int b = 2 * c; const int c = 5;", "a"), Value::of_int(11));
}

TEST(PrismExpressions, UndefinedConstantsComeFromTheCaller) {
  const std::string text = with_constants("const int N; const double p; const bool f;");
  const auto source = prism::ModelSource::parse(text, "t.prism");
  ASSERT_EQ(source.undefined_constants().size(), 3u);
  const auto built = prism::build(
      source, {{"N", Value::of_int(4)}, {"p", Value::of_double(0.25)}, {"f", Value::of_bool(true)}}, one_thread());
  EXPECT_EQ(built.constants.at("N"), Value::of_int(4));
  EXPECT_EQ(built.constants.at("p"), Value::of_double(0.25));
  try {
    (void)prism::build(source, {{"N", Value::of_int(4)}}, one_thread());
    ADD_FAILURE() << "built without p and f";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "constant p (double)")) << e.what();
  }
}

TEST(PrismExpressions, TypeErrorsNameThePlace) {
  auto e = error_of(with_constants("const int a = 1.5;"));
  EXPECT_EQ(e.line(), 2u) << e.what();
  EXPECT_TRUE(contains(e.what(), "t.prism:2:")) << e.what();
  e = error_of(with_constants("const bool a = 1;"));
  EXPECT_EQ(e.line(), 2u) << e.what();
  e = error_of("dtmc\nmodule m x : [0..1] init 0;\n[] x -> (x'=x); endmodule\n");  // an int guard
  EXPECT_EQ(e.line(), 3u) << e.what();
  e = error_of("dtmc\nmodule m x : [0..1] init 0;\n[] true -> (x'=0.5); endmodule\n");  // a double into an int
  EXPECT_EQ(e.line(), 3u) << e.what();
  e = error_of("dtmc\nmodule m b : bool init 0; [] true -> (b'=b); endmodule\n");  // an int initialising a bool
  EXPECT_EQ(e.line(), 2u) << e.what();
}

TEST(PrismExpressions, ExperimentRangesExpandAsPrismCountsThem) {
  const std::vector<prism::UndefinedConstant> needed = {{"N", ValueType::kInt}, {"x", ValueType::kDouble}};
  const auto all = prism::expand_constant_settings(prism::parse_constant_settings("N=1:4,x=0:0.1:1"), needed);
  ASSERT_EQ(all.size(), 4u * 11u);
  EXPECT_EQ(all[0].at("N"), Value::of_int(1));
  EXPECT_EQ(all[1].at("x").type, ValueType::kDouble);  // the last setting varies fastest
  EXPECT_NEAR(all[1].at("x").real, 0.1, 1e-15);
  EXPECT_NEAR(all[10].at("x").real, 1.0, 1e-12);
  EXPECT_EQ(all[43].at("N"), Value::of_int(4));
  const auto stepped =
      prism::expand_constant_settings(prism::parse_constant_settings("N=1:2:6"), {{"N", ValueType::kInt}});
  ASSERT_EQ(stepped.size(), 3u);  // 1, 3, 5
  EXPECT_EQ(stepped[2].at("N"), Value::of_int(5));
  EXPECT_THROW((void)prism::parse_constant_settings("N"), std::invalid_argument);
  EXPECT_THROW((void)prism::expand_constant_settings(prism::parse_constant_settings("M=1"), needed),
               std::invalid_argument);
}

// ---- Composition ------------------------------------------------------------------------------------------

TEST(PrismComposition, DtmcSynchronisationMultipliesProbabilities) {
  const std::string model = R"(dtmc
module a x : [0..2] init 0; [go] x=0 -> 0.5:(x'=1) + 0.5:(x'=2); endmodule
module b y : [0..2] init 0; [go] y=0 -> 0.3:(y'=1) + 0.7:(y'=2); endmodule
)";
  const auto built = build_text(model);
  EXPECT_EQ(built.statistics.states, 5u);            // (0,0) and the four products
  EXPECT_EQ(built.statistics.transitions, 4u + 4u);  // four from the start, a self-loop at each deadlock
  EXPECT_EQ(built.statistics.deadlocks, 4u);
  EXPECT_NEAR(value_of(model, "P=? [ F x=1 & y=1 ]"), 0.15, 1e-15);
  EXPECT_NEAR(value_of(model, "P=? [ F x=2 & y=2 ]"), 0.35, 1e-15);
}

TEST(PrismComposition, DtmcInterleavingIsUniformOverTheEnabledCommands) {
  // Two unlabelled commands enabled in one state: PRISM's DTMC picks each with probability 1/2.
  const std::string model = R"(dtmc
module a x : [0..1] init 0; [] x=0 -> (x'=1); endmodule
module b y : [0..1] init 0; [] x=0 & y=0 -> (y'=1); endmodule
)";
  EXPECT_NEAR(value_of(model, "P=? [ F x=1 & y=0 ]"), 0.5, 1e-15);
}

TEST(PrismComposition, MdpSynchronisationIsEveryCombination) {
  const std::string model = R"(mdp
module a x : [0..3] init 0;
  [s] x=0 -> (x'=1);
  [s] x=0 -> (x'=2);
  [] x=0 -> (x'=3);
endmodule
module b y : [0..2] init 0;
  [s] y=0 -> 0.25:(y'=1) + 0.75:(y'=2);
endmodule
)";
  const auto built = build_text(model);
  // The start has 2 (s-combinations) + 1 (the local move) choices.
  const auto gs = built.model.group_start();
  EXPECT_EQ(gs[1] - gs[0], 3u);
  EXPECT_NEAR(value_of(model, "Pmax=? [ F x=2 & y=1 ]"), 0.25, 1e-15);
  EXPECT_NEAR(value_of(model, "Pmin=? [ F y=2 ]"), 0.0, 1e-15);
}

TEST(PrismComposition, ActionsBlockWhenAPartnerIsNotReady) {
  const std::string model = R"(mdp
module a x : [0..1] init 0; [s] x=0 -> (x'=1); endmodule
module b y : [0..1] init 1; [s] y=0 -> (y'=1); endmodule
)";
  const auto built = build_text(model);
  EXPECT_EQ(built.statistics.states, 1u);
  EXPECT_EQ(built.statistics.deadlocks, 1u);
  EXPECT_TRUE(built.model.label("deadlock")->test(0));
}

TEST(PrismComposition, ModuleRenamingCopiesAModule) {
  const std::string model = R"(dtmc
module a x : [0..2] init 0; [t] x<2 -> (x'=x+1); [] x=2 -> true; endmodule
module b = a [x=y, t=u] endmodule
)";
  const auto built = build_text(model);
  EXPECT_EQ(built.statistics.states, 9u);  // t and u do not synchronise: 3 x 3
  ASSERT_EQ(built.variables.size(), 2u);
  EXPECT_EQ(built.variables[1].name, "y");
  EXPECT_EQ(built.variables[1].module, "b");
}

TEST(PrismComposition, SystemBlocksHidingAndRenaming) {
  const std::string modules = R"(
module a x : [0..1] init 0; [s] x=0 -> (x'=1); endmodule
module b y : [0..1] init 0; [s] y=0 -> (y'=1); [r] y=0 -> (y'=1); endmodule
)";
  // a || b: s synchronises, so x and y change together (or b moves alone on r).
  EXPECT_NEAR(value_of("mdp" + modules + "system a || b endsystem", "Pmax=? [ F x=1 & y=0 ]"), 0.0, 0.0);
  // a ||| b: nothing synchronises.
  EXPECT_NEAR(value_of("mdp" + modules + "system a ||| b endsystem", "Pmax=? [ F x=1 & y=0 ]"), 1.0, 0.0);
  // a |[r]| b: only r is shared (and a has none), so s interleaves.
  EXPECT_NEAR(value_of("mdp" + modules + "system a |[r]| b endsystem", "Pmax=? [ F x=1 & y=0 ]"), 1.0, 0.0);
  // (a || b) with b's s hidden first: s is no longer in both alphabets, so both sides move alone.
  EXPECT_NEAR(value_of("mdp" + modules + "system a || (b/{s}) endsystem", "Pmax=? [ F x=1 & y=0 ]"), 1.0, 0.0);
  EXPECT_NEAR(value_of("mdp" + modules + "system a || (b/{s}) endsystem", "Pmax=? [ F x=0 & y=1 ]"), 1.0, 0.0);
  // Renaming r to s in b makes both of b's commands synchronise with a: two equal choices, kept once.
  const auto built = build_text("mdp" + modules + "system a || b{r<-s} endsystem");
  const auto gs = built.model.group_start();
  EXPECT_EQ(gs[1] - gs[0], 1u);
  EXPECT_EQ(built.statistics.states, 2u);
  EXPECT_NEAR(value_of("mdp" + modules + "system a || b{r<-s} endsystem", "Pmax=? [ F x=0 & y=1 ]"), 0.0, 0.0);
}

// ---- CTMCs ------------------------------------------------------------------------------------------------

TEST(PrismCtmc, RatesAreKeptAndUntimedPropertiesUseTheEmbeddedDtmc) {
  const std::string model = R"(ctmc
module race x : [0..2] init 0;
  [] x=0 -> 1.0:(x'=1) + 3.0:(x'=2);
endmodule
)";
  const auto built = build_text(model);
  EXPECT_EQ(built.type, ModelType::kCtmc);
  ASSERT_FALSE(built.model.exit_rates().empty());
  EXPECT_DOUBLE_EQ(built.model.exit_rates()[0], 4.0);
  ASSERT_EQ(built.model.rates().size(), built.model.transition_count());
  EXPECT_DOUBLE_EQ(built.model.rates()[0] + built.model.rates()[1], 4.0);
  EXPECT_NEAR(value_of(model, "P=? [ F x=1 ]"), 0.25, 1e-15);
  EXPECT_NEAR(value_of(model, "P=? [ F x=2 ]"), 0.75, 1e-15);
}

TEST(PrismCtmc, SynchronisedRatesMultiply) {
  const std::string model = R"(ctmc
module a x : [0..1] init 0; [s] x=0 -> 2.0:(x'=1); endmodule
module b y : [0..1] init 0; [s] y=0 -> 3.0:(y'=1); endmodule
)";
  const auto built = build_text(model);
  EXPECT_DOUBLE_EQ(built.model.exit_rates()[0], 6.0);
}

// ---- Rewards, initial states, deadlocks, order ------------------------------------------------------------

TEST(PrismRewards, StateAndTransitionRewardsGiveTheirClosedForms) {
  // Retry until success with probability p: expected steps 1/p, expected cost c per step c/p.
  const std::string model = R"(dtmc
const double p = 0.25;
module m done : bool init false; [step] !done -> p:(done'=true) + (1-p):(done'=false); endmodule
rewards "steps" [step] true : 1; endrewards
rewards "cost" !done : 2.5; endrewards
rewards true : 1; endrewards
)";
  EXPECT_NEAR(value_of(model, "R{\"steps\"}=? [ F done ]"), 4.0, 1e-12);
  EXPECT_NEAR(value_of(model, "R{\"cost\"}=? [ F done ]"), 10.0, 1e-12);
  EXPECT_NEAR(value_of(model, "R{3}=? [ F done ]"), 4.0, 1e-12);
  const auto built = build_text(model);
  ASSERT_EQ(built.model.rewards().size(), 3u);
  EXPECT_EQ(built.model.rewards()[0].name, "steps");
  EXPECT_EQ(built.model.rewards()[2].name, "");
}

TEST(PrismStates, InitBlocksGiveSeveralInitialStates) {
  const auto built = build_text(R"(dtmc
module m x : [0..3]; [] true -> (x'=x); endmodule
init x >= 1 endinit
)");
  EXPECT_EQ(built.statistics.initial_states, 3u);
  EXPECT_EQ(built.model.label("init")->count(), 3u);
}

TEST(PrismStates, DeadlocksGetASelfLoopAndALabel) {
  const auto built = build_text("dtmc\nmodule m x : [0..3] init 0; [] x<3 -> (x'=x+1); endmodule\n");
  EXPECT_EQ(built.statistics.states, 4u);
  EXPECT_EQ(built.statistics.deadlocks, 1u);
  const BitSet* deadlock = built.model.label("deadlock");
  ASSERT_NE(deadlock, nullptr);
  EXPECT_TRUE(deadlock->test(3));
  EXPECT_EQ(deadlock->count(), 1u);
  const auto rs = built.model.row_start();
  const auto gs = built.model.group_start();
  EXPECT_EQ(built.model.columns()[rs[gs[3]]], 3u);  // the self-loop
}

TEST(PrismStates, NumberedByTheVariablesValuesInPrismsOrder) {
  // Globals first, then modules in file order; states sorted by those values (PRISM's explicit engine).
  const auto built = build_text(R"(dtmc
global g : [0..1] init 1;
module m x : [0..2] init 2; [] x>0 -> (x'=x-1) & (g'=1-g); [] x=0 -> true; endmodule
)");
  ASSERT_EQ(built.variables.size(), 2u);
  EXPECT_EQ(built.variables[0].name, "g");
  ASSERT_EQ(built.statistics.states, 3u);
  // Reached: (1,2) -> (0,1) -> (1,0); sorted: (0,1), (1,0), (1,2).
  EXPECT_EQ(built.states.value(0, 0), 0);
  EXPECT_EQ(built.states.value(0, 1), 1);
  EXPECT_EQ(built.states.value(1, 1), 0);
  EXPECT_EQ(built.states.value(2, 1), 2);
  EXPECT_EQ(built.model.initial_state(), 2u);
}

TEST(PrismStates, FormulasAndLabels) {
  const std::string model = R"(dtmc
formula twice = 2*x;
module m x : [0..4] init 0; [] twice < 8 -> (x'=x+1); [] twice >= 8 -> true; endmodule
label "high" = twice >= 6;
)";
  const auto built = build_text(model);
  ASSERT_NE(built.model.label("high"), nullptr);
  EXPECT_EQ(built.model.label("high")->count(), 2u);
  EXPECT_NEAR(value_of(model, "P=? [ F \"high\" ]"), 1.0, 0.0);
}

// ---- Errors, each kind by name -----------------------------------------------------------------------------

TEST(PrismErrors, AnUpdateLeavingItsRangeNamesTheCommandAndTheState) {
  const auto e = error_of("dtmc\nmodule m x : [0..2] init 0;\n  [] x<3 -> (x'=x+1);\nendmodule\n");
  EXPECT_EQ(e.file(), "t.prism");
  EXPECT_EQ(e.line(), 3u) << e.what();
  EXPECT_GT(e.column(), 0u) << e.what();
  EXPECT_TRUE(contains(e.what(), "x=2")) << e.what();     // the state
  EXPECT_TRUE(contains(e.what(), "x'=x+1")) << e.what();  // the command
  EXPECT_TRUE(contains(e.what(), "range")) << e.what();
}

TEST(PrismErrors, ProbabilitiesNotSummingToOne) {
  const auto e = error_of("dtmc\nmodule m x : [0..1] init 0;\n  [] true -> 0.5:(x'=0) + 0.4:(x'=1);\nendmodule\n");
  EXPECT_EQ(e.line(), 3u) << e.what();
  EXPECT_TRUE(contains(e.what(), "sum")) << e.what();
  EXPECT_TRUE(contains(e.what(), "0.9")) << e.what();
  // PRISM's explicit engine allows |sum - 1| / sum < 1e-12 (Evaluator.checkProbabilitySum), no more.
  EXPECT_NO_THROW((void)build_text(
      "dtmc\nmodule m x : [0..1] init 0; [] true -> 0.5:(x'=0) + 0.4999999999999:(x'=1); endmodule\n"));
  EXPECT_THROW(
      (void)build_text("dtmc\nmodule m x : [0..1] init 0; [] true -> 0.5:(x'=0) + 0.499999:(x'=1); endmodule\n"),
      prism::LanguageError);
}

TEST(PrismErrors, NegativeProbabilityOrRate) {
  auto e = error_of("dtmc\nmodule m x : [0..1] init 0;\n  [] true -> -0.5:(x'=0) + 1.5:(x'=1);\nendmodule\n");
  EXPECT_EQ(e.line(), 3u) << e.what();
  EXPECT_TRUE(contains(e.what(), "negative")) << e.what();
  e = error_of("ctmc\nmodule m x : [0..1] init 0;\n  [] x=0 -> -2:(x'=1);\nendmodule\n");
  EXPECT_EQ(e.line(), 3u) << e.what();
  EXPECT_TRUE(contains(e.what(), "negative")) << e.what();
}

TEST(PrismErrors, DuplicateNames) {
  auto e =
      error_of("dtmc\nconst int a = 1;\nconst int a = 2;\nmodule m x : [0..1] init 0; [] true -> true; endmodule\n");
  EXPECT_EQ(e.line(), 3u) << e.what();
  EXPECT_TRUE(contains(e.what(), "'a'") || contains(e.what(), " a ")) << e.what();
  e = error_of(
      "dtmc\nmodule m x : [0..1] init 0; [] true -> true; endmodule\nmodule n\n x : [0..1] init 0; endmodule\n");
  EXPECT_EQ(e.line(), 4u) << e.what();
  e = error_of("dtmc\nmodule m x : [0..1] init 0; [] true -> true; endmodule\nmodule m y : [0..1] init 0; endmodule\n");
  EXPECT_EQ(e.line(), 3u) << e.what();
  e = error_of(
      "dtmc\nmodule m x : [0..1] init 0; [] true -> true; endmodule\nlabel \"l\" = x=0;\nlabel \"l\" = x=1;\n");
  EXPECT_EQ(e.line(), 4u) << e.what();
}

TEST(PrismErrors, UndefinedNames) {
  const auto e = error_of("dtmc\nmodule m x : [0..1] init 0;\n  [] y=0 -> true;\nendmodule\n");
  EXPECT_EQ(e.line(), 3u) << e.what();
  EXPECT_EQ(e.column(), 6u) << e.what();
  EXPECT_TRUE(contains(e.what(), "'y'")) << e.what();
}

TEST(PrismErrors, UnsupportedModelTypesAreRefused) {
  for (const char* type : {"pta", "pomdp", "smg", "popta", "ctmdp"}) {
    const auto e = error_of(std::string(type) + "\nmodule m x : [0..1] init 0; [] true -> true; endmodule\n");
    EXPECT_EQ(e.line(), 1u) << type << ": " << e.what();
    EXPECT_TRUE(contains(e.what(), "not supported")) << type << ": " << e.what();
  }
}

TEST(PrismErrors, SyntaxErrorsNameLineAndColumn) {
  const auto e = error_of("dtmc\nmodule m x : [0..1] init 0;\n  [] true -> (x'=1)\nendmodule\n");  // no ';'
  EXPECT_EQ(e.line(), 4u) << e.what();
  EXPECT_EQ(e.column(), 1u) << e.what();
}

TEST(PrismErrors, DeepNestingIsAnErrorNotACrash) {
  const std::string deep = std::string(10000, '(') + "1" + std::string(10000, ')');
  const auto e = error_of(with_constants("const int a = " + deep + ";"));
  EXPECT_TRUE(contains(e.what(), "nested")) << std::string(e.what()).substr(0, 200);
  const std::string chain = [] {
    std::string s = "1";
    for (int i = 0; i < 10000; ++i) s += "+1";
    return s;
  }();
  // A long flat sum is fine or refused, never a stack overflow.
  try {
    EXPECT_EQ(constant("const int a = " + chain + ";", "a"), Value::of_int(10001));
  } catch (const prism::LanguageError& err) {
    EXPECT_TRUE(contains(err.what(), "nested")) << err.what();
  }
}

TEST(PrismErrors, IntegerOverflowIsAnError) {
  const auto e = error_of(with_constants("const int a = 2147483647 + 1;"));
  EXPECT_TRUE(contains(e.what(), "overflow")) << e.what();
}

TEST(PrismErrors, TooManyStatesStopsTheBuild) {
  prism::BuildOptions options = one_thread();
  options.max_states = 100;
  try {
    (void)build_text("dtmc\nmodule m x : [0..1000] init 0; [] x<1000 -> (x'=x+1); [] x=1000 -> true; endmodule\n", {},
                     options);
    ADD_FAILURE() << "no error";
  } catch (const ModelError& e) {
    EXPECT_TRUE(contains(e.what(), "more than 100 reachable states")) << e.what();
    EXPECT_TRUE(contains(e.what(), "--max-states")) << e.what();
  }
}

// ---- Export: numbers written as PRISM writes them ---------------------------------------------------------

TEST(PrismExport, NumbersAreTheShortestDigitsLaidOutAsPrismDoes) {
  const auto built = build_text(R"(dtmc
const double tiny = 0.1 * 0.0003;
module m x : [0..3] init 0;
  [] x=0 -> 0.98:(x'=1) + 0.02:(x'=2);
  [] x=1 -> tiny:(x'=3) + (1-tiny):(x'=0);
  [] x>=2 -> true;
endmodule
rewards x=0 : 100000; x=1 : 0.0000001; x=2 : 2.5; endrewards
)");
  std::map<std::string, std::string> files;
  prism::export_explicit(built, "m", [&](const std::string& f, const std::string& t) { files[f] = t; });
  const std::string& tra = files.at("m.tra");
  EXPECT_TRUE(contains(tra, " 0.98\n")) << tra;
  EXPECT_TRUE(contains(tra, " 0.02\n")) << tra;
  EXPECT_TRUE(contains(tra, " 2.9999999999999997e-05\n")) << tra;  // 0.1 * 0.0003 in doubles, as PRISM prints it
  EXPECT_TRUE(contains(tra, " 0.99997\n")) << tra;
  const std::string& srew = files.at("m.srew");
  EXPECT_TRUE(contains(srew, " 100000\n")) << srew;
  EXPECT_TRUE(contains(srew, " 1e-07\n")) << srew;
  EXPECT_TRUE(contains(srew, " 2.5\n")) << srew;
}
