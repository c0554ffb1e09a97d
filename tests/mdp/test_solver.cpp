// Solver: closed forms, Haddad–Monmege, end components, rewards against hand-computed values, random
// MDPs against brute force over all memoryless policies, sound bounds against exact values, policies.
#include <carepath/mdp/graph.hpp>
#include <carepath/mdp/prism_language.hpp>
#include <carepath/mdp/solver.hpp>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include <cmath>
#include <random>

using namespace carepath::mdp;

namespace {

// Haddad–Monmege: states 0..2N, start N; from N to N-1 with 0.7, else N+1; from any other inner state one
// step outward with 1/2, else back to N; 0 is the target, 2N a trap. The value is 0.7 for every N.
Model haddad_monmege(std::uint32_t n) {
  ModelBuilder b;
  for (std::uint32_t s = 0; s <= 2 * n; ++s) {
    b.add_state();
    b.add_choice();
    if (s == 0 || s == 2 * n) {
      b.add_transition(s, 1.0);
    } else if (s == n) {
      b.add_transition(n - 1, 0.7);
      b.add_transition(n + 1, 0.3);
    } else {
      b.add_transition(s < n ? s - 1 : s + 1, 0.5);
      b.add_transition(n, 0.5);
    }
  }
  b.set_initial_state(n);
  return b.finish();
}

BitSet single(std::size_t n, std::size_t s) {
  BitSet b(n);
  b.set(s);
  return b;
}

struct RandomMdp {
  Model model;
  BitSet target;
  std::vector<double> reward;
};

// Random MDPs with end components: each state gets 1-3 choices of 1-3 successors drawn near it (so
// cycles and end components are common); a few states are absorbing.
RandomMdp random_mdp(std::mt19937& rng, std::uint32_t states, std::uint32_t max_choices = 3) {
  std::uniform_int_distribution<std::uint32_t> n_choices(1, max_choices), n_succ(1, 3);
  std::uniform_real_distribution<double> weight(0.05, 1.0), coin(0.0, 1.0);
  ModelBuilder b;
  RandomMdp r;
  for (std::uint32_t s = 0; s < states; ++s) {
    b.add_state();
    const bool absorbing = coin(rng) < 0.08;
    const std::uint32_t k = absorbing ? 1 : n_choices(rng);
    for (std::uint32_t c = 0; c < k; ++c) {
      b.add_choice();
      r.reward.push_back(std::floor(coin(rng) * 4.0));
      if (absorbing) {
        b.add_transition(s, 1.0);
        continue;
      }
      std::vector<std::uint32_t> succ;
      const std::uint32_t m = n_succ(rng);
      for (std::uint32_t i = 0; i < m; ++i) {
        const std::uint32_t span = std::min<std::uint32_t>(states, 6);
        std::uniform_int_distribution<std::int64_t> off(-static_cast<std::int64_t>(span), span);
        const auto t = static_cast<std::uint32_t>((static_cast<std::int64_t>(s) + off(rng) + 10 * states) % states);
        if (std::find(succ.begin(), succ.end(), t) == succ.end()) succ.push_back(t);
      }
      std::vector<double> w;
      double total = 0;
      for (std::size_t i = 0; i < succ.size(); ++i) {
        w.push_back(weight(rng));
        total += w.back();
      }
      double used = 0;
      for (std::size_t i = 0; i < succ.size(); ++i) {
        const double p = i + 1 == succ.size() ? 1.0 - used : w[i] / total;
        used += p;
        if (p > 0) b.add_transition(succ[i], p);
      }
    }
  }
  b.set_initial_state(0);
  r.model = b.finish();
  r.target = BitSet(states);
  for (std::uint32_t s = 0; s < states; ++s) {
    if (coin(rng) < 0.1) r.target.set(s);
  }
  if (r.target.none()) r.target.set(states - 1);
  return r;
}

// Reachability probabilities of the DTMC induced by a memoryless policy, by dense LU on the states that
// reach the target (graph analysis done here, independently of the solver).
std::vector<double> dtmc_reachability(const Model& m, const std::vector<std::uint32_t>& policy, const BitSet& target) {
  const std::size_t n = m.state_count();
  std::vector<std::vector<std::pair<std::uint32_t, double>>> succ(n);
  for (std::size_t s = 0; s < n; ++s) {
    const std::uint32_t c = m.group_start()[s] + policy[s];
    for (std::uint32_t j = m.row_start()[c]; j < m.row_start()[c + 1]; ++j)
      succ[s].emplace_back(m.columns()[j], m.values()[j]);
  }
  std::vector<bool> reaches(n, false);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t s = 0; s < n; ++s) {
      if (reaches[s]) continue;
      bool r = target.test(s);
      for (auto [t, p] : succ[s]) r = r || reaches[t];
      if (r) reaches[s] = changed = true;
    }
  }
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  Eigen::VectorXd b = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  for (std::size_t s = 0; s < n; ++s) {
    const auto i = static_cast<Eigen::Index>(s);
    if (target.test(s)) {
      b(i) = 1.0;
    } else if (reaches[s]) {
      for (auto [t, p] : succ[s]) a(i, static_cast<Eigen::Index>(t)) -= p;
    }
  }
  const Eigen::VectorXd x = a.fullPivLu().solve(b);
  return std::vector<double>(x.data(), x.data() + x.size());
}

// Pmax and Pmin per state by enumerating every memoryless deterministic policy (small models only).
std::pair<std::vector<double>, std::vector<double>> brute_force_optimum(const Model& m, const BitSet& target) {
  const auto n = static_cast<std::uint32_t>(m.state_count());
  std::vector<std::uint32_t> policy(n, 0);
  std::vector<double> best_max(n, 0.0), best_min(n, 1.0);
  for (;;) {
    const auto x = dtmc_reachability(m, policy, target);
    for (std::uint32_t s = 0; s < n; ++s) {
      best_max[s] = std::max(best_max[s], x[s]);
      best_min[s] = std::min(best_min[s], x[s]);
    }
    std::uint32_t s = 0;
    while (s < n) {
      const std::uint32_t k = m.group_start()[s + 1] - m.group_start()[s];
      if (++policy[s] < k) break;
      policy[s] = 0;
      ++s;
    }
    if (s == n) return {best_max, best_min};
  }
}

// A model from nested lists: per state, per choice, its (target, probability) transitions.
using Transitions = std::vector<std::pair<StateIndex, double>>;
Model model_of(const std::vector<std::vector<Transitions>>& states, StateIndex initial = 0) {
  ModelBuilder b;
  for (const auto& choices : states) {
    b.add_state();
    for (const auto& transitions : choices) {
      b.add_choice();
      for (const auto& [target, p] : transitions) b.add_transition(target, p);
    }
  }
  b.set_initial_state(initial);
  return b.finish();
}

}  // namespace

TEST(Solver, SelfLoopIsDividedOutExactly) {
  // s0 --0.9--> goal, 0.07 --> s0, 0.03 --> fail: value 0.9 / 0.93 exactly in one pass.
  ModelBuilder b;
  b.add_state();
  b.add_choice();
  b.add_transition(1, 0.9);
  b.add_transition(0, 0.07);
  b.add_transition(2, 0.03);
  for (int s = 1; s <= 2; ++s) {
    b.add_state();
    b.add_choice();
    b.add_transition(static_cast<StateIndex>(s), 1.0);
  }
  const Model m = b.finish();
  Solver solver;
  const Result r = solver.reachability(m, nullptr, single(3, 1), Objective::kMaximize);
  EXPECT_DOUBLE_EQ(r.value, 0.9 / 0.93);
  EXPECT_EQ(r.guarantee, Guarantee::kDirect);
  EXPECT_EQ(r.iterations, 0u);
  EXPECT_NE(r.methods & kUsedClosedForm, 0u);
}

class HaddadMonmege : public ::testing::TestWithParam<std::uint32_t> {};
TEST_P(HaddadMonmege, SoundModeBoundsContainPointSeven) {
  const Model m = haddad_monmege(GetParam());
  Solver solver;
  SolverOptions options;
  options.sound = true;
  options.epsilon = 1e-6;
  options.max_iterations = 20000;
  const Result r = solver.reachability(m, nullptr, single(m.state_count(), 0), Objective::kMaximize, options);
  EXPECT_EQ(r.guarantee, Guarantee::kSoundBounds);
  EXPECT_LE(r.lower, 0.7);
  EXPECT_GE(r.upper, 0.7);
  if (GetParam() <= 20) {
    // LU, widened by its residual times the expected steps before leaving (about 2^20): tight.
    EXPECT_NEAR(r.value, 0.7, 1e-6);
    EXPECT_LE(r.upper - r.lower, 1e-6);
    EXPECT_NE(r.methods & kUsedLinearSolve, 0u) << method_names(r.methods);
  } else {
    // About 2^100 steps to leave: that bound says nothing, so interval iteration runs, and cannot finish.
    EXPECT_EQ(r.status, SolveStatus::kIterationCap);
    EXPECT_NE(r.methods & kUsedIntervalIteration, 0u) << method_names(r.methods);
  }
  // Outside sound mode LU's value stands, as exact but for rounding.
  const Result point = solver.reachability(m, nullptr, single(m.state_count(), 0), Objective::kMaximize);
  EXPECT_EQ(point.guarantee, Guarantee::kDirect);
  EXPECT_NEAR(point.value, 0.7, 1e-12);
}
INSTANTIATE_TEST_SUITE_P(N, HaddadMonmege, ::testing::Values(20u, 100u));

