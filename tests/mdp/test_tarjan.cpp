// The internal SCC decomposition (mdp/src/tarjan.hpp) against a recursive depth-first search written from
// the definitions: the same components, in reverse topological order, each in the order its searches ended.
#include "../../mdp/src/tarjan.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <random>
#include <ranges>
#include <vector>

namespace carepath::mdp::detail {
namespace {

struct Graph {
  std::uint32_t n = 0;
  std::vector<std::uint32_t> start, target;  // CSR: edges of v are target[start[v] .. start[v + 1])
};

Graph from_lists(const std::vector<std::vector<std::uint32_t>>& out) {
  Graph g;
  g.n = static_cast<std::uint32_t>(out.size());
  g.start.push_back(0);
  for (const auto& edges : out) {
    g.target.insert(g.target.end(), edges.begin(), edges.end());
    g.start.push_back(static_cast<std::uint32_t>(g.target.size()));
  }
  return g;
}

TarjanScratch decompose(const Graph& g, const std::vector<bool>& in_domain) {
  TarjanScratch t;
  const std::uint32_t* start = g.start.data();
  tarjan(
      g.n, g.target.data(),
      [start](std::uint32_t v) {
        return std::pair{start[v], start[v + 1]};
      },
      [&](std::uint32_t v) { return static_cast<bool>(in_domain[v]); }, detail::AllNodes{g.n}, t);
  return t;
}

std::vector<std::vector<std::uint32_t>> components(const TarjanScratch& t) {
  std::vector<std::vector<std::uint32_t>> out;
  for (std::size_t k = 0; k + 1 < t.start.size(); ++k) {
    out.emplace_back(t.nodes.begin() + t.start[k], t.nodes.begin() + t.start[k + 1]);
  }
  return out;
}

TEST(Tarjan, AnSccComesInTheOrderItsSearchesEnded) {
  // 0 -> 1 -> 0 and 0 -> 2 -> 0, searched from 0: 1 ends first, then 2, then 0. The search stack pops
  // 2, 1, 0 instead (the reverse of the order they were found in).
  const Graph g = from_lists({{1, 2}, {0}, {0}});
  const auto sccs = components(decompose(g, {true, true, true}));
  ASSERT_EQ(sccs.size(), 1u);
  EXPECT_EQ(sccs[0], (std::vector<std::uint32_t>{1, 2, 0}));
}

TEST(Tarjan, ComponentsComeSuccessorsFirst) {
  // {0, 1} -> {2, 3} -> {4}; 5 is outside the domain, so the edge 4 -> 5 is not followed.
  const Graph g = from_lists({{1, 2}, {0}, {3}, {2, 4}, {5}, {4}});
  const auto sccs = components(decompose(g, {true, true, true, true, true, false}));
  ASSERT_EQ(sccs.size(), 3u);
  EXPECT_EQ(sccs[0], (std::vector<std::uint32_t>{4}));
  EXPECT_EQ(sccs[1], (std::vector<std::uint32_t>{3, 2}));
  EXPECT_EQ(sccs[2], (std::vector<std::uint32_t>{1, 0}));
}

// Reference: reachability by repeated search, SCC of v = the nodes that reach v and that v reaches; the
// finishing order by a recursive search that takes roots and edges in the same order as tarjan.
TEST(Tarjan, MatchesTheDefinitionsOnRandomGraphs) {
  std::mt19937 rng(20261215);
  auto below = [&rng](std::uint32_t bound) { return static_cast<std::uint32_t>(rng() % bound); };
  for (int trial = 0; trial < 300; ++trial) {
    const std::uint32_t n = 1 + below(40);
    const std::uint32_t degree = below(4);
    std::vector<std::vector<std::uint32_t>> out(n);
    for (auto& edges : out) {
      const std::uint32_t d = below(degree + 1);
      for (std::uint32_t e = 0; e < d; ++e) edges.push_back(below(n));
    }
    std::vector<bool> in_domain(n);
    for (std::uint32_t v = 0; v < n; ++v) in_domain[v] = below(8) != 0;
    const Graph g = from_lists(out);
    const auto sccs = components(decompose(g, in_domain));

    std::vector<std::vector<bool>> reaches(n, std::vector<bool>(n, false));
    for (std::uint32_t s = 0; s < n; ++s) {
      if (!in_domain[s]) continue;
      std::vector<std::uint32_t> todo{s};
      reaches[s][s] = true;
      while (!todo.empty()) {
        const std::uint32_t v = todo.back();
        todo.pop_back();
        for (const std::uint32_t w : out[v]) {
          if (in_domain[w] && !reaches[s][w]) {
            reaches[s][w] = true;
            todo.push_back(w);
          }
        }
      }
    }
    std::vector<std::uint32_t> finish_rank(n, 0);
    {
      std::vector<bool> seen(n, false);
      std::uint32_t rank = 0;
      std::function<void(std::uint32_t)> search = [&](std::uint32_t v) {
        seen[v] = true;
        for (const std::uint32_t w : out[v]) {
          if (in_domain[w] && !seen[w]) search(w);
        }
        finish_rank[v] = rank++;
      };
      for (std::uint32_t v = 0; v < n; ++v) {
        if (in_domain[v] && !seen[v]) search(v);
      }
    }

    std::vector<int> component(n, -1);
    std::size_t covered = 0;
    for (std::size_t k = 0; k < sccs.size(); ++k) {
      for (const std::uint32_t v : sccs[k]) {
        ASSERT_TRUE(in_domain[v]) << "trial " << trial;
        ASSERT_EQ(component[v], -1) << "trial " << trial << ": node " << v << " twice";
        component[v] = static_cast<int>(k);
      }
      covered += sccs[k].size();
      for (std::size_t i = 1; i < sccs[k].size(); ++i) {
        EXPECT_LT(finish_rank[sccs[k][i - 1]], finish_rank[sccs[k][i]]) << "trial " << trial << ", component " << k;
      }
    }
    EXPECT_EQ(covered, static_cast<std::size_t>(std::count(in_domain.begin(), in_domain.end(), true)));
    for (std::uint32_t v = 0; v < n; ++v) {
      if (!in_domain[v]) continue;
      for (std::uint32_t w = 0; w < n; ++w) {
        if (!in_domain[w]) continue;
        const bool same = reaches[v][w] && reaches[w][v];
        EXPECT_EQ(component[v] == component[w], same) << "trial " << trial << ": " << v << ", " << w;
        // Reverse topological order: what v reaches outside its component was emitted before it.
        if (reaches[v][w] && !same) {
          EXPECT_LT(component[w], component[v]) << "trial " << trial;
        }
      }
    }
  }
}

}  // namespace
}  // namespace carepath::mdp::detail
