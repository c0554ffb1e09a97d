// PRISM's property language over PRISM-language models, against closed forms (geometric, exponential and
// two-state chains), PRISM's own RESULT numbers (its regression suite, in-repo copy and ../shared), and
// errors that must name file:line:column.
#include <carepath/mdp/analysis.hpp>
#include <carepath/mdp/prism_language.hpp>
#include <carepath/mdp/prism_properties.hpp>
#include <carepath/mdp/prism_regression.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

using namespace carepath::mdp;
namespace fs = std::filesystem;

namespace {

// Checks property `text` (the first of it) on model text; the result as PRISM types it.
prism::PropertyResult check_text(const std::string& model_text, const std::string& property,
                                 const SolverOptions& options = {}) {
  const auto source = prism::ModelSource::parse(model_text, "t.prism");
  const auto built = prism::build(source, {});
  const auto props = prism::PropertySource::parse(property, source, "t.props");
  Solver solver;
  return props.check(0, built, {}, options, solver);
}
double value(const std::string& model_text, const std::string& property) {
  const auto r = check_text(model_text, property);
  EXPECT_EQ(r.value.type, prism::ValueType::kDouble) << property;
  return r.value.real;
}

// A coin flipped until heads: success 1/2 per step, then absorbed.
const std::string kGeometric = R"(dtmc
module m s : [0..1] init 0; [] s=0 -> 0.5:(s'=0) + 0.5:(s'=1); [] s=1 -> (s'=1); endmodule
rewards "steps" s=0 : 1; endrewards
rewards "done" s=1 : 1; endrewards
)";
// Rate 2 from s=0 to the absorbing s=1.
const std::string kExponential = R"(ctmc
module m s : [0..1] init 0; [] s=0 -> 2:(s'=1); endmodule
rewards "waiting" s=0 : 1; endrewards
)";
// Rates a=1 (0 -> 1) and b=3 (1 -> 0): stationary P(s=0) = b/(a+b) = 3/4.
const std::string kTwoState = R"(ctmc
module m s : [0..1] init 0; [] s=0 -> 1:(s'=1); [] s=1 -> 3:(s'=0); endmodule
rewards "up" s=1 : 2; endrewards
)";
const std::string kChoice = R"(mdp
module m s : [0..2] init 0; [a] s=0 -> 0.5:(s'=1) + 0.5:(s'=2); [b] s=0 -> 0.9:(s'=1) + 0.1:(s'=0);
[] s>0 -> (s'=s); endmodule
)";

}  // namespace

TEST(PrismProperties, DiscreteTimePathFormulasMatchTheGeometricClosedForm) {
  // Reached within k steps: 1 - 2^-k; from step 2 on (F[2,3]): the first success at step 2 or 3, or before
  // (absorbed, so still there): 1 - 2^-3.
  EXPECT_NEAR(value(kGeometric, "P=? [ F<=3 s=1 ]"), 1 - 0.125, 1e-15);
  EXPECT_NEAR(value(kGeometric, "P=? [ F<3 s=1 ]"), 1 - 0.25, 1e-15);
  EXPECT_NEAR(value(kGeometric, "P=? [ F[2,3] s=1 ]"), 1 - 0.125, 1e-15);
  EXPECT_NEAR(value(kGeometric, "P=? [ s=0 U[2,3] s=1 ]"), 0.25 + 0.125, 1e-15);  // first success at 2 or 3
  EXPECT_NEAR(value(kGeometric, "P=? [ F>=4 s=1 ]"), 1.0, 1e-12);
  EXPECT_NEAR(value(kGeometric, "P=? [ X s=1 ]"), 0.5, 1e-15);
  EXPECT_NEAR(value(kGeometric, "P=? [ G<=2 s=0 ]"), 0.25, 1e-15);  // s=0 at steps 0, 1 and 2
  EXPECT_NEAR(value(kGeometric, "P=? [ G s=0 ]"), 0.0, 1e-12);
  EXPECT_NEAR(value(kGeometric, "P=? [ s=0 W s=1 ]"), 1.0, 1e-12);
  EXPECT_NEAR(value(kGeometric, "P=? [ s=1 R s=0 ]"), 0.0, 1e-12);  // s=0 must hold until s=1 does: it never does
  // Rewards: expected steps until heads 2; cumulative over k steps 2(1 - 2^-k); instantaneous at step k 2^-k.
  EXPECT_NEAR(value(kGeometric, "R{\"steps\"}=? [ F s=1 ]"), 2.0, 1e-12);
  EXPECT_NEAR(value(kGeometric, "R{\"steps\"}=? [ C ]"), 2.0, 1e-12);
  EXPECT_NEAR(value(kGeometric, "R{\"steps\"}=? [ C<=3 ]"), 2 * (1 - 0.125), 1e-15);
  EXPECT_NEAR(value(kGeometric, "R{\"steps\"}=? [ I=3 ]"), 0.125, 1e-15);
  EXPECT_EQ(value(kGeometric, "R{\"done\"}=? [ C ]"), kInfinity);
  EXPECT_NEAR(value(kGeometric, "R{\"done\"}=? [ S ]"), 1.0, 1e-12);
  EXPECT_NEAR(value(kGeometric, "S=? [ s=1 ]"), 1.0, 1e-12);
}

