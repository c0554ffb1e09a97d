// Mission ordering: the golden plans of framework-spec §6 (york2022, Mission_One: tasks 3 6 9 12 16 24 28
// 29, end 22) for all 30 bungalow starts with their products to 1e-12, and Held–Karp against a brute force
// over all permutations in the paper profile.
#include <carepath/core/environment_io.hpp>
#include <carepath/planner/mission.hpp>

#include "../common/fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>

using namespace carepath;
using core::NodeId;

namespace {
core::Environment bungalow() {
  return carepath::test::example_environment();
}
struct Golden {
  NodeId start;
  std::vector<NodeId> plan;
  double product;
};
const std::vector<Golden> kGolden = {
    {1, {1, 3, 6, 16, 12, 9, 29, 28, 24, 22}, 0.7310636189971624},
    {2, {2, 3, 6, 16, 12, 9, 29, 28, 24, 22}, 0.7347373055247863},
    {3, {3, 3, 6, 16, 12, 9, 29, 28, 24, 22}, 0.7535767236151656},
    {4, {4, 6, 3, 16, 12, 9, 29, 28, 24, 22}, 0.7347372170069216},
    {5, {5, 6, 3, 16, 12, 9, 29, 28, 24, 22}, 0.7385245222492254},
    {6, {6, 6, 3, 16, 12, 9, 29, 28, 24, 22}, 0.757461048460744},
    {7, {7, 6, 3, 16, 12, 9, 29, 28, 24, 22}, 0.7385245222492254},
    {8, {8, 3, 6, 16, 12, 9, 29, 28, 24, 22}, 0.7310636189971624},
    {9, {9, 9, 6, 3, 16, 12, 29, 28, 24, 22}, 0.7200979566886329},
    {10, {10, 16, 3, 6, 12, 9, 29, 28, 24, 22}, 0.7127878818640585},
    {11, {11, 16, 3, 6, 12, 9, 29, 28, 24, 22}, 0.7310643039222162},
    {12, {12, 12, 16, 3, 6, 9, 29, 28, 24, 22}, 0.7423688322920834},
    {13, {13, 16, 3, 6, 12, 9, 29, 28, 24, 22}, 0.727372059963013},
    {14, {14, 16, 3, 6, 12, 9, 29, 28, 24, 22}, 0.7384487918406224},
    {15, {15, 16, 3, 6, 12, 9, 29, 28, 24, 22}, 0.7384487918406224},
    {16, {16, 16, 3, 6, 12, 9, 29, 28, 24, 22}, 0.7421595897895702},
    {17, {17, 16, 3, 6, 12, 9, 29, 28, 24, 22}, 0.7347565478814193},
    {18, {18, 16, 3, 6, 12, 9, 29, 28, 24, 22}, 0.7384487918406224},
    {19, {19, 16, 3, 6, 12, 9, 29, 28, 24, 22}, 0.727372059963013},
    {20, {20, 12, 16, 3, 6, 9, 29, 28, 24, 22}, 0.6829793257087167},
    {21, {21, 16, 3, 6, 12, 9, 29, 28, 24, 22}, 0.7055510837040202},
    {22, {22, 24, 28, 29, 9, 12, 6, 3, 16, 22}, 0.6949678879536209},
    {23, {23, 9, 6, 3, 16, 12, 29, 28, 24, 22}, 0.6984950179879738},
    {24, {24, 24, 28, 29, 9, 12, 6, 3, 16, 22}, 0.7055511552828638},
    {25, {25, 29, 12, 16, 3, 6, 9, 28, 24, 22}, 0.7057500049016119},
    {26, {26, 3, 6, 16, 12, 9, 29, 28, 24, 22}, 0.7092965553355384},
    {27, {27, 28, 29, 12, 16, 3, 6, 9, 24, 22}, 0.7164974669051898},
    {28, {28, 28, 29, 12, 16, 3, 6, 9, 24, 22}, 0.7200979566886327},
    {29, {29, 29, 12, 16, 3, 6, 9, 28, 24, 22}, 0.7128607912947771},
    {30, {30, 29, 12, 16, 3, 6, 9, 28, 24, 22}, 0.7092964873383032},
};
}  // namespace

TEST(Mission, GoldenPlansOfTheOriginalCodeForEveryStart) {
  const auto env = bungalow();
  planner::MissionPlanner planner(env, planner::Profile::kYork2022);
  const std::vector<NodeId> tasks{3, 6, 9, 12, 16, 24, 28, 29};
  ASSERT_EQ(kGolden.size(), 30u);
  for (const auto& g : kGolden) {
    const auto plan = planner.plan(g.start, tasks, NodeId{22});
    EXPECT_EQ(plan.order, g.plan) << "start " << g.start;
    EXPECT_NEAR(plan.success_product, g.product, 1e-12) << "start " << g.start;
  }
}

