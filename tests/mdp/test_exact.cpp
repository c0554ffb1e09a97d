// Exact rational model checking against PRISM -exact's fractions (the York corpus' value_exact_rational)
// and closed forms.
#include <carepath/mdp/exact.hpp>
#include <carepath/mdp/prism_language.hpp>
#include <carepath/mdp/prism_properties.hpp>

#include "../common/csv.hpp"
#include "../common/fixtures.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>

using namespace carepath::mdp;
namespace fs = std::filesystem;

TEST(ExactArithmetic, SimplestFractionsAreTheDecimalsModelsAreWrittenWith) {
  EXPECT_EQ(simplest_fraction(0.95), "19/20");
  EXPECT_EQ(simplest_fraction(0.1), "1/10");
  EXPECT_EQ(simplest_fraction(1.0 / 3.0), "1/3");
  EXPECT_EQ(simplest_fraction(0.1 * 0.3), "3/100");  // 0.030000000000000002 in floating point
  EXPECT_EQ(simplest_fraction(3.6), "18/5");
  EXPECT_EQ(simplest_fraction(0.0), "0");
  EXPECT_EQ(simplest_fraction(2.0), "2");
  EXPECT_EQ(simplest_fraction(-0.25), "-1/4");
}

TEST(ExactArithmetic, GeometricChainsGiveTheirFractions) {
  // Success 1/3 per try, failure 1/6, retry 1/2: P(success) = (1/3)/(1/3+1/6) = 2/3; expected tries
  // until absorption 1/(1/2) = 2.
  const auto source = prism::ModelSource::parse(R"(dtmc
module m s : [0..2] init 0; [] s=0 -> 1/3:(s'=1) + 1/6:(s'=2) + 1/2:(s'=0); [] s>0 -> (s'=s); endmodule
rewards "tries" s=0 : 1; endrewards)",
                                                "g.prism");
  const auto built = prism::build(source, {});
  const auto props = prism::PropertySource::parse("P=? [ F s=1 ]; R=? [ F s>0 ]; R=? [ F s=1 ]", source, "g.props");
  Solver solver;
  EXPECT_EQ(props.check_exact(0, built, {}, {}, solver).exact, "2/3");
  EXPECT_EQ(props.check_exact(1, built, {}, {}, solver).exact, "2");
  EXPECT_EQ(props.check_exact(2, built, {}, {}, solver).exact, "Infinity");  // s=2 is reached with 1/3
  // Outside exact arithmetic's scope: refused by name, not computed in floating point.
  const auto bounded = prism::PropertySource::parse("P=? [ F<=3 s=1 ]", source, "b.props");
  EXPECT_THROW((void)bounded.check_exact(0, built, {}, {}, solver), prism::Unsupported);
}

TEST(ExactArithmetic, EveryYorkValueIsPrismExactsFraction) {
  const fs::path york = fs::path(CAREPATH_SOURCE_DIR) / "tests/data/york";
  const auto rows = carepath::test::read_csv((york / "results.csv").string());
  std::map<std::string, std::vector<const carepath::test::CsvRow*>> by_model;
  for (const auto& row : rows) by_model[row.at("model_file")].push_back(&row);
  Solver solver;
  std::size_t checked = 0;
  for (const auto& [file, model_rows] : by_model) {
    SCOPED_TRACE(file);
    const auto source = prism::ModelSource::read(york / "models" / file);
    const auto built = prism::build(source, {});
    const auto props = prism::PropertySource::read(york / "york.props", source);
    for (const auto* row : model_rows) {
      std::ptrdiff_t k = -1;
      for (std::size_t i = 0; i < props.size(); ++i) {
        if (carepath::test::without_blanks(props.text(i)) == carepath::test::without_blanks(row->at("property")))
          k = static_cast<std::ptrdiff_t>(i);
      }
      ASSERT_GE(k, 0);
      const auto r = props.check_exact(static_cast<std::size_t>(k), built, {}, {}, solver);
      ASSERT_TRUE(r.exact.has_value());
      EXPECT_EQ(*r.exact, row->at("value_exact_rational")) << row->at("property");
      ++checked;
    }
  }
  EXPECT_EQ(checked, 230u);
}

TEST(ExactArithmetic, TheInRepoCaseStudiesArePrismExactsFractions) {
  // consensus, brp, leader, csma: up to 1,038 states; PRISM -exact's value_exact_rational for each property.
  const fs::path root = fs::path(CAREPATH_SOURCE_DIR) / "tests/data/benchmarks";
  Solver solver;
  std::size_t checked = 0;
  for (const auto& row : carepath::test::read_csv((root / "results.csv").string())) {
    const std::string& name = row.at("benchmark");
    SCOPED_TRACE(name + ": " + row.at("property"));
    fs::path source;
    for (const char* ext : {".nm", ".pm", ".sm"}) {
      if (fs::exists(root / name / (name + ext))) source = root / name / (name + ext);
    }
    ASSERT_FALSE(source.empty());
    const auto model = prism::ModelSource::read(source);
    const auto settings = prism::expand_constant_settings(prism::parse_constant_settings(row.at("constants")),
                                                          model.undefined_constants(), true);
    const auto built = prism::build(model, settings.front());
    auto props = prism::PropertySource::read(root / name / (name + ".props"), model);
    props.add(row.at("property"));
    const auto r = props.check_exact(props.size() - 1, built, {}, {}, solver);
    ASSERT_TRUE(r.exact.has_value());
    EXPECT_EQ(*r.exact, row.at("value_exact_rational"));
    ++checked;
  }
  EXPECT_EQ(checked, 17u);
}
