// Reachability and expected total reward on a Model: graph precomputation, SCC decomposition of the
// undecided states in reverse topological order, and per SCC closed form / LU / policy iteration /
// Gauss–Seidel / interval iteration, with end components collapsed where a fixpoint would not be unique.
#include <carepath/mdp/graph.hpp>
#include <carepath/mdp/solver.hpp>

#include "linear.hpp"
#include "tarjan.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <ranges>
#include <cmath>
#include <numeric>
#include <string>
#include <type_traits>

namespace carepath::mdp {

std::string method_names(std::uint32_t methods) {
  static constexpr std::pair<std::uint32_t, const char*> kNames[] = {
      {kUsedGraph, "graph"},          {kUsedClosedForm, "closed-form"},          {kUsedLinearSolve, "lu"},
      {kUsedPolicyIteration, "policy-iteration"}, {kUsedGaussSeidel, "gauss-seidel"}, {kUsedIntervalIteration, "interval-iteration"},
      {kUsedStepBounded, "bounded-steps"}};
  std::string out;
  for (const auto& [bit, name] : kNames) {
    if ((methods & bit) != 0) {
      if (!out.empty()) out += '+';
      out += name;
    }
  }
  return out.empty() ? "none" : out;
}

std::string_view status_name(SolveStatus status) {
  switch (status) {
    case SolveStatus::kConverged: return "converged";
    case SolveStatus::kIterationCap: return "iteration-cap";
    case SolveStatus::kCancelled: return "cancelled";
  }
  return "unknown";
}

// x86-64 with GCC or Clang: the sweeps are also compiled for FMA and picked at run time (cpu_has_fma).
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define CAREPATH_FMA_CLONES 1
#else
#define CAREPATH_FMA_CLONES 0
#endif

namespace {

using Clock = std::chrono::steady_clock;
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr double kUlp = std::numeric_limits<double>::epsilon();

// The sweeps' stopping test: SolverOptions::epsilon (at least 0, so that a sweep that changes nothing always
// stops the iteration), relative or absolute.
struct Closeness {
  Closeness(double eps, bool rel) : epsilon(eps > 0.0 ? eps : 0.0), relative(rel) {}
  // Interval iteration's test: the bounds [lo, hi] are within epsilon (false for a NaN gap).
  [[nodiscard]] bool gap_within(double lo, double hi) const {
    return hi - lo <= (relative ? epsilon * std::abs(lo) : epsilon);
  }
  double epsilon;
  bool relative;
};

// Whether the CPU has fused multiply-add (then the sweeps' FMA build runs; see multiply_add).
bool cpu_has_fma() {
#if CAREPATH_FMA_CLONES
  __builtin_cpu_init();
  return __builtin_cpu_supports("fma") != 0;
#else
  return false;
#endif
}

// The equations of one SCC (or its quotient after collapsing end components): per local state its
// candidate choices; per choice the constant part (reward plus mass to already solved states, as a
// lower and an upper bound) and the transitions inside the SCC.
struct LocalSystem {
  std::uint32_t n = 0;
  std::vector<std::uint32_t> state_choice_start;  // n + 1
  std::vector<std::uint32_t> choice_global;       // model choice index
  std::vector<std::uint32_t> choice_owner;        // local (or quotient) state owning the choice
  std::vector<double> b_lo, b_hi;                 // constant part
  std::vector<double> non_self;                   // probability mass not returning to the owner
  std::vector<double> external;                   // probability mass leaving the SCC
  std::vector<std::uint8_t> exits;                // some mass leaves the SCC
  std::vector<std::uint32_t> trans_start;         // per choice
  std::vector<std::uint32_t> trans_target;        // local state
  std::vector<double> trans_p;

  [[nodiscard]] std::uint32_t choices() const { return static_cast<std::uint32_t>(choice_global.size()); }
  // Sizes every array for n states and at most `choice_count` choices and `transition_count` transitions,
  // to be filled by index; trim() cuts them to what was filled.
  void resize(std::uint32_t states, std::uint32_t choice_count, std::size_t transition_count) {
    n = states;
    state_choice_start.resize(states + 1);
    choice_global.resize(choice_count);
    choice_owner.resize(choice_count);
    b_lo.resize(choice_count);
    b_hi.resize(choice_count);
    non_self.resize(choice_count);
    external.resize(choice_count);
    exits.resize(choice_count);
    trans_start.resize(choice_count + 1);
    trans_target.resize(transition_count);
    trans_p.resize(transition_count);
  }
  void trim(std::uint32_t choice_count, std::size_t transition_count) {
    resize(n, choice_count, transition_count);
  }
};

// Size of an SCC's equations: candidate choices and transitions; whether each state has one candidate.
struct LocalShape {
  std::uint32_t choices = 0, transitions = 0;
  bool dtmc = true;
};

// The iteration form of a LocalSystem: self-loops divided out once, so a choice's value is
// b' + sum p' x_t over the other states (p' = p / non_self, b' = b / non_self).
// A state's lower and upper bound, iterated together: one gather brings both.
struct Bounds {
  double lo, hi;
};

struct Normalized {
  // The sweep prefetches the iterate of the transition this far ahead (its reads of x are a gather the
  // hardware cannot predict; 15-25% off zeroconf's sweeps); `target` is padded with as many zeros. 96
  // since the sweep's loops were tightened (fewer instructions a transition, so further to look ahead):
  // zeroconf_N1000_K6's four systems 1.46-1.65 -> 1.44-1.46 ns per nonzero on a standalone copy of the
  // sweep, where 192 was level with 96 and 128 and 256 fell between 64 and 96.
  static constexpr std::uint32_t kPrefetchDistance = 96;
  std::uint32_t n = 0;
  std::vector<std::uint32_t> state_start;   // n + 1, into choices
  std::vector<std::uint32_t> choice_start;  // choices + 1, into transitions
  std::vector<std::uint32_t> target;
  std::vector<double> p, b_lo, b_hi;
  std::vector<std::uint32_t> choice_global;  // model choice per choice (build_normalized only)
  // Every choice has a transition, so that the sweep's loop over a choice's transitions needs no test
  // before its first (one compare and branch a choice fewer; 6-9% fewer sweep instructions on zeroconf):
  // a choice with none of its own gets one of probability 0 to its own state, whose value is finite in
  // every iterate (states with infinite values are decided before any iteration). Not nonzeros: these
  // are left out of Result::nonzero_sweeps.
  std::uint32_t padding_transitions = 0;
  [[nodiscard]] std::size_t nonzeros() const { return p.size() - padding_transitions; }
  // Both builders, after a choice's transitions [first, kept): its padding transition where it has none.
  void pad_if_empty(std::uint32_t first, std::uint32_t& kept, std::uint32_t state) {
    if (kept != first) return;
    target[kept] = state;
    p[kept] = 0.0;
    ++kept;
    ++padding_transitions;
  }

  // In Gauss–Seidel order state i often reads state i - 1, written just before it. With that product summed
  // last in its choice, only the choice's last step waits on the write. Alone level with the stored order;
  // with fused multiply-adds 2-7% faster than FMA alone (docs/benchmarks.md). Changes only each sum's order.
  void previous_state_last() {
    for (std::uint32_t i = 1; i < n; ++i) {
      for (std::uint32_t c = state_start[i]; c < state_start[i + 1]; ++c) {
        const std::uint32_t last = choice_start[c + 1] - 1;
        for (std::uint32_t j = choice_start[c]; j < last; ++j) {
          if (target[j] != i - 1) continue;
          std::swap(target[j], target[last]);
          std::swap(p[j], p[last]);
          break;
        }
      }
    }
  }

  // Choice c's value for the iterate x: b' + sum p' x_t.
  [[nodiscard]] double choice_value(std::uint32_t c, const std::vector<double>& x) const {
    double v = b_lo[c];
    for (std::uint32_t j = choice_start[c]; j < choice_start[c + 1]; ++j) v += p[j] * x[target[j]];
    return v;
  }
};

}  // namespace

struct Solver::Workspace {
  GraphScratch graph;
  BitSet zero, one, maybe, infinite, in_scc, choice_ok;
  std::vector<double> lo, hi;  // per state: value (lo) and upper bound (hi, sound mode only)
  std::vector<std::uint32_t> chosen;  // per state: chosen global choice (policy), kNone if unset
  std::vector<std::uint32_t> local;   // state -> local index within the current SCC
  detail::TarjanScratch tarjan, local_tarjan;
  std::vector<std::uint32_t> state_row_start;  // n + 1: state v's transitions, for the SCC search
  LocalSystem sys, quotient;
  std::vector<std::uint32_t> quotient_of;  // local state -> quotient state
  std::vector<std::uint32_t> state_q, order, order_start;  // collapse_end_components: grouping by quotient state
  std::vector<std::uint8_t> is_ec;
  bool collapsed = false;  // collapse_end_components built a quotient (else it took sys over)
  std::vector<std::uint32_t> adj_start, adj_target;  // local adjacency for MEC search
  std::vector<std::uint8_t> active;   // per local choice: candidate for an end component
  std::vector<std::uint32_t> rev_start, rev_choice;  // reverse adjacency of a LocalSystem
  std::vector<std::uint32_t> policy_local;  // per quotient state: chosen local choice
  std::vector<std::uint32_t> policy_before;  // sweep_ahead: the policy to return to
  std::vector<std::uint32_t> policy_chunk;   // sweep_ahead: the improved policy after the last chunk
  std::vector<double> xl, xu, xv;       // local values
  std::vector<Bounds> xb;               // interval iteration: both bounds of a state side by side
  Normalized norm;
  std::vector<std::uint32_t> queue;
  detail::LinearSystem linear;
  detail::AbsorbingSystem absorbing;
  std::vector<double> dense;
  detail::BlockScratch blocks;

  // Query state.
  const Model* model = nullptr;
  const std::vector<double>* reward = nullptr;  // per choice, or null for probabilities
  Objective objective = Objective::kMaximize;
  SolverOptions options;
  bool sound = false;
  Result* result = nullptr;

  [[nodiscard]] bool maximize() const { return objective == Objective::kMaximize; }
  [[nodiscard]] bool better(double candidate, double incumbent) const {
    return maximize() ? candidate > incumbent : candidate < incumbent;
  }
  [[nodiscard]] double worst() const { return maximize() ? -kInfinity : kInfinity; }
  [[nodiscard]] bool cancelled() const { return options.cancel != nullptr && options.cancel->load(std::memory_order_relaxed); }