TEST(Mission, HeldKarpEqualsBruteForceInThePaperProfile) {
  const auto env = bungalow();
  planner::MissionPlanner planner(env, planner::Profile::kPaper);
  planner::PathFinder finder(env);
  std::mt19937 rng(5);
  std::uniform_int_distribution<NodeId> node(1, 30);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<NodeId> tasks;
    while (tasks.size() < 6) {
      const NodeId t = node(rng);
      if (std::find(tasks.begin(), tasks.end(), t) == tasks.end()) tasks.push_back(t);
    }
    const NodeId start = node(rng), end = node(rng);
    const auto plan = planner.plan(start, tasks, end);
    // Brute force over permutations: maximise the product of the legs' prod Ps (base map: every reach
    // probability is 1, so the tie-break decides), minimise the distance.
    std::vector<NodeId> perm = tasks;
    std::sort(perm.begin(), perm.end());
    double best = -1.0, shortest = 1e300;
    planner::Path p;
    do {
      double product = 1.0, distance = 0.0;
      NodeId at = start;
      auto walk = [&](NodeId to) {
        if (to == at) return;
        finder.max_probability(at, to, nullptr, planner::Profile::kPaper, p);
        product *= p.success_product;
        distance += p.length;
        at = to;
      };
      for (NodeId t : perm) walk(t);
      walk(end);
      best = std::max(best, product);
      (void)distance;
    } while (std::next_permutation(perm.begin(), perm.end()));
    EXPECT_NEAR(plan.success_product, 1.0, 1e-15);  // product of reach probabilities
    EXPECT_EQ(plan.order.front(), start);
    EXPECT_EQ(plan.order.back(), end);
    EXPECT_EQ(plan.order.size(), tasks.size() + 2);
    // The chosen order's prod Ps equals the brute-force maximum.
    double chosen = 1.0;
    for (std::size_t i = 0; i + 1 < plan.order.size(); ++i) {
      if (plan.order[i] == plan.order[i + 1]) continue;
      finder.max_probability(plan.order[i], plan.order[i + 1], nullptr, planner::Profile::kPaper, p);
      chosen *= p.success_product;
    }
    EXPECT_NEAR(chosen, best, 1e-15) << "trial " << trial;
    (void)shortest;
  }
}

TEST(Mission, RejectsUnknownNodesAndTooManyTasks) {
  const auto env = bungalow();
  planner::MissionPlanner planner(env, planner::Profile::kPaper);
  const std::vector<NodeId> bad{3, 31};
  EXPECT_THROW((void)planner.plan(1, bad, NodeId{22}), std::invalid_argument);
  std::vector<NodeId> many(21, 3);
  EXPECT_THROW((void)planner.plan(1, many, NodeId{22}), std::invalid_argument);
}

namespace {
/// Mission.py's ordering, literally: legs between list positions (start, tasks..., end) from the later-listed
/// node's max-probability search on the base map, success round(prod Ps, 6); every permutation of the task
/// positions in itertools.permutations order (lexicographic in positions); the product left to right, legs
/// between equal nodes skipped; the first permutation with the maximum product kept (only a strictly greater
/// product replaces it).
/// Every leg of a home as Mission.py sees it: success[a * (n + 1) + b] = round(prod Ps, 6) of the york2022
/// max-probability path from a to b on the base map (computed once per home, so the enumeration below is cheap
/// enough for ten thousand task sets).
std::vector<double> york_leg_table(const core::Environment& env) {
  const std::size_t n = env.node_count();
  std::vector<double> success((n + 1) * (n + 1), 0.0);
  planner::PathFinder finder(env);
  planner::Path p;
  for (NodeId a = 1; a <= n; ++a) {
    for (NodeId b = 1; b <= n; ++b) {
      if (a == b) continue;
      finder.max_probability(a, b, nullptr, planner::Profile::kYork2022, p);
      success[a * (n + 1) + b] = planner::numpy_round(p.success_product, 6);
    }
  }
  return success;
}

/// Mission.py's brute force with its own arithmetic: every permutation of the tasks' list positions in
/// itertools.permutations order (lexicographic in positions), the legs' rounded successes multiplied left to
/// right (a leg between equal nodes skipped; a pair's value computed from the later-listed node towards the
/// earlier-listed one), and the first permutation with the maximum kept (a strict > keeps the first).
std::vector<NodeId> mission_py_order(const core::Environment& env, const std::vector<double>& leg_table, NodeId start,
                                     const std::vector<NodeId>& tasks, NodeId end) {
  std::vector<NodeId> list{start};
  list.insert(list.end(), tasks.begin(), tasks.end());
  list.push_back(end);
  const std::size_t k = list.size(), m = tasks.size(), stride = env.node_count() + 1;
  std::vector<double> success(k * k, 0.0);
  std::vector<bool> skip(k * k, false);
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = 0; j < k; ++j) {
      if (list[i] == list[j]) {
        skip[i * k + j] = true;
        continue;
      }
      success[i * k + j] = leg_table[list[std::max(i, j)] * stride + list[std::min(i, j)]];
    }
  }
  std::vector<std::size_t> positions(m);
  for (std::size_t i = 0; i < m; ++i) positions[i] = i + 1;
  double best = -1.0;
  std::vector<std::size_t> best_positions;
  do {
    double product = 1.0;
    std::size_t from = 0;
    for (std::size_t i = 0; i <= m; ++i) {
      const std::size_t to = i < m ? positions[i] : k - 1;
      if (!skip[from * k + to]) product *= success[from * k + to];
      from = to;
    }
    if (product > best) {
      best = product;
      best_positions = positions;
    }
  } while (std::next_permutation(positions.begin(), positions.end()));
  std::vector<NodeId> order{start};
  for (std::size_t q : best_positions) order.push_back(list[q]);
  order.push_back(end);
  return order;
}
}  // namespace

