// Graph precomputation of a query: the states decided by Prob0/Prob1 (probabilities) or the almost-sure and
// zero-reward analyses (rewards), the candidate choices, and the policy on the decided states.
#include "workspace.hpp"

namespace carepath::mdp {

// The four graph algorithms (graph.hpp) through the analysis's kept sets (graph_set).
void Solver::Workspace::kept_prob0a(const BitSet* avoid, const BitSet& target, BitSet& out) {
  graph_set(GraphAlgorithm::kProb0A, avoid, target, nullptr, out,
            [&] { prob0a(*query.model, avoid, target, out, graph()); });
}
void Solver::Workspace::kept_prob0e(const BitSet* avoid, const BitSet& target, BitSet& out) {
  graph_set(GraphAlgorithm::kProb0E, avoid, target, nullptr, out,
            [&] { prob0e(*query.model, avoid, target, out, graph()); });
}
void Solver::Workspace::kept_prob1e(const BitSet* avoid, const BitSet& target, const BitSet* choices, BitSet& out) {
  graph_set(GraphAlgorithm::kProb1E, avoid, target, choices, out,
            [&] { prob1e(*query.model, avoid, target, out, graph(), choices); });
}
void Solver::Workspace::kept_prob1a(const BitSet* avoid, const BitSet& target, const BitSet& prob0e_states,
                                    BitSet& out) {
  graph_set(GraphAlgorithm::kProb1A, avoid, target, nullptr, out,
            [&] { prob1a(*query.model, avoid, target, prob0e_states, out, graph()); });
}

void Solver::Workspace::compute_one(const BitSet* avoid, const BitSet& target) {
  if (query.maximize())
    kept_prob1e(avoid, target, nullptr, pre.one);
  else
    kept_prob1a(avoid, target, pre.zero, pre.one);
}

void Solver::Workspace::precompute_reachability(const BitSet* avoid, const BitSet& target) {
  const Model& m = *query.model;
  // Prob0 makes the solution unique and is always needed. Prob1E (max) is put off (see run()): where every
  // SCC of the rest is a single state, the closed form gives the probability-1 states exactly 1 anyway.
  // Prob1A (min) is one backward search, cheaper than the SCC search it can make unnecessary.
  if (query.maximize())
    kept_prob0a(avoid, target, pre.zero);
  else
    kept_prob0e(avoid, target, pre.zero);
  pre.one_computed = query.options.produce_policy || !query.maximize();
  if (pre.one_computed)
    compute_one(avoid, target);
  else
    pre.one = target;
  const std::size_t n = m.state_count();
  pre.maybe.assign(n, true);
  for (std::size_t s = 0; s < n; ++s) {
    if (pre.zero.test(s)) {
      pre.maybe.reset(s);
      decide(s, 0.0);
    } else if (pre.one.test(s)) {
      pre.maybe.reset(s);
      decide(s, 1.0);
    }
  }
  pre.choice_ok.assign(m.choice_count(), true);
}

namespace {

// States that cannot collect a positive reward before the target (Rmax's value-0 states): those from which
// no rewarded choice is reachable without passing the target.
void states_without_reward_ahead(const Model& m, const std::vector<double>& reward, const BitSet& target, BitSet& out,
                                 GraphScratch& graph) {
  const std::size_t n = m.state_count();
  const auto gs = m.group_start();
  out.assign(n, false);
  for (std::size_t s = 0; s < n; ++s) {
    if (target.test(s)) continue;
    for (std::uint32_t c = gs[s]; c < gs[s + 1]; ++c) {
      if (reward[c] != 0.0) out.set(s);
    }
  }
  graph.stack.clear();
  // Where every state but the targets has a rewarded choice (leader_async's step counts), there is
  // nothing to spread: the search would only visit every transition to confirm it.
  if (out.count() + target.count() < n) {
    out.for_each([&](std::size_t s) { graph.stack.push_back(static_cast<StateIndex>(s)); });
  }
  const BackwardGraph& backward = backward_graph(m, graph);
  const std::uint32_t* ps = backward.start.data();
  const StateIndex* pred = backward.sources.data();
  while (!graph.stack.empty()) {  // can reach a rewarded choice without passing the target
    const StateIndex t = graph.stack.back();
    graph.stack.pop_back();
    for (std::uint32_t i = ps[t]; i < ps[t + 1]; ++i) {
      if (!out.test(pred[i]) && !target.test(pred[i])) {
        out.set(pred[i]);
        graph.stack.push_back(pred[i]);
      }
    }
  }
  out.flip();
}

// Per choice of an undecided state: not a candidate where it can reach an infinite-value state.
void exclude_choices_to_infinite(const Model& m, const BitSet& maybe, const BitSet& infinite, BitSet& choice_ok) {
  const auto gs = m.group_start();
  const auto rs = m.row_start();
  const auto cols = m.columns();
  maybe.for_each([&](std::size_t s) {
    for (std::uint32_t c = gs[s]; c < gs[s + 1]; ++c) {
      for (std::uint32_t j = rs[c]; j < rs[c + 1]; ++j) {
        if (infinite.test(cols[j])) {
          choice_ok.reset(c);
          break;
        }
      }
    }
  });
}

// Whether a path may pass through s: neither a target nor an avoid state.
bool passable(const BitSet* avoid, const BitSet& target, std::size_t s) {
  return !target.test(s) && (avoid == nullptr || !avoid->test(s));
}

// Pmax's policy on Prob1E: an attractor towards the target using choices that stay inside `one`.
void attractor_to_target(const Model& m, const BitSet* avoid, const BitSet& target, const BitSet& one,
                         std::vector<std::uint32_t>& chosen, Precomputation& pre, GraphScratch& graph) {
  const auto gs = m.group_start();
  const auto rs = m.row_start();
  const auto cols = m.columns();
  std::vector<std::uint32_t>& queue = pre.attractor_queue;
  queue.clear();
  BitSet& reached = pre.reached;
  reached = target;
  target.for_each([&](std::size_t s) { queue.push_back(static_cast<std::uint32_t>(s)); });
  const BackwardGraph& backward = backward_graph(m, graph);
  const std::uint32_t* ps = backward.start.data();
  const StateIndex* pred = backward.sources.data();
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const StateIndex t = queue[head];
    for (std::uint32_t i = ps[t]; i < ps[t + 1]; ++i) {
      const StateIndex s = pred[i];
      if (reached.test(s) || !one.test(s) || !passable(avoid, target, s)) continue;
      for (std::uint32_t c = gs[s]; c < gs[s + 1]; ++c) {
        bool inside = true, hits = false;
        for (std::uint32_t j = rs[c]; j < rs[c + 1]; ++j) {
          inside = inside && one.test(cols[j]);
          hits = hits || reached.test(cols[j]);
        }
        if (inside && hits) {
          chosen[s] = c;
          reached.set(s);
          queue.push_back(s);
          break;
        }
      }
    }
  }
}

// Pmin's policy on Prob0E: a choice that stays inside `zero`.
void stay_in_zero(const Model& m, const BitSet* avoid, const BitSet& target, const BitSet& zero,
                  std::vector<std::uint32_t>& chosen) {
  const auto gs = m.group_start();
  const auto rs = m.row_start();
  const auto cols = m.columns();
  for (std::size_t s = 0; s < m.state_count(); ++s) {
    if (!zero.test(s) || !passable(avoid, target, s)) continue;
    for (std::uint32_t c = gs[s]; c < gs[s + 1]; ++c) {
      bool inside = true;
      for (std::uint32_t j = rs[c]; j < rs[c + 1] && inside; ++j) inside = zero.test(cols[j]);
      if (inside) {
        chosen[s] = c;
        break;
      }
    }
  }
}

}  // namespace