  void run(const BitSet* avoid, const BitSet& target);
  void precompute_reachability(const BitSet* avoid, const BitSet& target);
  void precompute_reward(const BitSet& target);
  void compute_one(const BitSet* avoid, const BitSet& target);
  void decompose();
  // HasAvoid: an avoid set is given (probabilities only); without one, its tests are compiled out (the
  // validation path, `F target`: 12% fewer instructions per solve of the 61-state York model, callgrind).
  template <bool HasReward, bool Policy, bool Maximize, bool HasAvoid = false>
  bool topological_pass(const BitSet* avoid, const BitSet& target);
  bool ordered_pass(const BitSet* avoid, const BitSet& target) {  // topological_pass for this query
    const bool policy = options.produce_policy;
    if (reward == nullptr && avoid != nullptr) {
      if (policy) return maximize() ? topological_pass<false, true, true, true>(avoid, target) : topological_pass<false, true, false, true>(avoid, target);
      return maximize() ? topological_pass<false, false, true, true>(avoid, target) : topological_pass<false, false, false, true>(avoid, target);
    }
    if (reward == nullptr) {
      if (policy) return maximize() ? topological_pass<false, true, true>(avoid, target) : topological_pass<false, true, false>(avoid, target);
      return maximize() ? topological_pass<false, false, true>(avoid, target) : topological_pass<false, false, false>(avoid, target);
    }
    if (policy) return maximize() ? topological_pass<true, true, true>(avoid, target) : topological_pass<true, true, false>(avoid, target);
    return maximize() ? topological_pass<true, false, true>(avoid, target) : topological_pass<true, false, false>(avoid, target);
  }
  void fill_exact_result(std::chrono::steady_clock::time_point t0);
  void fill_result(std::chrono::steady_clock::time_point t0, std::chrono::steady_clock::time_point t1,
                   std::chrono::steady_clock::time_point t2);
  bool one_computed = true;
  void graph_policy(const BitSet* avoid, const BitSet& target);
  void solve_single(StateIndex s);
  void build_local(const std::uint32_t* states, std::uint32_t count, const LocalShape& shape);
  void solve_dtmc_scc(const std::uint32_t* states, std::uint32_t count);
  void solve_mdp_scc(const std::uint32_t* states, std::uint32_t count, bool upstream_exact);
  void collapse_end_components();
  void build_reverse(const LocalSystem& q);
  bool attractor_policy(const LocalSystem& q);
  bool evaluate_policy(const LocalSystem& q, const std::vector<double>& b, std::vector<double>& x);
  // by_blocks: the chain may fall apart into strongly connected blocks (a policy's, inside an MDP's SCC).
  bool solve_fixed_choices(const LocalSystem& q, const std::vector<std::uint32_t>& choice_of, const std::vector<double>& b,
                           std::vector<double>& x, bool by_blocks);
  void policy_iteration(const LocalSystem& q);
  static constexpr std::uint64_t kRoundsBeforeSweeps = 8, kSweepsAhead = 1000, kSweepChunk = 16;
  bool sweep_ahead(const LocalSystem& q);
  void value_iteration(const LocalSystem& q) {
    normalize(q);
    iterate_values();
  }
  void normalize(const LocalSystem& q);
  // ec_candidates: also gather the choices collapsing would consider, for may_have_end_component().
  LocalShape scan_local(const std::uint32_t* states, std::uint32_t count, bool ec_candidates);
  void prefetch_ahead(const std::uint32_t* states, std::uint32_t count, std::uint32_t i) const;
  // The loop the systems of an SCC are built by: its states in order (prefetching ahead), on_state(i, s),
  // then on_choice(i, s, c) for each candidate choice (choice_ok) of the state.
  template <class OnState, class OnChoice>
  void for_each_candidate(const std::uint32_t* states, std::uint32_t count, OnState&& on_state, OnChoice&& on_choice) {
    const std::uint32_t* gs = model->group_start().data();
    for (std::uint32_t i = 0; i < count; ++i) {
      prefetch_ahead(states, count, i);
      const StateIndex s = states[i];
      on_state(i, s);
      for (std::uint32_t c = gs[s]; c < gs[s + 1]; ++c) {
        if (choice_ok.test(c)) on_choice(i, s, c);
      }
    }
  }
  bool iterates_in_place(std::uint32_t count, bool dtmc, bool upstream_exact) const;
  bool may_have_end_component(std::uint32_t count);
  bool candidate_loops_only = false;  // scan_local with ec_candidates: some candidate choice only loops
  // Whether the fixpoint needs end components collapsed to be unique (Pmax: all; Rmin: zero-reward ones).
  [[nodiscard]] bool needs_collapse() const { return reward == nullptr ? maximize() : !maximize(); }
  [[nodiscard]] Method mdp_scc_method(std::uint32_t count, bool upstream_exact) const;
  void build_normalized(const std::uint32_t* states, std::uint32_t count, const LocalShape& shape);
  void order_from_exits(std::uint32_t* states, std::uint32_t count);
  void iterate_values();
  void iterate_intervals();
  template <bool Maximize>
  bool sweep(std::vector<double>& x, const std::vector<double>& b) const;
  template <bool Maximize>
  bool sweep_bounds(std::vector<Bounds>& x) const;
  const bool cpu_fma = cpu_has_fma();  // read once per solver
  // The sweeps use fused multiply-adds (SolverOptions::fused_multiply_add, where the CPU has them).
  [[nodiscard]] bool fused() const { return options.fused_multiply_add && cpu_fma; }
  [[nodiscard]] Closeness closeness() const { return {options.epsilon, options.relative}; }
  bool sweep_any(std::vector<double>& x, const std::vector<double>& b) const {
    return maximize() ? sweep<true>(x, b) : sweep<false>(x, b);
  }
  void interval_iteration(const LocalSystem& q) {
    normalize(q);
    iterate_intervals();
  }
  double choice_value(const LocalSystem& q, std::uint32_t c, const std::vector<double>& x, const std::vector<double>& b) const;
  void greedy_policy(const std::vector<double>& x);
  void write_back(const std::uint32_t* states, std::uint32_t count);
};

// ---------------------------------------------------------------------------------------------
// Precomputation

void Solver::Workspace::compute_one(const BitSet* avoid, const BitSet& target) {
  if (maximize()) prob1e(*model, avoid, target, one, graph);
  else prob1a(*model, avoid, target, zero, one, graph);
}

void Solver::Workspace::precompute_reachability(const BitSet* avoid, const BitSet& target) {
  const Model& m = *model;
  // Prob0 makes the solution unique and is always needed. Prob1E (max) is put off (see run()): where every
  // SCC of the rest is a single state, the closed form gives the probability-1 states exactly 1 anyway.
  // Prob1A (min) is one backward search, cheaper than the SCC search it can make unnecessary.
  if (maximize()) prob0a(m, avoid, target, zero, graph);
  else prob0e(m, avoid, target, zero, graph);
  one_computed = options.produce_policy || sound || !maximize();
  if (one_computed) compute_one(avoid, target);
  else one = target;
  const std::size_t n = m.state_count();
  maybe.assign(n, true);
  for (std::size_t s = 0; s < n; ++s) {
    if (zero.test(s)) {
      maybe.reset(s);
      lo[s] = hi[s] = 0.0;
    } else if (one.test(s)) {
      maybe.reset(s);
      lo[s] = hi[s] = 1.0;
    }
  }
  choice_ok.assign(m.choice_count(), true);
}

void Solver::Workspace::precompute_reward(const BitSet& target) {
  const Model& m = *model;
  // Finite exactly where the target is reached almost surely: under every scheduler (max) or some (min).
  if (maximize()) {
    prob0e(m, nullptr, target, zero, graph);
    prob1a(m, nullptr, target, zero, one, graph);
  } else {
    prob1e(m, nullptr, target, one, graph);
  }
  const std::size_t n = m.state_count();
  infinite = one;
  infinite.flip();
  // Value exactly 0: for min, the target is reached almost surely by zero-reward choices; for max, no
  // positive reward can be collected before the target.
  const auto gs = m.group_start();
  const auto rs = m.row_start();
  const auto cols = m.columns();
  BitSet& zero_reward = in_scc;  // scratch until the SCC loop
  if (maximize()) {
    zero_reward.assign(n, false);
    for (std::size_t s = 0; s < n; ++s) {
      if (target.test(s)) continue;
      for (std::uint32_t c = gs[s]; c < gs[s + 1]; ++c) {
        if ((*reward)[c] != 0.0) zero_reward.set(s);
      }
    }
    graph.stack.clear();
    // Where every state but the targets has a rewarded choice (leader_async's step counts), there is
    // nothing to spread: the search would only visit every transition to confirm it.
    if (zero_reward.count() + target.count() < n) {
      zero_reward.for_each([&](std::size_t s) { graph.stack.push_back(static_cast<StateIndex>(s)); });
    }
    const BackwardGraph& backward = backward_graph(m, graph);
    const std::uint32_t* ps = backward.start.data();
    const StateIndex* pred = backward.sources.data();
    while (!graph.stack.empty()) {  // can reach a rewarded choice without passing the target
      const StateIndex t = graph.stack.back();
      graph.stack.pop_back();
      for (std::uint32_t i = ps[t]; i < ps[t + 1]; ++i) {
        if (!zero_reward.test(pred[i]) && !target.test(pred[i])) {
          zero_reward.set(pred[i]);
          graph.stack.push_back(pred[i]);
        }
      }
    }
    zero_reward.flip();
  } else {
    BitSet& free_choice = graph.other;
    free_choice.assign(m.choice_count(), false);
    for (std::size_t c = 0; c < m.choice_count(); ++c) {
      if ((*reward)[c] == 0.0) free_choice.set(c);
    }
    BitSet mask = free_choice;  // prob1e uses graph.other itself
    prob1e(m, nullptr, target, zero_reward, graph, &mask);
  }
  maybe.assign(n, false);
  for (std::size_t s = 0; s < n; ++s) {
    if (target.test(s)) {
      lo[s] = hi[s] = 0.0;
    } else if (infinite.test(s)) {
      lo[s] = hi[s] = kInfinity;
    } else if (zero_reward.test(s)) {
      lo[s] = hi[s] = 0.0;
    } else {
      maybe.set(s);
    }
  }
  // A choice that can leave the almost-sure region has infinite value: never a candidate for min.
  choice_ok.assign(m.choice_count(), true);
  if (infinite.none()) return;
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

// Policies for the states fixed by graph analysis: for max, reach the target inside Prob1E; for min,
// stay inside Prob0E. Elsewhere any choice is optimal.
void Solver::Workspace::graph_policy(const BitSet* avoid, const BitSet& target) {
  const Model& m = *model;
  const auto gs = m.group_start();
  const auto rs = m.row_start();
  const auto cols = m.columns();
  const std::size_t n = m.state_count();
  auto passable = [&](std::size_t s) { return !target.test(s) && (avoid == nullptr || !avoid->test(s)); };
  if (reward == nullptr && maximize()) {
    // Attractor towards the target using choices that stay inside `one`.
    queue.clear();
    BitSet& reached = graph.marked;
    reached = target;
    target.for_each([&](std::size_t s) { queue.push_back(static_cast<std::uint32_t>(s)); });
    const BackwardGraph& backward = backward_graph(m, graph);
    const std::uint32_t* ps = backward.start.data();
    const StateIndex* pred = backward.sources.data();
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const StateIndex t = queue[head];
      for (std::uint32_t i = ps[t]; i < ps[t + 1]; ++i) {
        const StateIndex s = pred[i];
        if (reached.test(s) || !one.test(s) || !passable(s)) continue;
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
  } else if (reward == nullptr) {
    for (std::size_t s = 0; s < n; ++s) {
      if (!zero.test(s) || !passable(s)) continue;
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
}

// ---------------------------------------------------------------------------------------------
// Single-state SCCs: x = max/min over choices of (r + sum_{t != s} p x_t) / (sum_{t != s} p).

inline void Solver::Workspace::solve_single(StateIndex s) {
  const Model& m = *model;
  const std::uint32_t* gs = m.group_start().data();
  const std::uint32_t* rs = m.row_start().data();
  const StateIndex* cols = m.columns().data();
  const double* vals = m.values().data();
  const double* rew = reward != nullptr ? reward->data() : nullptr;
  const double* xlo = lo.data();
  const double* xhi = hi.data();
  const double loop_value = rew != nullptr ? kInfinity : 0.0;
  const bool max = maximize();
  double best_lo = worst(), best_hi = worst();
  std::uint32_t best_c = kNone;
  for (std::uint32_t c = gs[s]; c < gs[s + 1]; ++c) {
    if (!choice_ok.test(c)) continue;
    double other = 0.0;
    double acc_lo = rew != nullptr ? rew[c] : 0.0;
    double acc_hi = acc_lo;
    for (std::uint32_t j = rs[c]; j < rs[c + 1]; ++j) {
      const StateIndex t = cols[j];
      if (t == s) continue;
      other += vals[j];
      acc_lo += vals[j] * xlo[t];
      if (sound) acc_hi += vals[j] * xhi[t];
    }
    const double v_lo = other > 0.0 ? acc_lo / other : loop_value;  // a choice that only loops never arrives
    if (best_c == kNone || (max ? v_lo > best_lo : v_lo < best_lo)) {
      best_lo = v_lo;
      best_c = c;
    }
    if (sound) {
      const double v_hi = other > 0.0 ? acc_hi / other : loop_value;
      if (max ? v_hi > best_hi : v_hi < best_hi) best_hi = v_hi;
    }
  }
  if (best_c == kNone) {  // cannot happen after precomputation; keep the value defined
    best_lo = best_hi = loop_value;
    best_c = gs[s];
  }
  lo[s] = best_lo;
  hi[s] = sound ? best_hi : best_lo;
  chosen[s] = best_c;
}

// ---------------------------------------------------------------------------------------------
// Local systems of multi-state SCCs

// Loops over an SCC's states (in Tarjan's order, which jumps around the model's arrays) call this at
// position i: it prefetches in three stages, each reading what the one before brought in — the choice
// offset of the state 12 on, the transition offset of the state 8 on, the targets and probabilities of
// the state 4 on (leader_async6's 57 policy-iteration SCCs waited on these loads).
void Solver::Workspace::prefetch_ahead(const std::uint32_t* states, std::uint32_t count, std::uint32_t i) const {
  const std::uint32_t* gs = model->group_start().data();
  const std::uint32_t* rs = model->row_start().data();
  if (i + 12 < count) __builtin_prefetch(gs + states[i + 12]);
  if (i + 8 < count) __builtin_prefetch(rs + gs[states[i + 8]]);
  if (i + 4 < count) {
    const std::uint32_t j = rs[gs[states[i + 4]]];
    __builtin_prefetch(model->columns().data() + j);
    __builtin_prefetch(model->values().data() + j);
  }
}

// Numbers the SCC's states locally and counts their candidate choices and transitions, so that the
// systems below are sized first and filled by index (growing them by push_back copied and faulted in each
// array about twice over on large SCCs).
LocalShape Solver::Workspace::scan_local(const std::uint32_t* states, std::uint32_t count, bool ec_candidates) {
  const std::uint32_t* rs = model->row_start().data();
  const StateIndex* cols = model->columns().data();
  const double* rew = reward != nullptr ? reward->data() : nullptr;
  LocalShape shape;
  std::uint32_t ok = 1;  // candidate choices of the state before
  if (ec_candidates) {
    adj_start.resize(std::size_t{count} + 1);
    adj_target.clear();
    candidate_loops_only = false;
  }
  for_each_candidate(
      states, count,
      [&](std::uint32_t i, StateIndex s) {
        local[s] = i;
        shape.dtmc = shape.dtmc && ok == 1;
        ok = 0;
        if (ec_candidates) adj_start[i] = static_cast<std::uint32_t>(adj_target.size());
      },
      [&](std::uint32_t, StateIndex s, std::uint32_t c) {
        ++ok;
        ++shape.choices;
        shape.transitions += rs[c + 1] - rs[c];
        // The choices collapsing would consider: never leaving the SCC and, for Rmin, collecting nothing.
        // Their targets go in as model states (not all have a local index yet); see may_have_end_component.
        if (!ec_candidates || (rew != nullptr && rew[c] != 0.0)) return;
        bool inside = true, loops = true;
        for (std::uint32_t j = rs[c]; j < rs[c + 1] && inside; ++j) {
          inside = in_scc.test(cols[j]);
          loops = loops && cols[j] == s;
        }
        if (!inside) return;
        candidate_loops_only = candidate_loops_only || loops;
        for (std::uint32_t j = rs[c]; j < rs[c + 1]; ++j) {
          if (cols[j] != s) adj_target.push_back(cols[j]);
        }
      });
  shape.dtmc = shape.dtmc && ok == 1;
  if (ec_candidates) adj_start[count] = static_cast<std::uint32_t>(adj_target.size());
  return shape;
}

void Solver::Workspace::build_local(const std::uint32_t* states, std::uint32_t count, const LocalShape& shape) {
  const Model& m = *model;
  const std::uint32_t* rs = m.row_start().data();
  const StateIndex* cols = m.columns().data();
  const double* vals = m.values().data();
  const double* rew = reward != nullptr ? reward->data() : nullptr;
  sys.resize(count, shape.choices, shape.transitions);  // transitions: an upper bound (those leaving the SCC are not kept)
  std::uint32_t* trans_target = sys.trans_target.data();
  double* trans_p = sys.trans_p.data();
  const double* xlo = lo.data();
  const double* xhi = hi.data();
  std::uint32_t k = 0, kept = 0;
  sys.trans_start[0] = 0;
  for_each_candidate(
      states, count, [&](std::uint32_t i, StateIndex) { sys.state_choice_start[i] = k; },
      [&](std::uint32_t i, StateIndex s, std::uint32_t c) {
        double b_lo = rew != nullptr ? rew[c] : 0.0;
        double b_hi = b_lo, non_self = 0.0, external = 0.0;
        bool exits = false;
        for (std::uint32_t j = rs[c]; j < rs[c + 1]; ++j) {
          const StateIndex t = cols[j];
          if (t != s) non_self += vals[j];
          if (in_scc.test(t)) {
            trans_target[kept] = local[t];
            trans_p[kept] = vals[j];
            ++kept;
          } else {
            exits = true;
            external += vals[j];
            b_lo += vals[j] * xlo[t];
            if (sound) b_hi += vals[j] * xhi[t];
          }
        }
        sys.choice_global[k] = c;
        sys.choice_owner[k] = i;
        sys.b_lo[k] = b_lo;
        sys.b_hi[k] = sound ? b_hi : b_lo;
        sys.non_self[k] = non_self;
        sys.external[k] = external;
        sys.exits[k] = exits ? 1 : 0;
        sys.trans_start[++k] = kept;
      });
  sys.state_choice_start[count] = k;
  sys.trim(k, kept);
}

void Solver::Workspace::write_back(const std::uint32_t* states, std::uint32_t count) {
  for (std::uint32_t i = 0; i < count; ++i) {
    lo[states[i]] = xl[quotient_of[i]];
    hi[states[i]] = sound ? xu[quotient_of[i]] : xl[quotient_of[i]];
  }
}

// Solves x = Q x + b for one fixed choice per local state (a DTMC SCC, or a policy's chain).
bool Solver::Workspace::solve_fixed_choices(const LocalSystem& q, const std::vector<std::uint32_t>& choice_of,
                                            const std::vector<double>& b, std::vector<double>& x, bool by_blocks) {
  absorbing.clear(q.n);
  for (std::uint32_t i = 0; i < q.n; ++i) {
    const std::uint32_t c = choice_of[i];
    for (std::uint32_t j = q.trans_start[c]; j < q.trans_start[c + 1]; ++j) {
      if (q.trans_target[j] != i) absorbing.add(i, q.trans_target[j], q.trans_p[j]);
    }
    absorbing.exit[i] = q.external[c];
    absorbing.rhs[i] = b[c];
  }
  if (by_blocks ? !detail::solve_absorbing_by_blocks(absorbing, linear, dense, blocks)
                : !detail::solve_absorbing(absorbing, linear, dense)) {
    return false;
  }
  x.assign(absorbing.rhs.begin(), absorbing.rhs.end());
  return true;
}

void Solver::Workspace::solve_dtmc_scc(const std::uint32_t* states, std::uint32_t count) {
  linear.forget_ordering();
  quotient_of.resize(count);
  for (std::uint32_t i = 0; i < count; ++i) quotient_of[i] = i;
  policy_local.resize(count);
  for (std::uint32_t i = 0; i < count; ++i) policy_local[i] = sys.state_choice_start[i];
  // A DTMC's SCC is one block already.
  bool ok = solve_fixed_choices(sys, policy_local, sys.b_lo, xl, false);
  if (ok && sound) ok = solve_fixed_choices(sys, policy_local, sys.b_hi, xu, false);
  if (!ok) {  // numerically singular: fall back to iteration on the same equations
    quotient = sys;
    if (sound) interval_iteration(quotient);
    else value_iteration(quotient);
  } else {
    result->methods |= kUsedLinearSolve;  // outside sound mode the upper values (xu) are never read
  }
  write_back(states, count);
  for (std::uint32_t c = 0; c < sys.choices(); ++c) chosen[states[sys.choice_owner[c]]] = sys.choice_global[c];
}

// Maximal end components of `sys` restricted to candidate choices (no exit, no constant part), found by
// repeated SCC refinement; each becomes one quotient state whose choices are its members' other choices.
void Solver::Workspace::collapse_end_components() {
  const std::uint32_t n = sys.n;
  active.assign(sys.choices(), 0);
  bool any_active = false;
  for (std::uint32_t c = 0; c < sys.choices(); ++c) {
    active[c] = (!sys.exits[c] && sys.b_lo[c] == 0.0) ? 1 : 0;
    any_active = any_active || active[c] != 0;
  }
  std::vector<std::uint32_t>& comp = quotient_of;  // reused: SCC id per local state
  comp.assign(n, 0);
  // Without a candidate choice (every choice rewarded, as leader_async's step counts) each state is its own
  // component and none is an end component: no search needed.
  if (!any_active) std::iota(comp.begin(), comp.end(), 0u);
  for (; any_active;) {
    adj_start.assign(n + 1, 0);
    adj_target.clear();
    for (std::uint32_t i = 0; i < n; ++i) {
      for (std::uint32_t c = sys.state_choice_start[i]; c < sys.state_choice_start[i + 1]; ++c) {
        if (!active[c]) continue;
        for (std::uint32_t j = sys.trans_start[c]; j < sys.trans_start[c + 1]; ++j) adj_target.push_back(sys.trans_target[j]);
      }
      adj_start[i + 1] = static_cast<std::uint32_t>(adj_target.size());
    }
    detail::tarjan(
        n, adj_target.data(), [&](std::uint32_t v) { return std::pair{adj_start[v], adj_start[v + 1]}; },
        [](std::uint32_t) { return true; }, std::views::iota(0u, n), local_tarjan);
    for (std::uint32_t k = 0; k + 1 < local_tarjan.start.size(); ++k) {
      for (std::uint32_t j = local_tarjan.start[k]; j < local_tarjan.start[k + 1]; ++j) comp[local_tarjan.nodes[j]] = k;
    }
    bool changed = false;
    for (std::uint32_t c = 0; c < sys.choices(); ++c) {
      if (!active[c]) continue;
      const std::uint32_t own = comp[sys.choice_owner[c]];
      for (std::uint32_t j = sys.trans_start[c]; j < sys.trans_start[c + 1]; ++j) {
        if (comp[sys.trans_target[j]] != own) {
          active[c] = 0;
          changed = true;
          break;
        }
      }
    }
    // All singletons: the next round could only find them again (the usual outcome inside an SCC whose
    // zero-reward choices form no cycle, every one of leader_async6's 57 for Rmin).
    if (!changed || local_tarjan.start.size() - 1 == n) break;
  }
  // A component is an end component if each member keeps an active choice (singletons: a pure loop).
  // Members of other components become quotient states of their own.
  const std::uint32_t comps = any_active ? static_cast<std::uint32_t>(local_tarjan.start.size() - 1) : n;
  std::vector<std::uint32_t>& qid = queue;  // per component: quotient id, or per state when not an EC
  qid.assign(comps, kNone);
  std::vector<std::uint32_t>& has_active = rev_choice;  // scratch: per state, 1 if it has an active choice
  has_active.assign(n, 0);
  for (std::uint32_t c = 0; c < sys.choices(); ++c) {
    if (active[c]) has_active[sys.choice_owner[c]] = 1;
  }
  is_ec.assign(comps, 1);
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!has_active[i]) is_ec[comp[i]] = 0;
  }
  // No end component, and no choice that only loops (the quotient would drop it): the quotient is sys
  // itself, so take it over instead of copying it (half the memory written on large SCCs).
  bool any_ec = false;
  for (std::uint32_t k = 0; k < comps && !any_ec; ++k) any_ec = is_ec[k] != 0;
  bool any_loop_only = false;
  for (std::uint32_t c = 0; c < sys.choices() && !any_ec && !any_loop_only; ++c) {
    if (sys.exits[c]) continue;
    bool loops = true;
    for (std::uint32_t j = sys.trans_start[c]; j < sys.trans_start[c + 1] && loops; ++j) loops = sys.trans_target[j] == sys.choice_owner[c];
    any_loop_only = loops;
  }
  collapsed = any_ec || any_loop_only;
  if (!collapsed) {
    for (std::uint32_t i = 0; i < n; ++i) quotient_of[i] = i;
    std::swap(quotient, sys);  // sys is not read again for this SCC
    return;
  }
  state_q.resize(n);
  std::uint32_t q_count = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t k = comp[i];
    if (is_ec[k]) {
      if (qid[k] == kNone) qid[k] = q_count++;
      state_q[i] = qid[k];
    } else {
      state_q[i] = q_count++;
    }
  }
  // Local states grouped by quotient state, in local order within each (a counting sort).
  order_start.assign(q_count + 1, 0);
  for (std::uint32_t i = 0; i < n; ++i) ++order_start[state_q[i] + 1];
  for (std::uint32_t q = 0; q < q_count; ++q) order_start[q + 1] += order_start[q];
  order.resize(n);
  adj_start.assign(order_start.begin(), order_start.end() - 1);  // reused as fill cursors
  for (std::uint32_t i = 0; i < n; ++i) order[adj_start[state_q[i]]++] = i;
  // Quotient system: group choices by quotient state; drop choices that stay inside their own EC. Sized
  // for every choice and transition of sys (an upper bound), filled by index, trimmed at the end.
  quotient.resize(q_count, sys.choices(), sys.trans_target.size());
  std::uint32_t k = 0, kept = 0;
  quotient.trans_start[0] = 0;
  for (std::uint32_t q = 0; q < q_count; ++q) {
    quotient.state_choice_start[q] = k;
    for (std::uint32_t pos = order_start[q]; pos < order_start[q + 1]; ++pos) {
      const std::uint32_t i = order[pos];
      for (std::uint32_t c = sys.state_choice_start[i]; c < sys.state_choice_start[i + 1]; ++c) {
        // Mass not returning to the quotient state: leaving the SCC, or to another quotient state.
        bool stays = !sys.exits[c];
        double internal_other = 0.0;
        for (std::uint32_t j = sys.trans_start[c]; j < sys.trans_start[c + 1]; ++j) {
          if (state_q[sys.trans_target[j]] != q) {
            stays = false;
            internal_other += sys.trans_p[j];
          }
        }
        if (stays) continue;
        for (std::uint32_t j = sys.trans_start[c]; j < sys.trans_start[c + 1]; ++j) {
          quotient.trans_target[kept] = state_q[sys.trans_target[j]];
          quotient.trans_p[kept] = sys.trans_p[j];
          ++kept;
        }
        quotient.choice_global[k] = sys.choice_global[c];
        quotient.choice_owner[k] = q;
        quotient.b_lo[k] = sys.b_lo[c];
        quotient.b_hi[k] = sys.b_hi[c];
        quotient.non_self[k] = sys.external[c] + internal_other;
        quotient.external[k] = sys.external[c];
        quotient.exits[k] = sys.exits[c];
        quotient.trans_start[++k] = kept;
      }
    }
  }
  quotient.state_choice_start[q_count] = k;
  quotient.trim(k, kept);
  quotient_of.assign(state_q.begin(), state_q.end());
}

double Solver::Workspace::choice_value(const LocalSystem& q, std::uint32_t c, const std::vector<double>& x,
                                       const std::vector<double>& b) const {
  // Self-loop divided out: (b + sum_{t != owner} p x_t) / non_self.
  const std::uint32_t owner = q.choice_owner[c];
  if (q.non_self[c] <= 0.0) return reward != nullptr ? kInfinity : 0.0;
  double acc = b[c];
  for (std::uint32_t j = q.trans_start[c]; j < q.trans_start[c + 1]; ++j) {
    if (q.trans_target[j] != owner) acc += q.trans_p[j] * x[q.trans_target[j]];
  }
  return acc / q.non_self[c];
}

void Solver::Workspace::build_reverse(const LocalSystem& q) {
  rev_start.assign(q.n + 1, 0);
  for (std::uint32_t t : q.trans_target) ++rev_start[t + 1];
  for (std::uint32_t i = 1; i <= q.n; ++i) rev_start[i] += rev_start[i - 1];
  rev_choice.resize(q.trans_target.size());
  queue.assign(rev_start.begin(), rev_start.end() - 1);
  for (std::uint32_t c = 0; c < q.choices(); ++c) {
    for (std::uint32_t j = q.trans_start[c]; j < q.trans_start[c + 1]; ++j) rev_choice[queue[q.trans_target[j]]++] = c;
  }
}

// A proper initial policy: exit where possible, else move towards a state that can exit.
bool Solver::Workspace::attractor_policy(const LocalSystem& q) {
  build_reverse(q);
  policy_local.assign(q.n, kNone);
  queue.clear();
  for (std::uint32_t i = 0; i < q.n; ++i) {
    double best = worst();
    for (std::uint32_t c = q.state_choice_start[i]; c < q.state_choice_start[i + 1]; ++c) {
      if (q.exits[c] && (policy_local[i] == kNone || better(q.b_lo[c], best))) {
        policy_local[i] = c;
        best = q.b_lo[c];
      }
    }
    if (policy_local[i] != kNone) queue.push_back(i);
  }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::uint32_t t = queue[head];
    for (std::uint32_t r = rev_start[t]; r < rev_start[t + 1]; ++r) {
      const std::uint32_t c = rev_choice[r];
      const std::uint32_t s = q.choice_owner[c];
      if (policy_local[s] == kNone) {
        policy_local[s] = c;
        queue.push_back(s);
      }
    }
  }
  for (std::uint32_t i = 0; i < q.n; ++i) {
    if (policy_local[i] == kNone) {
      policy_local[i] = q.state_choice_start[i];
      return false;
    }
  }
  return true;
}

bool Solver::Workspace::evaluate_policy(const LocalSystem& q, const std::vector<double>& b, std::vector<double>& x) {
  return solve_fixed_choices(q, policy_local, b, x, true);
}

// A choice per local state that is best for x, by the normalized equations (self-loops divided out);
// policy_local then holds indices of norm's choices, which are the system's choices in the same order.
void Solver::Workspace::greedy_policy(const std::vector<double>& x) {
  policy_local.resize(norm.n);
  for (std::uint32_t i = 0; i < norm.n; ++i) {
    double best = worst();
    for (std::uint32_t c = norm.state_start[i]; c < norm.state_start[i + 1]; ++c) {
      const double v = norm.choice_value(c, x);
      if (c == norm.state_start[i] || better(v, best)) {
        best = v;
        policy_local[i] = c;
      }
    }
  }
}

// When policy iteration is still switching after eight rounds, Gauss–Seidel sweeps from the current
// policy's exact values (a bound on the optimum from the safe side: below for max, above for min) move
// them towards the optimum at a fraction of a factorization each, and the improvement step on the result
// skips the rounds in between (consensus_coin4_K2: up to 110 and 250 rounds in all, each an LU
// factorization, before). SCCs that settle within eight rounds (wlan's) never pay for sweeps that would
// not save a round. The values still come from the exact evaluation of the policy that no longer
// switches; a policy from the sweeps whose system is singular (one that can cycle forever) is dropped
// for the one before.
bool Solver::Workspace::sweep_ahead(const LocalSystem& q) {
  normalize(q);
  policy_before.assign(policy_local.begin(), policy_local.end());
  xv.assign(xl.begin(), xl.end());  // the current policy's exact values, to return to
  // The improvement step on the swept values: a state keeps its choice unless another beats it clearly
  // (as in the rounds, so that ties do not cost a factorization).
  auto improve = [&] {
    for (std::uint32_t i = 0; i < norm.n; ++i) {
      std::uint32_t best_c = policy_before[i];
      double best = norm.choice_value(best_c, xl);
      const double tolerance = 1e-14 * std::max(1.0, std::abs(best));
      for (std::uint32_t c = norm.state_start[i]; c < norm.state_start[i + 1]; ++c) {
        const double v = norm.choice_value(c, xl);
        if (maximize() ? v > best + tolerance : v < best - tolerance) {
          best = v;
          best_c = c;
        }
      }
      policy_local[i] = best_c;
    }
  };
  // Sweep in chunks until the improved policy stops changing from one chunk to the next (long before
  // the values converge, where the rounds would have gone on), the values converge, or the cap.
  std::uint64_t sweeps = 0;
  bool converged = false;
  policy_chunk.assign(policy_before.begin(), policy_before.end());
  while (!converged && sweeps < kSweepsAhead) {
    const auto t0 = options.measure_time ? Clock::now() : Clock::time_point{};
    for (std::uint64_t k = 0; k < kSweepChunk && !converged; ++k) {
      ++sweeps;
      converged = sweep_any(xl, norm.b_lo);
    }
    if (options.measure_time) result->sweep_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    improve();
    if (policy_local == policy_chunk) break;
    policy_chunk.assign(policy_local.begin(), policy_local.end());
  }
  result->iterations += sweeps;
  result->nonzero_sweeps += sweeps * norm.nonzeros();
  if (policy_local != policy_before && evaluate_policy(q, q.b_lo, xl)) return true;
  policy_local.swap(policy_before);  // nothing gained (or a singular system): as a round ago
  xl.swap(xv);
  return false;
}

void Solver::Workspace::policy_iteration(const LocalSystem& q) {
  result->methods |= kUsedPolicyIteration;
  linear.forget_ordering();  // a new system: its rounds share one fill-reducing ordering
  if (!attractor_policy(q) || !evaluate_policy(q, q.b_lo, xl)) {
    // No proper policy found (numerically): iterate instead, and report that method.
    if (sound) interval_iteration(q);
    else value_iteration(q);
    return;
  }
  for (std::uint64_t round = 0;; ++round) {
    ++result->iterations;
    if (round == kRoundsBeforeSweeps && sweep_ahead(q)) continue;
    bool switched = false;
    for (std::uint32_t i = 0; i < q.n; ++i) {
      const double current = xl[i];
      const double tolerance = 1e-14 * std::max(1.0, std::abs(current));
      double best = current;
      std::uint32_t best_c = policy_local[i];
      for (std::uint32_t c = q.state_choice_start[i]; c < q.state_choice_start[i + 1]; ++c) {
        const double v = choice_value(q, c, xl, q.b_lo);
        if (maximize() ? v > best + tolerance : v < best - tolerance) {
          best = v;
          best_c = c;
        }
      }
      if (best_c != policy_local[i]) {
        policy_local[i] = best_c;
        switched = true;
      }
    }
    if (!switched) break;
    if (round + 1 >= options.max_iterations) {
      result->status = SolveStatus::kIterationCap;
      break;
    }
    if (!evaluate_policy(q, q.b_lo, xl)) {
      if (sound) interval_iteration(q);
      else value_iteration(q);
      return;
    }
  }
  if (sound) xu = xl;  // exact: the bounds meet (outside sound mode xu is never read)
}

void Solver::Workspace::normalize(const LocalSystem& q) {
  // A choice that only loops has no value from iteration (0 for probabilities, infinite for rewards):
  // kept as a choice with constant 0 or infinity and no transitions. Sized first, filled by index.
  const double loop_value = reward != nullptr ? kInfinity : 0.0;
  const std::uint32_t choices = q.choices();
  norm.n = q.n;
  norm.state_start.assign(q.state_choice_start.begin(), q.state_choice_start.end());
  norm.choice_start.resize(choices + 1);
  norm.b_lo.resize(choices);
  norm.b_hi.resize(sound ? choices : 0);  // the upper bounds' constants: interval iteration only
  // An upper bound: self-loops are dropped; a choice without transitions here (all to solved states)
  // takes one slot for its padding transition, one that only loops reuses its loop's.
  std::size_t capacity = q.trans_target.size();
  for (std::uint32_t c = 0; c < choices; ++c) capacity += q.trans_start[c] == q.trans_start[c + 1] ? 1u : 0u;
  norm.target.resize(capacity);
  norm.p.resize(capacity);
  std::uint32_t kept = 0;
  norm.padding_transitions = 0;
  norm.choice_start[0] = 0;
  for (std::uint32_t c = 0; c < choices; ++c) {
    const std::uint32_t owner = q.choice_owner[c];
    const double ns = q.non_self[c];
    const std::uint32_t first = kept;
    if (ns <= 0.0) {
      norm.b_lo[c] = loop_value;
      if (sound) norm.b_hi[c] = loop_value;
    } else {
      norm.b_lo[c] = q.b_lo[c] / ns;
      if (sound) norm.b_hi[c] = q.b_hi[c] / ns;
      for (std::uint32_t j = q.trans_start[c]; j < q.trans_start[c + 1]; ++j) {
        if (q.trans_target[j] == owner) continue;
        norm.target[kept] = q.trans_target[j];
        norm.p[kept] = q.trans_p[j] / ns;
        ++kept;
      }
    }
    norm.pad_if_empty(first, kept, owner);
    norm.choice_start[c + 1] = kept;
  }
  norm.target.resize(kept);
  norm.target.resize(kept + Normalized::kPrefetchDistance, 0);  // see Normalized
  norm.p.resize(kept);
  norm.previous_state_last();
}

// Whether the SCC is solved by iteration on its own equations — no end components to collapse, no LU,
// no policy iteration — in which case its normalized system is built straight from the model
// (build_normalized), skipping the LocalSystem: half the memory written on large SCCs. Mirrors the
// choices of run() and solve_mdp_scc(); run() also iterates in place an SCC that needs collapsing in
// principle but holds no end component (may_have_end_component).
bool Solver::Workspace::iterates_in_place(std::uint32_t count, bool dtmc, bool upstream_exact) const {
  if (dtmc) {
    if (options.method == Method::kAuto || options.method == Method::kExact) return false;  // LU
    if (options.method == Method::kValueIteration && !sound) return true;
  }
  return !needs_collapse() && mdp_scc_method(count, upstream_exact) != Method::kExact;
}

// Whether the SCC may hold an end component of the choices collapsing would consider (candidates that
// never leave it and, for Rmin, collect no reward): a cycle of such choices, or one that only loops. Read
// from the model by scan_local(..., true), so that an SCC with none — zeroconf's Pmax and Rmin SCCs of
// 450,000 and 520,000 states — is iterated on equations built straight from the model, without the
// LocalSystem the collapse works on (60 MB there).
bool Solver::Workspace::may_have_end_component(std::uint32_t count) {
  if (candidate_loops_only) return true;
  if (adj_target.empty()) return false;
  for (std::uint32_t& t : adj_target) t = local[t];
  const std::uint32_t* start = adj_start.data();
  detail::tarjan(
      count, adj_target.data(), [start](std::uint32_t v) { return std::pair{start[v], start[v + 1]}; },
      [](std::uint32_t) { return true; }, std::views::iota(0u, count), local_tarjan);
  return local_tarjan.start.size() - 1 != count;  // some cycle: look closer (collapse_end_components)
}

// The method for an MDP SCC (or a DTMC SCC not given to LU): options.method, with kAuto resolved by size,
// and in sound mode interval iteration wherever the result could not be exact.
Method Solver::Workspace::mdp_scc_method(std::uint32_t count, bool upstream_exact) const {
  Method method = options.method;
  if (method == Method::kAuto) method = count <= options.exact_scc_limit ? Method::kExact : Method::kValueIteration;
  if (sound && method == Method::kExact && !upstream_exact) method = Method::kIntervalIteration;
  if (sound && method == Method::kValueIteration) method = Method::kIntervalIteration;
  return method;
}

// The Gauss–Seidel order of minimizing queries: the states with mass to solved states of positive value
// (or, for rewards, a rewarded choice) first, then the rest by backward breadth-first search from them, so
// each sweep carries the exits' values furthest. On zeroconf_N1000_K6 (default mode) Tarjan's finishing
// order needs 76 sweeps for Pmin, this one 73, and Rmin 58 against 53; for Pmax it is the other way round (15
// against 46, Rmax 14 against 57), so maximizing keeps Tarjan's order. Renumbers `local` to match.
void Solver::Workspace::order_from_exits(std::uint32_t* states, std::uint32_t count) {
  const Model& m = *model;
  const std::uint32_t* gs = m.group_start().data();
  const std::uint32_t* rs = m.row_start().data();
  const StateIndex* cols = m.columns().data();
  const BackwardGraph& backward = backward_graph(m, graph);
  const std::uint32_t* ps = backward.start.data();
  const StateIndex* pred = backward.sources.data();
  std::vector<std::uint32_t>& ordered = queue;
  ordered.clear();
  BitSet& seen = graph.marked;
  seen.assign(m.state_count(), false);
  for (std::uint32_t i = 0; i < count; ++i) {
    const StateIndex s = states[i];
    bool exits = false;
    for (std::uint32_t c = gs[s]; c < gs[s + 1] && !exits; ++c) {
      if (!choice_ok.test(c)) continue;
      exits = reward != nullptr && (*reward)[c] != 0.0;  // for rewards, where value is collected
      for (std::uint32_t j = rs[c]; j < rs[c + 1] && !exits; ++j) exits = !in_scc.test(cols[j]) && lo[cols[j]] > 0.0;
    }
    if (exits) {
      seen.set(s);
      ordered.push_back(s);
    }
  }
  if (ordered.empty()) return;  // nothing to spread (every value is 0): keep Tarjan's ordered
  for (std::size_t head = 0; head < ordered.size(); ++head) {
    const StateIndex t = ordered[head];
    for (std::uint32_t i = ps[t]; i < ps[t + 1]; ++i) {
      const StateIndex s = pred[i];
      if (in_scc.test(s) && !seen.test(s)) {
        seen.set(s);
        ordered.push_back(s);
      }
    }
  }
  for (std::uint32_t i = 0; i < count; ++i) {  // an SCC's states all reach an exit; kept for safety
    if (!seen.test(states[i])) ordered.push_back(states[i]);
  }
  std::copy(ordered.begin(), ordered.end(), states);
  for (std::uint32_t i = 0; i < count; ++i) local[states[i]] = i;
}

// The normalized equations of the SCC, from the model: per candidate choice b' = (reward + mass to solved
// states x their values) / non_self and p' = p / non_self for the transitions to other states of the SCC.
void Solver::Workspace::build_normalized(const std::uint32_t* states, std::uint32_t count, const LocalShape& shape) {
  const Model& m = *model;
  const std::uint32_t* rs = m.row_start().data();
  const StateIndex* cols = m.columns().data();
  const double* vals = m.values().data();
  const double* rew = reward != nullptr ? reward->data() : nullptr;
  const double loop_value = reward != nullptr ? kInfinity : 0.0;
  const double* xlo = lo.data();
  const double* xhi = hi.data();
  norm.n = count;
  norm.state_start.resize(count + 1);
  norm.choice_start.resize(shape.choices + 1);
  norm.choice_global.resize(shape.choices);
  norm.b_lo.resize(shape.choices);
  norm.b_hi.resize(sound ? shape.choices : 0);
  // shape.transitions, every transition of the candidate choices, bounds what is kept: a padding
  // transition stands in for at least one that leaves the SCC or loops.
  norm.target.resize(shape.transitions + Normalized::kPrefetchDistance);
  norm.p.resize(shape.transitions);
  norm.padding_transitions = 0;
  std::uint32_t* target = norm.target.data();
  double* p = norm.p.data();
  std::uint32_t k = 0, kept = 0;
  norm.choice_start[0] = 0;
  for_each_candidate(
      states, count, [&](std::uint32_t i, StateIndex) { norm.state_start[i] = k; },
      [&](std::uint32_t i, StateIndex s, std::uint32_t c) {
        double b_lo = rew != nullptr ? rew[c] : 0.0;
        double b_hi = b_lo, non_self = 0.0;
        const std::uint32_t first = kept;
        for (std::uint32_t j = rs[c]; j < rs[c + 1]; ++j) {
          const StateIndex t = cols[j];
          if (t == s) continue;
          non_self += vals[j];
          if (in_scc.test(t)) {
            target[kept] = local[t];
            p[kept] = vals[j];
            ++kept;
          } else {
            b_lo += vals[j] * xlo[t];
            if (sound) b_hi += vals[j] * xhi[t];
          }
        }
        norm.choice_global[k] = c;
        if (non_self <= 0.0) {  // only loops: no value from iteration
          kept = first;
          norm.b_lo[k] = loop_value;
          if (sound) norm.b_hi[k] = loop_value;
        } else {
          norm.b_lo[k] = b_lo / non_self;
          if (sound) norm.b_hi[k] = b_hi / non_self;
          for (std::uint32_t j = first; j < kept; ++j) p[j] /= non_self;
        }
        norm.pad_if_empty(first, kept, i);
        norm.choice_start[++k] = kept;
      });
  norm.state_start[count] = k;
  norm.p.resize(kept);
  std::fill(norm.target.begin() + kept, norm.target.begin() + kept + Normalized::kPrefetchDistance, 0u);
  norm.target.resize(kept + Normalized::kPrefetchDistance);
  norm.previous_state_last();
}

// The loop both Gauss–Seidel passes share: for each state, the best value of its choices, then
// close(state, best). Value is a double (one iterate) or Bounds (both, compared component by component);
// value_of(c, j, end) is choice c's value on the iterate from its transitions [j, end), leaving j at end
// (a choice's transitions follow the previous choice's, so the index runs on and each choice reads one
// offset). States without choices are skipped, never closed.
// The sweep is mostly bound by instruction throughput (about 6 a cycle on zeroconf_N1000_K6, whose iterate
// and structure stream from L2 and L3 with the prefetch ahead). Where a system's order puts a state right
// after one it reads (Tarjan's finishing order: 31% of the maximizing systems' transitions), waiting for
// that state's store costs about 16% more (docs/benchmarks.md); fused multiply-adds and that product summed
// last in its choice (multiply_add, Normalized::previous_state_last) shorten the wait. This shape — 64-bit indices (a 32-bit index that may wrap costs an address computation per transition), the
// transition index carried on, a loop over states with one over their choices inside — takes 36-38% fewer
// instructions per sweep than a loop over choices with 32-bit [choice_start[c], choice_start[c + 1])
// ranges and the state boundary tested per choice, and sweeps zeroconf 20-25% faster.
// Always inlined: left to the compiler, the default sweep took 21% more instructions (zeroconf_N1000_K2).
template <bool Maximize, class Value, class ValueOf, class Close>
[[gnu::always_inline]] inline void for_each_state_best(const Normalized& norm, ValueOf&& value_of, Close&& close) {
  // best op v, written so that the compiler keeps best in its register (maxsd/minsd v into it, no copy).
  auto keep_better = [](double v, double best) { return Maximize ? (best > v ? best : v) : (best < v ? best : v); };
  const std::uint32_t* state_start = norm.state_start.data();
  const std::uint32_t* choice_start = norm.choice_start.data();
  const std::size_t states = norm.n;
  std::size_t c = 0;  // the next choice (state_start[0] == 0)
  std::size_t j = 0;  // the next transition (choice_start[0] == 0)
  for (std::size_t i = 0; i < states; ++i) {
    const std::size_t state_end = state_start[i + 1];
    if (c == state_end) continue;
    // The first choice's value is the best so far: the same as keep_better(v, -inf or +inf), which is v for
    // every v, without the load of that bound and one compare a state. 7-10% off the sweeps of zeroconf's and
    // consensus's systems, with the same iterates bit for bit (docs/benchmarks.md).
    Value best = value_of(c, j, std::size_t{choice_start[c + 1]});
    while (++c < state_end) {
      const Value v = value_of(c, j, std::size_t{choice_start[c + 1]});
      if constexpr (std::is_same_v<Value, Bounds>) {
        best = Bounds{keep_better(v.lo, best.lo), keep_better(v.hi, best.hi)};
      } else {
        best = keep_better(v, best);
      }
    }
    close(i, best);
  }
}

namespace {

// p x + v: fused (rounded once) where the sweep is compiled for FMA. In Gauss–Seidel order a state often
// reads the one updated just before it (31% of zeroconf_N1000_K6's maximizing systems' transitions, 18-25%
// of consensus_coin4_K2's); the wait on that write runs through this step, one instruction shorter fused.
template <bool Fused>
[[gnu::always_inline]] inline double multiply_add(double p, double x, double v) {
  if constexpr (Fused) return __builtin_fma(p, x, v);
  else return v + p * x;
}

// One Gauss–Seidel sweep in place; returns true when no state moved by more than epsilon.
template <bool Maximize, bool Fused>
[[gnu::always_inline]] inline bool sweep_values(const Normalized& norm, double* xx, const double* bb, Closeness close) {
  const std::uint32_t* tg = norm.target.data();
  const double* pp = norm.p.data();
  const double eps = close.epsilon;
  const bool relative = close.relative;
  bool done = true;
  for_each_state_best<Maximize, double>(
      norm,
      [&](std::size_t c, std::size_t& j, std::size_t end) {
        double v = bb[c];
        do {  // every choice has a transition (Normalized::padding_transitions)
          __builtin_prefetch(xx + tg[j + Normalized::kPrefetchDistance]);
          v = multiply_add<Fused>(pp[j], xx[tg[j]], v);
        } while (++j < end);
        return v;
      },
      [&](std::size_t i, double best) {
        if (done) {  // once a state has moved, the sweep's answer is known: no more reads of the old value
          const double diff = std::abs(best - xx[i]);
          if (diff > (relative ? eps * std::abs(best) : eps)) done = false;
        }
        xx[i] = best;
      });
  return done;
}

// One Gauss–Seidel pass that updates both bounds, each exactly as its own sweep would (the lower iterate's
// updates never read the upper's, nor the other way round), over the choices' transitions once: the
// structure is streamed once for two iterates, and a state's two bounds share the cache line the gather
// brings in. True when every state's gap is within ε (what interval iteration stops on).
template <bool Maximize, bool Fused>
[[gnu::always_inline]] inline bool sweep_both_bounds(const Normalized& norm, Bounds* xx, Closeness close) {
  const std::uint32_t* tg = norm.target.data();
  const double* pp = norm.p.data();
  const double* lo_constant = norm.b_lo.data();
  const double* hi_constant = norm.b_hi.data();
  bool close_enough = true;
  for_each_state_best<Maximize, Bounds>(
      norm,
      [&](std::size_t c, std::size_t& j, std::size_t end) {
        double lower = lo_constant[c], upper = hi_constant[c];
        do {  // every choice has a transition (Normalized::padding_transitions)
          __builtin_prefetch(xx + tg[j + Normalized::kPrefetchDistance]);
          const Bounds& t = xx[tg[j]];
          lower = multiply_add<Fused>(pp[j], t.lo, lower);
          upper = multiply_add<Fused>(pp[j], t.hi, upper);
        } while (++j < end);
        return Bounds{lower, upper};
      },
      [&](std::size_t i, Bounds best) {
        if (close_enough) close_enough = close.gap_within(best.lo, best.hi);  // once a gap is too wide, the answer is known
        xx[i] = best;
      });
  return close_enough;
}

// The sweeps as compiled: for the machine's baseline, and (x86-64) with FMA, chosen when the CPU has it
// and SolverOptions::fused_multiply_add allows it.
template <bool Maximize>
bool sweep_values_plain(const Normalized& norm, double* x, const double* b, Closeness close) {
  return sweep_values<Maximize, false>(norm, x, b, close);
}
template <bool Maximize>
bool sweep_both_bounds_plain(const Normalized& norm, Bounds* x, Closeness close) {
  return sweep_both_bounds<Maximize, false>(norm, x, close);
}
#if CAREPATH_FMA_CLONES
template <bool Maximize>
[[gnu::target("fma")]] bool sweep_values_fused(const Normalized& norm, double* x, const double* b, Closeness close) {
  return sweep_values<Maximize, true>(norm, x, b, close);
}
template <bool Maximize>
[[gnu::target("fma")]] bool sweep_both_bounds_fused(const Normalized& norm, Bounds* x, Closeness close) {
  return sweep_both_bounds<Maximize, true>(norm, x, close);
}
#endif

}  // namespace

template <bool Maximize>
bool Solver::Workspace::sweep(std::vector<double>& x, const std::vector<double>& b) const {
  const Closeness close = closeness();
#if CAREPATH_FMA_CLONES
  if (fused()) return sweep_values_fused<Maximize>(norm, x.data(), b.data(), close);
#endif
  return sweep_values_plain<Maximize>(norm, x.data(), b.data(), close);
}

template <bool Maximize>
bool Solver::Workspace::sweep_bounds(std::vector<Bounds>& x) const {
  const Closeness close = closeness();
#if CAREPATH_FMA_CLONES
  if (fused()) return sweep_both_bounds_fused<Maximize>(norm, x.data(), close);
#endif
  return sweep_both_bounds_plain<Maximize>(norm, x.data(), close);
}

void Solver::Workspace::iterate_values() {
  result->methods |= kUsedGaussSeidel;
  xl.assign(norm.n, 0.0);
  std::uint64_t sweeps = 0;
  const auto t0 = options.measure_time ? Clock::now() : Clock::time_point{};
  for (;;) {
    if (cancelled()) {
      result->status = SolveStatus::kCancelled;
      break;
    }
    ++sweeps;
    if (sweep_any(xl, norm.b_lo)) break;
    if (sweeps >= options.max_iterations) {
      result->status = SolveStatus::kIterationCap;
      break;
    }
  }
  result->iterations += sweeps;
  result->nonzero_sweeps += sweeps * norm.nonzeros();
  if (options.measure_time) result->sweep_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
  greedy_policy(xl);  // (value iteration runs outside sound mode only, where xu is never read)
}

// Interval iteration (Haddad & Monmege 2018; Baier et al. CAV 2017): Gauss–Seidel from a lower and an
// upper bound until they meet within epsilon. Probabilities start from [0, 1]; rewards from 0 and an
// upper bound guessed and verified inductively (optimistic value iteration, Hartmanns & Kaminski 2020).
void Solver::Workspace::iterate_intervals() {
  result->methods |= kUsedIntervalIteration;
  const std::uint32_t n = norm.n;
  xl.assign(n, 0.0);
  xu.assign(n, reward != nullptr ? kInfinity : 1.0);
  xv.resize(n);
  std::uint64_t sweeps = 0;
  auto sweep = [&](std::vector<double>& x, const std::vector<double>& b) { return sweep_any(x, b); };
  const Closeness close = closeness();
  auto gap_ok = [&] {
    for (std::uint32_t i = 0; i < n; ++i) {
      if (!close.gap_within(xl[i], xu[i])) return false;
    }
    return true;
  };
  bool upper_known = reward == nullptr;
  std::uint64_t single_sweeps = 0;  // of one iterate: the lower bound's before an upper one is known, and the guesses'
  const auto t0 = options.measure_time ? Clock::now() : Clock::time_point{};
  bool stop = false;
  while (!stop) {
    if (cancelled()) {
      result->status = SolveStatus::kCancelled;
      break;
    }
    if (upper_known) {
      // Both bounds in one pass from here on.
      xb.resize(n);
      for (std::uint32_t i = 0; i < n; ++i) xb[i] = Bounds{xl[i], xu[i]};
      const std::uint64_t first = sweeps;
      for (;;) {
        if (cancelled()) {
          result->status = SolveStatus::kCancelled;
          break;
        }
        ++sweeps;
        if (maximize() ? sweep_bounds<true>(xb) : sweep_bounds<false>(xb)) break;
        if (sweeps >= options.max_iterations) {
          result->status = SolveStatus::kIterationCap;
          break;
        }
      }
      for (std::uint32_t i = 0; i < n; ++i) {
        xl[i] = xb[i].lo;
        xu[i] = xb[i].hi;
      }
      result->nonzero_sweeps += 2 * (sweeps - first) * norm.nonzeros();
      break;
    }
    ++sweeps;
    ++single_sweeps;
    const bool lower_settled = sweep(xl, norm.b_lo);
    if (lower_settled || sweeps % 64 == 0) {
      // Guess an upper bound a little above the lower iterate, from tight to loose, and keep the first
      // that one Gauss–Seidel sweep does not raise (then it is above the unique fixpoint).
      for (double delta = std::max(options.epsilon, 1e-14); delta <= 1e-2 && !upper_known; delta *= 10.0) {
        // u = l + delta (l + 1): for non-negative rewards one sweep from u raises no state when l is exact.
        for (std::uint32_t i = 0; i < n; ++i) xu[i] = xl[i] + delta * (std::abs(xl[i]) + 1.0);
        std::copy(xu.begin(), xu.end(), xv.begin());
        sweep(xv, norm.b_hi);
        ++single_sweeps;
        bool inductive = true;
        // Zero-reward moves make the inequality tight (B(u) = u exactly in real arithmetic): allow the
        // rounding of one sweep, 4 ulps.
        for (std::uint32_t i = 0; i < n && inductive; ++i) inductive = xv[i] <= xu[i] + 4 * kUlp * std::abs(xu[i]);
        if (inductive) {
          upper_known = true;
          xu.swap(xv);
        }
      }
      if (!upper_known) xu.assign(n, kInfinity);
      else stop = gap_ok();
    }
    if (!stop && sweeps >= options.max_iterations) {
      result->status = SolveStatus::kIterationCap;
      break;
    }
  }
  result->iterations += sweeps;
  result->nonzero_sweeps += single_sweeps * norm.nonzeros();
  if (options.measure_time) result->sweep_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
  greedy_policy(xl);
}

void Solver::Workspace::solve_mdp_scc(const std::uint32_t* states, std::uint32_t count, bool upstream_exact) {
  const bool collapse = needs_collapse();
  if (collapse) {
    collapse_end_components();
  } else {
    std::swap(quotient, sys);  // no end components to collapse: solve the SCC's own equations (sys is not used again)
    quotient_of.resize(count);
    for (std::uint32_t i = 0; i < count; ++i) quotient_of[i] = i;
  }
  switch (mdp_scc_method(count, upstream_exact)) {
    case Method::kExact: policy_iteration(quotient); break;
    case Method::kIntervalIteration: interval_iteration(quotient); break;
    default: value_iteration(quotient); break;
  }
  write_back(states, count);
  // Policy: the quotient choice's owner takes it; other members of a collapsed end component walk
  // towards that owner inside the component.
  for (std::uint32_t i = 0; i < count; ++i) chosen[states[i]] = kNone;
  for (std::uint32_t q = 0; q < quotient.n; ++q) {
    const std::uint32_t c = policy_local[q];
    if (c == kNone || c >= quotient.choices()) continue;
    chosen[model->state_of_choice(quotient.choice_global[c])] = quotient.choice_global[c];
  }
  if (collapse && collapsed && options.produce_policy) {
    for (bool progress = true; progress;) {
      progress = false;
      for (std::uint32_t c = 0; c < sys.choices(); ++c) {
        const std::uint32_t i = sys.choice_owner[c];
        if (chosen[states[i]] != kNone || sys.exits[c]) continue;
        bool inside = true, hits = false;
        for (std::uint32_t j = sys.trans_start[c]; j < sys.trans_start[c + 1]; ++j) {
          const std::uint32_t t = sys.trans_target[j];
          inside = inside && quotient_of[t] == quotient_of[i];
          hits = hits || chosen[states[t]] != kNone;
        }
        if (inside && hits) {
          chosen[states[i]] = sys.choice_global[c];
          progress = true;
        }
      }
    }
  }
  // Where the quotient took sys over, hand it back: each keeps the capacity it grew to, so the next solves
  // allocate nothing (swapping only one way made the second solve of a model grow sys again).
  if (!collapse || !collapsed) std::swap(quotient, sys);
}

// ---------------------------------------------------------------------------------------------

// SCCs of the undecided states, over all their transitions, in reverse topological order.
void Solver::Workspace::decompose() {
  const Model& m = *model;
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
        do ++v; while (v < n && !set->test(v));
        return *this;
      }
      bool operator!=(const Iter& o) const { return v != o.v; }
    };
    Iter begin() const {
      Iter it{set, 0, n};
      if (n > 0 && !set->test(0)) ++it;
      return it;
    }
    Iter end() const { return Iter{set, n, n}; }
  };
  // A state's transitions straight from one array: the search's step into a newly found state is then one
  // load it can prefetch, not the two dependent ones through the choice offsets.
  state_row_start.resize(std::size_t{n} + 1);
  std::uint32_t* srs = state_row_start.data();
  for (std::uint32_t v = 0; v <= n; ++v) srs[v] = rs[gs[v]];
  detail::tarjan(
      n, m.columns().data(), [srs](std::uint32_t v) { return std::pair{srs[v], srs[v + 1]}; },
      [&](std::uint32_t v) { return maybe.test(v); }, Roots{&maybe, n}, tarjan,
      [srs](std::uint32_t w) { __builtin_prefetch(srs + w); });

}