// Expected total reward on Haddad–Monmege's chain with reward r on the middle state's move only: each visit
// to the middle leaves for good with 2^-(N-1) (N - 1 steps in a row away from it), so the value there is
// r 2^(N-1). With r = 1e-23 every iterate moves by less than its rounding in a sweep: an upper guess a
// little above the lower iterate (about 1e-6) passes a sweep that raises no state by more than 4 ulps, and
// sound mode returned [2e-19, 1e-6] for 6.3e6 until guesses were certified by outward-rounded sweeps
// (certify_upper_guess), which never settle on this chain.
TEST(HaddadMonmegeIteration, SoundRewardBoundsHoldWhereIteratesMoveBelowTheirRounding) {
  const std::uint32_t n = 100;
  Model m = haddad_monmege(n);
  BitSet ends(m.state_count());
  ends.set(0);
  ends.set(2 * n);
  for (const double r : {1e-23, 1e-3, 1.0}) {
    std::vector<double> reward(m.choice_count(), 0.0);
    reward[n] = r;
    const RewardStructure structure{"r", reward};
    const double exact = r * std::ldexp(1.0, static_cast<int>(n) - 1);
    Solver solver;
    SolverOptions options;
    options.sound = true;
    options.max_iterations = 20000;
    for (const Objective objective : {Objective::kMinimize, Objective::kMaximize}) {
      const Result bounds = solver.total_reward(m, structure, ends, objective, options);
      EXPECT_EQ(bounds.guarantee, Guarantee::kSoundBounds) << r;
      EXPECT_LE(bounds.lower, exact) << r;
      EXPECT_GE(bounds.upper, exact) << r << ": " << method_names(bounds.methods);
    }
    // Outside sound mode LU's value stands.
    EXPECT_NEAR(solver.total_reward(m, structure, ends, Objective::kMinimize).value, exact, 1e-9 * exact) << r;
  }
}

TEST(HaddadMonmegeIteration, IntervalIterationAloneCannotFinishAndSaysSo) {
  // Forced interval iteration with a small cap: both bounds move by about 2^-N a sweep.
  const Model m = haddad_monmege(100);
  Solver solver;
  SolverOptions options;
  options.method = Method::kIntervalIteration;
  options.max_iterations = 2000;
  const Result r = solver.reachability(m, nullptr, single(m.state_count(), 0), Objective::kMaximize, options);
  EXPECT_EQ(r.status, SolveStatus::kIterationCap);
  // The bounds so far still hold; the status says they did not meet.
  EXPECT_EQ(r.guarantee, Guarantee::kSoundBounds);
  EXPECT_LE(r.lower_values[m.initial_state()], 0.7);
  EXPECT_GE(r.upper_values[m.initial_state()], 0.7);
}

TEST(Solver, MaxWithEndComponentNeedsCollapsing) {
  // s0 <-> s1 (an end component), s1 can exit to goal with 0.5 / fail with 0.5. Pmax = 0.5; the naive upper
  // iteration would stay at 1 forever.
  // s1's choices: back to s0, or exit.
  const Model m = model_of({{{{1, 1.0}}}, {{{0, 1.0}}, {{2, 0.5}, {3, 0.5}}}, {{{2, 1.0}}}, {{{3, 1.0}}}});
  Solver solver;
  for (Method method : {Method::kAuto, Method::kExact, Method::kIntervalIteration, Method::kValueIteration}) {
    SolverOptions options;
    options.method = method;
    options.produce_policy = true;
    const Result r = solver.reachability(m, nullptr, single(4, 2), Objective::kMaximize, options);
    EXPECT_NEAR(r.value, 0.5, 1e-6) << method_names(r.methods);
    EXPECT_EQ(r.status, SolveStatus::kConverged);
    ASSERT_EQ(r.policy.size(), 4u);
    EXPECT_EQ(r.policy[0], 0u);
    EXPECT_EQ(r.policy[1], 1u);  // the exit; looping forever would give 0
  }
  const Result rmin = solver.reachability(m, nullptr, single(4, 2), Objective::kMinimize);
  EXPECT_EQ(rmin.value, 0.0);  // min loops forever
}

TEST(Solver, UntilTreatsAvoidStatesAsFailures) {
  // s0 -> a (0.4), b (0.6); a -> goal. Pmax(!a U goal) = 0 via a; with s0 -> goal directly 0.6.
  const Model m = model_of({{{{1, 0.4}, {2, 0.6}}}, {{{2, 1.0}}}, {{{2, 1.0}}}});
  Solver solver;
  BitSet avoid = single(3, 1);
  EXPECT_DOUBLE_EQ(solver.reachability(m, &avoid, single(3, 2), Objective::kMaximize).value, 0.6);
  EXPECT_DOUBLE_EQ(solver.reachability(m, nullptr, single(3, 2), Objective::kMaximize).value, 1.0);
}

TEST(Solver, RewardsFollowPrismSemantics) {
  // s0: "a" (reward 1) -> s1; "b" (reward 5) -> goal. s1 (reward 2) -> goal 0.5, s1 0.5.
  // Rmin = min(1 + 2/0.5, 5) = 5; Rmax = max(5, 5) = 5 with a: 1 + 4 = 5. Use 3 for b: Rmin = 3, Rmax = 5.
  const Model m = model_of({{{{1, 1.0}}, {{2, 1.0}}}, {{{2, 0.5}, {1, 0.5}}}, {{{2, 1.0}}}});  // s0: a, b
  const RewardStructure reward{"r", {1.0, 3.0, 2.0, 0.0}};
  Solver solver;
  EXPECT_DOUBLE_EQ(solver.total_reward(m, reward, single(3, 2), Objective::kMinimize).value, 3.0);
  EXPECT_DOUBLE_EQ(solver.total_reward(m, reward, single(3, 2), Objective::kMaximize).value, 5.0);
  // Target unreachable with probability 1 from a state -> infinite.
  const Result inf = solver.total_reward(m, reward, single(3, 1), Objective::kMaximize);
  EXPECT_TRUE(std::isinf(inf.value));
}

TEST(Solver, RminCollapsesZeroRewardEndComponents) {
  // s0 <-> s1 at zero reward; s1 -> goal at reward 4; s0 -> goal at reward 7. Rmin = 4 (wander for free),
  // while the least fixpoint of plain value iteration would be 0.
  const Model m = model_of({{{{1, 1.0}}, {{2, 1.0}}}, {{{0, 1.0}}, {{2, 1.0}}}, {{{2, 1.0}}}});
  const RewardStructure reward{"r", {0.0, 7.0, 0.0, 4.0, 0.0}};
  Solver solver;
  for (Method method : {Method::kAuto, Method::kValueIteration, Method::kIntervalIteration}) {
    SolverOptions options;
    options.method = method;
    EXPECT_NEAR(solver.total_reward(m, reward, single(3, 2), Objective::kMinimize, options).value, 4.0, 1e-6)
        << static_cast<int>(method);
  }
  // Iterated under kAuto (above exact_scc_limit): planned in place with a greedy policy's start, the end
  // component found while its equations are built, then planned again, collapsed and in exits-first order.
  SolverOptions iterated;
  iterated.exact_scc_limit = 0;
  for (bool sound : {false, true}) {
    iterated.sound = sound;
    const Result r = solver.total_reward(m, reward, single(3, 2), Objective::kMinimize, iterated);
    EXPECT_NEAR(r.value, 4.0, 1e-6) << "sound " << sound;
    EXPECT_NEAR(r.values[1], 4.0, 1e-6) << "sound " << sound;
  }
}