TEST(PrismProperties, ContinuousTimeMatchesTheExponentialClosedForm) {
  const double t = 0.7;
  EXPECT_NEAR(value(kExponential, "P=? [ F<=0.7 s=1 ]"), 1 - std::exp(-2 * t), 1e-10);
  EXPECT_NEAR(value(kExponential, "P=? [ F[0.5,0.7] s=1 ]"), 1 - std::exp(-2 * t), 1e-10);
  EXPECT_NEAR(value(kExponential, "P=? [ s=0 U[0.5,0.7] s=1 ]"), std::exp(-1.0) - std::exp(-2 * t), 1e-10);
  EXPECT_NEAR(value(kExponential, "P=? [ G<=0.7 s=0 ]"), std::exp(-2 * t), 1e-10);
  EXPECT_NEAR(value(kExponential, "P=? [ F s=1 ]"), 1.0, 1e-12);
  // Time spent in s=0 up to t: (1 - e^-2t)/2; P(in s=0 at t) = e^-2t; expected time to leave 1/2.
  EXPECT_NEAR(value(kExponential, "R=? [ C<=0.7 ]"), (1 - std::exp(-2 * t)) / 2, 1e-10);
  EXPECT_NEAR(value(kExponential, "R=? [ I=0.7 ]"), std::exp(-2 * t), 1e-10);
  EXPECT_NEAR(value(kExponential, "R=? [ F s=1 ]"), 0.5, 1e-12);
  const auto r = check_text(kExponential, "P=? [ F<=0.7 s=1 ]");
  EXPECT_GT(r.iterations, 0u);
  EXPECT_LT(r.error_bound, 1e-11);
  EXPECT_EQ(r.guarantee, Guarantee::kEstimate);  // a truncated sum: its error bound is what it is worth
}

TEST(PrismProperties, SteadyStateAndLongRunRewardMatchTheTwoStateChain) {
  EXPECT_NEAR(value(kTwoState, "S=? [ s=0 ]"), 0.75, 1e-14);
  EXPECT_NEAR(value(kTwoState, "R=? [ S ]"), 2 * 0.25, 1e-14);
  // Transient: P(s=1 at t) = a/(a+b) (1 - e^-(a+b)t).
  EXPECT_NEAR(value(kTwoState, "P=? [ F=0.3 s=1 ]"), 0.25 * (1 - std::exp(-4 * 0.3)), 1e-10);
}