// Models numbered in topological order — every successor of an undecided state, other than itself, has a
// larger index — need neither graph analysis nor SCC search: one pass from the last state down with the
// closed form is exact (a state whose choices only loop gets 0, or infinity for rewards, which is what
// Prob0 and the almost-sure analysis would decide). carepath's own validation models are built this way.
// The order is checked while solving: a successor below its state that is not decided ends the pass
// (false), and run() starts over on the general path. Writes lo (and chosen with a policy) only.
template <bool HasReward, bool Policy, bool Maximize, bool HasAvoid>
bool Solver::Workspace::topological_pass(const BitSet* avoid, const BitSet& target) {
  const Model& m = *model;
  const auto n = static_cast<std::uint32_t>(m.state_count());
  const std::uint32_t* gs = m.group_start().data();
  const std::uint32_t* rs = m.row_start().data();
  const StateIndex* cols = m.columns().data();
  const double* vals = m.values().data();
  const double* rew = HasReward ? reward->data() : nullptr;
  const std::uint64_t* target_words = target.word_data();
  const std::uint64_t* avoid_words = HasAvoid ? avoid->word_data() : nullptr;
  auto in = [](const std::uint64_t* words, StateIndex s) { return ((words[s >> 6] >> (s & 63)) & 1u) != 0; };
  constexpr double kLoopValue = HasReward ? kInfinity : 0.0;
  constexpr double kTargetValue = HasReward ? 0.0 : 1.0;
  lo.resize(n);
  if (Policy) chosen.resize(n);
  double* x = lo.data();
  std::uint32_t* choice_of = Policy ? chosen.data() : nullptr;
  double previous = 0.0;  // x[s + 1]
  // The value of choice c of state s, its transitions from j to j_end; false where the order breaks.
  // x[s] = (next x[s+1] + acc) / other is computed as (next / other) x[s+1] + acc / other: the divisions
  // do not wait for x[s+1] (the state just solved, still in a register), so one multiply and one add are
  // all that lie on the chain a path's states form. Correctly rounded quotients keep certainties exact:
  // where next == other (no failure outcome) the factor is exactly 1.
  auto choice_value = [&](StateIndex s, std::uint32_t c, std::uint32_t j, std::uint32_t j_end, double& value) {
    double other = 0.0;
    double acc = HasReward ? rew[c] : 0.0;
    double next = 0.0;  // probability of moving to s + 1
    for (; j < j_end; ++j) {
      const StateIndex t = cols[j];
      const double p = vals[j];
      if (t > s) {
        other += p;
        if (t == s + 1) next += p;
        else acc += p * x[t];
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
  };
  // A target or avoid state: its value is known, nothing to read.
  auto settle_decided = [&](StateIndex s) {
    if (!in(target_words, s) && (!HasAvoid || !in(avoid_words, s))) return false;
    x[s] = previous = in(target_words, s) ? kTargetValue : 0.0;
    return true;
  };
  if (m.is_dtmc()) {
    // One choice per state (choice s of state s): descending, state s's transitions end where state
    // s + 1's begin, so each offset is read once and no choice bookkeeping is needed.
    std::uint32_t j_end = rs[n];
    for (StateIndex s = n; s-- > 0;) {
      const std::uint32_t j_begin = rs[s];
      const std::uint32_t state_j_end = j_end;
      j_end = j_begin;
      if (!settle_decided(s)) {
        double v = 0.0;
        if (!choice_value(s, s, j_begin, state_j_end, v)) return false;
        x[s] = previous = v;
      }
      if (Policy) choice_of[s] = s;
    }
    return true;
  }
  // Descending, state s's choices end where state s + 1's begin: each offset is read once.
  std::uint32_t c_end = gs[n];
  for (StateIndex s = n; s-- > 0;) {
    const std::uint32_t c_begin = gs[s];
    const std::uint32_t state_c_end = c_end;
    c_end = c_begin;
    if (settle_decided(s)) {
      if (Policy) choice_of[s] = c_begin;
      continue;
    }
    double best = 0.0;
    if (!choice_value(s, c_begin, rs[c_begin], rs[c_begin + 1], best)) return false;
    std::uint32_t best_c = c_begin;
    // Further choices; the first best is kept. A probability at its bound (1 maximizing, 0 minimizing)
    // cannot be beaten, so the remaining choices are not read — nor need they be in order: York's final
    // node, whose own move leads back up the path beside its [end], is solved here for Pmax.
    for (std::uint32_t c = c_begin + 1; c < state_c_end; ++c) {
      if (!HasReward && best == (Maximize ? 1.0 : 0.0)) break;
      double v = 0.0;
      if (!choice_value(s, c, rs[c], rs[c + 1], v)) return false;
      if (Maximize ? v > best : v < best) {
        best = v;
        best_c = c;
      }
    }
    x[s] = previous = best;
    if (Policy) choice_of[s] = best_c;
  }
  return true;
}

// The result of a topological pass: exact values, lower = upper.
void Solver::Workspace::fill_exact_result(Clock::time_point t0) {
  const Model& m = *model;
  Result& r = *result;
  // Hand lo's vector over by swap when the result's own can take the next solve's values (its storage then
  // comes back as workspace); into a fresh result, copy — a swap would leave the workspace empty.
  if (r.values.capacity() >= lo.size()) {
    r.values.swap(lo);
  } else {
    r.values.assign(lo.begin(), lo.end());
  }
  r.value = r.values[m.initial_state()];
  r.lower = r.upper = r.value;
  r.exact = r.bounded = true;
  if (sound) {
    r.lower_values.assign(r.values.begin(), r.values.end());
    r.upper_values.assign(r.values.begin(), r.values.end());
  } else {
    r.lower_values.clear();
    r.upper_values.clear();
  }
  if (options.produce_policy) {
    const auto gs = m.group_start();
    const auto n = static_cast<std::uint32_t>(m.state_count());
    r.policy.resize(n);
    for (std::uint32_t s = 0; s < n; ++s) r.policy[s] = chosen[s] - gs[s];
  } else {
    r.policy.clear();
  }
  r.precompute_seconds = 0.0;
  r.solve_seconds = options.measure_time ? std::chrono::duration<double>(Clock::now() - t0).count() : 0.0;
}

void Solver::Workspace::run(const BitSet* avoid, const BitSet& target) {
  const Model& m = *model;
  const auto n = static_cast<std::uint32_t>(m.state_count());
  Result& r = *result;
  r.status = SolveStatus::kConverged;
  r.iterations = 0;
  r.nonzero_sweeps = 0;
  r.sweep_seconds = 0.0;
  r.methods = kUsedGraph;
  sound = options.sound || options.method == Method::kIntervalIteration;
  graph.forget();  // predecessor lists built for an earlier model are not this one's
  const bool timed = options.measure_time;
  const auto t0 = timed ? Clock::now() : Clock::time_point{};
  if (ordered_pass(avoid, target)) {
    r.methods = kUsedClosedForm;
    fill_exact_result(t0);
    return;
  }
  lo.assign(n, 0.0);
  hi.assign(n, 0.0);
  chosen.assign(n, kNone);
  local.resize(n);
  if (reward == nullptr) precompute_reachability(avoid, target);
  else precompute_reward(target);
  if (options.produce_policy) graph_policy(avoid, target);
  const auto t1 = timed ? Clock::now() : Clock::time_point{};

  const auto gs = m.group_start();
  if (maybe.none()) {  // graph analysis decided every state
    tarjan.start.assign(1, 0);
    tarjan.nodes.clear();
  } else {
    decompose();
  }
  if (!one_computed) {
    bool trivial = true;
    for (std::size_t k = 0; k + 1 < tarjan.start.size() && trivial; ++k) trivial = tarjan.start[k + 1] - tarjan.start[k] == 1;
    if (!trivial) {  // cycles remain: decide the probability-1 states by graph analysis after all
      // The SCC order stays valid for what is left; the loop below drops the decided states from each SCC.
      compute_one(avoid, target);
      maybe.for_each([&](std::size_t s) {
        if (one.test(s)) {
          maybe.reset(s);
          lo[s] = hi[s] = 1.0;
        }
      });
    }
    one_computed = true;
  }

  in_scc.assign(n, false);
  bool upstream_exact = true;
  const std::size_t scc_count = tarjan.start.size() - 1;
  // SCCs come in Tarjan's order, which jumps around the model's arrays: most are single states solved in a
  // few nanoseconds once their data is in cache, so their loads (choice range, transition range, targets and
  // probabilities, reward, the targets' values) are prefetched in stages a few SCCs ahead, each stage
  // reading what the previous one brought in.
  const std::uint32_t* p_gs = gs.data();
  const std::uint32_t* p_rs = m.row_start().data();
  const StateIndex* p_cols = m.columns().data();
  const double* p_vals = m.values().data();
  const double* p_rew = reward != nullptr ? reward->data() : nullptr;
  const std::uint32_t* p_nodes = tarjan.nodes.data();
  const std::uint32_t* p_start = tarjan.start.data();
  auto first_state = [&](std::size_t scc) { return p_nodes[p_start[scc]]; };
  constexpr std::size_t kStage = 4;  // SCCs between prefetch stages
  for (std::size_t k = 0; k < scc_count; ++k) {
    if (r.status == SolveStatus::kCancelled) break;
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
    std::uint32_t* states = tarjan.nodes.data() + tarjan.start[k];
    std::uint32_t count = tarjan.start[k + 1] - tarjan.start[k];
    if (count > 1) {  // drop states decided after the decomposition (probability 1), keeping the order
      std::uint32_t kept = 0;
      for (std::uint32_t i = 0; i < count; ++i) {
        if (maybe.test(states[i])) states[kept++] = states[i];
      }
      count = kept;
    } else if (!maybe.test(states[0])) {
      count = 0;
    }
    if (count == 0) continue;
    if (count == 1) {
      solve_single(states[0]);
      r.methods |= kUsedClosedForm;
      continue;
    }
    // Tarjan's order within the SCC — the order the states' searches ended in, so successors come first
    // except along the search's back edges — is what makes Gauss–Seidel converge fast here: index order
    // tripled the sweeps on zeroconf, and the search stack's order took 215 sweeps for zeroconf_N1000_K6's
    // four properties where this one takes 155.
    for (std::uint32_t i = 0; i < count; ++i) in_scc.set(states[i]);
    // An SCC to be iterated whose fixpoint may need collapsing: look for end components on the way.
    const bool ec_check = needs_collapse() && mdp_scc_method(count, upstream_exact) != Method::kExact;
    const LocalShape shape = scan_local(states, count, ec_check);
    const bool dtmc = shape.dtmc;
    const bool lu = dtmc && (options.method == Method::kAuto || options.method == Method::kExact);
    const std::uint32_t before = r.methods;
    // In place also where the check finds nothing to collapse after all.
    const bool in_place = iterates_in_place(count, dtmc, upstream_exact) || (ec_check && !lu && !may_have_end_component(count));
    if (in_place) {
      if (!maximize()) order_from_exits(states, count);
      build_normalized(states, count, shape);
      if (sound) iterate_intervals();
      else iterate_values();
      for (std::uint32_t i = 0; i < count; ++i) {
        lo[states[i]] = xl[i];
        hi[states[i]] = sound ? xu[i] : xl[i];
        chosen[states[i]] = norm.choice_global[policy_local[i]];
      }
    } else {
      // Minimizing SCCs that will be iterated (after collapsing, for Rmin) get the exits-first order too.
      if (!maximize() && !lu && mdp_scc_method(count, upstream_exact) != Method::kExact) order_from_exits(states, count);
      build_local(states, count, shape);
      if (lu) {
        solve_dtmc_scc(states, count);
      } else {
        solve_mdp_scc(states, count, upstream_exact);
      }
    }
    if ((r.methods & ~before & (kUsedGaussSeidel | kUsedIntervalIteration)) != 0) upstream_exact = false;
    for (std::uint32_t i = 0; i < count; ++i) in_scc.reset(states[i]);
  }
  const auto t2 = timed ? Clock::now() : Clock::time_point{};

  fill_result(t0, t1, t2);
}

void Solver::Workspace::fill_result(Clock::time_point t0, Clock::time_point t1, Clock::time_point t2) {
  const Model& m = *model;
  const auto n = static_cast<std::uint32_t>(m.state_count());
  const auto gs = m.group_start();
  Result& r = *result;
  r.values.resize(n);
  if (sound) {
    r.lower_values.assign(lo.begin(), lo.end());
    r.upper_values.assign(hi.begin(), hi.end());
    // The midpoint of the bounds; the lower bound where no finite upper bound was established.
    for (std::uint32_t s = 0; s < n; ++s) {
      r.values[s] = lo[s] == hi[s] || !std::isfinite(hi[s]) ? lo[s] : 0.5 * (lo[s] + hi[s]);
    }
  } else {
    r.lower_values.clear();
    r.upper_values.clear();
    std::copy(lo.begin(), lo.end(), r.values.begin());
  }
  const StateIndex init = m.initial_state();
  r.value = r.values[init];
  r.exact = (r.methods & (kUsedGaussSeidel | kUsedIntervalIteration)) == 0 && r.status == SolveStatus::kConverged;
  r.bounded = r.exact || (sound && r.status == SolveStatus::kConverged);
  if (sound && std::isfinite(r.lower_values.empty() ? 0.0 : lo[init]) && !std::isfinite(hi[init])) r.bounded = false;
  r.lower = sound ? lo[init] : r.value;
  r.upper = sound ? hi[init] : r.value;
  if (options.produce_policy) {
    r.policy.resize(n);
    for (std::uint32_t s = 0; s < n; ++s) r.policy[s] = chosen[s] == kNone ? 0 : chosen[s] - gs[s];
  } else {
    r.policy.clear();
  }
  r.precompute_seconds = std::chrono::duration<double>(t1 - t0).count();
  r.solve_seconds = std::chrono::duration<double>(t2 - t1).count();
}

Solver::Solver() : ws_(std::make_unique<Workspace>()) {}
Solver::~Solver() = default;
Solver::Solver(Solver&&) noexcept = default;
Solver& Solver::operator=(Solver&&) noexcept = default;

void Solver::reachability(const Model& model, const BitSet* avoid, const BitSet& target, Objective objective,
                          const SolverOptions& options, Result& result) {
  ws_->model = &model;
  ws_->reward = nullptr;
  ws_->objective = objective;
  ws_->options = options;
  ws_->result = &result;
  ws_->run(avoid, target);
}

void Solver::total_reward(const Model& model, const RewardStructure& reward, const BitSet& target,
                          Objective objective, const SolverOptions& options, Result& result) {
  ws_->model = &model;
  ws_->reward = &reward.choice_reward;
  ws_->objective = objective;
  ws_->options = options;
  ws_->result = &result;
  ws_->run(nullptr, target);
}

void Solver::bounded_reachability(const Model& model, const BitSet* avoid, const BitSet& target, std::uint64_t steps,
                                  Objective objective, const SolverOptions& options, Result& result) {
  const auto t0 = Clock::now();
  const auto n = static_cast<std::uint32_t>(model.state_count());
  const auto gs = model.group_start();
  const auto rs = model.row_start();
  const auto cols = model.columns();
  const auto vals = model.values();
  std::vector<double>& x = ws_->xl;
  std::vector<double>& next = ws_->xv;
  x.assign(n, 0.0);
  target.for_each([&](std::size_t s) { x[s] = 1.0; });
  next = x;
  const bool max = objective == Objective::kMaximize;
  result.status = SolveStatus::kConverged;
  // A step that leaves the iterate unchanged bit for bit is a fixpoint of the (deterministic) step, so
  // every later step would too: stop there. The value is the same as after all `steps`, and a huge bound
  // (F<=10^18) finishes once the iterate settles instead of running for ever.
  std::uint64_t done = 0;
  while (done < steps) {
    if (options.cancel != nullptr && options.cancel->load(std::memory_order_relaxed)) {
      result.status = SolveStatus::kCancelled;
      break;
    }
    bool changed = false;
    for (std::uint32_t s = 0; s < n; ++s) {
      if (target.test(s) || (avoid != nullptr && avoid->test(s))) continue;  // 1 and 0 stay
      double best = max ? -kInfinity : kInfinity;
      for (std::uint32_t c = gs[s]; c < gs[s + 1]; ++c) {
        double v = 0.0;
        for (std::uint32_t j = rs[c]; j < rs[c + 1]; ++j) v += vals[j] * x[cols[j]];
        best = max ? std::max(best, v) : std::min(best, v);
      }
      changed = changed || std::bit_cast<std::uint64_t>(best) != std::bit_cast<std::uint64_t>(x[s]);
      next[s] = best;
    }
    x.swap(next);
    ++done;
    if (!changed) break;
  }
  result.values.assign(x.begin(), x.end());
  result.lower_values.clear();
  result.upper_values.clear();
  result.policy.clear();
  result.value = result.lower = result.upper = x[model.initial_state()];
  result.exact = result.bounded = result.status == SolveStatus::kConverged;
  result.iterations = done;
  result.nonzero_sweeps = done * model.transition_count();
  result.methods = kUsedStepBounded;
  result.precompute_seconds = 0.0;
  result.solve_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  result.sweep_seconds = result.solve_seconds;
}

Result Solver::reachability(const Model& model, const BitSet* avoid, const BitSet& target, Objective objective,
                            const SolverOptions& options) {
  Result r;
  reachability(model, avoid, target, objective, options, r);
  return r;
}

Result Solver::total_reward(const Model& model, const RewardStructure& reward, const BitSet& target,
                            Objective objective, const SolverOptions& options) {
  Result r;
  total_reward(model, reward, target, objective, options, r);
  return r;
}

}  // namespace carepath::mdp