// A ring of 70,000 states, one SCC above the size where build_normalized splits the equations between two
// threads (Workspace::kParallelBuildFrom): move on (0.9 on, 0.05 to the goal, 0.05 to a trap; reward 1) or
// back (0.8 back, 0.16 goal, 0.04 trap; reward 3). Every fifth state has the move on twice and every third
// splits its way back's trap mass between two traps: the states' counts of choices and transitions differ,
// their values do not. By symmetry every ring state has the same value: Pmin = 0.05 / 0.1 = 0.5,
// Pmax = 0.16 / 0.2 = 0.8, Rmin of the goal or a trap = 1 / 0.1 = 10, Rmax = 3 / 0.2 = 15. Two variants:
// kFreeMove adds a move on at no reward (an end component of zero reward, the candidates the build gathers
// for Rmin; Pmin 0 and Rmax infinite, decided by graph analysis; Pmax and Rmin as without it); kHallway makes
// every fourth state a hallway with no way out and no reward (1.0 on, or 1.0 back), so that the exits-first
// order of sound Rmin differs from the order the split was counted in — no closed form there. One thread and two
// give the same equations, so the same values and iterations, bit for bit.
TEST(Solver, TwoThreadsBuildTheSameEquationsOfALargeScc) {
  constexpr StateIndex kRing = 70000, kGoal = kRing, kTrap = kRing + 1, kOtherTrap = kRing + 2;
  enum Variant { kPlain, kFreeMove, kHallway };
  for (Variant variant : {kPlain, kFreeMove, kHallway}) {
    ModelBuilder b;
    std::vector<double> per_choice;
    for (StateIndex s = 0; s < kRing; ++s) {
      b.add_state();
      const StateIndex on = (s + 1) % kRing, back = (s + kRing - 1) % kRing;
      if (variant == kHallway && s % 4 == 1) {
        b.add_choice();
        b.add_transition(on, 1.0);
        b.add_choice();
        b.add_transition(back, 1.0);
        per_choice.insert(per_choice.end(), {0.0, 0.0});
        continue;
      }
      for (int copy = 0; copy < (s % 5 == 0 ? 2 : 1); ++copy) {
        b.add_choice();
        b.add_transition(on, 0.9);
        b.add_transition(kGoal, 0.05);
        b.add_transition(kTrap, 0.05);
        per_choice.push_back(1.0);
      }
      b.add_choice();
      b.add_transition(back, 0.8);
      b.add_transition(kGoal, 0.16);
      if (s % 3 == 0) {
        b.add_transition(kTrap, 0.02);
        b.add_transition(kOtherTrap, 0.02);
      } else {
        b.add_transition(kTrap, 0.04);
      }
      per_choice.push_back(3.0);
      if (variant == kFreeMove) {
        b.add_choice();
        b.add_transition(on, 1.0);
        per_choice.push_back(0.0);
      }
    }
    for (StateIndex s : {kGoal, kTrap, kOtherTrap}) {
      b.add_state();
      b.add_choice();
      b.add_transition(s, 1.0);
      per_choice.push_back(0.0);
    }
    b.set_initial_state(0);
    const Model m = b.finish();
    const RewardStructure reward{"r", per_choice};
    BitSet goal(m.state_count(), false), absorbing(m.state_count(), false);
    goal.set(kGoal);
    for (StateIndex s : {kGoal, kTrap, kOtherTrap}) absorbing.set(s);
    struct Query {
      const char* name;
      bool reward;
      Objective objective;
      double value;  // the closed form, where there is one
    };
    std::vector<Query> queries{{"Pmax", false, Objective::kMaximize, 0.8}, {"Rmin", true, Objective::kMinimize, 10.0}};
    if (variant != kFreeMove) {
      queries.push_back({"Pmin", false, Objective::kMinimize, 0.5});
      queries.push_back({"Rmax", true, Objective::kMaximize, 15.0});
    }
    Solver one, two;
    for (bool sound : {false, true}) {
      for (const Query& q : queries) {
        SolverOptions options;
        options.sound = sound;
        auto solve = [&](Solver& solver, unsigned threads) {
          options.threads = threads;
          return q.reward ? solver.total_reward(m, reward, absorbing, q.objective, options)
                          : solver.reachability(m, nullptr, goal, q.objective, options);
        };
        const Result a = solve(one, 1), c = solve(two, 2);
        const std::string what = std::string(q.name) + (sound ? " sound" : "") + " variant " + std::to_string(variant);
        EXPECT_EQ(a.status, SolveStatus::kConverged) << what;
        EXPECT_EQ(c.status, SolveStatus::kConverged) << what;
        EXPECT_EQ(a.values, c.values) << what;
        EXPECT_EQ(a.lower_values, c.lower_values) << what;
        EXPECT_EQ(a.upper_values, c.upper_values) << what;
        EXPECT_EQ(a.iterations, c.iterations) << what;
        EXPECT_GT(c.iterations, 0u) << what;  // iterated, not decided by graph analysis
        if (variant == kHallway) continue;
        EXPECT_NEAR(c.value, q.value, 1e-4 * q.value) << what;
        EXPECT_NEAR(c.values[kRing / 2], q.value, 1e-4 * q.value) << what;
        if (sound) {
          EXPECT_LE(c.lower, q.value * (1 + 1e-12)) << what;
          EXPECT_GE(c.upper, q.value * (1 - 1e-12)) << what;
        }
      }
    }
  }
}

TEST(RandomMdps, ExactEqualsBruteForceOverMemorylessPolicies) {
  std::mt19937 rng(20221);
  Solver solver;
  SolverOptions exact;
  exact.method = Method::kExact;
  exact.produce_policy = true;
  for (int trial = 0; trial < 150; ++trial) {
    const std::uint32_t n = 2 + static_cast<std::uint32_t>(trial % 6);
    const RandomMdp r = random_mdp(rng, n, 2);
    const Model& m = r.model;
    const auto [best_max, best_min] = brute_force_optimum(m, r.target);
    const Result rmax = solver.reachability(m, nullptr, r.target, Objective::kMaximize, exact);
    const Result rmin = solver.reachability(m, nullptr, r.target, Objective::kMinimize, exact);
    for (std::uint32_t s = 0; s < n; ++s) {
      EXPECT_NEAR(rmax.values[s], best_max[s], 1e-12) << "trial " << trial << " state " << s;
      EXPECT_NEAR(rmin.values[s], best_min[s], 1e-12) << "trial " << trial << " state " << s;
    }
    // The returned policy achieves the optimum.
    const auto achieved = dtmc_reachability(m, rmax.policy, r.target);
    for (std::uint32_t s = 0; s < n; ++s) EXPECT_NEAR(achieved[s], best_max[s], 1e-12) << "trial " << trial;
    const auto achieved_min = dtmc_reachability(m, rmin.policy, r.target);
    for (std::uint32_t s = 0; s < n; ++s) EXPECT_NEAR(achieved_min[s], best_min[s], 1e-12) << "trial " << trial;
  }
}

// Policy iteration that switches one state per round: a chain 0..12 where each state may take its exit
// (target with q_i = 0.5 - 0.01 i, else a trap) or move on (to i + 1 with 0.98, back to 0 with 0.02), and
// only the last exit (0.99) is worth the walk. From the exits-only start, plain rounds would switch the
// states from the end one at a time; after eight rounds the solver sweeps ahead. The values must still be
// the exact optimum (against all 4096 policies) and the policy must achieve it.
TEST(Solver, PolicyIterationSweepingAheadStaysExact) {
  constexpr StateIndex kChain = 13, kTarget = kChain, kTrap = kChain + 1;
  ModelBuilder b;
  for (StateIndex i = 0; i < kChain; ++i) {
    b.add_state();
    b.add_choice();  // exit
    const double q = i + 1 == kChain ? 0.99 : 0.5 - 0.01 * i;
    b.add_transition(kTarget, q);
    b.add_transition(kTrap, 1.0 - q);
    if (i + 1 < kChain) {
      b.add_choice();  // move on
      b.add_transition(i + 1, 0.98);
      b.add_transition(0, 0.02);
    }
  }
  for (StateIndex s : {kTarget, kTrap}) {
    b.add_state();
    b.add_choice();
    b.add_transition(s, 1.0);
  }
  const Model m = b.finish();
  BitSet target(m.state_count());
  target.set(kTarget);
  const auto [best_max, best_min] = brute_force_optimum(m, target);
  Solver solver;
  SolverOptions o;
  o.produce_policy = true;
  const Result r = solver.reachability(m, nullptr, target, Objective::kMaximize, o);
  EXPECT_NE(r.methods & kUsedPolicyIteration, 0u);
  EXPECT_EQ(r.methods & (kUsedGaussSeidel | kUsedIntervalIteration), 0u);
  EXPECT_EQ(r.guarantee, Guarantee::kDirect);
  for (StateIndex s = 0; s < kChain; ++s) EXPECT_NEAR(r.values[s], best_max[s], 1e-12) << "state " << s;
  const auto achieved = dtmc_reachability(m, r.policy, target);
  for (StateIndex s = 0; s < kChain; ++s) EXPECT_NEAR(achieved[s], best_max[s], 1e-12) << "state " << s;
  EXPECT_EQ(r.policy[0], 1u);  // moving on from the start pays
  // The sweeps ahead count as sweeps, and their time as sweep time (ns per nonzero per sweep needs both).
  EXPECT_GT(r.nonzero_sweeps, 0u);
  EXPECT_GT(r.sweep_seconds, 0.0);
  EXPECT_LE(r.sweep_seconds, r.solve_seconds);
  const Result rmin = solver.reachability(m, nullptr, target, Objective::kMinimize, o);
  for (StateIndex s = 0; s < kChain; ++s) EXPECT_NEAR(rmin.values[s], best_min[s], 1e-12) << "state " << s;
}

