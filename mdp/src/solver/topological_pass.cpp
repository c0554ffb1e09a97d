// The ordered pass: models numbered in topological order (carepath's validation models) solved exactly in
// one pass from the last state down, with no graph analysis or SCC search.
#include "workspace.hpp"

#include <algorithm>

namespace carepath::mdp {

namespace {

// One ordered pass over a model (the state arrays, the target and avoid sets, the values written), as
// always-inlined steps so that the pass compiles to the one loop it was written as.
template <bool HasReward, bool Policy, bool Maximize, bool HasAvoid>
struct OrderedPass {
  static constexpr double kLoopValue = HasReward ? kInfinity : 0.0;
  static constexpr double kTargetValue = HasReward ? 0.0 : 1.0;
  const std::uint32_t* gs;
  const std::uint32_t* rs;
  const StateIndex* cols;
  const double* vals;
  const double* rew;
  const std::uint64_t* target_words;
  const std::uint64_t* avoid_words;
  double* x;
  std::uint32_t* choice_of;

  [[gnu::always_inline]] static bool in(const std::uint64_t* words, StateIndex s) {
    return ((words[s >> 6] >> (s & 63)) & 1u) != 0;
  }

  // The value of choice c of state s, its transitions from j to j_end, given previous = x[s + 1]; false where
  // the order breaks.
  // x[s] = (next x[s+1] + acc) / other is computed as (next / other) x[s+1] + acc / other: the divisions
  // do not wait for x[s+1] (the state just solved, still in a register), so one multiply and one add are
  // all that lie on the chain a path's states form. Correctly rounded quotients keep certainties exact:
  // where next == other (no failure outcome) the factor is exactly 1.
  [[gnu::always_inline]] bool choice_value(StateIndex s, std::uint32_t c, std::uint32_t j, std::uint32_t j_end,
                                           double previous, double& value) const {
    double other = 0.0;
    double acc = HasReward ? rew[c] : 0.0;
    double next = 0.0;  // probability of moving to s + 1
    for (; j < j_end; ++j) {
      const StateIndex t = cols[j];
      const double p = vals[j];
      if (t > s) {
        other += p;
        if (t == s + 1)
          next += p;
        else
          acc += p * x[t];
      } else if (t != s) {
        // A decided state below s (its value is known without solving); anything else breaks the order.
        if (in(target_words, t)) {
          acc += p * kTargetValue;
        } else if (!HasAvoid || !in(avoid_words, t)) {
          return false;
        }
        other += p;
      }
    }
    value = kLoopValue;  // a choice that only loops never arrives
    if (other > 0.0) {
      value = acc / other;
      if (next != 0.0) value += (next / other) * previous;
    }
    return true;
  }

  // The value kept for a state: a probability's rounding can pass 1 by an ulp (a fuzzed MDP with 1e-9
  // probabilities gave 1.0000000000000002), so it is clamped — on the store, off the chain the next state
  // waits for (that one reads the unclamped value and is clamped in turn).
  [[gnu::always_inline]] static double stored(double v) { return HasReward ? v : std::min(v, kTargetValue); }

  // A target or avoid state: its value is known, nothing to read.
  [[gnu::always_inline]] bool settle_decided(StateIndex s, double& previous) const {
    if (!in(target_words, s) && (!HasAvoid || !in(avoid_words, s))) return false;
    x[s] = previous = in(target_words, s) ? kTargetValue : 0.0;
    return true;
  }

  // One choice per state (choice s of state s): descending, state s's transitions end where state s + 1's
  // begin, so each offset is read once and no choice bookkeeping is needed.
  [[gnu::always_inline]] bool solve_dtmc(std::uint32_t n) const {
    double previous = 0.0;  // x[s + 1]
    std::uint32_t j_end = rs[n];
    for (StateIndex s = n; s-- > 0;) {
      const std::uint32_t j_begin = rs[s];
      const std::uint32_t state_j_end = j_end;
      j_end = j_begin;
      if (!settle_decided(s, previous)) {
        double v = 0.0;
        if (!choice_value(s, s, j_begin, state_j_end, previous, v)) return false;
        previous = v;
        x[s] = stored(v);
      }
      if (Policy) choice_of[s] = s;
    }
    return true;
  }

