// Normalisation and ordering of an SCC's equations: self-loops divided out (the form the sweeps iterate), and
// the exits-first Gauss–Seidel order of minimizing queries.
#include "workspace.hpp"

namespace carepath::mdp {

void Solver::Workspace::normalize(const LocalSystem& q) {
  // A choice that only loops has no value from iteration (0 for probabilities, infinite for rewards):
  // kept as a choice with constant 0 or infinity and no transitions. Sized first, filled by index.
  const double loop_value = query.loop_value();
  const std::uint32_t choices = q.choices();
  eq.norm.n = q.n;
  eq.norm.state_start.assign(q.state_choice_start.begin(), q.state_choice_start.end());
  eq.norm.choice_start.resize(choices + 1);
  eq.norm.b_lo.resize(choices);
  eq.norm.b_hi.resize(query.sound ? choices : 0);  // the upper bounds' constants: interval iteration only
  // An upper bound: self-loops are dropped; a choice without transitions here (all to solved states)
  // takes one slot for its padding transition, one that only loops reuses its loop's.
  std::size_t capacity = q.trans_target.size();
  for (std::uint32_t c = 0; c < choices; ++c) capacity += q.trans_start[c] == q.trans_start[c + 1] ? 1u : 0u;
  eq.norm.target.resize(capacity);
  eq.norm.p.resize(capacity);
  std::uint32_t kept = 0;
  eq.norm.padding_transitions = 0;
  eq.norm.choice_start[0] = 0;
  for (std::uint32_t c = 0; c < choices; ++c) {
    const std::uint32_t owner = q.choice_owner[c];
    const double ns = q.non_self[c];
    const std::uint32_t first = kept;
    if (ns <= 0.0) {
      eq.norm.b_lo[c] = loop_value;
      if (query.sound) eq.norm.b_hi[c] = loop_value;
    } else {
      eq.norm.b_lo[c] = q.b_lo[c] / ns;
      if (query.sound) eq.norm.b_hi[c] = q.b_hi[c] / ns;
      for (std::uint32_t j = q.trans_start[c]; j < q.trans_start[c + 1]; ++j) {
        if (q.trans_target[j] == owner) continue;
        eq.norm.target[kept] = q.trans_target[j];
        eq.norm.p[kept] = q.trans_p[j] / ns;
        ++kept;
      }
    }
    eq.norm.pad_if_empty(first, kept, owner, eq.norm.padding_transitions);
    eq.norm.choice_start[c + 1] = kept;
  }
  eq.norm.target.resize(kept);
  eq.norm.target.resize(kept + Normalized::kPrefetchDistance, 0);  // see Normalized
  eq.norm.p.resize(kept);
  eq.norm.previous_state_last();
}

// The Gauss–Seidel order of minimizing queries: the states with mass to solved states of positive value
// (or, for rewards, a rewarded choice) first, then the rest by backward breadth-first search from them, so
// each sweep carries the exits' values furthest. On zeroconf_N1000_K6 (default mode) Tarjan's finishing
// order needs 76 sweeps for Pmin, this one 73, and Rmin 58 against 53; for Pmax it is the other way round (15
// against 46, Rmax 14 against 57), so maximizing keeps Tarjan's order. Renumbers `local` to match.
void Solver::Workspace::order_from_exits(std::uint32_t* states, std::uint32_t count) {
  const Model& m = *query.model;
  const std::uint32_t* gs = m.group_start().data();
  const std::uint32_t* rs = m.row_start().data();
  const StateIndex* cols = m.columns().data();
  const BackwardGraph& backward = backward_graph(m, graph());
  const std::uint32_t* ps = backward.start.data();
  const StateIndex* pred = backward.sources.data();
  std::vector<std::uint32_t>& ordered = exits_first.ordered;
  ordered.clear();
  BitSet& seen = exits_first.seen;
  seen.assign(m.state_count(), false);
  for (std::uint32_t i = 0; i < count; ++i) {
    const StateIndex s = states[i];
    bool exits = false;
    for (std::uint32_t c = gs[s]; c < gs[s + 1] && !exits; ++c) {
      if (!pre.choice_ok.test(c)) continue;
      exits = query.has_reward() && (*query.reward)[c] != 0.0;  // for rewards, where value is collected
      for (std::uint32_t j = rs[c]; j < rs[c + 1] && !exits; ++j)
        exits = !scc.in_scc.test(cols[j]) && lo[cols[j]] > 0.0;
    }
    if (exits) {
      seen.set(s);
      ordered.push_back(s);
    }
  }
  if (ordered.empty()) return;  // nothing to spread (every value is 0): keep Tarjan's ordered
  for (std::size_t head = 0; head < ordered.size(); ++head) {
    detail::prefetch_lists_ahead(ordered.data(), head, ordered.size(), ps, pred);
    const StateIndex t = ordered[head];
    for (std::uint32_t i = ps[t]; i < ps[t + 1]; ++i) {
      const StateIndex s = pred[i];
      if (scc.in_scc.test(s) && !seen.test(s)) {
        seen.set(s);
        ordered.push_back(s);
      }
    }
  }
  for (std::uint32_t i = 0; i < count; ++i) {  // an SCC's states all reach an exit; kept for safety
    if (!seen.test(states[i])) ordered.push_back(states[i]);
  }
  std::copy(ordered.begin(), ordered.end(), states);
  for (std::uint32_t i = 0; i < count; ++i) scc.local[states[i]] = i;
}

}  // namespace carepath::mdp
