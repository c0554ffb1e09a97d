// Validation: the closed form prod Ps/(Ps+Pf) (framework-spec §3.3), and every fixed-policy model of the
// York corpus: Pmax and R{"distance"}min [F end] against PRISM's exact rationals (manifest.json).
#include <carepath/core/environment_io.hpp>
#include <carepath/planner/validation.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cctype>
#include <fstream>
#include <random>
#include <sstream>

using namespace carepath;

TEST(Validation, MatchesTheClosedFormOnRandomPaths) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  planner::Validator validator;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<planner::Move> moves(1 + static_cast<std::size_t>(trial % 40));
    double closed = 1.0;
    for (auto& m : moves) {
      const double ps = 0.5 + 0.5 * u(rng);
      const double pf = (1.0 - ps) * u(rng);
      m = planner::Move{0.5 + u(rng), core::OutcomeTriple{ps, 1.0 - ps - pf, pf}};
      closed *= ps / (ps + pf);
    }
    const auto v = validator.validate(moves);
    EXPECT_NEAR(v.success_probability, closed, 1e-14 * closed) << trial;
    EXPECT_EQ(v.guarantee, mdp::Guarantee::kDirect);
    EXPECT_EQ(v.states, moves.size() + 4);
  }
}

TEST(Validation, BaseMapPathsAreCertainAndInvalidPathsAreWorthNothing) {
  const auto env =
      core::read_environment(std::string(CAREPATH_SOURCE_DIR) + "/examples/environments/bungalow.json").environment;
  planner::Validator validator;
  const std::vector<core::NodeId> path{25, 10, 11, 14, 17};
  const auto v = validator.validate(env, nullptr, path);
  EXPECT_EQ(v.success_probability, 1.0);  // Pf = 0 on the base map: every stay is retried until success
  // Expected distance: each move of distance d and success Ps is attempted 1/Ps times on average.
  double expected = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const auto& e = env.edge(env.find_edge(path[i], path[i + 1]));
    expected += e.distance / e.outcome.success;
  }
  EXPECT_NEAR(v.expected_distance, expected, 1e-12);
  const std::vector<core::NodeId> broken{25, 17};
  const auto w = validator.validate(env, nullptr, broken);
  EXPECT_EQ(w.success_probability, 0.0);
  EXPECT_TRUE(std::isinf(w.expected_distance));
}

namespace {
// The text after `[s<u>_s<v>] ` up to the end of its line, in a York .prism model.
std::string command_line(const std::string& prism, const std::string& label) {
  const auto at = prism.find(label);
  if (at == std::string::npos) return {};
  return prism.substr(at + label.size(), prism.find('\n', at) - at - label.size());
}
// The probability written before ":(s'=<target>)" in a command's right-hand side.
double branch(const std::string& rhs, const std::string& target) {
  const auto at = rhs.find(":(s'=" + target + ")");
  if (at == std::string::npos) return -1.0;
  std::size_t start = at;
  while (start > 0 && (std::isdigit(static_cast<unsigned char>(rhs[start - 1])) || rhs[start - 1] == '.' ||
                       rhs[start - 1] == 'e' || rhs[start - 1] == '-')) {
    --start;
  }
  return std::stod(rhs.substr(start, at - start));
}
}  // namespace

TEST(Validation, AgreesWithPrismOnTheYorkCorpus) {
  const std::string york = std::string(CAREPATH_SOURCE_DIR) + "/tests/data/york";
  std::ifstream in(york + "/manifest.json");
  const auto manifest = nlohmann::json::parse(in);
  planner::Validator validator;
  std::size_t checked = 0;
  for (const auto& m : manifest.at("models")) {
    if (m.at("kind") != "fixed") continue;
    // The triples and distances of the policy's moves, as the .prism file writes them.
    std::ifstream model_in(york + "/models/" + m.at("file").get<std::string>());
    std::stringstream text;
    text << model_in.rdbuf();
    const std::string prism = text.str();
    const auto path = m.at("path").get<std::vector<int>>();
    std::vector<planner::Move> moves;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      const std::string u = std::to_string(path[i]), v = std::to_string(path[i + 1]);
      const std::string label = "[s" + u + "_s" + v + "] ";
      // The command (its guard mentions a_s<u>) and the reward line ("true : d;").
      std::string command = command_line(prism, label + "(s=" + u + ")");
      const std::string reward = command_line(prism, label + "true : ");
      ASSERT_FALSE(command.empty()) << m.at("file") << " " << label;
      ASSERT_FALSE(reward.empty()) << m.at("file") << " " << label;
      command = command.substr(command.find("->"));
      const double ps = branch(command, v), pr = branch(command, u), pf = branch(command, "0");
      ASSERT_GE(ps, 0.0);
      ASSERT_GE(pr, 0.0);
      ASSERT_GE(pf, 0.0);
      moves.push_back({std::stod(reward), core::OutcomeTriple{ps, pr, pf}});
    }
    const auto val = validator.validate(moves);
    EXPECT_NEAR(val.success_probability, m.at("exact_Pmax_reach_final_float").get<double>(), 1e-12) << m.at("file");
    EXPECT_NEAR(val.expected_distance, m.at("exact_Rmin_F_end_float").get<double>(), 1e-12) << m.at("file");
    EXPECT_EQ(val.guarantee, mdp::Guarantee::kDirect);
    ++checked;
  }
  EXPECT_EQ(checked, 30u);
}
