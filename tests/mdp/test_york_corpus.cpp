// Every York-shaped model (tests/data/york, values from real PRISM -exact): Pmax, Pmin, Rmin and Rmax
// within 1e-12 absolute of PRISM's exact rationals, under each exact solver configuration; sound mode's
// bounds contain the exact value; and once more with the properties as PRISM wrote them, over the .sta files.
#include <carepath/mdp/explicit_io.hpp>
#include <carepath/mdp/property.hpp>

#include "../common/csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

using namespace carepath::mdp;

namespace {

const std::string kYork = std::string(CAREPATH_SOURCE_DIR) + "/tests/data/york";

// results.csv speaks of the PRISM model; the explicit files carry labels "goal" and "end" for its targets.
std::string explicit_property(std::string p) {
  auto replace = [&](const std::string& from, const std::string& to) {
    for (auto at = p.find(from); at != std::string::npos; at = p.find(from, at + to.size()))
      p.replace(at, from.size(), to);
  };
  replace("(end & s=final)", "\"goal\"");
  replace("F end ]", "F \"end\" ]");
  return p;
}

// The explicit files of a model of results.csv; with_states adds its .sta (the variables end and s).
Model load(const std::string& model_file, bool with_states = false) {
  const std::string stem =
      kYork + "/explicit/" + model_file.substr(0, model_file.size() - std::string(".prism").size());
  PrismExplicitFiles files;
  files.tra = stem + ".tra";
  files.lab = stem + ".lab";
  files.srew = {stem + ".srew"};
  files.trew = {stem + ".trew"};
  if (with_states) files.sta = stem + ".sta";
  return read_prism_explicit(files);
}

struct Configuration {
  const char* name;
  SolverOptions options;
  /// Exact methods must meet 1e-12 absolute; iterative ones their epsilon, plus floating-point rounding
  /// accumulated over thousands of sweeps of slowly contracting retry loops (relative ~1e-13 here).
  double relative_slack = 0.0;
  /// Read the properties as PRISM wrote them (`F (end & s=final)`, `F end`) with the models' .sta files and
  /// `final` (results.csv's column) as a constant, instead of through the labels "goal" and "end".
  bool prism_text = false;
};

SolverOptions with(Method method, bool sound = false, double epsilon = 1e-6) {
  SolverOptions o;
  o.method = method;
  o.sound = sound;
  o.epsilon = epsilon;
  return o;
}

class YorkCorpus : public ::testing::TestWithParam<Configuration> {};

}  // namespace

TEST_P(YorkCorpus, AgreesWithPrismExactValues) {
  const auto rows = carepath::test::read_csv(kYork + "/results.csv");
  ASSERT_EQ(rows.size(), 230u);
  std::string current;
  Model model;
  Solver solver;
  std::size_t checked = 0;
  for (const auto& row : rows) {
    if (row.at("model_file") != current) {
      current = row.at("model_file");
      model = load(current, GetParam().prism_text);
      EXPECT_EQ(model.state_count(), std::stoul(row.at("states"))) << current;
      EXPECT_EQ(model.choice_count(), std::stoul(row.at("choices"))) << current;
      EXPECT_EQ(model.transition_count(), std::stoul(row.at("transitions"))) << current;
    }
    const std::string text = GetParam().prism_text ? row.at("property") : explicit_property(row.at("property"));
    const PropertyConstants constants{{"final", std::stoll(row.at("final"))}};
    const double expected = carepath::test::parse_value(row.at("value_precise"));
    const Result r = check(model, parse_property(text, constants), GetParam().options, solver);
    SCOPED_TRACE(current + "  " + text);
    EXPECT_EQ(r.status, SolveStatus::kConverged);
    if (std::isinf(expected)) {
      EXPECT_TRUE(std::isinf(r.value)) << r.value;
    } else {
      const double tolerance = std::max(1e-12, GetParam().relative_slack * std::abs(expected));
      EXPECT_NEAR(r.value, expected, tolerance) << "method " << method_names(r.methods);
      if (GetParam().options.sound || GetParam().options.method == Method::kIntervalIteration) {
        // Sound bounds contain PRISM's exact rational (value_precise is it rounded to a double: 1 ulp).
        EXPECT_EQ(r.guarantee, Guarantee::kSoundBounds);
        const double ulp = std::numeric_limits<double>::epsilon() * std::abs(expected);
        EXPECT_LE(r.lower, expected + ulp) << method_names(r.methods);
        EXPECT_GE(r.upper, expected - ulp) << method_names(r.methods);
      } else {
        EXPECT_EQ(r.guarantee, Guarantee::kDirect) << method_names(r.methods);
        EXPECT_EQ(r.lower, r.value);
        EXPECT_EQ(r.upper, r.value);
      }
    }
    ++checked;
  }
  EXPECT_EQ(checked, 230u);
}

INSTANTIATE_TEST_SUITE_P(
    Solvers, YorkCorpus,
    ::testing::Values(Configuration{"auto", with(Method::kAuto)}, Configuration{"exact", with(Method::kExact)},
                      Configuration{"auto_sound", with(Method::kAuto, true), 1e-6},
                      Configuration{"interval_1e12", with(Method::kIntervalIteration, true, 1e-12), 1e-11},
                      Configuration{"auto_prism_text", with(Method::kAuto), 0.0, true}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(YorkCorpusModes, ValueIterationIsAnEstimateWithinItsEpsilon) {
  // Gauss–Seidel at relative 1e-10 is not exact; check it lands within a relative 1e-8 and says so.
  const Model model = load("york_free_000_s22_f12.prism");
  Solver solver;
  SolverOptions options = with(Method::kValueIteration, false, 1e-10);
  const Result r = check(model, parse_property("Pmax=? [ F \"goal\" ]"), options, solver);
  const auto rows = carepath::test::read_csv(kYork + "/results.csv");
  double expected = -1;
  for (const auto& row : rows) {
    if (row.at("model_file") == "york_free_000_s22_f12.prism" && row.at("property").rfind("Pmax", 0) == 0) {
      expected = std::stod(row.at("value_precise"));
    }
  }
  ASSERT_GT(expected, 0.0);
  EXPECT_EQ(r.guarantee, Guarantee::kEstimate);
  EXPECT_NE(r.methods & kUsedGaussSeidel, 0u);
  EXPECT_NEAR(r.value, expected, 1e-8 * expected);
}