// Policy iteration on one SCC of 1,101 states whose optimal policy's chain falls apart into blocks: a ring
// of 500 states (larger than the elimination takes whole), 50 alone, and 250 pairs — evaluated block by
// block. Closed forms (every step costs 1, "reset" back to state 0 never pays): around the ring, state i
// reaches its exit after (500 - i) + (1 - q) V_0 + q V_after steps, so V_0 = 500 / q + V_after; a state
// alone adds 1; a pair (even e -> odd o; o on with q, else back to e) adds 2 / q.
TEST(Solver, PolicyIterationEvaluatesAChainBlockByBlock) {
  constexpr StateIndex kRing = 500, kAlone = 50, kPairs = 250;
  constexpr StateIndex kStates = kRing + kAlone + 2 * kPairs, kGoal = kStates;
  constexpr double q = 0.25;
  ModelBuilder b;
  std::vector<double> reward;
  auto choice = [&](std::initializer_list<std::pair<StateIndex, double>> transitions) {
    b.add_choice();
    for (const auto& [t, p] : transitions) b.add_transition(t, p);
    reward.push_back(1.0);
  };
  for (StateIndex i = 0; i < kStates; ++i) {
    b.add_state();
    const StateIndex next = i + 1;  // kGoal after the last
    if (i + 1 < kRing)
      choice({{next, 1.0}});
    else if (i + 1 == kRing)
      choice({{next, q}, {0, 1.0 - q}});
    else if (i < kRing + kAlone || (i - kRing - kAlone) % 2 == 0)
      choice({{next, 1.0}});
    else
      choice({{next, q}, {i - 1, 1.0 - q}});
    if (i != 0) choice({{0, 1.0}});  // reset: makes the whole an SCC
  }
  b.add_state();
  choice({{kGoal, 1.0}});
  reward.back() = 0.0;
  Model m = b.finish();
  m.add_reward(RewardStructure{"steps", reward});
  std::vector<double> expected(kStates + 1, 0.0);
  for (StateIndex p = kPairs; p-- > 0;) {
    const StateIndex e = kRing + kAlone + 2 * p;
    const double after = expected[e + 2];
    expected[e] = after + 2.0 / q;
    expected[e + 1] = after + (2.0 - q) / q;
  }
  for (StateIndex i = kRing + kAlone; i-- > kRing;) expected[i] = expected[i + 1] + 1.0;
  expected[0] = kRing / q + expected[kRing];
  for (StateIndex i = 1; i < kRing; ++i) expected[i] = (kRing - i) + (1.0 - q) * expected[0] + q * expected[kRing];
  BitSet goal(m.state_count());
  goal.set(kGoal);
  Solver solver;
  SolverOptions o;
  o.produce_policy = true;
  const Result r = solver.total_reward(m, *m.reward("steps"), goal, Objective::kMinimize, o);
  EXPECT_NE(r.methods & kUsedPolicyIteration, 0u);
  EXPECT_EQ(r.guarantee, Guarantee::kDirect);
  for (StateIndex s = 0; s <= kStates; ++s) {
    ASSERT_NEAR(r.values[s], expected[s], 1e-12 * expected[s]) << "state " << s;
    if (s < kStates) {
      EXPECT_EQ(r.policy[s], 0u) << "state " << s;  // never reset
    }
  }
}

// The iterative methods' values and policies against the same brute force: Gauss–Seidel and interval
// iteration (Pmin's SCCs are iterated on equations built straight from the model, Pmax's after collapsing
// end components; the policy is read greedily from the iterate).
// Both builds of the sweeps run on every model: with fused multiply-adds (where the CPU has them) and without.
TEST(RandomMdps, IterativeMethodsReachTheOptimumAndTheirPoliciesAchieveIt) {
  std::mt19937 rng(20261215);
  Solver solver;
  for (Method method : {Method::kValueIteration, Method::kIntervalIteration}) {
    for (int trial = 0; trial < 150; ++trial) {
      const std::uint32_t n = 2 + static_cast<std::uint32_t>(trial % 6);
      const RandomMdp r = random_mdp(rng, n, 2);
      const Model& m = r.model;
      const auto [best_max, best_min] = brute_force_optimum(m, r.target);
      for (bool fused : {true, false}) {
        SolverOptions options;
        options.method = method;
        options.epsilon = 1e-10;
        options.produce_policy = true;
        options.fused_multiply_add = fused;
        const Result rmax = solver.reachability(m, nullptr, r.target, Objective::kMaximize, options);
        const Result rmin = solver.reachability(m, nullptr, r.target, Objective::kMinimize, options);
        ASSERT_EQ(rmax.status, SolveStatus::kConverged) << trial;
        ASSERT_EQ(rmin.status, SolveStatus::kConverged) << trial;
        const auto achieved_max = dtmc_reachability(m, rmax.policy, r.target);
        const auto achieved_min = dtmc_reachability(m, rmin.policy, r.target);
        for (std::uint32_t s = 0; s < n; ++s) {
          EXPECT_NEAR(rmax.values[s], best_max[s], 1e-8) << "trial " << trial << " state " << s << " fused " << fused;
          EXPECT_NEAR(rmin.values[s], best_min[s], 1e-8) << "trial " << trial << " state " << s << " fused " << fused;
          EXPECT_NEAR(achieved_max[s], best_max[s], 1e-8) << "trial " << trial << " state " << s << " fused " << fused;
          EXPECT_NEAR(achieved_min[s], best_min[s], 1e-8) << "trial " << trial << " state " << s << " fused " << fused;
        }
      }
    }
  }
}

// Under kAuto, a minimizing SCC above exact_scc_limit (0 here: every SCC of more than one state) is iterated
// from the values of the policy greedy after one sweep; the sweeps must still reach the optimum (against
// every memoryless policy) and return a policy that achieves it. Maximizing SCCs never take that start.
TEST(RandomMdps, GaussSeidelFromAGreedyPolicysValuesReachesTheMinimum) {
  std::mt19937 rng(20261224);
  Solver solver;
  int started_from_a_policy = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const std::uint32_t n = 3 + static_cast<std::uint32_t>(trial % 6);
    const RandomMdp r = random_mdp(rng, n, 3);
    const Model& m = r.model;
    const auto [best_max, best_min] = brute_force_optimum(m, r.target);
    SolverOptions options;
    options.exact_scc_limit = 0;
    options.epsilon = 1e-10;
    options.produce_policy = true;
    const Result rmin = solver.reachability(m, nullptr, r.target, Objective::kMinimize, options);
    const Result rmax = solver.reachability(m, nullptr, r.target, Objective::kMaximize, options);
    ASSERT_EQ(rmin.status, SolveStatus::kConverged) << trial;
    EXPECT_EQ(rmax.methods & kUsedPolicyEvaluation, 0u) << trial << ": " << method_names(rmax.methods);
    if ((rmin.methods & kUsedPolicyEvaluation) != 0) ++started_from_a_policy;
    const auto achieved_min = dtmc_reachability(m, rmin.policy, r.target);
    for (std::uint32_t s = 0; s < n; ++s) {
      EXPECT_NEAR(rmin.values[s], best_min[s], 1e-8) << "trial " << trial << " state " << s;
      EXPECT_NEAR(achieved_min[s], best_min[s], 1e-8) << "trial " << trial << " state " << s;
      EXPECT_NEAR(rmax.values[s], best_max[s], 1e-8) << "trial " << trial << " state " << s;
    }
  }
  EXPECT_GE(started_from_a_policy, 5) << "too few trials had a minimizing SCC to iterate";
}

// Sound mode, the same start: a minimizing SCC above exact_scc_limit gets Gauss–Seidel's estimate from a
// greedy policy's values and bounds guessed around it, each certified by sweeps rounded outward; where that
// fails (an epsilon of 1e-15 leaves the guesses no room above the rounding), interval iteration from [0, 1].
// Either way the bounds must hold the minimum (against every memoryless policy) within the gap asked for.
TEST(RandomMdps, SoundBoundsFromAGreedyPolicysEstimateHoldTheMinimum) {
  std::mt19937 rng(20261225);
  Solver solver;
  int certified = 0, fell_back = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const std::uint32_t n = 3 + static_cast<std::uint32_t>(trial % 6);
    const RandomMdp r = random_mdp(rng, n, 3);
    const auto best_min = brute_force_optimum(r.model, r.target).second;
    SolverOptions options;
    options.exact_scc_limit = 0;
    options.sound = true;
    options.epsilon = trial % 4 == 3 ? 1e-15 : 1e-8;
    const Result b = solver.reachability(r.model, nullptr, r.target, Objective::kMinimize, options);
    ASSERT_EQ(b.status, SolveStatus::kConverged) << trial;
    ASSERT_EQ(b.guarantee, Guarantee::kSoundBounds) << trial;
    if ((b.methods & kUsedCertifiedBounds) != 0) ++certified;
    if ((b.methods & kUsedPolicyEvaluation) != 0 && (b.methods & kUsedIntervalIteration) != 0) ++fell_back;
    for (std::uint32_t s = 0; s < n; ++s) {
      // The brute force's own rounding: up to 1.1e-14 below a Pmin of exactly 1 (Prob1A).
      EXPECT_LE(b.lower_values[s], best_min[s] + 1e-12) << "trial " << trial << " state " << s;
      EXPECT_GE(b.upper_values[s], best_min[s] - 1e-12) << "trial " << trial << " state " << s;
      if (options.epsilon == 1e-8) {
        EXPECT_LE(b.upper_values[s] - b.lower_values[s], 1e-8 * b.lower_values[s]) << "trial " << trial;
      }
    }
  }
  EXPECT_GE(certified, 5) << "too few trials had a minimizing SCC whose bounds were certified";
  EXPECT_GE(fell_back, 1) << "no trial fell back to interval iteration";
}

