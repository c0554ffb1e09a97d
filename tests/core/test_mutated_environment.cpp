// Mutated environment files: the three examples with values replaced, members removed and elements
// duplicated at random (fixed seed) must load or be refused with one line of EnvironmentError naming the
// file — never another exception, a crash (the ASan build runs this too) or an environment that breaks
// the invariants the planner relies on.
#include <carepath/core/environment_io.hpp>
#include <carepath/core/outcome.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace carepath::core;
using nlohmann::json;

json example(const std::string& name) {
  std::ifstream in(std::string(CAREPATH_SOURCE_DIR) + "/examples/environments/" + name);
  return json::parse(in);
}

// Every value's JSON pointer, the root excluded.
void pointers(const json& j, const json::json_pointer& at, std::vector<json::json_pointer>& out) {
  if (!at.empty()) out.push_back(at);
  if (j.is_object()) {
    for (const auto& [key, value] : j.items()) pointers(value, at / key, out);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) pointers(j[i], at / i, out);
  }
}

// Values at the edges of what the format allows, and of the wrong types.
json weird_value(std::mt19937_64& rng) {
  const json values[] = {0,
                         -1,
                         1e308,
                         -1e308,
                         1.5,
                         0.5,
                         2,
                         4294967295u,
                         4294967296u,
                         9223372036854775807ll,
                         -0.0,
                         "",
                         "x",
                         nullptr,
                         true,
                         json::array(),
                         json::object(),
                         "L",
                         "VH",
                         1e-320,
                         99999,
                         1e12,
                         1.0000001e12,
                         0.9,
                         1.0};
  return values[rng() % std::size(values)];
}

void mutate(json& doc, std::mt19937_64& rng) {
  const int edits = 1 + static_cast<int>(rng() % 3);
  for (int k = 0; k < edits; ++k) {
    std::vector<json::json_pointer> all;
    pointers(doc, json::json_pointer(), all);
    const json::json_pointer at = all[rng() % all.size()];
    json& parent = doc[at.parent_pointer()];
    const std::string key = at.back();
    const auto roll = rng() % 10;
    if (roll < 6) {
      doc[at] = weird_value(rng);
    } else if (roll < 8) {
      if (parent.is_object())
        parent.erase(key);
      else
        parent.erase(parent.begin() + std::stol(key));
    } else if (parent.is_array()) {
      parent.insert(parent.begin() + std::stol(key), json(doc[at]));  // a duplicate element
    } else if (doc[at].is_number()) {
      doc[at] = doc[at].get<double>() + static_cast<double>(rng() % 3) - 1.0;
    }
  }
}

TEST(MutatedEnvironment, LoadsOrIsRefusedWithOneLineNamingTheFile) {
  const json seeds[] = {example("bungalow.json"), example("living_area.json"), example("csi_cobot.json")};
  std::mt19937_64 rng(20221217);
  int loaded = 0, refused = 0;
  for (int round = 0; round < 3000; ++round) {
    json doc = seeds[rng() % std::size(seeds)];
    mutate(doc, rng);
    try {
      const LoadedEnvironment loaded_env = parse_environment(doc.dump(), "case.json");
      ++loaded;
      // What loads keeps the invariants: every move's distance in (0, 1e12], a triple of probabilities
      // summing to 1, its reverse present in an undirected map.
      const Environment& env = loaded_env.environment;
      for (EdgeId e = 0; e < env.directed_edge_count(); ++e) {
        const DirectedEdge& move = env.edge(e);
        ASSERT_GT(move.distance, 0.0) << round;
        ASSERT_LE(move.distance, kMaxEdgeDistance) << round;
        const OutcomeTriple& t = move.outcome;
        ASSERT_TRUE(is_valid_outcome(t)) << round;
        if (!env.directed()) {
          ASSERT_NE(env.find_edge(move.to, move.from), kNoEdge) << round;
        }
      }
    } catch (const EnvironmentError& e) {
      ++refused;
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("case.json", 0), 0u) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
  EXPECT_GT(loaded, 300);
  EXPECT_GT(refused, 1000);
}

}  // namespace
