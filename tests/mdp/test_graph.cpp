// Graph precomputation (Prob0A, Prob0E, Prob1E, Prob1A) against the fixpoint definitions of Baier &
// Katoen §10.6, evaluated naively by rescanning every state until nothing changes, on random MDPs.
#include <carepath/mdp/graph.hpp>

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <string>
#include <vector>

using namespace carepath::mdp;

namespace {

// Random MDP: each state 1-3 choices of 1-3 successors, mostly near it (long chains, so Prob1E's nested
// fixpoint needs many rounds), sometimes anywhere; some states absorbing.
Model random_model(std::mt19937& rng, std::uint32_t states) {
  std::uniform_int_distribution<std::uint32_t> n_choices(1, 3), n_succ(1, 3);
  std::uniform_real_distribution<double> coin(0.0, 1.0);
  ModelBuilder b;
  for (std::uint32_t s = 0; s < states; ++s) {
    b.add_state();
    const bool absorbing = coin(rng) < 0.05;
    const std::uint32_t k = absorbing ? 1 : n_choices(rng);
    for (std::uint32_t c = 0; c < k; ++c) {
      b.add_choice();
      if (absorbing) {
        b.add_transition(s, 1.0);
        continue;
      }
      std::vector<std::uint32_t> succ;
      const std::uint32_t m = n_succ(rng);
      for (std::uint32_t i = 0; i < m; ++i) {
        std::uint32_t t;
        if (coin(rng) < 0.1) {
          t = std::uniform_int_distribution<std::uint32_t>(0, states - 1)(rng);
        } else {
          const std::uint32_t lo = s >= 3 ? s - 3 : 0;
          t = std::uniform_int_distribution<std::uint32_t>(lo, std::min(states - 1, s + 2))(rng);
        }
        bool seen = false;
        for (auto x : succ) seen = seen || x == t;
        if (!seen) succ.push_back(t);
      }
      for (auto t : succ) b.add_transition(t, 1.0 / static_cast<double>(succ.size()));
    }
  }
  return b.finish();
}

BitSet random_set(std::mt19937& rng, std::size_t n, double p) {
  std::uniform_real_distribution<double> coin(0.0, 1.0);
  BitSet b(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (coin(rng) < p) b.set(i);
  }
  return b;
}

struct Naive {
  const Model& m;
  const BitSet* avoid;
  const BitSet& target;
  [[nodiscard]] bool passable(std::size_t s) const { return !target.test(s) && (avoid == nullptr || !avoid->test(s)); }
  template <class F>
  [[nodiscard]] bool any_choice(std::size_t s, F&& f) const {
    for (auto c = m.group_start()[s]; c < m.group_start()[s + 1]; ++c) {
      if (f(c)) return true;
    }
    return false;
  }
  template <class F>
  [[nodiscard]] bool all_succ(std::uint32_t c, F&& f) const {
    for (auto j = m.row_start()[c]; j < m.row_start()[c + 1]; ++j) {
      if (!f(m.columns()[j])) return false;
    }
    return true;
  }
  template <class F>
  [[nodiscard]] bool any_succ(std::uint32_t c, F&& f) const {
    return !all_succ(c, [&](std::uint32_t t) { return !f(t); });
  }
  // Least fixpoint of Y = target ∪ {s passable : step(s, Y)}, by rescanning all states.
  template <class Step>
  [[nodiscard]] std::vector<bool> least(Step&& step) const {
    std::vector<bool> y(m.state_count());
    for (std::size_t s = 0; s < y.size(); ++s) y[s] = target.test(s);
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t s = 0; s < y.size(); ++s) {
        if (!y[s] && passable(s) && step(s, y)) y[s] = changed = true;
      }
    }
    return y;
  }
  // Pmax > 0: some choice has a successor in Y.
  [[nodiscard]] std::vector<bool> positive_max() const {
    return least([&](std::size_t s, const std::vector<bool>& y) {
      return any_choice(s, [&](std::uint32_t c) { return any_succ(c, [&](std::uint32_t t) { return y[t]; }); });
    });
  }
  // Pmin > 0: every choice has a successor in Y.
  [[nodiscard]] std::vector<bool> positive_min() const {
    return least([&](std::size_t s, const std::vector<bool>& y) {
      return !any_choice(s, [&](std::uint32_t c) { return !any_succ(c, [&](std::uint32_t t) { return y[t]; }); });
    });
  }
  // Pmax = 1: greatest fixpoint over U of (least fixpoint over V of: a choice with all successors in U and
  // one in V), starting from all states.
  [[nodiscard]] std::vector<bool> one_max(const BitSet* allowed) const {
    std::vector<bool> u(m.state_count(), true);
    for (;;) {
      const auto v = least([&](std::size_t s, const std::vector<bool>& y) {
        return any_choice(s, [&](std::uint32_t c) {
          return (allowed == nullptr || allowed->test(c)) && all_succ(c, [&](std::uint32_t t) { return u[t]; }) &&
                 any_succ(c, [&](std::uint32_t t) { return y[t]; });
        });
      });
      if (v == u) return u;
      u = v;
    }
  }
};

void expect_same(const BitSet& got, const std::vector<bool>& want, const char* what, int round) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t s = 0; s < want.size(); ++s) {
    ASSERT_EQ(got.test(s), want[s]) << what << ", model " << round << ", state " << s;
  }
}

}  // namespace