// A ring of three states, each with a move on (0.99, else target 0.005 and trap 0.005) and a worse one
// (0.98, target 0.015): Pmin = x with x = 0.005 + 0.99 x, so 1/2. From 0, Gauss–Seidel closes the gap by
// about 0.99^3 a sweep (hundreds of sweeps to 1e-10); the policy greedy after one sweep is the optimal one, whose
// exact values leave one sweep to confirm them. The same with rewards (no trap; reward 1 on the move on with
// target 0.01, 5 on the other with 0.02): Rmin = 1 / 0.01 = 100.
TEST(Solver, GaussSeidelStartsFromTheGreedyPolicysValuesInMinimizingSccs) {
  const Model ring = model_of({{{{1, 0.99}, {3, 0.005}, {4, 0.005}}, {{1, 0.98}, {3, 0.015}, {4, 0.005}}},
                               {{{2, 0.99}, {3, 0.005}, {4, 0.005}}, {{2, 0.98}, {3, 0.015}, {4, 0.005}}},
                               {{{0, 0.99}, {3, 0.005}, {4, 0.005}}, {{0, 0.98}, {3, 0.015}, {4, 0.005}}},
                               {{{3, 1.0}}},
                               {{{4, 1.0}}}});
  const Model paid = model_of({{{{1, 0.99}, {3, 0.01}}, {{1, 0.98}, {3, 0.02}}},
                               {{{2, 0.99}, {3, 0.01}}, {{2, 0.98}, {3, 0.02}}},
                               {{{0, 0.99}, {3, 0.01}}, {{0, 0.98}, {3, 0.02}}},
                               {{{3, 1.0}}}});
  const RewardStructure reward{"r", {1.0, 5.0, 1.0, 5.0, 1.0, 5.0, 0.0}};
  Solver solver;
  SolverOptions from_policy;
  from_policy.exact_scc_limit = 0;
  from_policy.epsilon = 1e-10;
  SolverOptions plain = from_policy;
  plain.method = Method::kValueIteration;
  const Result p = solver.reachability(ring, nullptr, single(5, 3), Objective::kMinimize, from_policy);
  EXPECT_NEAR(p.value, 0.5, 1e-12);
  EXPECT_NE(p.methods & kUsedPolicyEvaluation, 0u) << method_names(p.methods);
  EXPECT_LE(p.iterations, 3u);  // a sweep, the evaluation, a sweep
  const Result r = solver.total_reward(paid, reward, single(4, 3), Objective::kMinimize, from_policy);
  EXPECT_NEAR(r.value, 100.0, 1e-10);
  EXPECT_NE(r.methods & kUsedPolicyEvaluation, 0u) << method_names(r.methods);
  EXPECT_LE(r.iterations, 3u);
  // Asked for value iteration, the sweeps start from 0 and take their time.
  const Result slow = solver.reachability(ring, nullptr, single(5, 3), Objective::kMinimize, plain);
  EXPECT_NEAR(slow.value, 0.5, 1e-8);
  EXPECT_EQ(slow.methods & kUsedPolicyEvaluation, 0u) << method_names(slow.methods);
  EXPECT_GT(slow.iterations, 100u);
}

// A negative epsilon counts as 0: Gauss–Seidel stops at the first sweep that changes nothing. The chain
// 0 -> 1 (0.5) | target (0.25) | trap; 1 -> 0 (0.5) | target (0.5): x0 = 0.5 x1 + 0.25, x1 = 0.5 x0 + 0.5
// give x0 = 2/3, x1 = 5/6.
TEST(Solver, NegativeEpsilonIteratesToAFixpoint) {
  const Model m = model_of({{{{1, 0.5}, {2, 0.25}, {3, 0.25}}}, {{{0, 0.5}, {2, 0.5}}}, {{{2, 1.0}}}, {{{3, 1.0}}}});
  BitSet target(4);
  target.set(2);
  Solver solver;
  SolverOptions o;
  o.method = Method::kValueIteration;
  o.epsilon = -1.0;
  o.max_iterations = 10'000;
  for (bool relative : {true, false}) {
    o.relative = relative;
    const Result r = solver.reachability(m, nullptr, target, Objective::kMaximize, o);
    ASSERT_EQ(r.status, SolveStatus::kConverged);
    EXPECT_NE(r.methods & kUsedGaussSeidel, 0u);
    EXPECT_LT(r.iterations, 200u);
    EXPECT_NEAR(r.values[0], 2.0 / 3.0, 1e-15);
    EXPECT_NEAR(r.values[1], 5.0 / 6.0, 1e-15);
  }
}

TEST(RandomMdps, SoundBoundsContainTheExactValue) {
  std::mt19937 rng(7);
  Solver solver;
  SolverOptions exact;
  exact.method = Method::kExact;
  SolverOptions sound;
  sound.method = Method::kIntervalIteration;
  sound.epsilon = 1e-8;
  for (int trial = 0; trial < 300; ++trial) {
    const std::uint32_t n = 2 + static_cast<std::uint32_t>((trial * 37) % 299);
    const RandomMdp r = random_mdp(rng, n);
    const RewardStructure reward{"r", r.reward};
    for (Objective objective : {Objective::kMaximize, Objective::kMinimize}) {
      const Result e = solver.reachability(r.model, nullptr, r.target, objective, exact);
      const Result b = solver.reachability(r.model, nullptr, r.target, objective, sound);
      ASSERT_EQ(b.status, SolveStatus::kConverged) << trial;
      for (std::uint32_t s = 0; s < n; ++s) {
        ASSERT_LE(b.lower_values[s], e.values[s] + 1e-12) << "trial " << trial << " state " << s;
        ASSERT_GE(b.upper_values[s], e.values[s] - 1e-12) << "trial " << trial << " state " << s;
      }
      const Result er = solver.total_reward(r.model, reward, r.target, objective, exact);
      const Result br = solver.total_reward(r.model, reward, r.target, objective, sound);
      ASSERT_EQ(br.status, SolveStatus::kConverged) << trial;
      ASSERT_EQ(br.guarantee, Guarantee::kSoundBounds) << trial;
      for (std::uint32_t s = 0; s < n; ++s) {
        if (std::isinf(er.values[s])) {
          ASSERT_TRUE(std::isinf(br.values[s])) << "trial " << trial;
          continue;
        }
        const double slack = 1e-9 * std::max(1.0, std::abs(er.values[s]));
        ASSERT_LE(br.lower_values[s], er.values[s] + slack) << "trial " << trial << " state " << s;
        ASSERT_GE(br.upper_values[s], er.values[s] - slack) << "trial " << trial << " state " << s;
      }
    }
  }
}

TEST(Solver, ReusedWorkspaceGivesIdenticalResults) {
  std::mt19937 rng(3);
  const RandomMdp r = random_mdp(rng, 50);
  Solver solver;
  Result first, again;
  solver.reachability(r.model, nullptr, r.target, Objective::kMaximize, {}, first);
  const RandomMdp other = random_mdp(rng, 120);
  (void)solver.reachability(other.model, nullptr, other.target, Objective::kMinimize);
  solver.reachability(r.model, nullptr, r.target, Objective::kMaximize, {}, again);
  EXPECT_EQ(first.values, again.values);
}

// The topological pass accepts successors below a state when they are decided (target or avoid), and still
// answers exactly in closed form: 1 -> {0 (target): 0.3, 2: 0.7}, 2 -> {0: 0.5, 3: 0.2, 4 (avoid): 0.3}.
TEST(Solver, TopologicalPassAcceptsDecidedStatesBelow) {
  // 0: target, 3: a trap, 4: avoid; initial state 1.
  const Model m =
      model_of({{{{0, 1.0}}}, {{{0, 0.3}, {2, 0.7}}}, {{{0, 0.5}, {3, 0.2}, {4, 0.3}}}, {{{3, 1.0}}}, {{{1, 1.0}}}}, 1);
  BitSet target(5), avoid(5);
  target.set(0);
  avoid.set(4);
  Solver solver;
  SolverOptions o;
  o.produce_policy = true;
  const Result r = solver.reachability(m, &avoid, target, Objective::kMaximize, o);
  EXPECT_EQ(r.methods, kUsedClosedForm);
  EXPECT_EQ(r.guarantee, Guarantee::kDirect);
  EXPECT_DOUBLE_EQ(r.value, 0.3 + 0.7 * 0.5);
  EXPECT_EQ(r.values[3], 0.0);
  EXPECT_EQ(r.values[4], 0.0);
  // Without the avoid set, 4 -> 1 goes back up: not topological, so the general path answers (and agrees
  // with the closed form of the cycle: x1 = 0.3 + 0.7 (0.5 + 0.3 x1)).
  const Result g = solver.reachability(m, nullptr, target, Objective::kMaximize, o);
  EXPECT_NE(g.methods, kUsedClosedForm);
  EXPECT_NEAR(g.value, (0.3 + 0.35) / (1.0 - 0.21), 1e-15);
}

// The topological pass over an MDP (several choices per state): 0 -a-> {1: 0.5, 2: 0.5}, 0 -b-> 1,
// 0 -c-> as a; 1 -> {3 (target): 0.9, 4 (trap): 0.1}; 2 -> 3. Closed forms: x1 = 0.9, x2 = 1, so a and c
// give 0.95, b 0.9; ties keep the first choice. Rewards a 1, b 2, c 1, at 1: 3, at 2: 1, to reach {3, 4}:
// a and c 1 + 0.5 * 3 + 0.5 * 1 = 3, b 2 + 3 = 5.
TEST(Solver, TopologicalPassOverChoicesKeepsTheFirstBest) {
  Model m = model_of({{{{1, 0.5}, {2, 0.5}}, {{1, 1.0}}, {{1, 0.5}, {2, 0.5}}},
                      {{{3, 0.9}, {4, 0.1}}},
                      {{{3, 1.0}}},
                      {{{3, 1.0}}},
                      {{{4, 1.0}}}});
  m.add_reward(RewardStructure{"cost", {1.0, 2.0, 1.0, 3.0, 1.0, 0.0, 0.0}});
  BitSet target(5), ends(5);
  target.set(3);
  ends.set(3);
  ends.set(4);
  Solver solver;
  SolverOptions o;
  o.produce_policy = true;
  const Result max = solver.reachability(m, nullptr, target, Objective::kMaximize, o);
  EXPECT_EQ(max.methods, kUsedClosedForm);
  EXPECT_DOUBLE_EQ(max.value, 0.95);
  EXPECT_EQ(max.policy[0], 0u);  // a, not the equal c
  const Result min = solver.reachability(m, nullptr, target, Objective::kMinimize, o);
  EXPECT_EQ(min.methods, kUsedClosedForm);
  EXPECT_DOUBLE_EQ(min.value, 0.9);
  EXPECT_EQ(min.policy[0], 1u);
  const Result rmin = solver.total_reward(m, *m.reward("cost"), ends, Objective::kMinimize, o);
  EXPECT_EQ(rmin.methods, kUsedClosedForm);
  EXPECT_DOUBLE_EQ(rmin.value, 3.0);
  EXPECT_EQ(rmin.policy[0], 0u);
  const Result rmax = solver.total_reward(m, *m.reward("cost"), ends, Objective::kMaximize, o);
  EXPECT_DOUBLE_EQ(rmax.value, 5.0);
  EXPECT_EQ(rmax.policy[0], 1u);
}

