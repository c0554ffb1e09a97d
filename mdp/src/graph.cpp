// Prob0A/Prob0E/Prob1E/Prob1A by backward search over the model's predecessor lists.
#include <carepath/mdp/graph.hpp>

namespace carepath::mdp {
namespace {

bool passable(const BitSet* avoid, const BitSet& target, StateIndex s) {
  return !target.test(s) && (avoid == nullptr || !avoid->test(s));
}

// Backward worklist search from the states already in `reached`: a passable predecessor s of a newly
// reached state t joins when joins(s, t) holds. With joins = true: existential backward reachability.
template <class Joins>
void backward_reach(const Model& m, const BitSet* avoid, const BitSet& target, BitSet& reached, GraphScratch& g,
                    Joins&& joins) {
  g.stack.clear();
  reached.for_each([&](std::size_t s) { g.stack.push_back(static_cast<StateIndex>(s)); });
  const BackwardGraph& b = backward_graph(m, g);
  const std::uint32_t* ps = b.start.data();
  const StateIndex* pred = b.sources.data();
  while (!g.stack.empty()) {
    const StateIndex t = g.stack.back();
    g.stack.pop_back();
    for (std::uint32_t i = ps[t]; i < ps[t + 1]; ++i) {
      const StateIndex s = pred[i];
      if (!reached.test(s) && passable(avoid, target, s) && joins(s, t)) {
        reached.set(s);
        g.stack.push_back(s);
      }
    }
  }
}

}  // namespace

const BackwardGraph& backward_graph(const Model& m, GraphScratch& g) {
  if (m.has_backward_graph() || m.state_count() == 0) return m.backward_graph();
  if (g.backward_of != &m) {
    g.backward.build(m);
    g.backward_of = &m;
  }
  return g.backward;
}

void prob0a(const Model& m, const BitSet* avoid, const BitSet& target, BitSet& out, GraphScratch& g) {
  out = target;
  backward_reach(m, avoid, target, out, g, [](StateIndex, StateIndex) { return true; });
  out.flip();
}

void prob0e(const Model& m, const BitSet* avoid, const BitSet& target, BitSet& out, GraphScratch& g) {
  // Least fixpoint of Y = target ∪ {s passable : every choice of s has a successor in Y} (Pmin > 0).
  const std::size_t n = m.state_count();
  const auto gs = m.group_start();
  const auto rs = m.row_start();
  const auto cols = m.columns();
  g.marked.assign(m.choice_count(), false);  // choice already known to hit Y
  g.counter.assign(n, 0);                   // per state: choices known to hit Y
  out = target;
  backward_reach(m, avoid, target, out, g, [&](StateIndex s, StateIndex t) {
    for (std::uint32_t c = gs[s]; c < gs[s + 1]; ++c) {
      if (g.marked.test(c)) continue;
      for (std::uint32_t j = rs[c]; j < rs[c + 1]; ++j) {
        if (cols[j] == t) {
          g.marked.set(c);
          ++g.counter[s];
          break;
        }
      }
    }
    return g.counter[s] == gs[s + 1] - gs[s];
  });
  out.flip();
}

void prob1e(const Model& m, const BitSet* avoid, const BitSet& target, BitSet& out, GraphScratch& g,
            const BitSet* choices) {
  // Greatest fixpoint: U := states with Pmax > 0; repeat V := states that reach target using only
  // choices that stay inside U; U := V; until stable.
  if (m.is_dtmc() && choices == nullptr) {
    // One choice per state: probability 1 exactly where no probability-0 state can be reached (O(m), where the
    // nested fixpoint below may need one round per layer of a long chain).
    BitSet& zero = g.other;
    prob0a(m, avoid, target, zero, g);
    out = zero;
    backward_reach(m, avoid, target, out, g, [](StateIndex, StateIndex) { return true; });
    out.flip();
    return;
  }
  const auto gs = m.group_start();
  const auto rs = m.row_start();
  const auto cols = m.columns();
  BitSet& u = g.other;
  u = target;
  backward_reach(m, avoid, target, u, g, [](StateIndex, StateIndex) { return true; });
  for (;;) {
    // s joins V if it has a choice with all successors in U and one in V: checked when a successor enters V.
    out = target;
    backward_reach(m, avoid, target, out, g, [&](StateIndex s, StateIndex) {
      if (!u.test(s)) return false;
      for (std::uint32_t c = gs[s]; c < gs[s + 1]; ++c) {
        if (choices != nullptr && !choices->test(c)) continue;
        bool all_in_u = true, hits_v = false;
        for (std::uint32_t j = rs[c]; j < rs[c + 1]; ++j) {
          all_in_u = all_in_u && u.test(cols[j]);
          hits_v = hits_v || out.test(cols[j]);
        }
        if (all_in_u && hits_v) return true;
      }
      return false;
    });
    if (out == u) return;
    u = out;
  }
}

void prob1a(const Model& m, const BitSet* avoid, const BitSet& target, const BitSet& prob0e_states, BitSet& out,
            GraphScratch& g) {
  // Pmin < 1 exactly where some scheduler reaches a Pmin = 0 state with positive probability.
  out = prob0e_states;
  backward_reach(m, avoid, target, out, g, [](StateIndex, StateIndex) { return true; });
  out.flip();
}

}  // namespace carepath::mdp
