// The fuzz_solver target's input format: bytes describing a small MDP (up to 24 states, 1-3 choices of
// 1-3 successors, weights 1..255 or 1e-9), its target and avoid sets and objective. Shared with the unit
// test that replays the target's findings (tests/mdp/test_hostile_input.cpp).
#pragma once

#include <carepath/mdp/bit_set.hpp>
#include <carepath/mdp/model.hpp>
#include <carepath/mdp/solver.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace carepath::fuzz {

struct FuzzedMdp {
  mdp::Model model;
  mdp::BitSet target, avoid;
  mdp::Objective objective = mdp::Objective::kMaximize;
};

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t next() { return at_ < size_ ? data_[at_++] : 0; }

 private:
  const std::uint8_t* data_;
  std::size_t size_, at_ = 0;
};

/// The MDP the bytes describe; false when the builder refuses it (a distribution off 1 by rounding).
inline bool fuzzed_mdp(const std::uint8_t* data, std::size_t size, FuzzedMdp& out) {
  using namespace carepath::mdp;
  Bytes in(data, size);
  const std::uint32_t n = 1 + in.next() % 24;
  ModelBuilder b;
  for (std::uint32_t s = 0; s < n; ++s) {
    b.add_state();
    const int choices = 1 + in.next() % 3;
    for (int c = 0; c < choices; ++c) {
      b.add_choice();
      const int k = 1 + in.next() % 3;
      std::vector<StateIndex> targets;
      std::vector<double> weights;
      double total = 0.0;
      for (int t = 0; t < k; ++t) {
        const auto target = static_cast<StateIndex>(in.next() % n);
        bool seen = false;
        for (const StateIndex u : targets) seen = seen || u == target;
        if (seen) continue;
        // Weights 1..256, with a 1e-9 now and then: the slow cycles interval iteration must bound.
        const std::uint8_t w = in.next();
        const double weight = w == 0 ? 1e-9 : static_cast<double>(w);
        targets.push_back(target);
        weights.push_back(weight);
        total += weight;
      }
      double left = 1.0;
      for (std::size_t t = 0; t < targets.size(); ++t) {
        const double p = t + 1 == targets.size() ? left : weights[t] / total;
        left -= p;
        b.add_transition(targets[t], p);
      }
    }
  }
  Model& m = out.model;
  try {
    b.finish_into(m);
  } catch (const ModelError&) {
    return false;  // e.g. a rounding left a distribution off 1 by more than the builder allows
  }
  BitSet& target = out.target;
  BitSet& avoid = out.avoid;
  target = BitSet(n);
  avoid = BitSet(n);
  for (std::uint32_t s = 0; s < n; ++s) {
    const std::uint8_t t = in.next();
    if (t % 5 == 0) target.set(s);
    if (t % 7 == 1 && !target.test(s)) avoid.set(s);
  }
  out.objective = in.next() % 2 == 0 ? Objective::kMaximize : Objective::kMinimize;
  return true;
}

/// "" when the engine's invariants hold on the MDP: interval iteration's bounds ordered in [0, 1], every
/// method's values in [0, 1], the direct methods' values inside the sound bounds; else what failed.
inline std::string solver_invariant_violation(const FuzzedMdp& f) {
  using namespace carepath::mdp;
  const Model& m = f.model;
  const auto n = static_cast<std::uint32_t>(m.state_count());
  const BitSet& target = f.target;
  const BitSet& avoid = f.avoid;
  const Objective objective = f.objective;
  auto describe = [](const char* what, int method, std::uint32_t s, double v, double lo, double hi) {
    char text[200];
    std::snprintf(text, sizeof text, "method %d state %u: %s %.17g outside [%.17g, %.17g]", method, s, what, v, lo, hi);
    return std::string(text);
  };
  Solver solver;
  SolverOptions sound;
  sound.method = Method::kIntervalIteration;
  sound.epsilon = 1e-9;
  sound.max_iterations = 200000;
  const Result bounds = solver.reachability(m, &avoid, target, objective, sound);
  for (std::uint32_t s = 0; s < n; ++s) {
    if (!(bounds.lower_values[s] <= bounds.upper_values[s]) || bounds.lower_values[s] < 0.0 ||
        bounds.upper_values[s] > 1.0)
      return describe("sound bounds", -1, s, bounds.lower_values[s], bounds.lower_values[s], bounds.upper_values[s]);
  }
  for (const Method method : {Method::kAuto, Method::kExact, Method::kValueIteration}) {
    SolverOptions o;
    o.method = method;
    const Result r = solver.reachability(m, &avoid, target, objective, o);
    for (std::uint32_t s = 0; s < n; ++s) {
      const double v = r.values[s];
      if (!(v >= 0.0 && v <= 1.0)) return describe("value", static_cast<int>(method), s, v, 0.0, 1.0);
      // Direct answers lie inside the sound bounds (up to their own rounding).
      if (r.guarantee == Guarantee::kDirect && (v < bounds.lower_values[s] - 1e-9 || v > bounds.upper_values[s] + 1e-9))
        return describe("direct value", static_cast<int>(method), s, v, bounds.lower_values[s], bounds.upper_values[s]);
    }
  }
  // Total reward to the target (rewards 0, 0.5, 1, 1.5 by choice, so that zero-reward end components occur):
  // interval iteration's bounds, its upper guess certified, contain policy iteration's exact answer (up to
  // its rounding), and are infinite where it is.
  std::vector<double> per_choice(m.choice_count());
  for (std::size_t c = 0; c < per_choice.size(); ++c) per_choice[c] = 0.5 * static_cast<double>(c % 4);
  const RewardStructure reward{"fuzz", per_choice};
  SolverOptions exact;
  exact.method = Method::kExact;
  const Result reward_exact = solver.total_reward(m, reward, target, objective, exact);
  const Result reward_bounds = solver.total_reward(m, reward, target, objective, sound);
  for (std::uint32_t s = 0; s < n; ++s) {
    const double v = reward_exact.values[s];
    const double lo = reward_bounds.lower_values[s], hi = reward_bounds.upper_values[s];
    if (!(lo <= hi)) return describe("reward bounds", -1, s, lo, lo, hi);
    const double slack = 1e-9 * std::max(1.0, std::abs(v));
    if (std::isinf(v) ? hi != v : (lo > v + slack || hi < v - slack))
      return describe("exact reward", static_cast<int>(Method::kExact), s, v, lo, hi);
  }
  return {};
}

}  // namespace carepath::fuzz