// A probability at its bound ends the topological pass's look at a state's choices, so a later choice may
// go back up the order (York's final node: [end] beside its own move back). 0 -> {1: 0.5, 3 (trap): 0.5};
// 1 -a-> 2 (target), 1 -b-> 0. Pmax: x1 = 1 by a, x0 = 0.5, in closed form. Pmin must weigh b (going
// back): the general path answers, and the loop 0 -> 1 -> 0 escapes to the trap, so Pmin = 0.
TEST(Solver, TopologicalPassStopsAtAProbabilityOfOne) {
  const Model m = model_of({{{{1, 0.5}, {3, 0.5}}}, {{{2, 1.0}}, {{0, 1.0}}}, {{{2, 1.0}}}, {{{3, 1.0}}}});
  BitSet target(4);
  target.set(2);
  Solver solver;
  SolverOptions o;
  o.produce_policy = true;
  const Result max = solver.reachability(m, nullptr, target, Objective::kMaximize, o);
  EXPECT_EQ(max.methods, kUsedClosedForm);
  EXPECT_EQ(max.values[1], 1.0);
  EXPECT_EQ(max.value, 0.5);
  EXPECT_EQ(max.policy[1], 0u);
  const Result min = solver.reachability(m, nullptr, target, Objective::kMinimize, o);
  EXPECT_NE(min.methods, kUsedClosedForm);
  EXPECT_EQ(min.value, 0.0);
  EXPECT_EQ(min.values[1], 0.0);
  EXPECT_EQ(min.policy[1], 1u);
}

// Choices with no transition inside the SCC they are iterated in — all to solved states, or only a
// self-loop — get a padding transition of probability 0 in the iteration's equations (every choice then
// has one); it must change no value and not count as a nonzero. The SCC {0, 1}, target 2, trap 3:
// 0 -> {1: 0.5, 3: 0.5} or {2: 0.3, 3: 0.7}; 1 -> {0: 0.6, 2: 0.4} or a self-loop. Pmax by hand:
// x0 = max(0.5 x1, 0.3), x1 = max(0.6 x0 + 0.4, loop) give x0 = 0.3 (0.5 x 0.58 = 0.29 below it),
// x1 = 0.58; the self-loop is an end component, collapsed before iterating. Rewards, iterated on
// equations built straight from the model (no end component): every choice earns its reward; 0 -> {1:
// 0.5, 2: 0.5} (1) or {2} (3.5); 1 -> {0} (1) or {2} (5). Rmin: x0 = min(1 + 0.5 x1, 3.5), x1 = min(1 + x0,
// 5) give x0 = 3, x1 = 4; Rmax: x0 = 3.5, x1 = 5. Two true nonzeros in each system (0 -> 1, 1 -> 0).
TEST(Solver, ChoicesWithoutTransitionsInTheirSccAreIteratedExactly) {
  const Model prob = model_of(
      {{{{1, 0.5}, {3, 0.5}}, {{2, 0.3}, {3, 0.7}}}, {{{0, 0.6}, {2, 0.4}}, {{1, 1.0}}}, {{{2, 1.0}}}, {{{3, 1.0}}}});
  BitSet target(4);
  target.set(2);
  Solver solver;
  // Iterated to an absolute 1e-13 by the given method.
  auto iterated = [](Method method) {
    SolverOptions o;
    o.method = method;
    o.epsilon = 1e-13;
    o.relative = false;
    return o;
  };
  for (Method method : {Method::kValueIteration, Method::kIntervalIteration}) {
    const SolverOptions o = iterated(method);
    const Result max = solver.reachability(prob, nullptr, target, Objective::kMaximize, o);
    ASSERT_EQ(max.status, SolveStatus::kConverged);
    EXPECT_NEAR(max.values[0], 0.3, 1e-12);
    EXPECT_NEAR(max.values[1], 0.58, 1e-12);
    EXPECT_LE(max.lower, 0.3 + 1e-15);
    EXPECT_GE(max.upper, 0.3 - 1e-15);
    if (method == Method::kValueIteration) {
      EXPECT_EQ(max.nonzero_sweeps, 2 * max.iterations);
    }
  }
  const Model rewarded = model_of({{{{1, 0.5}, {2, 0.5}}, {{2, 1.0}}}, {{{0, 1.0}}, {{2, 1.0}}}, {{{2, 1.0}}}});
  const RewardStructure reward{"r", {1.0, 3.5, 1.0, 5.0, 0.0}};
  BitSet goal(3);
  goal.set(2);
  for (Method method : {Method::kValueIteration, Method::kIntervalIteration}) {
    const SolverOptions o = iterated(method);
    const Result rmin = solver.total_reward(rewarded, reward, goal, Objective::kMinimize, o);
    const Result rmax = solver.total_reward(rewarded, reward, goal, Objective::kMaximize, o);
    ASSERT_EQ(rmin.status, SolveStatus::kConverged);
    ASSERT_EQ(rmax.status, SolveStatus::kConverged);
    EXPECT_NEAR(rmin.values[0], 3.0, 1e-11);
    EXPECT_NEAR(rmin.values[1], 4.0, 1e-11);
    EXPECT_NEAR(rmax.values[0], 3.5, 1e-11);
    EXPECT_NEAR(rmax.values[1], 5.0, 1e-11);
    if (method == Method::kValueIteration) {
      EXPECT_EQ(rmin.nonzero_sweeps, 2 * rmin.iterations);
      EXPECT_EQ(rmax.nonzero_sweeps, 2 * rmax.iterations);
    }
  }
}

// The same model rebuilt without predecessor lists, into one Model object reused in place: the solver builds
// the lists it needs in its workspace, for the model it is given, so every result equals the default build's.
TEST(Solver, ModelsWithoutBackwardGraphGiveTheSameResults) {
  std::mt19937 rng(17);
  ModelBuilder builder;
  builder.set_backward_graph(false);
  Model reused;
  Solver with, without;
  for (int i = 0; i < 40; ++i) {
    const RandomMdp r = random_mdp(rng, 5 + static_cast<std::uint32_t>(i) * 7);
    const Model& m = r.model;
    builder.clear();
    for (std::uint32_t st = 0; st < m.state_count(); ++st) {
      builder.add_state();
      for (std::uint32_t c = m.group_start()[st]; c < m.group_start()[st + 1]; ++c) {
        builder.add_choice();
        for (std::uint32_t j = m.row_start()[c]; j < m.row_start()[c + 1]; ++j) {
          builder.add_transition(m.columns()[j], m.values()[j]);
        }
      }
    }
    builder.set_initial_state(m.initial_state());
    builder.finish_into(reused);
    ASSERT_FALSE(reused.has_backward_graph());
    ASSERT_TRUE(m.has_backward_graph());
    const RewardStructure reward{"r", r.reward};
    for (auto objective : {Objective::kMaximize, Objective::kMinimize}) {
      Result a, b;
      with.reachability(m, nullptr, r.target, objective, {}, a);
      without.reachability(reused, nullptr, r.target, objective, {}, b);
      EXPECT_EQ(a.values, b.values) << "model " << i;
      with.total_reward(m, reward, r.target, objective, {}, a);
      without.total_reward(reused, reward, r.target, objective, {}, b);
      EXPECT_EQ(a.values, b.values) << "model " << i << " rewards";
    }
  }
}

TEST(Solver, StepBoundedReachabilityMatchesTheGeometricClosedForm) {
  // s0: "wait" reaches goal with 0.3, stays with 0.7; "risk" reaches goal with 0.5, else a trap.
  // Pmax(F<=k): wait while steps remain, risk on the last: v_k = 0.3 + 0.7 v_{k-1}, v_1 = 0.5, so
  // v_k = 1 - 0.5 * 0.7^(k-1). Pmin(F<=k) = min(1 - 0.7^k, 0.5).
  const Model m = model_of({{{{1, 0.3}, {0, 0.7}}, {{1, 0.5}, {2, 0.5}}}, {{{1, 1.0}}}, {{{2, 1.0}}}});
  Solver solver;
  Result r;
  for (std::uint64_t k : {0u, 1u, 2u, 5u, 20u}) {
    solver.bounded_reachability(m, nullptr, single(3, 1), k, Objective::kMaximize, {}, r);
    const double closed = k == 0 ? 0.0 : 1.0 - 0.5 * std::pow(0.7, static_cast<double>(k - 1));
    EXPECT_NEAR(r.value, closed, 1e-14) << k;
    EXPECT_EQ(r.iterations, k);
    EXPECT_EQ(r.guarantee, Guarantee::kDirect);
  }
  for (std::uint64_t k : {1u, 2u, 7u}) {
    solver.bounded_reachability(m, nullptr, single(3, 1), k, Objective::kMinimize, {}, r);
    EXPECT_NEAR(r.value, std::min(1.0 - std::pow(0.7, static_cast<double>(k)), 0.5), 1e-14) << k;
  }
}