TEST(PrismProperties, FiltersBoundsAndNestedOperators) {
  EXPECT_EQ(check_text(kGeometric, "filter(count, s=0)").value, prism::Value::of_int(1));
  EXPECT_NEAR(value(kGeometric, "filter(sum, P=? [ F<=1 s=1 ])"), 1.5, 1e-15);
  EXPECT_NEAR(value(kGeometric, "filter(avg, P=? [ F<=1 s=1 ])"), 0.75, 1e-15);
  EXPECT_NEAR(value(kGeometric, "filter(min, P=? [ X s=1 ], true)"), 0.5, 1e-15);
  EXPECT_EQ(check_text(kGeometric, "filter(forall, P>=0.5 [ F<=1 s=1 ])").value, prism::Value::of_bool(true));
  EXPECT_EQ(check_text(kGeometric, "filter(exists, P<0.5 [ X s=1 ])").value, prism::Value::of_bool(false));
  EXPECT_EQ(check_text(kGeometric, "P>0.6 [ F<=1 s=1 ]").value, prism::Value::of_bool(false));
  EXPECT_NEAR(value(kGeometric, "1 - P=? [ F<=2 s=1 ]"), 0.25, 1e-15);
  EXPECT_NEAR(value(kGeometric, "P=? [ F<=2 s=1 ] * 2 + 1"), 2.5, 1e-15);
  // Nested: from s=0, reach (within one step) a state where reaching s=1 within a step is certain.
  EXPECT_NEAR(value(kGeometric, "P=? [ X P>=1 [ F<=1 s=1 ] ]"), 0.5, 1e-15);
  EXPECT_NEAR(value(kGeometric, "P=? [ F s=1 {s=0}{max} ]"), 1.0, 1e-12);  // the old {states}{max} filter
  // Several initial states: the range over them (PRISM's default filter).
  const std::string every_start = R"(dtmc
module m s : [0..1]; [] s=0 -> 0.5:(s'=0) + 0.5:(s'=1); [] s=1 -> (s'=1); endmodule
init true endinit)";
  const auto r = check_text(every_start, "P=? [ X s=1 ]");
  ASSERT_TRUE(r.range.has_value());
  EXPECT_DOUBLE_EQ(r.range->first, 0.5);
  EXPECT_DOUBLE_EQ(r.range->second, 1.0);
  EXPECT_EQ(check_text(every_start, "P>=0.5 [ X s=1 ]").value, prism::Value::of_bool(true));  // forall
}

TEST(PrismProperties, MdpsOptimiseAndRefuseAnUnqualifiedQuery) {
  EXPECT_NEAR(value(kChoice, "Pmax=? [ F<=1 s=1 ]"), 0.9, 1e-15);
  EXPECT_NEAR(value(kChoice, "Pmin=? [ F<=1 s=1 ]"), 0.5, 1e-15);
  EXPECT_NEAR(value(kChoice, "Pmax=? [ F s=1 ]"), 1.0, 1e-12);  // b forever: 0.9 / (1 - 0.1)
  EXPECT_NEAR(value(kChoice, "Pmin=? [ G s!=2 ]"), 0.5, 1e-12);
  EXPECT_EQ(check_text(kChoice, "P>=0.5 [ F<=1 s=1 ]").value, prism::Value::of_bool(true));  // min over policies
  EXPECT_THROW((void)check_text(kChoice, "P=? [ F s=1 ]"), prism::LanguageError);
  // Total rewards: a loop earning 2 left with 1/3 per visit (3 on average), or a free self-loop to stay.
  const std::string loop = R"(mdp
module m s : [0..1] init 0; [a] s=0 -> 1/3:(s'=0) + 2/3:(s'=1); [b] s=0 -> (s'=0); [] s=1 -> (s'=1); endmodule
rewards "a" [a] true : 2; endrewards
rewards "b" [b] true : 1; endrewards)";
  EXPECT_NEAR(value(loop, "R{\"a\"}max=? [ C ]"), 3.0, 1e-5);
  EXPECT_NEAR(value(loop, "R{\"a\"}min=? [ C ]"), 0.0, 1e-12);  // b forever earns nothing
  EXPECT_EQ(value(loop, "R{\"b\"}max=? [ C ]"), kInfinity);     // b forever earns 1 a step
  EXPECT_NEAR(value(loop, "R{\"b\"}min=? [ C ]"), 0.0, 1e-12);
}