class GraphAnalysis : public ::testing::TestWithParam<std::size_t> {};

// Parameter: the size from which prob1e uses its decremental search (0: always; huge: never).
TEST_P(GraphAnalysis, AgreesWithTheFixpointDefinitionsOnRandomMdps) {
  std::mt19937 rng(20261215);
  GraphScratch scratch;  // reused across models of different sizes, as the solver does
  scratch.decremental_prob1e_from = GetParam();
  for (int round = 0; round < 300; ++round) {
    const auto n = std::uniform_int_distribution<std::uint32_t>(2, 250)(rng);
    const Model m = random_model(rng, n);
    const BitSet target = random_set(rng, n, 0.04);
    const BitSet avoid_set = random_set(rng, n, 0.05);
    const BitSet* avoid = round % 2 == 0 ? nullptr : &avoid_set;
    const BitSet allowed = random_set(rng, m.choice_count(), 0.8);
    const Naive naive{m, avoid, target};
    scratch.forget();

    auto flip = [](std::vector<bool> v) {
      v.flip();
      return v;
    };
    BitSet out;
    prob0a(m, avoid, target, out, scratch);
    expect_same(out, flip(naive.positive_max()), "prob0a", round);
    BitSet zero_min;
    prob0e(m, avoid, target, zero_min, scratch);
    const auto want_zero_min = flip(naive.positive_min());
    expect_same(zero_min, want_zero_min, "prob0e", round);
    prob1e(m, avoid, target, out, scratch);
    expect_same(out, naive.one_max(nullptr), "prob1e", round);
    prob1e(m, avoid, target, out, scratch, &allowed);
    expect_same(out, naive.one_max(&allowed), "prob1e with allowed choices", round);
    // Pmin = 1: no path through passable states reaches a Pmin = 0 state.
    std::vector<bool> y = want_zero_min;
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t s = 0; s < n; ++s) {
        if (!y[s] && naive.passable(s) && naive.any_choice(s, [&](std::uint32_t c) {
              return naive.any_succ(c, [&](std::uint32_t t) { return y[t]; });
            })) {
          y[s] = changed = true;
        }
      }
    }
    prob1a(m, avoid, target, zero_min, out, scratch);
    expect_same(out, flip(y), "prob1a", round);
  }
}

INSTANTIATE_TEST_SUITE_P(Prob1E, GraphAnalysis,
                         ::testing::Values(std::size_t{0}, std::numeric_limits<std::size_t>::max()),
                         [](const auto& param_info) {
                           return param_info.param == 0 ? std::string("decremental") : std::string("rounds");
                         });

// Models of 12,000 states: the searches' worklists pass the size from which their handled prefix is
// dropped (graph.cpp's Worklist), many times over, and put their dense levels in index order (a level that
// lost its states there fails this test); the sets are still the fixpoints'.
TEST(GraphAnalysis, LargeModelsAgreeWithTheFixpointDefinitions) {
  std::mt19937 rng(20261224);
  GraphScratch scratch;
  scratch.decremental_prob1e_from = std::numeric_limits<std::size_t>::max();  // Prob1E's rounds: backward_reach
  for (int round = 0; round < 2; ++round) {
    const std::uint32_t n = 12000;
    const Model m = random_model(rng, n);
    const BitSet target = random_set(rng, n, 0.002);
    const BitSet avoid_set = random_set(rng, n, 0.01);
    const BitSet* avoid = round == 0 ? nullptr : &avoid_set;
    const Naive naive{m, avoid, target};
    scratch.forget();
    auto flip = [](std::vector<bool> v) {
      v.flip();
      return v;
    };
    BitSet out, zero_min;
    prob0a(m, avoid, target, out, scratch);
    expect_same(out, flip(naive.positive_max()), "prob0a", round);
    prob0e(m, avoid, target, zero_min, scratch);
    expect_same(zero_min, flip(naive.positive_min()), "prob0e", round);
    prob1e(m, avoid, target, out, scratch);
    expect_same(out, naive.one_max(nullptr), "prob1e", round);
  }
}

// Where every state reaches the target, Prob1E is every state whatever the choices (none can leave); the
// decremental search stops there. Here a choice of s1 only loops, and s0 reaches the target only half the
// time without passing s1: with s1's way back to s0 refused (an allowed-choices set), only the target is
// left, found by the search itself.
TEST(GraphAnalysis, Prob1eOfAModelWhoseStatesAllReachTheTarget) {
  ModelBuilder b;
  b.add_state();  // s0 -> s1 or the target, half each
  b.add_choice();
  b.add_transition(1, 0.5);
  b.add_transition(2, 0.5);
  b.add_state();  // s1: back to s0, or loop
  b.add_choice();
  b.add_transition(0, 1.0);
  b.add_choice();
  b.add_transition(1, 1.0);
  b.add_state();  // s2: the target
  b.add_choice();
  b.add_transition(2, 1.0);
  const Model m = b.finish();
  BitSet target(3);
  target.set(2);
  GraphScratch scratch;
  scratch.decremental_prob1e_from = 0;
  BitSet out;
  prob1e(m, nullptr, target, out, scratch);
  EXPECT_EQ(out.count(), 3u);
  BitSet allowed(m.choice_count(), true);
  allowed.reset(1);  // s1 may only loop
  prob1e(m, nullptr, target, out, scratch, &allowed);
  EXPECT_TRUE(!out.test(0) && !out.test(1) && out.test(2));
}