TEST(Solver, StepBoundedReachabilityStopsAtAFixpointOfTheStep) {
  // s0 reaches the goal with 0.5 and stays with 0.5: P(F<=k) = 1 - 0.5^k, which is 1.0 in floating point
  // from k = 54 on. A bound of 10^18 must give 1 after the iterate settles, not run 10^18 steps; a bound
  // below that point runs every step. A goal out of reach settles after one step at 0.
  const Model m = model_of({{{{1, 0.5}, {0, 0.5}}}, {{{1, 1.0}}}, {{{2, 1.0}}}});
  Solver solver;
  Result r;
  solver.bounded_reachability(m, nullptr, single(3, 1), 1'000'000'000'000'000'000u, Objective::kMaximize, {}, r);
  EXPECT_EQ(r.value, 1.0);
  EXPECT_EQ(r.status, SolveStatus::kConverged);
  EXPECT_GE(r.iterations, 53u);
  EXPECT_LE(r.iterations, 60u);
  EXPECT_EQ(r.nonzero_sweeps, r.iterations * m.transition_count());
  solver.bounded_reachability(m, nullptr, single(3, 1), 30, Objective::kMaximize, {}, r);
  EXPECT_EQ(r.iterations, 30u);
  EXPECT_NEAR(r.value, 1.0 - std::pow(0.5, 30.0), 1e-15);
  solver.bounded_reachability(m, nullptr, single(3, 2), 1'000'000'000'000'000'000u, Objective::kMaximize, {}, r);
  EXPECT_EQ(r.value, 0.0);
  EXPECT_EQ(r.iterations, 1u);
}

// A ModelAnalysis kept across queries gives exactly what each query gives alone (values, bounds, policies,
// iterations, methods), reuses its entries when a query repeats one (hits), and builds the predecessor
// lists of a model without its own once.
TEST(ModelAnalysis, GivesExactlyTheResultsOfQueriesWithoutIt) {
  std::mt19937 rng(2412);
  ModelBuilder builder;
  builder.set_backward_graph(false);
  std::uint64_t hits = 0, decomposition_hits = 0;
  for (int i = 0; i < 30; ++i) {
    const RandomMdp r = random_mdp(rng, 5 + static_cast<std::uint32_t>(i) * 11);
    // Half the models without predecessor lists of their own (as the PRISM-language builder makes them).
    Model copy;
    if (i % 2 == 1) {
      builder.clear();
      const Model& m = r.model;
      for (std::uint32_t st = 0; st < m.state_count(); ++st) {
        builder.add_state();
        for (std::uint32_t c = m.group_start()[st]; c < m.group_start()[st + 1]; ++c) {
          builder.add_choice();
          for (std::uint32_t j = m.row_start()[c]; j < m.row_start()[c + 1]; ++j)
            builder.add_transition(m.columns()[j], m.values()[j]);
        }
      }
      builder.set_initial_state(m.initial_state());
      builder.finish_into(copy);
    }
    const Model& m = i % 2 == 1 ? copy : r.model;
    BitSet avoid(m.state_count());
    for (std::uint32_t s = 1; s < m.state_count(); s += 5) avoid.set(s);
    const RewardStructure reward{"r", r.reward};
    ModelAnalysis analysis(m);
    Solver alone, kept;
    std::vector<SolverOptions> modes(4);
    modes[1].sound = true;
    modes[2].produce_policy = true;
    modes[3].method = Method::kValueIteration;
    modes[3].exact_scc_limit = 0;
    // Every query twice: the second time every graph set and decomposition is there to be reused.
    for (int round = 0; round < 2; ++round) {
      for (const SolverOptions& options : modes) {
        for (const auto objective : {Objective::kMaximize, Objective::kMinimize}) {
          for (int kind = 0; kind < 3; ++kind) {
            Result a, b;
            if (kind == 2) {
              alone.total_reward(m, reward, r.target, objective, options, a);
              kept.total_reward(analysis, reward, r.target, objective, options, b);
            } else {
              const BitSet* av = kind == 1 ? &avoid : nullptr;
              alone.reachability(m, av, r.target, objective, options, a);
              kept.reachability(analysis, av, r.target, objective, options, b);
            }
            const std::string where = "model " + std::to_string(i) + " kind " + std::to_string(kind);
            EXPECT_EQ(a.values, b.values) << where;
            EXPECT_EQ(a.lower_values, b.lower_values) << where;
            EXPECT_EQ(a.upper_values, b.upper_values) << where;
            EXPECT_EQ(a.policy, b.policy) << where;
            EXPECT_EQ(a.iterations, b.iterations) << where;
            EXPECT_EQ(a.methods, b.methods) << where;
            EXPECT_EQ(a.guarantee, b.guarantee) << where;
          }
        }
      }
    }
    hits += analysis.counters().graph_hits;
    decomposition_hits += analysis.counters().decomposition_hits;
    EXPECT_GT(analysis.counters().graph_misses, 0u);
    analysis.clear();
    Result after;
    kept.reachability(analysis, nullptr, r.target, Objective::kMaximize, {}, after);
    EXPECT_EQ(after.values, alone.reachability(m, nullptr, r.target, Objective::kMaximize, {}).values);
  }
  EXPECT_GT(hits, 0u);
  EXPECT_GT(decomposition_hits, 0u);
}

// The same query again on an analysis: every graph set and decomposition computed the first time is reused.
TEST(ModelAnalysis, CountsEachReuse) {
  const Model m = haddad_monmege(8);
  ModelAnalysis analysis(m);
  Solver solver;
  Result r;
  const BitSet target = single(m.state_count(), 0);
  solver.reachability(analysis, nullptr, target, Objective::kMaximize, {}, r);
  EXPECT_NEAR(r.value, 0.7, 1e-9);
  const ModelAnalysis::Counters first = analysis.counters();
  EXPECT_EQ(first.graph_hits, 0u);
  solver.reachability(analysis, nullptr, target, Objective::kMaximize, {}, r);
  EXPECT_NEAR(r.value, 0.7, 1e-9);
  EXPECT_EQ(analysis.counters().graph_hits, first.graph_misses);  // every set computed the first time is reused
  EXPECT_EQ(analysis.counters().decomposition_hits, first.decomposition_misses);
  EXPECT_EQ(&analysis.model(), &m);
}

// Sound mode puts Prob1E off like default mode: with every undecided SCC a single state, the closed forms find
// the states of Pmax exactly 1 in SCC order and give them [1, 1] (not 1 widened by rounding); with a cycle
// left, Prob1E runs and the rest is decomposed again. State 0 retries (0.5 self-loop) towards 1, which goes to
// the target 3 or, by its second choice, 0.3 to the trap 2: Pmax = 1 at 0 and 1. States 4 and 5 form a cycle
// with exits to the target and the trap: Pmax(4) = x, x = 0.5 * 1 + 0.25 * 0 + 0.25 * x5, x5 = 0.5 x + 0.5.
TEST(Solver, SoundModeGivesStatesOfPmaxOneExactlyOne) {
  auto build = [](bool with_cycle) {
    ModelBuilder b;
    b.add_state();  // 0
    b.add_choice();
    b.add_transition(0, 0.5);
    b.add_transition(1, 0.5);
    b.add_state();  // 1
    b.add_choice();
    b.add_transition(3, 1.0);
    b.add_choice();
    b.add_transition(2, 0.3);
    b.add_transition(3, 0.7);
    for (int s = 2; s <= 3; ++s) {  // trap, target
      b.add_state();
      b.add_choice();
      b.add_transition(static_cast<StateIndex>(s), 1.0);
    }
    if (with_cycle) {
      b.add_state();  // 4
      b.add_choice();
      b.add_transition(3, 0.5);
      b.add_transition(2, 0.25);
      b.add_transition(5, 0.25);
      b.add_state();  // 5
      b.add_choice();
      b.add_transition(4, 0.5);
      b.add_transition(3, 0.5);
    }
    return b.finish();
  };
  SolverOptions sound;
  sound.sound = true;
  Solver solver;
  for (const bool with_cycle : {false, true}) {
    const Model m = build(with_cycle);
    const Result r = solver.reachability(m, nullptr, single(m.state_count(), 3), Objective::kMaximize, sound);
    EXPECT_EQ(r.guarantee, Guarantee::kSoundBounds);
    for (const std::size_t s : {std::size_t{0}, std::size_t{1}, std::size_t{3}}) {
      EXPECT_EQ(r.lower_values[s], 1.0) << s << (with_cycle ? " with the cycle" : "");
      EXPECT_EQ(r.upper_values[s], 1.0) << s << (with_cycle ? " with the cycle" : "");
    }
    EXPECT_EQ(r.values[2], 0.0);
    if (!with_cycle) continue;
    // x = 0.5 + 0.25 (0.5 x + 0.5) = 0.625 + 0.125 x: x = 5/7; x5 = 6/7.
    EXPECT_LE(r.lower_values[4], 5.0 / 7.0);
    EXPECT_GE(r.upper_values[4], 5.0 / 7.0);
    EXPECT_NEAR(r.values[4], 5.0 / 7.0, 1e-6);
    EXPECT_NEAR(r.values[5], 6.0 / 7.0, 1e-6);
  }
}