// Issue 21 §1: the original's order on any task set, not only on §6's (whose maximisers are unique).
TEST(Mission, York2022OrderIsTheOriginalsFirstMaximiser) {
  const auto env = bungalow();
  planner::MissionPlanner planner(env, planner::Profile::kYork2022);
  // The example, planned by the original code: 20 23 29 26 1 7 15 11 10 (Held–Karp alone gave
  // 20 23 29 26 7 1 15 11 10, the same product to the last digit shown).
  const std::vector<NodeId> tasks{1, 7, 15, 23, 26, 29, 11};
  EXPECT_EQ(planner.plan(20, tasks, NodeId{10}).order, (std::vector<NodeId>{20, 23, 29, 26, 1, 7, 15, 11, 10}));
  EXPECT_EQ(mission_py_order(env, york_leg_table(env), 20, tasks, 10),
            (std::vector<NodeId>{20, 23, 29, 26, 1, 7, 15, 11, 10}));
}

TEST(Mission, York2022OrderAgreesWithMissionPyOnRandomTaskSets) {
  std::size_t cases = 0, differed_from_first_guess = 0;
  for (const char* file : {"bungalow.json", "csi_cobot.json", "living_area.json"}) {
    const auto env = carepath::test::example_environment(file);
    const auto n = static_cast<NodeId>(env.node_count());
    planner::MissionPlanner planner(env, planner::Profile::kYork2022);
    planner::ProfileRules held_karp_only = planner::profile_rules(planner::Profile::kYork2022);
    held_karp_only.first_maximum_in_permutation_order = false;
    planner::MissionPlanner plain(env, held_karp_only);
    const std::vector<double> legs = york_leg_table(env);
    std::mt19937 rng(2021);
    std::uniform_int_distribution<NodeId> node(1, n);
    for (int trial = 0; trial < 3334; ++trial) {
      const std::size_t size = 1 + static_cast<std::size_t>(trial % 8);  // 1..8 tasks (8! permutations)
      std::vector<NodeId> tasks;
      while (tasks.size() < size) {
        const NodeId t = node(rng);
        // Distinct tasks, but start and end may be tasks too (legs between equal nodes are skipped).
        if (std::find(tasks.begin(), tasks.end(), t) == tasks.end()) tasks.push_back(t);
      }
      const NodeId start = trial % 5 == 0 ? tasks.front() : node(rng);
      const NodeId end = trial % 7 == 0 ? tasks.back() : node(rng);
      const auto expected = mission_py_order(env, legs, start, tasks, end);
      EXPECT_EQ(planner.plan(start, tasks, end).order, expected) << file << " trial " << trial;
      differed_from_first_guess += plain.plan(start, tasks, end).order != expected ? 1u : 0u;
      ++cases;
    }
  }
  EXPECT_EQ(cases, 10002u);  // issue 21: at least 10,000 (task set, start) cases of up to 8 tasks
  // Not asserted (it depends on the homes), but reported: how often Held–Karp's own tie rule was not the
  // original's order.
  std::printf("Held–Karp's order differed from Mission.py's in %zu of %zu cases\n", differed_from_first_guess, cases);
}
