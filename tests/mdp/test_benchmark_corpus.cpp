// PRISM case studies as explicit files (tests/data/benchmarks, plus ../shared/reference/benchmarks when
// present, up to a size that keeps the suite short): sound mode within 1e-6 relative of PRISM's
// high-precision reference, with the bounds containing it; the default mode within 1e-4 relative.
#include <carepath/mdp/explicit_io.hpp>
#include <carepath/mdp/property.hpp>

#include "../common/csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>

using namespace carepath::mdp;
namespace fs = std::filesystem;

namespace {

struct Case {
  std::string name;
  fs::path dir;
  std::vector<carepath::test::CsvRow> rows;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  std::set<std::string> seen;
  // In-repo copies first; then the shared corpus, models up to kMaxStates only (the rest is for bench/).
  constexpr std::size_t kMaxStates = 100'000;
  for (const fs::path& root : {fs::path(CAREPATH_SOURCE_DIR) / "tests/data/benchmarks",
                               fs::path(CAREPATH_SHARED_DIR) / "reference/benchmarks"}) {
    if (!fs::exists(root / "results.csv")) continue;
    const auto rows = carepath::test::read_csv((root / "results.csv").string());
    for (const auto& row : rows) {
      const std::string& name = row.at("benchmark");
      if (seen.count(name) != 0 || std::stoul(row.at("states")) > kMaxStates || !fs::is_directory(root / name))
        continue;
      if (out.empty() || out.back().name != name) out.push_back(Case{name, root / name, {}});
      out.back().rows.push_back(row);
    }
    for (const auto& c : out) seen.insert(c.name);
  }
  return out;
}

double reference(const carepath::test::CsvRow& row) {
  return carepath::test::parse_value(row.at("value_precise"));
}

}  // namespace

TEST(BenchmarkCorpus, SoundModeBoundsContainThePrismReference) {
  const auto all = cases();
  ASSERT_GE(all.size(), 5u) << "the in-repo benchmark copies are missing";
  if (!fs::exists(fs::path(CAREPATH_SHARED_DIR) / "reference/benchmarks")) {
    std::cout << "note: " << CAREPATH_SHARED_DIR
              << "/reference/benchmarks not found; checking the in-repo copies only\n";
  }
  Solver solver;
  SolverOptions sound;
  sound.sound = true;
  sound.epsilon = 1e-6;
  for (const auto& c : all) {
    const Model model = read_prism_explicit(find_prism_export(c.dir));
    for (const auto& row : c.rows) {
      SCOPED_TRACE(c.name + "  " + row.at("property"));
      const double expected = reference(row);
      const Result r = check(model, parse_property(row.at("property")), sound, solver);
      ASSERT_EQ(r.status, SolveStatus::kConverged);
      if (std::isinf(expected)) {
        EXPECT_TRUE(std::isinf(r.value));
        continue;
      }
      EXPECT_EQ(r.guarantee, Guarantee::kSoundBounds);
      const double tolerance = 1e-6 * std::abs(expected) + 1e-15;
      EXPECT_NEAR(r.value, expected, tolerance) << method_names(r.methods);
      // The reference itself is only good to ~1e-12 relative where it comes from interval iteration; from
      // PRISM's rational arithmetic (-exact) it is the true value rounded to a double, and the bounds must
      // contain it (consensus_coin2_K4's Rmin = 192 was once a point at 191.99999999999991).
      const bool rational = row.at("method").rfind("prism -exact", 0) == 0;
      const double slack =
          rational ? std::numeric_limits<double>::epsilon() * std::abs(expected) : 1e-11 * std::abs(expected) + 1e-300;
      EXPECT_LE(r.lower, expected + slack) << method_names(r.methods);
      EXPECT_GE(r.upper, expected - slack) << method_names(r.methods);
    }
  }
}

TEST(BenchmarkCorpus, SoundBoundsContainTheRationalValueThatPolicyIterationMisses) {
  // consensus_coin2_K4: R{"steps"}min = 192 exactly (PRISM -exact); policy iteration answers 191.99999999999991
  // in floating point, which sound mode once reported as a point (lower = upper).
  const fs::path dir = fs::path(CAREPATH_SOURCE_DIR) / "tests/data/benchmarks/consensus_coin2_K4";
  const Model model = read_prism_explicit(find_prism_export(dir));
  Solver solver;
  SolverOptions sound;
  sound.sound = true;
  const Result r = check(model, parse_property("R{\"steps\"}min=? [ F \"finished\" ]"), sound, solver);
  EXPECT_EQ(r.guarantee, Guarantee::kSoundBounds);
  EXPECT_LE(r.lower, 192.0);
  EXPECT_GE(r.upper, 192.0);
  EXPECT_LE(r.upper - r.lower, 1e-6 * 192.0);
  const Result point = check(model, parse_property("R{\"steps\"}min=? [ F \"finished\" ]"), {}, solver);
  EXPECT_EQ(point.guarantee, Guarantee::kDirect);
  EXPECT_NE(point.methods & kUsedPolicyIteration, 0u) << method_names(point.methods);
  EXPECT_NEAR(point.value, 192.0, 1e-9);
}

TEST(BenchmarkCorpus, DefaultModeIsWithinItsEpsilon) {
  Solver solver;
  for (const auto& c : cases()) {
    const Model model = read_prism_explicit(find_prism_export(c.dir));
    for (const auto& row : c.rows) {
      SCOPED_TRACE(c.name + "  " + row.at("property"));
      const double expected = reference(row);
      const Result r = check(model, parse_property(row.at("property")), {}, solver);
      EXPECT_EQ(r.status, SolveStatus::kConverged);
      if (std::isinf(expected)) {
        EXPECT_TRUE(std::isinf(r.value));
      } else {
        EXPECT_NEAR(r.value, expected, 1e-4 * std::abs(expected) + 1e-15) << method_names(r.methods);
      }
    }
  }
}

TEST(BenchmarkCorpus, LabelDefinitionsOverTheStaFileMatchPrismsLabels) {
  // Each case study's .props defines its labels over the model's variables (`label "bm_used" = l=4&ip=1;`,
  // `!(coin1=coin2)`, `!recv`). Evaluated on the .sta file's valuations, each must hold in exactly the
  // states of PRISM's own .lab file.
  std::size_t checked = 0;
  for (const auto& c : cases()) {
    const Model model = read_prism_explicit(find_prism_export(c.dir));
    ASSERT_NE(model.state_valuations(), nullptr) << c.name << ": no .sta file";
    std::ifstream props(c.dir / (c.name + ".props"));
    std::string line;
    while (std::getline(props, line)) {
      if (line.rfind("label \"", 0) != 0) continue;
      const auto name_end = line.find('"', 7);
      const auto eq = line.find('=', name_end);
      const auto semicolon = line.rfind(';');
      ASSERT_TRUE(name_end != std::string::npos && eq != std::string::npos && semicolon != std::string::npos) << line;
      const std::string name = line.substr(7, name_end - 7);
      const BitSet* expected = model.label(name);
      ASSERT_NE(expected, nullptr) << c.name << ": PRISM's .lab has no label " << name;
      const BitSet ours = evaluate(model, parse_state_formula(line.substr(eq + 1, semicolon - eq - 1)));
      EXPECT_TRUE(ours == *expected) << c.name << " " << line << ": " << ours.count() << " states against PRISM's "
                                     << expected->count();
      ++checked;
    }
  }
  EXPECT_GE(checked, 7u);  // the in-repo copies alone define 7; the shared corpus, where present, more
}
