// PRISM export: for the fixed-policy models of the York corpus, the text carepath writes (same map, the
// corpus's triples and policy) has the same constants, commands and rewards — line for line — as the corpus
// files PRISM checked.
#include <carepath/core/environment_io.hpp>
#include <carepath/planner/prism_export.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <set>
#include <sstream>

using namespace carepath;

namespace {
// The lines that define the model: constants, the state variable, commands, [end] and rewards.
std::vector<std::string> model_lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("const int", 0) == 0 || line.rfind("\t[", 0) == 0 || line.rfind("\ts :", 0) == 0 ||
        line.rfind("\tend :", 0) == 0 || line == "mdp" || line.rfind("rewards", 0) == 0) {
      out.push_back(line);
    }
  }
  return out;
}
double after_colon_before(const std::string& s, std::size_t end) {
  std::size_t start = s.rfind(' ', end - 1);
  return std::stod(s.substr(start + 1, end - start - 1));
}
}  // namespace

TEST(PrismExport, SameModelAsTheYorkCorpusFiles) {
  const std::string york = std::string(CAREPATH_SOURCE_DIR) + "/tests/data/york";
  const auto env =
      core::read_environment(std::string(CAREPATH_SOURCE_DIR) + "/examples/environments/bungalow.json").environment;
  std::ifstream in(york + "/manifest.json");
  const auto manifest = nlohmann::json::parse(in);
  std::size_t checked = 0;
  for (const auto& m : manifest.at("models")) {
    if (m.at("kind") != "fixed") continue;
    std::ifstream f(york + "/models/" + m.at("file").get<std::string>());
    std::stringstream text;
    text << f.rdbuf();
    const std::string corpus = text.str();
    // The corpus's triples (its generator split 1 - Ps at random) into an overlay on the same map.
    core::HeatOverlay triples(env);
    std::istringstream lines(corpus);
    std::string line;
    while (std::getline(lines, line)) {
      if (line.rfind("\t[s", 0) != 0 || line.find("->") == std::string::npos) continue;
      const auto us = line.find("_s");
      const auto u = static_cast<core::NodeId>(std::stoul(line.substr(3, us - 3)));
      const auto v = static_cast<core::NodeId>(std::stoul(line.substr(us + 2, line.find(']') - us - 2)));
      const std::string rhs = line.substr(line.find("->") + 2);
      const double ps = after_colon_before(rhs, rhs.find(":(s'=" + std::to_string(v) + ")"));
      const double pr = after_colon_before(rhs, rhs.find(":(s'=" + std::to_string(u) + ")"));
      const double pf = after_colon_before(rhs, rhs.find(":(s'=0)"));
      ASSERT_TRUE(triples.set(env.find_edge(u, v), core::OutcomeTriple{ps, pr, pf})) << line;
    }
    std::vector<std::uint32_t> actions(env.node_count() + 1, 0);
    for (const auto& [node, action] : m.at("policy").items()) actions[std::stoul(node)] = action.get<std::uint32_t>();
    std::ostringstream ours;
    planner::write_prism_model(ours, env, &triples, m.at("start").get<core::NodeId>(),
                               m.at("final").get<core::NodeId>(), actions);
    const auto a = model_lines(ours.str()), b = model_lines(corpus);
    EXPECT_EQ(a.size(), b.size()) << m.at("file");
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
      if (a[i] != b[i]) {
        ADD_FAILURE() << m.at("file") << " line " << i << ":\n ours:   " << a[i] << "\n corpus: " << b[i];
        break;
      }
    }
    ++checked;
  }
  EXPECT_EQ(checked, 30u);
}

TEST(PrismExport, PolicyFromPathPointsEachNodeAtItsSuccessor) {
  const auto env =
      core::read_environment(std::string(CAREPATH_SOURCE_DIR) + "/examples/environments/bungalow.json").environment;
  const std::vector<core::NodeId> path{25, 10, 11, 14, 17};
  const auto actions = planner::policy_from_path(env, path);
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    EXPECT_EQ(env.out_edges(path[i])[actions[path[i]] - 1].to, path[i + 1]);
  }
}