  // Descending, state s's choices end where state s + 1's begin: each offset is read once.
  [[gnu::always_inline]] bool solve_mdp(std::uint32_t n) const {
    double previous = 0.0;  // x[s + 1]
    std::uint32_t c_end = gs[n];
    for (StateIndex s = n; s-- > 0;) {
      const std::uint32_t c_begin = gs[s];
      const std::uint32_t state_c_end = c_end;
      c_end = c_begin;
      if (settle_decided(s, previous)) {
        if (Policy) choice_of[s] = c_begin;
        continue;
      }
      double best = 0.0;
      if (!choice_value(s, c_begin, rs[c_begin], rs[c_begin + 1], previous, best)) return false;
      std::uint32_t best_c = c_begin;
      // Further choices; the first best is kept. A probability at its bound (1 maximizing, 0 minimizing)
      // cannot be beaten, so the remaining choices are not read — nor need they be in order: York's final
      // node, whose own move leads back up the path beside its [end], is solved here for Pmax.
      for (std::uint32_t c = c_begin + 1; c < state_c_end; ++c) {
        if (!HasReward && best == (Maximize ? 1.0 : 0.0)) break;
        double v = 0.0;
        if (!choice_value(s, c, rs[c], rs[c + 1], previous, v)) return false;
        if (Maximize ? v > best : v < best) {
          best = v;
          best_c = c;
        }
      }
      previous = best;
      x[s] = stored(best);
      if (Policy) choice_of[s] = best_c;
    }
    return true;
  }
};

}  // namespace

// Models numbered in topological order — every successor of an undecided state, other than itself, has a
// larger index — need neither graph analysis nor SCC search: one pass from the last state down with the
// closed form is exact (a state whose choices only loop gets 0, or infinity for rewards, which is what
// Prob0 and the almost-sure analysis would decide). carepath's own validation models are built this way.
// The order is checked while solving: a successor below its state that is not decided ends the pass
// (false), and run() starts over on the general path. Writes lo (and chosen with a policy) only.
template <bool HasReward, bool Policy, bool Maximize, bool HasAvoid>
bool Solver::Workspace::topological_pass(const BitSet* avoid, const BitSet& target) {
  const Model& m = *query.model;
  const auto n = static_cast<std::uint32_t>(m.state_count());
  lo.resize(n);
  if (Policy) chosen.resize(n);
  const OrderedPass<HasReward, Policy, Maximize, HasAvoid> pass{m.group_start().data(),
                                                                m.row_start().data(),
                                                                m.columns().data(),
                                                                m.values().data(),
                                                                HasReward ? query.reward->data() : nullptr,
                                                                target.word_data(),
                                                                HasAvoid ? avoid->word_data() : nullptr,
                                                                lo.data(),
                                                                Policy ? chosen.data() : nullptr};
  return m.is_dtmc() ? pass.solve_dtmc(n) : pass.solve_mdp(n);
}

// topological_pass for this query.
bool Solver::Workspace::ordered_pass(const BitSet* avoid, const BitSet& target) {
  const bool policy = query.options.produce_policy;
  if (!query.has_reward() && avoid != nullptr) {
    if (policy)
      return query.maximize() ? topological_pass<false, true, true, true>(avoid, target)
                              : topological_pass<false, true, false, true>(avoid, target);
    return query.maximize() ? topological_pass<false, false, true, true>(avoid, target)
                            : topological_pass<false, false, false, true>(avoid, target);
  }
  if (!query.has_reward()) {
    if (policy)
      return query.maximize() ? topological_pass<false, true, true>(avoid, target)
                              : topological_pass<false, true, false>(avoid, target);
    return query.maximize() ? topological_pass<false, false, true>(avoid, target)
                            : topological_pass<false, false, false>(avoid, target);
  }
  if (policy)
    return query.maximize() ? topological_pass<true, true, true>(avoid, target)
                            : topological_pass<true, true, false>(avoid, target);
  return query.maximize() ? topological_pass<true, false, true>(avoid, target)
                          : topological_pass<true, false, false>(avoid, target);
}

}  // namespace carepath::mdp
