// summarize(): counts and histogram of the bungalow, checked against the file's own edge list.
#include <carepath/core/environment_io.hpp>
#include <carepath/planner/summary.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <map>

TEST(Summary, BungalowHistogramMatchesTheFile) {
  const std::string path = std::string(CAREPATH_SOURCE_DIR) + "/examples/environments/bungalow.json";
  const auto s = carepath::planner::summarize(carepath::core::read_environment(path).environment);
  std::ifstream in(path);
  const auto doc = nlohmann::json::parse(in);
  std::map<std::string, std::size_t> expected;
  for (const auto& e : doc["edges"]) ++expected[e["risk"].get<std::string>()];
  std::size_t total = 0;
  for (const auto& [level, count] : s.risk_histogram) {
    EXPECT_EQ(count, expected[level]) << level;
    total += count;
  }
  EXPECT_EQ(total, 60u);
  EXPECT_TRUE(s.connected);
  EXPECT_EQ(s.nodes, 30u);
  EXPECT_GE(s.min_degree, 1u);
  EXPECT_LE(s.min_degree, s.max_degree);
}
