// The SCC driver: the undecided states decomposed into SCCs (reverse topological order), each solved in turn
// — a single state in closed form, a larger one by the method its plan gives.
#include "workspace.hpp"

#include <ranges>

namespace carepath::mdp {

// Single-state SCCs: x = max/min over choices of (r + sum_{t != s} p x_t) / (sum_{t != s} p).
inline void Solver::Workspace::solve_single(StateIndex s) {
  const Model& m = *query.model;
  const std::uint32_t* gs = m.group_start().data();
  const std::uint32_t* rs = m.row_start().data();
  const StateIndex* cols = m.columns().data();
  const double* vals = m.values().data();
  const double* rew = query.has_reward() ? query.reward->data() : nullptr;
  const double* xlo = lo.data();
  const double* xhi = hi.data();
  const double loop_value = rew != nullptr ? kInfinity : 0.0;
  const bool max = query.maximize();
  double best_lo = query.worst(), best_hi = query.worst();
  std::uint32_t best_c = kNone;
  std::uint32_t widest = 0;  // the most transitions of a choice (sound mode's rounding bound)
  // Sound mode, Pmax with Prob1E put off: this state's Pmax is exactly 1 when a choice leaves it (retrying
  // its self-loop) only for states of Pmax exactly 1 — found here in the SCC order, as Prob1E would, so
  // the state gets [1, 1] rather than 1 widened by the closed form's rounding.
  const bool track_one = pre.one_in_closed_forms;
  bool surely_one = false;
  for (std::uint32_t c = gs[s]; c < gs[s + 1]; ++c) {
    if (!pre.choice_ok.test(c)) continue;
    widest = std::max(widest, rs[c + 1] - rs[c]);
    double other = 0.0;
    double acc_lo = rew != nullptr ? rew[c] : 0.0;
    double acc_hi = acc_lo;
    bool only_to_one = track_one;
    for (std::uint32_t j = rs[c]; j < rs[c + 1]; ++j) {
      const StateIndex t = cols[j];
      if (t == s) continue;
      other += vals[j];
      acc_lo += vals[j] * xlo[t];
      if (query.sound) acc_hi += vals[j] * xhi[t];
      if (only_to_one && !pre.one.test(t)) only_to_one = false;
    }
    surely_one = surely_one || (only_to_one && other > 0.0);
    const double v_lo = other > 0.0 ? acc_lo / other : loop_value;  // a choice that only loops never arrives
    if (best_c == kNone || (max ? v_lo > best_lo : v_lo < best_lo)) {
      best_lo = v_lo;
      best_c = c;
    }
    if (query.sound) {
      const double v_hi = other > 0.0 ? acc_hi / other : loop_value;
      if (max ? v_hi > best_hi : v_hi < best_hi) best_hi = v_hi;
    }
  }
  if (best_c == kNone) {  // cannot happen after precomputation; keep the value defined
    best_lo = best_hi = loop_value;
    best_c = gs[s];
  }
  chosen[s] = best_c;
  if (surely_one) {
    pre.one.set(s);
    decide(s, 1.0);
    return;
  }
  lo[s] = best_lo;
  if (query.sound) hi[s] = best_hi;
  if (query.sound) widen_closed_form(s, widest);
}

void Solver::Workspace::solve_mdp_scc(const std::uint32_t* states, std::uint32_t count, const SccPlan& plan) {
  const bool collapse = plan.collapse;
  if (collapse) {
    collapse_end_components();
  } else {
    std::swap(eq.quotient,
              eq.sys);  // no end components to collapse: solve the SCC's own equations (sys is not used again)
    eq.quotient_of.resize(count);
    for (std::uint32_t i = 0; i < count; ++i) eq.quotient_of[i] = i;
  }
  if (plan.method == SccMethod::kPolicyIteration)
    policy_iteration(eq.quotient, plan.fallback);
  else
    iterate(plan.method, eq.quotient);
  write_back(states, count);
  // Policy: the quotient choice's owner takes it; other members of a collapsed end component walk
  // towards that owner inside the component.
  for (std::uint32_t i = 0; i < count; ++i) chosen[states[i]] = kNone;
  for (std::uint32_t q = 0; q < eq.quotient.n; ++q) {
    const std::uint32_t c = sol.policy[q];
    if (c == kNone || c >= eq.quotient.choices()) continue;
    chosen[query.model->state_of_choice(eq.quotient.choice_global[c])] = eq.quotient.choice_global[c];
  }
  if (collapse && eq.collapsed && query.options.produce_policy) {
    for (bool progress = true; progress;) {
      progress = false;
      for (std::uint32_t c = 0; c < eq.sys.choices(); ++c) {
        const std::uint32_t i = eq.sys.choice_owner[c];
        if (chosen[states[i]] != kNone || eq.sys.exits[c]) continue;
        bool inside = true, hits = false;
        for (std::uint32_t j = eq.sys.trans_start[c]; j < eq.sys.trans_start[c + 1]; ++j) {
          const std::uint32_t t = eq.sys.trans_target[j];
          inside = inside && eq.quotient_of[t] == eq.quotient_of[i];
          hits = hits || chosen[states[t]] != kNone;
        }
        if (inside && hits) {
          chosen[states[i]] = eq.sys.choice_global[c];
          progress = true;
        }
      }
    }
  }
  // Where the quotient took sys over, hand it back: each keeps the capacity it grew to, so the next solves
  // allocate nothing (swapping only one way made the second solve of a model grow sys again).
  if (!collapse || !eq.collapsed) std::swap(eq.quotient, eq.sys);
}

// The undecided states that reach no cycle, found from the bottom (Kahn's algorithm over the predecessor
// lists): a state whose undecided successors (itself aside) are all found is found next. Each is an SCC
// of its own, and in this order every state comes after its successors. Into scc.tarjan: the states at
// the front of `nodes`, start[k] = k for each, and per undecided state in `rindex` its successors not
// found (0 for the states found); returns how many, and sets `undecided` to the number of undecided
// states. Tarjan's search then walks only the rest, whose SCCs, their order and the order within each
// are what one search of every undecided state finds (no state found here leads to them). On
// firewire_impl_deadline800_delay3's Pmax, 1.56 million states and no cycle: the queue can load the next
// states' predecessor lists ahead, which a depth-first search, one state at a time, cannot.
std::uint32_t Solver::Workspace::peel_from_bottom(const std::uint32_t* srs, std::uint32_t& undecided) {
  const Model& m = *query.model;
  const auto n = static_cast<std::uint32_t>(m.state_count());
  const StateIndex* cols = m.columns().data();
  detail::TarjanScratch& t = scc.tarjan;
  t.rindex.resize(n);
  t.finished.resize(n);
  t.nodes.resize(n);
  std::uint32_t* pending = t.rindex.data();
  std::uint32_t* counted_by = t.finished.data();  // a successor's last counter, so that each counts once
  std::uint32_t* order = t.nodes.data();
  std::fill(counted_by, counted_by + n, kNone);
  std::uint32_t found = 0;
  undecided = 0;
  pre.maybe.for_each([&](std::size_t state) {
    ++undecided;
    const auto s = static_cast<std::uint32_t>(state);
    std::uint32_t successors = 0;
    for (std::uint32_t j = srs[s]; j < srs[s + 1]; ++j) {
      const StateIndex w = cols[j];
      if (w == s || counted_by[w] == s || !pre.maybe.test(w)) continue;
      counted_by[w] = s;
      ++successors;
    }
    pending[s] = successors;
    if (successors == 0) order[found++] = s;
  });
  const BackwardGraph& backward = backward_graph(m, graph());
  const std::uint32_t* ps = backward.start.data();
  const StateIndex* pred = backward.sources.data();
  for (std::uint32_t head = 0; head < found; ++head) {
    detail::prefetch_lists_ahead(order, head, found, ps, pred);
    const StateIndex v = order[head];
    for (std::uint32_t i = ps[v]; i < ps[v + 1]; ++i) {
      const StateIndex s = pred[i];
      if (s == v || !pre.maybe.test(s)) continue;
      if (--pending[s] == 0) order[found++] = s;
    }
  }
  t.start.resize(found);
  for (std::uint32_t k = 0; k < found; ++k) t.start[k] = k;
  return found;
}

// SCCs of the undecided states, over all their transitions, in reverse topological order.
void Solver::Workspace::decompose() {
  const Model& m = *query.model;
  const auto n = static_cast<std::uint32_t>(m.state_count());
  const std::uint32_t* gs = m.group_start().data();
  const std::uint32_t* rs = m.row_start().data();
  struct Roots {
    const BitSet* set;
    std::uint32_t n;
    struct Iter {
      const BitSet* set;
      std::uint32_t v, n;
      std::uint32_t operator*() const { return v; }
      Iter& operator++() {
        do ++v;
        while (v < n && !set->test(v));
        return *this;
      }
      bool operator!=(const Iter& o) const { return v != o.v; }
    };
    Iter begin() const {
      Iter first{set, 0, n};
      if (n > 0 && !set->test(0)) ++first;
      return first;
    }
    Iter end() const { return Iter{set, n, n}; }
  };
  // The same undecided states decomposed before on this model: the analysis's copy (solve_sccs reorders
  // the SCCs' states in place, so the kept one is copied, not lent).
  if (analysis != nullptr) {
    if (const detail::DecompositionEntry* e = analysis->find_decomposition(pre.maybe)) {
      ++analysis->counters.decomposition_hits;
      scc.tarjan.start.assign(e->start.begin(), e->start.end());
      scc.tarjan.nodes.assign(e->nodes.begin(), e->nodes.end());
      return;
    }
    ++analysis->counters.decomposition_misses;
  }
  // A state's transitions straight from one array: the search's step into a newly found state is then one
  // load it can prefetch, not the two dependent ones through the choice offsets. Built once per model when
  // there is an analysis.
  std::vector<std::uint32_t>& row_start = analysis != nullptr ? analysis->state_row_start : scc.state_row_start;
  if (analysis == nullptr || row_start.size() != std::size_t{n} + 1) {
    row_start.resize(std::size_t{n} + 1);
    for (std::uint32_t v = 0; v <= n; ++v) row_start[v] = rs[gs[v]];
  }
  const std::uint32_t* srs = row_start.data();
  // Small models' searches run in cache, where the peeling's own pass costs more than it saves (the
  // 57-move York model's general path: 10% more instructions a query); their search walks every state.
  constexpr std::uint32_t kPeelFromStates = 4096;
  const bool peel = n >= kPeelFromStates;
  std::uint32_t undecided = 0;
  const std::uint32_t peeled = peel ? peel_from_bottom(srs, undecided) : 0;
  if (peel && peeled == undecided) {  // no cycle: no search needed
    scc.tarjan.start.push_back(peeled);
    scc.tarjan.nodes.resize(peeled);
  } else {
    // The rest by Tarjan's search: the undecided states peel_from_bottom left, whose pending count (in
    // tarjan.rindex, read once per state before the search sets that state's word) is not 0; without the
    // peeling, every undecided state.
    const std::uint32_t* pending = peel ? scc.tarjan.rindex.data() : nullptr;
    detail::tarjan(
        n, m.columns().data(),
        [srs](std::uint32_t v) {
          return std::pair{srs[v], srs[v + 1]};
        },
        [&](std::uint32_t v) { return pre.maybe.test(v) && (!peel || pending[v] != 0); }, Roots{&pre.maybe, n},
        scc.tarjan, [srs](std::uint32_t w) { __builtin_prefetch(srs + w); }, peeled);
  }
  if (analysis != nullptr) {
    detail::DecompositionEntry& e = analysis->new_decomposition(pre.maybe);
    e.start.assign(scc.tarjan.start.begin(), scc.tarjan.start.end());
    e.nodes.assign(scc.tarjan.nodes.begin(), scc.tarjan.nodes.end());
  }
}

// Every query but the step-bounded: the ordered pass where the model's numbering allows it, else the
// precomputation, the SCC decomposition and each SCC solved in reverse topological order.
void Solver::Workspace::run(const BitSet* avoid, const BitSet& target) {
  Result& r = *query.result;
  r.status = SolveStatus::kConverged;
  r.iterations = 0;
  r.nonzero_sweeps = 0;
  r.sweep_seconds = 0.0;
  r.methods = kUsedGraph;
  // Predecessor lists built for an earlier model are not this one's; an analysis keeps its model's.
  if (analysis == nullptr) pre.graph.forget();
  const bool timed = query.options.measure_time;
  const auto t0 = timed ? Clock::now() : Clock::time_point{};
  // Sound mode takes the general path, whose closed forms bound their rounding (widen_closed_form).
  if (!query.sound && ordered_pass(avoid, target)) {
    r.methods = kUsedClosedForm;
    fill_exact_result(t0);
    return;
  }
  precompute(avoid, target);
  const auto t1 = timed ? Clock::now() : Clock::time_point{};
  if (pre.maybe.none()) {  // graph analysis decided every state
    scc.tarjan.start.assign(1, 0);
    scc.tarjan.nodes.clear();
  } else {
    decompose();
  }
  if (!pre.one_computed) complete_prob1(avoid, target);
  solve_sccs();
  const auto t2 = timed ? Clock::now() : Clock::time_point{};
  fill_result(t0, t1, t2);
}

// The general path's start: every state's value and choice reset, then the graph precomputation.
void Solver::Workspace::precompute(const BitSet* avoid, const BitSet& target) {
  const auto n = static_cast<std::uint32_t>(query.model->state_count());
  pre.one_in_closed_forms = false;
  lo.assign(n, 0.0);
  hi.assign(query.sound ? n : 0, 0.0);
  chosen.assign(n, kNone);
  scc.local.resize(n);
  if (!query.has_reward())
    precompute_reachability(avoid, target);
  else
    precompute_reward(target);
  if (query.options.produce_policy) graph_policy(avoid, target);
}

// Prob1E, put off by precompute_reachability, where the decomposition left an SCC of more than one state
// (every SCC a single state: the closed form gives the probability-1 states exactly 1 anyway). The SCC
// order stays valid for what is left; solve_sccs drops the decided states from each SCC.
void Solver::Workspace::complete_prob1(const BitSet* avoid, const BitSet& target) {
  const std::vector<std::uint32_t>& start = scc.tarjan.start;
  bool trivial = true;
  for (std::size_t k = 0; k + 1 < start.size() && trivial; ++k) trivial = start[k + 1] - start[k] == 1;
  if (!trivial) {
    compute_one(avoid, target);
    pre.maybe.for_each([&](std::size_t s) {
      if (pre.one.test(s)) {
        pre.maybe.reset(s);
        decide(s, 1.0);
      }
    });
    // Sound mode decomposes again without the states just decided: interval iteration in what is left of
    // an SCC that lost states, no longer strongly connected, needed 5443 sweeps where the SCCs of the rest
    // need 2294 (consensus_coin4_K2's Pmax) — the same SCCs and sweeps as with Prob1E computed first.
    if (query.sound) decompose();
  } else {
    pre.one_in_closed_forms = query.sound;
  }
  pre.one_computed = true;
}

// The SCCs in reverse topological order, each after the SCCs it reaches. They come in Tarjan's order, which
// jumps around the model's arrays: most are single states solved in a few nanoseconds once their data is in
// cache, so their loads (choice range, transition range, targets and probabilities, reward, the targets'
// values) are prefetched in stages a few SCCs ahead, each stage reading what the previous one brought in.
void Solver::Workspace::solve_sccs() {
  const Model& m = *query.model;
  Result& r = *query.result;
  scc.in_scc.assign(m.state_count(), false);
  const std::size_t scc_count = scc.tarjan.start.size() - 1;
  const std::uint32_t* p_gs = m.group_start().data();
  const std::uint32_t* p_rs = m.row_start().data();
  const StateIndex* p_cols = m.columns().data();
  const double* p_vals = m.values().data();
  const double* p_rew = query.has_reward() ? query.reward->data() : nullptr;
  const std::uint32_t* p_nodes = scc.tarjan.nodes.data();
  const std::uint32_t* p_start = scc.tarjan.start.data();
  auto first_state = [&](std::size_t component) { return p_nodes[p_start[component]]; };
  constexpr std::size_t kStage = 4;  // SCCs between prefetch stages
  for (std::size_t k = 0; k < scc_count; ++k) {
    if (r.status == SolveStatus::kCancelled) {
      widen_unsolved(k);
      break;
    }
    if (k + 3 * kStage < scc_count) __builtin_prefetch(p_gs + first_state(k + 3 * kStage));
    if (k + 2 * kStage < scc_count) {
      const std::uint32_t c = p_gs[first_state(k + 2 * kStage)];
      __builtin_prefetch(p_rs + c);
      if (p_rew != nullptr) __builtin_prefetch(p_rew + c);
    }
    if (k + kStage < scc_count) {
      const std::uint32_t j = p_rs[p_gs[first_state(k + kStage)]];
      __builtin_prefetch(p_cols + j);
      __builtin_prefetch(p_vals + j);
    }
    std::uint32_t* states = scc.tarjan.nodes.data() + scc.tarjan.start[k];
    const std::uint32_t count = undecided_states(states, scc.tarjan.start[k + 1] - scc.tarjan.start[k]);
    if (count == 0) continue;
    if (count == 1) {
      solve_single(states[0]);
      r.methods |= kUsedClosedForm;
      continue;
    }
    solve_scc(states, count);
  }
}

// A cancelled solve in sound mode: components first_component.. were never solved, so their states get the
// bounds that hold for any value (probabilities in [0, 1], rewards in [0, inf]); the solved ones keep theirs
// (an interrupted interval iteration's iterates are bounds too). Outside sound mode the values stay the
// estimate they are.
void Solver::Workspace::widen_unsolved(std::size_t first_component) {
  if (!query.sound) return;
  const std::size_t scc_count = scc.tarjan.start.size() - 1;
  const double top = query.has_reward() ? kInfinity : 1.0;
  for (std::size_t k = first_component; k < scc_count; ++k) {
    for (std::uint32_t i = scc.tarjan.start[k]; i < scc.tarjan.start[k + 1]; ++i) {
      const std::uint32_t s = scc.tarjan.nodes[i];
      if (!pre.maybe.test(s)) continue;
      lo[s] = 0.0;
      hi[s] = top;
    }
  }
}

// The SCC's states still undecided (complete_prob1 may have decided some), moved to its front in order.
std::uint32_t Solver::Workspace::undecided_states(std::uint32_t* states, std::uint32_t count) const {
  if (count == 1) return pre.maybe.test(states[0]) ? 1 : 0;
  std::uint32_t kept = 0;
  for (std::uint32_t i = 0; i < count; ++i) {
    if (pre.maybe.test(states[i])) states[kept++] = states[i];
  }
  return kept;
}

// An SCC of more than one state, by its plan. Tarjan's order within it — the order the states' searches
// ended in, so successors come first except along the search's back edges — is what makes Gauss–Seidel
// converge fast here: index order tripled the sweeps on zeroconf, and the search stack's order took 215
// sweeps for zeroconf_N1000_K6's four properties where this one takes 155.
void Solver::Workspace::solve_scc(std::uint32_t* states, std::uint32_t count) {
  for (std::uint32_t i = 0; i < count; ++i) scc.in_scc.set(states[i]);
  SccPlan plan = plan_scc(states, count, false);
  // The exits-first order, after which the scan's split for a second thread no longer holds: one builds.
  auto order_exits_first = [&] {
    order_from_exits(states, count);
    plan.shape.split_state = 0;
  };
  if (plan.exits_first) order_exits_first();
  if (plan.in_place) {
    build_normalized(states, count, plan.shape, plan.end_components_after_build);
    if (plan.end_components_after_build && may_have_end_component(count, true)) {
      // Not in place after all: the LocalSystem, its end components collapsed (the states are in the
      // exits-first order already where the first plan put them so).
      const bool ordered = plan.exits_first;
      plan = plan_scc(states, count, true);
      if (plan.exits_first && !ordered) order_exits_first();
    }
  }
  if (plan.in_place) {
    if (plan.method == SccMethod::kIntervalIteration) {
      if (plan.policy_start && !bound_estimate_in_place()) {
        // Interval iteration as planned without the estimate: in the exits-first order, built again.
        order_exits_first();
        build_normalized(states, count, plan.shape, false);
        plan.policy_start = false;
      }
      if (!plan.policy_start) iterate_intervals();
    } else {
      iterate_values(plan.policy_start);
    }
    for (std::uint32_t i = 0; i < count; ++i) {
      lo[states[i]] = sol.xl[i];
      if (query.sound) hi[states[i]] = sol.xu[i];
      chosen[states[i]] = eq.norm.choice_global[sol.policy[i]];
    }
  } else {
    build_local(states, count, plan.shape);
    if (plan.method == SccMethod::kLinear) {
      solve_dtmc_scc(states, count, plan);
    } else {
      solve_mdp_scc(states, count, plan);
    }
  }
  for (std::uint32_t i = 0; i < count; ++i) scc.in_scc.reset(states[i]);
}

}  // namespace carepath::mdp