void Solver::Workspace::precompute_reward(const BitSet& target) {
  const Model& m = *query.model;
  // Finite exactly where the target is reached almost surely: under every scheduler (max) or some (min).
  if (query.maximize()) {
    kept_prob0e(nullptr, target, pre.zero);
    kept_prob1a(nullptr, target, pre.zero, pre.one);
  } else {
    kept_prob1e(nullptr, target, nullptr, pre.one);
  }
  const std::size_t n = m.state_count();
  pre.infinite = pre.one;
  pre.infinite.flip();
  // Value exactly 0: for min, the target is reached almost surely by zero-reward choices; for max, no
  // positive reward can be collected before the target.
  BitSet& zero_reward = pre.zero_reward;
  if (query.maximize()) {
    states_without_reward_ahead(m, *query.reward, target, zero_reward, graph());
  } else {
    BitSet& free_choice = pre.free_choice;
    free_choice.assign(m.choice_count(), false);
    for (std::size_t c = 0; c < m.choice_count(); ++c) {
      if ((*query.reward)[c] == 0.0) free_choice.set(c);
    }
    kept_prob1e(nullptr, target, &free_choice, zero_reward);
  }
  pre.maybe.assign(n, false);
  for (std::size_t s = 0; s < n; ++s) {
    if (target.test(s)) {
      decide(s, 0.0);
    } else if (pre.infinite.test(s)) {
      decide(s, kInfinity);
    } else if (zero_reward.test(s)) {
      decide(s, 0.0);
    } else {
      pre.maybe.set(s);
    }
  }
  // A choice that can leave the almost-sure region has infinite value: never a candidate for min.
  pre.choice_ok.assign(m.choice_count(), true);
  if (pre.infinite.none()) return;
  exclude_choices_to_infinite(m, pre.maybe, pre.infinite, pre.choice_ok);
}

// Policies for the states fixed by graph analysis: for max, reach the target inside Prob1E; for min,
// stay inside Prob0E. Elsewhere (and for rewards) any choice is optimal.
void Solver::Workspace::graph_policy(const BitSet* avoid, const BitSet& target) {
  if (query.has_reward()) return;
  if (query.maximize())
    attractor_to_target(*query.model, avoid, target, pre.one, chosen, pre, graph());
  else
    stay_in_zero(*query.model, avoid, target, pre.zero, chosen);
}

}  // namespace carepath::mdp
