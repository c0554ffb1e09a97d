// carepath-prism's code path (run_prism_command) over the York corpus: every model with York's properties
// file, as a script calling PRISM would, and the token after each "Result:" within 1e-12 of PRISM -exact.
#include "prism_cli.hpp"

#include "../common/csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

namespace {

const std::string kYork = std::string(CAREPATH_SOURCE_DIR) + "/tests/data/york";

// Runs the command line, returns what it printed.
std::string run(const std::vector<std::string>& args, int& code) {
  std::FILE* out = std::tmpfile();
  code = carepath::cli::run_prism_command(args, out);
  std::rewind(out);
  std::string text;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, out)) > 0) text.append(buffer, n);
  std::fclose(out);
  return text;
}

// The tokens after "Result: ", in order.
std::vector<std::string> results(const std::string& log) {
  std::vector<std::string> out;
  for (std::size_t at = log.find("\nResult: "); at != std::string::npos; at = log.find("\nResult: ", at + 1)) {
    const std::size_t begin = at + 9;
    out.push_back(log.substr(begin, log.find_first_of(" \n", begin) - begin));
  }
  return out;
}

}  // namespace

TEST(PrismCommandLine, EveryYorkModelPrintsPrismsExactValues) {
  const auto rows = carepath::test::read_csv(kYork + "/results.csv");
  // york.props in file order, to find each row's property.
  const std::vector<std::string> props = {"Pmax=?[F(end&s=final)]", "Pmin=?[F(end&s=final)]",
                                          "R{\"distance\"}min=?[Fend]", "R{\"distance\"}max=?[Fend]",
                                          "R{\"distance\"}min=?[F(end&s=final)]"};
  std::map<std::string, std::vector<std::string>> printed;
  std::size_t checked = 0;
  for (const auto& row : rows) {
    const std::string& model = row.at("model_file");
    if (printed.count(model) == 0) {
      int code = -1;
      const std::string log = run({kYork + "/models/" + model, kYork + "/york.props"}, code);
      ASSERT_EQ(code, 0) << model << "\n" << log;
      printed[model] = results(log);
      ASSERT_EQ(printed[model].size(), props.size()) << model << "\n" << log;
    }
    std::size_t k = 0;
    while (k < props.size() && props[k] != carepath::test::without_blanks(row.at("property"))) ++k;
    ASSERT_LT(k, props.size()) << row.at("property");
    const std::string& token = printed[model][k];
    const double expected = carepath::test::parse_value(row.at("value_precise"));
    if (std::isinf(expected)) {
      EXPECT_EQ(token, "Infinity") << model << " " << row.at("property");
    } else {
      char* end = nullptr;
      const double v = std::strtod(token.c_str(), &end);  // Java's spelling (1.0E-5) reads as a C double too
      EXPECT_EQ(*end, '\0') << token;
      EXPECT_NEAR(v, expected, 1e-12 * std::max(1.0, std::abs(expected))) << model << " " << row.at("property");
    }
    ++checked;
  }
  EXPECT_EQ(checked, 230u);
}

TEST(PrismCommandLine, ErrorsArePrintedAsPrismDoesAndExitWithOne) {
  int code = -1;
  std::string log = run({"/nonexistent/Model_1.prism", "-pctl", "Pmax=? [F (end & s=final)]"}, code);
  EXPECT_EQ(code, 1);
  EXPECT_NE(log.find("\nError: /nonexistent/Model_1.prism: cannot open the file for reading.\n"), std::string::npos)
      << log;
  log = run({kYork + "/models/york_fixed_000_dist_s8_f24.prism", "-pctl", "Pmax=? [F nope]"}, code);
  EXPECT_EQ(code, 1);
  EXPECT_NE(log.find("Error: -pctl:1:11: unknown name 'nope'"), std::string::npos) << log;
  log = run({kYork + "/models/york_fixed_000_dist_s8_f24.prism", "-maxiters", "zero"}, code);
  EXPECT_EQ(code, 1);
  EXPECT_NE(log.find("Error: Invalid value for -maxiters switch: zero"), std::string::npos) << log;
}

TEST(PrismCommandLine, IntervalIterationSaysItsBounds) {
  int code = -1;
  // The free-policy model iterates (its value is not found in closed form); -ii gives sound bounds.
  const std::string log = run(
      {kYork + "/models/york_free_000_s22_f12.prism", "-pctl", "Pmax=? [F (end & s=final)]", "-ii", "-epsilon", "1e-9"},
      code);
  ASSERT_EQ(code, 0) << log;
  const auto at = log.find("\nResult: ");
  ASSERT_NE(at, std::string::npos) << log;
  const std::string line = log.substr(at + 1, log.find('\n', at + 1) - at - 1);
  EXPECT_TRUE(line.find("(floating point, direct") != std::string::npos ||
              line.find("sound bounds [") != std::string::npos)
      << line;
}