TEST(PrismProperties, TypeErrorsAndUnknownNamesNameTheirPlace) {
  auto message = [](const std::string& property) {
    try {
      (void)check_text(kGeometric, property);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(message("P=? [ F s ]").rfind("t.props:1:", 0), 0u) << message("P=? [ F s ]");  // an int as a formula
  EXPECT_NE(message("P=? [ F \"nowhere\" ]").find("unknown label \"nowhere\""), std::string::npos);
  EXPECT_NE(message("R{\"nothing\"}=? [ F s=1 ]").find("reward structure \"nothing\" is not defined"),
            std::string::npos);
  EXPECT_NE(message("P=? [ F s=1 ] & true").find("t.props:1:"), std::string::npos);  // a number where a bool goes
  EXPECT_NE(message("P>=2 [ F s=1 ]").find("not in [0,1]"), std::string::npos);
  EXPECT_NE(message("P=? [ F<=s s=1 ]").find("must be constant"), std::string::npos);
  EXPECT_NE(message("P=? [ F s=1").find("t.props:1:"), std::string::npos);
  // Outside the scope: refused by name, as Unsupported (a regression run skips it).
  EXPECT_THROW((void)check_text(kGeometric, "P=? [ F G s=1 ]"), prism::Unsupported);
  EXPECT_NE(message("multi(P>=0.5 [ F s=1 ])").find("multi-objective"), std::string::npos);
}

TEST(PrismProperties, CtlPathQuantifiersFollowTheGraph) {
  auto holds = [](const std::string& property) {
    const auto r = check_text(kGeometric, property);
    EXPECT_EQ(r.value.type, prism::ValueType::kBool) << property;
    return r.value.integer != 0;
  };
  EXPECT_TRUE(holds("E [ F s=1 ]"));
  EXPECT_FALSE(holds("A [ F s=1 ]"));  // the path that stays in s=0 forever (probability 0, but a path)
  EXPECT_TRUE(holds("E [ G s=0 ]"));
  EXPECT_TRUE(holds("A [ G s<=1 ]"));
  EXPECT_TRUE(holds("E [ X s=1 ]"));
  EXPECT_FALSE(holds("A [ X s=1 ]"));
  EXPECT_TRUE(holds("A [ s=0 W s=1 ]"));
  EXPECT_FALSE(holds("A [ s=0 U s=1 ]"));
  EXPECT_TRUE(holds("E [ s=1 R s=0 ]"));  // s=0 forever releases nothing: G s=0 is a path
  EXPECT_TRUE(holds("filter(forall, A [ X A [ G s<=1 ] ])"));
  EXPECT_THROW((void)check_text(kGeometric, "E [ F<=2 s=1 ]"), prism::LanguageError);  // PRISM refuses it too
}

TEST(PrismProperties, PoissonWeightsSumToOneAndUniformisationConverges) {
  for (const double lambda : {0.0, 0.5, 7.0, 120.0, 5000.0}) {
    const auto w = poisson_weights(lambda, 1e-12);
    double total = 0.0;
    for (const double x : w.weights) total += x;
    EXPECT_NEAR(total, 1.0, 1e-11) << lambda;
    EXPECT_LE(w.truncated, 1e-11) << lambda;
    EXPECT_LE(w.left, static_cast<std::uint64_t>(lambda));
    EXPECT_GE(w.right, static_cast<std::uint64_t>(lambda));
  }
  // The mode's weight from the closed form e^-l l^m / m!.
  const auto w = poisson_weights(3.0, 1e-12);
  EXPECT_NEAR(w.weights[3 - w.left], std::exp(-3.0) * 27.0 / 6.0, 1e-15);
}

// ---- cancel flag and deadline in the step-bounded and transient analyses -------------------------------

namespace {

// A DTMC flipping between s=0 and s=1 every step: its step-bounded values never settle.
const std::string kFlip = R"(dtmc
module m s : [0..1] init 0; [] true -> (s'=1-s); endmodule
rewards "at0" s=0 : 1; endrewards
)";
// A ring of 1000 states at rate 1: uniformised, a near-rotation (staying put with 1 - 1/1.02) that takes
// ~10^7 steps to spread round the ring, so its transient sums do not settle early.
std::string ctmc_ring() {
  return "ctmc\nmodule m s : [0..999] init 0; [] true -> 1:(s'=mod(s+1,1000)); endmodule\n"
         "rewards \"home\" s=0 : 1; endrewards\n";
}

SolverOptions with_deadline_in(std::chrono::milliseconds wait) {
  SolverOptions o;
  o.deadline = std::chrono::steady_clock::now() + wait;
  return o;
}

}  // namespace

TEST(PrismProperties, HugeStepBoundsStopAtTheDeadlineWithTheStepsTaken) {
  using std::chrono::milliseconds;
  // Reward "done" (s=1) accumulates for ever; after j steps the expected reward is sum_{i<j} (1 - 2^-i) =
  // j - 2 (1 - 2^-j). A deadline cuts the 2^31 - 1 steps short: the value is that of the steps taken.
  const auto cumulative = check_text(kGeometric, "R{\"done\"}=? [ C<=2147483647 ]", with_deadline_in(milliseconds(30)));
  EXPECT_EQ(cumulative.status, SolveStatus::kCancelled);
  EXPECT_EQ(cumulative.guarantee, Guarantee::kEstimate);
  ASSERT_GT(cumulative.iterations, 100u);
  ASSERT_LT(cumulative.iterations, 2147483647u);
  const double j = static_cast<double>(cumulative.iterations);
  EXPECT_NEAR(cumulative.value.real, j - 2.0, 1e-9 * j);
  // Instantaneous reward on the flip chain: 1 at even steps, 0 at odd ones.
  const auto instant = check_text(kFlip, "R=? [ I=2147483647 ]", with_deadline_in(milliseconds(30)));
  EXPECT_EQ(instant.status, SolveStatus::kCancelled);
  ASSERT_GT(instant.iterations, 0u);
  EXPECT_EQ(instant.value.real, instant.iterations % 2 == 0 ? 1.0 : 0.0);
  // F[k,k]: the interval's lower bound stepped; at s=1 after an odd number of steps.
  const auto interval = check_text(kFlip, "P=? [ F[2147483647,2147483647] s=1 ]", with_deadline_in(milliseconds(30)));
  EXPECT_EQ(interval.status, SolveStatus::kCancelled);
  ASSERT_GT(interval.iterations, 0u);
  EXPECT_EQ(interval.value.real, interval.iterations % 2 == 1 ? 1.0 : 0.0);
  // Without a deadline: back at s=0 after an even number of steps.
  EXPECT_EQ(value(kFlip, "R=? [ I=1000 ]"), 1.0);
  EXPECT_EQ(check_text(kFlip, "R=? [ I=1000 ]").iterations, 1000u);
}

TEST(PrismProperties, ARaisedCancelFlagStopsEveryAnalysisBeforeItsFirstStep) {
  std::atomic<bool> cancel{true};
  SolverOptions o;
  o.cancel = &cancel;
  for (const auto& [model, property] :
       std::vector<std::pair<std::string, std::string>>{{kGeometric, "R{\"done\"}=? [ C<=50 ]"},
                                                        {kFlip, "R=? [ I=50 ]"},
                                                        {kFlip, "P=? [ F[50,60] s=1 ]"},
                                                        {kExponential, "P=? [ F<=0.7 s=1 ]"},
                                                        {kExponential, "R=? [ C<=0.7 ]"},
                                                        {kChoice, "Pmax=? [ F[3,5] s=1 ]"}}) {
    const auto r = check_text(model, property, o);
    EXPECT_EQ(r.status, SolveStatus::kCancelled) << property;
    EXPECT_EQ(r.guarantee, Guarantee::kEstimate) << property;
    EXPECT_EQ(r.iterations, 0u) << property;
  }
  // Rmax of total reward (value iteration from 0) stops too, with no sweep.
  const std::string rewarded = kChoice + "rewards [a] true : 1; endrewards\n";
  const auto total = check_text(rewarded, "Rmax=? [ C ]", o);
  EXPECT_EQ(total.status, SolveStatus::kCancelled);
  EXPECT_EQ(total.iterations, 0u);
  // A cancelled uniformisation sum says what it left out: (almost) all the weight of the Poisson window.
  const auto transient = check_text(kExponential, "P=? [ F<=0.7 s=1 ]", o);
  EXPECT_GT(transient.error_bound, 0.5);
}

TEST(PrismProperties, ALongTransientSumStopsAtTheDeadlineAndAHopelessOneIsRefused) {
  const auto r = check_text(ctmc_ring(), "R=? [ I=100000000.0 ]", with_deadline_in(std::chrono::milliseconds(300)));
  EXPECT_EQ(r.status, SolveStatus::kCancelled);
  EXPECT_GT(r.iterations, 0u);
  EXPECT_LT(r.iterations, 100000000u);
  EXPECT_GT(r.error_bound, 0.5);  // the window's weight starts near q t = 1.02e8: none of it was added
  // q t = 2.04e13 steps: refused, naming the bound and the rate.
  try {
    (void)check_text(kExponential, "P=? [ F<=10000000000000.0 s=1 ]");
    ADD_FAILURE() << "a time bound of 1e13 was not refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("the time bound 1e+13 needs about q*t = 2.04e+13"), std::string::npos)
        << e.what();
  }
}

TEST(PrismRegression, ExpectedResultsAreComparedAsPrismsTestMode) {
  using prism::Value;
  EXPECT_EQ(prism::compare_with_expected("0.5", Value::of_double(0.500004), {}, {}), "");
  EXPECT_NE(prism::compare_with_expected("0.5", Value::of_double(0.50002), {}, {}), "");
  EXPECT_EQ(prism::compare_with_expected("1/3", Value::of_double(1.0 / 3.0), {}, {}), "");
  EXPECT_EQ(prism::compare_with_expected("~0.25", Value::of_double(0.25), {}, {}), "");
  EXPECT_EQ(prism::compare_with_expected("Infinity", Value::of_double(kInfinity), {}, {}), "");
  EXPECT_NE(prism::compare_with_expected("Infinity", Value::of_double(1e300), {}, {}), "");
  EXPECT_EQ(prism::compare_with_expected("NaN", Value::of_double(std::nan("")), {}, {}), "");
  EXPECT_EQ(prism::compare_with_expected("true", Value::of_bool(true), {}, {}), "");
  EXPECT_NE(prism::compare_with_expected("false", Value::of_bool(true), {}, {}), "");
  EXPECT_EQ(prism::compare_with_expected("3", Value::of_int(3), {}, {}), "");
  EXPECT_EQ(prism::compare_with_expected("[0.1,0.2]", Value::of_double(0.15), {}, {}), "");
  EXPECT_EQ(prism::compare_with_expected("N/4", Value::of_double(0.5), {}, {{"N", Value::of_int(2)}}), "");
}

namespace {
struct SuiteCounts {
  std::size_t passed = 0, failed = 0, skipped = 0;
  std::string failures, unnamed_skips;
};
SuiteCounts run_suite(const fs::path& root) {
  SuiteCounts c;
  Solver solver;
  for (const auto& test : prism::find_regression_cases(root)) {
    prism::run_regression_case(test, {}, solver, [&](prism::RegressionRecord r) {
      switch (r.status) {
        case prism::RegressionRecord::Status::kPass:
          ++c.passed;
          break;
        case prism::RegressionRecord::Status::kFail:
          ++c.failed;
          c.failures += r.properties + ":" + std::to_string(r.line) + " " + r.property + " [" + r.switches +
                        "]: expected " + r.expected + ", got " + r.got + " " + r.reason + "\n";
          break;
        case prism::RegressionRecord::Status::kSkip:
          ++c.skipped;
          if (r.reason.find("outside") == std::string::npos && r.reason.find("not supported") == std::string::npos)
            c.unnamed_skips += r.reason + "\n";
          break;
      }
    });
  }
  return c;
}
}  // namespace

TEST(PrismRegression, InRepoCopyOfPrismsSuitePassesEveryResultInScope) {
  const auto c = run_suite(fs::path(CAREPATH_SOURCE_DIR) / "tests/data/prism-tests");
  EXPECT_EQ(c.failed, 0u) << c.failures;
  EXPECT_GE(c.passed, 300u);
  EXPECT_EQ(c.unnamed_skips, "");
}

TEST(PrismRegression, PrismsWholeSuitePassesEveryResultInScope) {
  const fs::path root = fs::path(CAREPATH_SHARED_DIR) / "reference/prism-tests";
  if (!fs::exists(root)) GTEST_SKIP() << root.string() << " not found (../shared is not here)";
  const auto c = run_suite(root);
  EXPECT_EQ(c.failed, 0u) << c.failures;
  EXPECT_GE(c.passed, 1460u);
  EXPECT_EQ(c.unnamed_skips, "");
  std::printf("PRISM's suite: %zu passed, %zu failed, %zu skipped\n", c.passed, c.failed, c.skipped);
}

// A properties file's properties on one ModelAnalysis: PRISM's values as without it, the graph sets of the
// repeated target reused; an analysis of another model is refused, not answered from. States 0 and 2 form a
// cycle: Pmax by a, x0 = 1/2 + 1/2 * 1/2 x0 = 2/3; Pmin 0 (b forever never reaches s=1).
TEST(PrismProperties, OneModelAnalysisServesEveryPropertyOfTheModel) {
  const std::string cycle = R"(mdp
module m s : [0..3] init 0;
[a] s=0 -> 0.5:(s'=1) + 0.5:(s'=2); [b] s=0 -> 0.2:(s'=3) + 0.8:(s'=2);
[] s=2 -> 0.5:(s'=0) + 0.5:(s'=3); [] s=1 | s=3 -> (s'=s); endmodule
)";
  const auto source = prism::ModelSource::parse(cycle, "t.prism");
  const auto built = prism::build(source, {});
  const auto props =
      prism::PropertySource::parse("Pmax=? [F s=1];\nPmin=? [F s=1];\nPmax=? [F s=1];\n", source, "t.props");
  Solver solver;
  ModelAnalysis analysis(built.model);
  const double expected[] = {2.0 / 3.0, 0.0, 2.0 / 3.0};
  for (std::size_t i = 0; i < 3; ++i) {
    const auto with = props.check(i, built, {}, {}, solver, &analysis);
    const auto without = props.check(i, built, {}, {}, solver);
    EXPECT_NEAR(with.value.real, expected[i], 1e-12) << i;
    EXPECT_EQ(with.value.real, without.value.real) << i;
    EXPECT_EQ(with.iterations, without.iterations) << i;
  }
  EXPECT_GT(analysis.counters().graph_hits, 0u);
  EXPECT_GT(analysis.counters().decomposition_hits, 0u);
  const auto other = prism::build(source, {});
  EXPECT_THROW((void)props.check(0, other, {}, {}, solver, &analysis), std::invalid_argument);
}