// The states below every cycle (solved one by one, found from the bottom) numbered against their order,
// in a model large enough for that search (scc_driver.cpp's kPeelFromStates), with a self-loop, one
// successor reached by two choices and a diamond; above them a cycle (solved by Tarjan's search after
// them), or none. Hand values: x5 = 0.9, x6 = 0.3 + 0.7 x5 = 0.93, x4 = (x5 + x6) / 2 = 0.915,
// x3 = 0.4 x5 + 0.6 x6 = 0.918, x2 = max/min(x4, x4, 0.2 x5 + 0.8 x6 = 0.924); the cycle
// x0 = (x1 + x2) / 2, x1 = (x0 + x3) / 2 gives x0 = (x3 + 2 x2) / 3, x1 = (x0 + x3) / 2.
TEST(Solver, StatesBelowTheCyclesComeAfterTheirSuccessors) {
  auto build = [](bool with_cycle) {
    ModelBuilder b;
    auto state = [&](std::initializer_list<std::initializer_list<std::pair<StateIndex, double>>> choices) {
      b.add_state();
      for (const auto& choice : choices) {
        b.add_choice();
        for (const auto& [to, p] : choice) b.add_transition(to, p);
      }
    };
    if (with_cycle) {
      state({{{1, 0.5}, {2, 0.5}}});  // 0
      state({{{0, 0.5}, {3, 0.5}}});  // 1
    } else {
      state({{{2, 1.0}}});  // 0
      state({{{3, 1.0}}});  // 1
    }
    state({{{4, 0.5}, {2, 0.5}}, {{4, 1.0}}, {{5, 0.2}, {6, 0.8}}});  // 2
    state({{{5, 0.4}, {6, 0.6}}});                                    // 3
    state({{{5, 0.5}, {6, 0.5}}});                                    // 4
    state({{{7, 0.9}, {8, 0.1}}});                                    // 5
    state({{{7, 0.3}, {5, 0.7}}});                                    // 6
    state({{{7, 1.0}}});                                              // 7: target
    state({{{8, 1.0}}});                                              // 8: trap
    // Absorbing states, decided by Prob0, to the size from which the states below the cycles are found
    // from the bottom (a smaller model's Tarjan search walks them all).
    for (StateIndex s = 9; s < 4096 + 9; ++s) state({{{s, 1.0}}});
    return b.finish();
  };
  Solver solver;
  for (const bool with_cycle : {false, true}) {
    const Model m = build(with_cycle);
    for (const Objective objective : {Objective::kMaximize, Objective::kMinimize}) {
      const double x2 = objective == Objective::kMaximize ? 0.924 : 0.915;
      const double x3 = 0.918;
      const double x0 = with_cycle ? (x3 + 2 * x2) / 3 : x2;
      const double x1 = with_cycle ? (x0 + x3) / 2 : x3;
      const std::vector<double> expected{x0, x1, x2, x3, 0.915, 0.9, 0.93, 1.0, 0.0};
      for (const bool sound : {false, true}) {
        SolverOptions options;
        options.sound = sound;
        const Result r = solver.reachability(m, nullptr, single(m.state_count(), 7), objective, options);
        const std::string what = std::string(with_cycle ? "with" : "without") + " the cycle, " +
                                 (objective == Objective::kMaximize ? "max" : "min") + (sound ? ", sound" : "");
        for (std::size_t s = 0; s < expected.size(); ++s) {
          EXPECT_NEAR(r.values[s], expected[s], 1e-12) << "state " << s << ", " << what;
          if (!sound) continue;
          EXPECT_LE(r.lower_values[s], expected[s] + 1e-15) << "state " << s << ", " << what;
          EXPECT_GE(r.upper_values[s], expected[s] - 1e-15) << "state " << s << ", " << what;
        }
      }
    }
  }
}

// Sound mode's certificate after policy iteration where choices tie with the policy's towards states of a
// longer stay: consensus coin4 with K = 2 (PRISM's example, tests/data/prism-models), whose 3767-state SCC
// took interval iteration's 1290 sweeps for Pmin while the guess below the policy's values was not a
// post-fixpoint at 36 states; swept on, it settles (36, 3, then no state moving the wrong way). The bounds
// must contain PRISM's -ii -epsilon 1e-12 value, within 1e-6 relative, without interval iteration.
TEST(Solver, SoundBoundsAfterPolicyIterationSettleWhereChoicesTie) {
  const auto source =
      prism::ModelSource::read(std::string(CAREPATH_SOURCE_DIR) + "/tests/data/prism-models/consensus_coin4.nm");
  prism::ConstantValues constants;
  constants.emplace("K", prism::Value::of_int(2));
  const prism::BuiltModel built = prism::build(source, constants);
  ASSERT_EQ(built.model.state_count(), 22656u);
  // "bm_fin_all1" = every process finished (pc = 3) with coin = 1.
  BitSet target(built.model.state_count());
  std::vector<std::size_t> pc, coin;
  for (std::size_t v = 0; v < built.variables.size(); ++v) {
    const std::string& name = built.variables[v].name;
    if (name.rfind("pc", 0) == 0) pc.push_back(v);
    if (name.rfind("coin", 0) == 0) coin.push_back(v);
  }
  ASSERT_EQ(pc.size(), 4u);
  ASSERT_EQ(coin.size(), 4u);
  for (std::size_t s = 0; s < built.model.state_count(); ++s) {
    bool all = true;
    for (std::size_t k = 0; k < 4; ++k)
      all = all && built.states.value(s, pc[k]) == 3 && built.states.value(s, coin[k]) == 1;
    if (all) target.set(s);
  }
  SolverOptions sound;
  sound.sound = true;
  Solver solver;
  const Result r = solver.reachability(built.model, nullptr, target, Objective::kMinimize, sound);
  ASSERT_EQ(r.guarantee, Guarantee::kSoundBounds);
  constexpr double kPrism = 0.3173828124999976, kPrismError = 3.2e-13;
  EXPECT_LE(r.lower, kPrism + kPrismError);
  EXPECT_GE(r.upper, kPrism - kPrismError);
  EXPECT_LE(r.upper - r.lower, 1e-6 * r.lower);
  EXPECT_EQ(r.methods & kUsedIntervalIteration, 0u) << method_names(r.methods) << ", " << r.iterations << " iterations";
}

// Interval iteration's upper bound for rewards, guessed above the lower iterate once that settles: on
// zeroconf (N = 1000, K = 2, PRISM's example, tests/data/prism-models) the lower iterate still climbed at
// states whose moves collect nothing, where a guess has no slack, and every guess failed for rounds (57
// sweeps for Rmin, 32 for Rmax); swept on while fewer states rise, a guess holds (39 and 18). The bounds
// must contain PRISM's -ii -epsilon 1e-12 values, within 1e-6 relative.
TEST(Solver, IntervalIterationsUpperGuessSettlesWhereMovesCollectNothing) {
  const auto source =
      prism::ModelSource::read(std::string(CAREPATH_SOURCE_DIR) + "/tests/data/prism-models/zeroconf.nm");
  prism::ConstantValues constants;
  constants.emplace("N", prism::Value::of_int(1000));
  constants.emplace("K", prism::Value::of_int(2));
  constants.emplace("reset", prism::Value::of_bool(false));
  constants.emplace("err", prism::Value::of_double(0.0));
  const prism::BuiltModel built = prism::build(source, constants);
  ASSERT_EQ(built.model.state_count(), 89586u);
  std::size_t l = built.variables.size();
  for (std::size_t v = 0; v < built.variables.size(); ++v) {
    if (built.variables[v].name == "l") l = v;
  }
  ASSERT_LT(l, built.variables.size());
  BitSet configured(built.model.state_count());  // "bm_configured" = l=4
  for (std::size_t s = 0; s < built.model.state_count(); ++s) {
    if (built.states.value(s, l) == 4) configured.set(s);
  }
  ASSERT_FALSE(built.model.rewards().empty());
  SolverOptions sound;
  sound.sound = true;
  Solver solver;
  struct Case {
    Objective objective;
    double prism, prism_error;
    std::uint64_t most_iterations;
  };
  for (const Case& c : {Case{Objective::kMinimize, 9.019851670540632, 8.8e-12, 45},
                        Case{Objective::kMaximize, 9.059488910787653, 9.1e-12, 25}}) {
    const Result r = solver.total_reward(built.model, built.model.rewards()[0], configured, c.objective, sound);
    const char* what = c.objective == Objective::kMinimize ? "Rmin" : "Rmax";
    ASSERT_EQ(r.guarantee, Guarantee::kSoundBounds) << what;
    EXPECT_LE(r.lower, c.prism + c.prism_error) << what;
    EXPECT_GE(r.upper, c.prism - c.prism_error) << what;
    EXPECT_LE(r.upper - r.lower, 1e-6 * r.lower) << what;
    EXPECT_LE(r.iterations, c.most_iterations) << what << ": " << method_names(r.methods);
  }
}
