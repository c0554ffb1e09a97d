// Internal: the solver's workspace (the query being solved and every stage's scratch) and the equations the
// stages hand each other (LocalSystem, Normalized). Not public; included by the files of mdp/src/solver/.
#pragma once

#include <carepath/mdp/graph.hpp>
#include <carepath/mdp/solver.hpp>

#include "../cancellation.hpp"
#include "../graph_internals.hpp"
#include "../linear.hpp"
#include "../tarjan.hpp"
#include "analysis_state.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

// x86-64 with GCC or Clang: the sweeps are also compiled for FMA and picked at run time (cpu_has_fma).
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define CAREPATH_FMA_CLONES 1
#else
#define CAREPATH_FMA_CLONES 0
#endif

namespace carepath::mdp {

namespace detail {

using Clock = std::chrono::steady_clock;
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr double kUlp = std::numeric_limits<double>::epsilon();
constexpr double kUnitRoundoff = kUlp / 2;  // u: the relative error of one rounding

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
inline bool cpu_has_fma() {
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
  void trim(std::uint32_t choice_count, std::size_t transition_count) { resize(n, choice_count, transition_count); }
};

// Size of an SCC's equations: candidate choices and transitions; whether each state has one candidate.
struct LocalShape {
  std::uint32_t choices = 0, transitions = 0;
  bool dtmc = true;
  // Where build_normalized may split the SCC between two threads (SolverOptions::threads): the candidate
  // choices and transitions of its states before `split_state`, which is 0 where it is not split.
  std::uint32_t split_state = 0, split_choices = 0, split_transitions = 0;
};

// The iteration form of a LocalSystem: self-loops divided out once, so a choice's value is
// b' + sum p' x_t over the other states (p' = p / non_self, b' = b / non_self).
// A state's lower and upper bound, iterated together: one gather brings both.
struct Bounds {
  double lo, hi;
};

struct Normalized {
  // The sweep prefetches the iterate of the transition this far ahead (its reads of x are a gather the
  // hardware cannot predict); `target` is padded with as many zeros. 96: docs/benchmarks.md.
  static constexpr std::uint32_t kPrefetchDistance = 96;
  std::uint32_t n = 0;
  std::vector<std::uint32_t> state_start;   // n + 1, into choices
  std::vector<std::uint32_t> choice_start;  // choices + 1, into transitions
  std::vector<std::uint32_t> target;
  std::vector<double> p, b_lo, b_hi;
  std::vector<std::uint32_t> choice_global;  // model choice per choice (build_normalized only)
  // Every choice has a transition, so that the sweep's loop over a choice's transitions needs no test
  // before its first (one compare and branch a choice fewer): a choice with none of its own gets one of
  // probability 0 to its own state, whose value is finite in
  // every iterate (states with infinite values are decided before any iteration). Not nonzeros: these
  // are left out of Result::nonzero_sweeps.
  std::uint32_t padding_transitions = 0;
  [[nodiscard]] std::size_t nonzeros() const { return p.size() - padding_transitions; }
  // Both builders, after a choice's transitions [first, kept): its padding transition where it has none,
  // counted in `padding` (padding_transitions, or a part's count where two threads build).
  void pad_if_empty(std::uint32_t first, std::uint32_t& kept, std::uint32_t state, std::uint32_t& padding) {
    if (kept != first) return;
    target[kept] = state;
    p[kept] = 0.0;
    ++kept;
    ++padding;
  }

  // In Gauss–Seidel order state i often reads state i - 1, written just before it. With that product summed
  // last in its choice, only the choice's last step waits on the write (with fused multiply-adds: faster,
  // docs/benchmarks.md). Changes only each sum's order.
  void previous_state_last() {
    for (std::uint32_t i = 1; i < n; ++i) {
      for (std::uint32_t c = state_start[i]; c < state_start[i + 1]; ++c)
        previous_state_last(choice_start[c], choice_start[c + 1], i);
    }
  }
  // The same for one choice of state i > 0, its transitions [first, end).
  void previous_state_last(std::uint32_t first, std::uint32_t end, std::uint32_t i) {
    const std::uint32_t last = end - 1;
    for (std::uint32_t j = first; j < last; ++j) {
      if (target[j] != i - 1) continue;
      std::swap(target[j], target[last]);
      std::swap(p[j], p[last]);
      return;
    }
  }

  // Choice c's value for the iterate x: b' + sum p' x_t.
  [[nodiscard]] double choice_value(std::uint32_t c, const std::vector<double>& x) const {
    double v = b_lo[c];
    for (std::uint32_t j = choice_start[c]; j < choice_start[c + 1]; ++j) v += p[j] * x[target[j]];
    return v;
  }
};

// One Gauss–Seidel sweep of the normalized equations from x, in place, each state's new value rounded
// outward: up (Upper) by a bound on the sum's rounding — (2m + 8) u for m products of non-negative terms,
// their normalized coefficients' own rounding, and the multiplication's — or down. Every state takes its
// new value; returns how many moved the wrong way (up for Upper, down otherwise). None: then, in exact
// arithmetic, the result x' is a pre-fixpoint B(x') <= x' (Upper: the sweep only lowered values, so each
// x'_i is at least B_i of the vector it was computed from, which is above x') or a post-fixpoint
// B(x') >= x' — whatever x the sweep started from. With OnlyWrongWay, a state takes its new value only where
// it moves the wrong way (certify_upper_guess): a sweep that moves none has then evaluated B at x, rounded
// outward. A choice whose sum is not a number bounds nothing: infinity for an upper bound, -infinity for a
// lower one.
template <bool Upper, bool Maximize, bool OnlyWrongWay = false>
std::uint32_t rounded_sweep_wrong_way(const Normalized& norm, const std::vector<double>& b, std::vector<double>& x) {
  std::uint32_t wrong_way = 0;
  for (std::uint32_t i = 0; i < norm.n; ++i) {
    double best = Maximize ? -kInfinity : kInfinity;
    for (std::uint32_t c = norm.state_start[i]; c < norm.state_start[i + 1]; ++c) {
      double v = b[c];
      for (std::uint32_t j = norm.choice_start[c]; j < norm.choice_start[c + 1]; ++j)
        v += norm.p[j] * x[norm.target[j]];
      const double terms = norm.choice_start[c + 1] - norm.choice_start[c];
      const double rounding = (2.0 * terms + 8.0) * kUnitRoundoff;
      if (std::isfinite(v)) v *= Upper ? 1.0 + rounding : 1.0 - rounding;
      if (std::isnan(v)) v = Upper ? kInfinity : -kInfinity;
      best = Maximize ? std::max(best, v) : std::min(best, v);
    }
    if (norm.state_start[i] == norm.state_start[i + 1]) continue;
    const bool wrong = Upper ? best > x[i] : best < x[i];
    if (wrong) ++wrong_way;
    if (!OnlyWrongWay || wrong) x[i] = best;
  }
  return wrong_way;
}

// How one SCC of more than one state is solved (Solver::Workspace::plan_scc decides it, in one place).
enum class SccMethod {
  kLinear,            // one choice per state: the chain's equations by LU (GTH elimination or KLU)
  kPolicyIteration,   // policy iteration with exact (LU) evaluations
  kGaussSeidel,       // Gauss–Seidel value iteration: an estimate
  kIntervalIteration  // interval iteration: sound bounds
};

struct SccPlan {
  LocalShape shape;  // its candidate choices and transitions
  SccMethod method = SccMethod::kGaussSeidel;
  SccMethod fallback = SccMethod::kGaussSeidel;  // where a direct method fails numerically (singular system)
  bool in_place = false;     // normalized equations straight from the model (build_normalized), no LocalSystem
  bool collapse = false;     // end components collapsed into a quotient first (LocalSystem only)
  bool exits_first = false;  // Gauss–Seidel order from the exits (order_from_exits) before building
  // Gauss–Seidel goes on from the exact values of the policy greedy after its first sweep (in place only;
  // in sound mode the estimate is then bounded, bound_estimate_in_place)
  bool policy_start = false;
  // In place on the condition that the SCC holds no end component collapsing would consider, which
  // build_normalized gathers the choices for and may_have_end_component decides (Rmin); if it may hold
  // one, the SCC is planned again with end_component_found.
  bool end_components_after_build = false;
};

// The query being solved — model, rewards, objective, options, where the result goes — which every stage
// reads and none keeps. Set by the entry points (Solver::reachability, total_reward) before any stage runs.
struct Query {
  const Model* model = nullptr;
  const std::vector<double>* reward = nullptr;  // per choice; null for probabilities
  Objective objective = Objective::kMaximize;
  SolverOptions options;
  bool sound = false;  // bounds wanted: options.sound, or interval iteration asked for
  bool fma = false;    // the sweeps use fused multiply-adds (options.fused_multiply_add, and the CPU has them)
  Result* result = nullptr;

  [[nodiscard]] bool has_reward() const { return reward != nullptr; }
  [[nodiscard]] bool maximize() const { return objective == Objective::kMaximize; }
  [[nodiscard]] bool better(double candidate, double incumbent) const {
    return maximize() ? candidate > incumbent : candidate < incumbent;
  }
  [[nodiscard]] double worst() const { return maximize() ? -kInfinity : kInfinity; }
  [[nodiscard]] bool cancelled() const { return past_deadline_or_cancelled(options); }
  // Whether the fixpoint needs end components collapsed to be unique (Pmax: all; Rmin: zero-reward ones).
  [[nodiscard]] bool needs_collapse() const { return has_reward() ? !maximize() : maximize(); }
  [[nodiscard]] bool fused() const { return fma; }
  [[nodiscard]] Closeness closeness() const { return {options.epsilon, options.relative}; }
  // The value of a choice that only loops, which never arrives: probability 0, reward infinite.
  [[nodiscard]] double loop_value() const { return has_reward() ? kInfinity : 0.0; }
};

}  // namespace detail

using detail::Bounds;
using detail::Clock;
using detail::Closeness;
using detail::cpu_has_fma;
using detail::kNone;
using detail::kUlp;
using detail::kUnitRoundoff;
using detail::LocalShape;
using detail::LocalSystem;
using detail::Normalized;
using detail::Query;
using detail::rounded_sweep_wrong_way;
using detail::SccMethod;
using detail::SccPlan;

namespace detail {

// What the precomputation decides (precomputation.cpp), and its own scratch.
struct Precomputation {
  BitSet zero, one;  // states with value 0 (Prob0) and, probabilities, 1 (Prob1; rewards: reached almost surely)
  BitSet maybe;      // the undecided states, left to the SCC driver
  BitSet infinite;   // rewards: states with infinite value
  BitSet choice_ok;  // per choice: a candidate for the optimum (rewards: cannot leave the almost-sure region)
  bool one_computed = true;  // Prob1E put off (see precompute_reachability)
  // Sound mode, every undecided SCC a single state: Prob1E left to solve_single, which finds its states in
  // the SCC order (complete_prob1)
  bool one_in_closed_forms = false;
  GraphScratch graph;
  BitSet zero_reward;  // rewards: states whose value is 0
  BitSet free_choice;  // Rmin: choices collecting no reward
  BitSet reached;      // graph_policy: states the attractor has reached
  std::vector<std::uint32_t> attractor_queue;
};

// The SCC decomposition of the undecided states and the numbering of the SCC being solved (scc_driver.cpp).
struct SccDecomposition {
  TarjanScratch tarjan;
  std::vector<std::uint32_t> state_row_start;  // n + 1: state v's transitions, for the SCC search
  BitSet in_scc;                               // the states of the SCC being solved
  std::vector<std::uint32_t> local;            // state -> its index within that SCC
};

// The equations of the SCC being solved, in the forms the stages hand each other.
struct SccEquations {
  LocalSystem sys;       // built from the model (build_local)
  LocalSystem quotient;  // sys with end components collapsed, or sys itself taken over (collapsed false)
  std::vector<std::uint32_t> quotient_of;  // local state -> quotient state
  bool collapsed = false;                  // collapse_end_components built a quotient (else it took sys over)
  Normalized norm;                         // the iteration form (normalize, build_normalized)
  // scan_local with ec_candidates: the choices collapsing would consider, as adjacency over model states
  // (local indices once may_have_end_component has read them), and whether one of them only loops;
  // build_normalized with ec_candidates: the same, over local indices from the start.
  std::vector<std::uint32_t> candidate_start, candidate_target;
  bool candidate_loops_only = false;
  std::vector<std::uint32_t> tail_candidate_target;  // the second thread's candidates (scan_local, build_normalized)
};

// One part of scan_local's work: the SCC's states [from, to); what the part finds is filled in.
struct ScanPart {
  std::uint32_t from = 0, to = 0;
  std::vector<std::uint32_t>* candidate_target = nullptr;  // where its end-component candidates go
  std::uint32_t choices = 0, transitions = 0;              // out: its candidate choices and their transitions
  bool dtmc = true;                                        // out: each of its states has one candidate choice
  bool candidate_loops_only = false;                       // out
};

// One part of build_normalized's work: the SCC's states [from, to), their candidate choices numbered from
// `choice` and their transitions written from `transition`; what the part leaves is filled in.
struct NormalizedPart {
  std::uint32_t from = 0, to = 0, choice = 0, transition = 0;
  std::vector<std::uint32_t>* candidate_target = nullptr;  // where its end-component candidates go
  std::uint32_t kept = 0;                                  // out: the end of its transitions
  std::uint32_t padding = 0;                               // out: its padding transitions
  bool candidate_loops_only = false;                       // out
};

// collapse_end_components's scratch (end_components.cpp).
struct EndComponentScratch {
  TarjanScratch tarjan;
  std::vector<std::uint32_t> adj_start, adj_target;  // the active choices' adjacency
  std::vector<std::uint8_t> active;                  // per local choice: candidate for an end component
  std::vector<std::uint32_t> component;              // per local state: its SCC under the active choices
  std::vector<std::uint32_t> component_quotient;     // per component: its quotient state, when an end component
  std::vector<std::uint32_t> has_active;             // per local state: 1 if it keeps an active choice
  std::vector<std::uint8_t> is_ec;                   // per component
  std::vector<std::uint32_t> state_q, order, order_start, cursor;  // local states grouped by quotient state
};

// The solution of the SCC being solved, per local (or quotient) state.
struct SccSolution {
  std::vector<double> xl, xu;         // values (xl) and upper bounds (xu, sound mode only)
  std::vector<std::uint32_t> policy;  // the chosen choice, an index into the equations' choices
};

// Policy iteration's scratch (policy_iteration.cpp): the linear solves, the reverse adjacency, sweep_ahead's.
struct PolicyScratch {
  std::vector<std::uint32_t> rev_start, rev_choice, reverse_cursor;  // reverse adjacency of a LocalSystem
  std::vector<std::uint32_t> frontier;                               // attractor_policy's search
  std::vector<std::uint32_t> policy_before;                          // sweep_ahead: the policy to return to
  std::vector<std::uint32_t> policy_chunk;   // sweep_ahead: the improved policy after the last chunk;
                                             // bound_estimate_in_place: z's chain
  std::vector<double> values_before;         // sweep_ahead: that policy's exact values
  std::vector<double> steps;                 // widen_direct_solution: expected steps before leaving;
                                             // bound_estimate_in_place: z
  std::vector<double> policy_lo, policy_hi;  // bound_policy_values: the policy's values for each constant;
                                             // bound_estimate_in_place: x (policy_lo)
  LinearSystem linear;
  AbsorbingSystem absorbing;
  std::vector<double> dense;
  BlockScratch blocks;
};

// Value and interval iteration's scratch (iteration.cpp).
struct IterationScratch {
  std::vector<double> guess;   // an upper bound guessed, after one sweep
  std::vector<Bounds> bounds;  // both bounds of a state side by side
};

// order_from_exits's scratch (normalize.cpp).
struct ExitsFirstScratch {
  std::vector<std::uint32_t> ordered;
  BitSet seen;
};

// Step-bounded reachability's iterates (bounded.cpp).
struct BoundedScratch {
  std::vector<double> x, next;
};

}  // namespace detail

using detail::AnalysisState;
using detail::BoundedScratch;
using detail::EndComponentScratch;
using detail::ExitsFirstScratch;
using detail::GraphAlgorithm;
using detail::GraphEntry;
using detail::IterationScratch;
using detail::PolicyScratch;
using detail::Precomputation;
using detail::SccDecomposition;
using detail::SccEquations;
using detail::SccSolution;

// The solver's workspace: the query, the per-state solution every stage reads and writes, and each stage's
// own scratch. Everything grows to the largest model seen and is then reused: no allocation after warm-up.
struct Solver::Workspace {
  std::vector<double> lo, hi;         // per state: value (lo) and upper bound (hi: sound mode only, else empty)
  std::vector<std::uint32_t> chosen;  // per state: chosen model choice (policy), kNone if unset
  Precomputation pre;
  SccDecomposition scc;
  SccEquations eq;
  SccSolution sol;
  EndComponentScratch ec;
  PolicyScratch pi;
  IterationScratch it;
  ExitsFirstScratch exits_first;
  BoundedScratch bounded;

  Query query;                         // the query being solved (start() sets it)
  const bool cpu_fma = cpu_has_fma();  // read once per solver
  // The caller's per-model analysis, or nullptr: then the predecessor lists live in pre.graph and are
  // forgotten at each query, and nothing is kept (start() sets it).
  AnalysisState* analysis = nullptr;

  // Sets the query for the stages to read: the entry points call it first.
  void start(const Model& model, const std::vector<double>* reward, Objective objective, const SolverOptions& options,
             Result& result, AnalysisState* model_analysis = nullptr) {
    analysis = model_analysis;
    query.model = &model;
    query.reward = reward;
    query.objective = objective;
    query.options = options;
    query.sound = options.sound || options.method == Method::kIntervalIteration;
    query.fma = options.fused_multiply_add && cpu_fma;
    query.result = &result;
  }

  void run(const BitSet* avoid, const BitSet& target);
  // State s's value decided: lo, and in sound mode hi too (outside it hi is never read, and left empty: on a
  // large model one array fewer to fault in).
  void decide(std::size_t s, double value) {
    lo[s] = value;
    if (query.sound) hi[s] = value;
  }
  // The graph algorithms' scratch: the analysis's (its predecessor lists kept) or the workspace's own.
  GraphScratch& graph() { return analysis != nullptr ? analysis->graph : pre.graph; }
  // out = algorithm(avoid, target, choices), from the analysis when it has it, else by compute() (and kept
  // there when there is an analysis).
  template <class Compute>
  void graph_set(GraphAlgorithm algorithm, const BitSet* avoid, const BitSet& target, const BitSet* choices,
                 BitSet& out, Compute&& compute) {
    if (analysis == nullptr) {
      compute();
      return;
    }
    if (const GraphEntry* e = analysis->find_graph(algorithm, avoid, target, choices)) {
      ++analysis->counters.graph_hits;
      out = e->result;
      return;
    }
    ++analysis->counters.graph_misses;
    compute();
    analysis->keep_graph(algorithm, avoid, target, choices, out);
  }
  // The SCC driver's steps (scc_driver.cpp).
  void precompute(const BitSet* avoid, const BitSet& target);
  void complete_prob1(const BitSet* avoid, const BitSet& target);
  void solve_sccs();
  void widen_unsolved(std::size_t first_component);
  [[nodiscard]] std::uint32_t undecided_states(std::uint32_t* states, std::uint32_t count) const;
  void solve_scc(std::uint32_t* states, std::uint32_t count);
  void precompute_reachability(const BitSet* avoid, const BitSet& target);
  void precompute_reward(const BitSet& target);
  void compute_one(const BitSet* avoid, const BitSet& target);
  void kept_prob0a(const BitSet* avoid, const BitSet& target, BitSet& out);
  void kept_prob0e(const BitSet* avoid, const BitSet& target, BitSet& out);
  void kept_prob1e(const BitSet* avoid, const BitSet& target, const BitSet* choices, BitSet& out);
  void kept_prob1a(const BitSet* avoid, const BitSet& target, const BitSet& prob0e_states, BitSet& out);
  void decompose();
  std::uint32_t peel_from_bottom(const std::uint32_t* srs, std::uint32_t& undecided);
  // HasAvoid: an avoid set is given (probabilities only); without one, its tests are compiled out (the
  // validation path, `F target`: 12% fewer instructions per solve of the 61-state York model, callgrind).
  template <bool HasReward, bool Policy, bool Maximize, bool HasAvoid = false>
  bool topological_pass(const BitSet* avoid, const BitSet& target);
  bool ordered_pass(const BitSet* avoid, const BitSet& target);  // topological_pass for this query
  void fill_exact_result(std::chrono::steady_clock::time_point t0);
  [[nodiscard]] Guarantee guarantee_of(const Result& r) const;
  void fill_result(std::chrono::steady_clock::time_point t0, std::chrono::steady_clock::time_point t1,
                   std::chrono::steady_clock::time_point t2);
  void graph_policy(const BitSet* avoid, const BitSet& target);
  void solve_single(StateIndex s);
  void widen_closed_form(StateIndex s, std::uint32_t transitions);
  // Sound mode's bounds around direct answers (sound_bounds.cpp).
  bool widen_direct_solution(const LocalSystem& q, const std::vector<std::uint32_t>& choice_of);
  bool bound_policy_values(const LocalSystem& q);
  void build_local(const std::uint32_t* states, std::uint32_t count, const LocalShape& shape);
  // The plan of the SCC (scc_plan.cpp): scans its states (scan_local) to decide. end_component_found: a
  // look put off to build_normalized (SccPlan::end_components_after_build) found the SCC may hold one.
  SccPlan plan_scc(const std::uint32_t* states, std::uint32_t count, bool end_component_found);
  void solve_dtmc_scc(const std::uint32_t* states, std::uint32_t count, const SccPlan& plan);
  void solve_mdp_scc(const std::uint32_t* states, std::uint32_t count, const SccPlan& plan);
  void collapse_end_components();
  void build_reverse(const LocalSystem& q);
  bool attractor_policy(const LocalSystem& q);
  bool evaluate_policy(const LocalSystem& q, const std::vector<double>& b, std::vector<double>& x);
  // by_blocks: the chain may fall apart into strongly connected blocks (a policy's, inside an MDP's SCC).
  bool solve_fixed_choices(const LocalSystem& q, const std::vector<std::uint32_t>& choice_of,
                           const std::vector<double>& b, std::vector<double>& x, bool by_blocks);
  void policy_iteration(const LocalSystem& q, SccMethod fallback);
  static constexpr std::uint64_t kRoundsBeforeSweeps = 8, kSweepsAhead = 1000, kSweepChunk = 16;
  bool sweep_ahead(const LocalSystem& q);
  // Gauss–Seidel or interval iteration (method) on q's normalized equations.
  void iterate(SccMethod method, const LocalSystem& q) {
    normalize(q);
    if (method == SccMethod::kIntervalIteration)
      iterate_intervals();
    else
      iterate_values(false);
  }
  void normalize(const LocalSystem& q);
  // ec_candidates: also gather the choices collapsing would consider, for may_have_end_component().
  LocalShape scan_local(const std::uint32_t* states, std::uint32_t count, bool ec_candidates);
  void scan_local_part(const std::uint32_t* states, bool ec_candidates, detail::ScanPart& part);
  void append_tail_candidates(std::uint32_t from, std::uint32_t count);
  void prefetch_ahead(const std::uint32_t* states, std::uint32_t count, std::uint32_t i) const;
  // The loop the systems of an SCC are built by: its states in order (prefetching ahead), on_state(i, s),
  // then on_choice(i, s, c) for each candidate choice (choice_ok) of the state.
  template <class OnState, class OnChoice>
  void for_each_candidate(const std::uint32_t* states, std::uint32_t count, OnState&& on_state, OnChoice&& on_choice) {
    const std::uint32_t* gs = query.model->group_start().data();
    for (std::uint32_t i = 0; i < count; ++i) {
      prefetch_ahead(states, count, i);
      const StateIndex s = states[i];
      on_state(i, s);
      for (std::uint32_t c = gs[s]; c < gs[s + 1]; ++c) {
        if (pre.choice_ok.test(c)) on_choice(i, s, c);
      }
    }
  }
  // targets_local: gathered by build_normalized (local indices), not scan_local (model states).
  bool may_have_end_component(std::uint32_t count, bool targets_local);
  void build_normalized(const std::uint32_t* states, std::uint32_t count, const LocalShape& shape, bool ec_candidates);
  void build_normalized_part(const std::uint32_t* states, bool ec_candidates, detail::NormalizedPart& part);
  // Where scan_local marks a split for build_normalized's two threads: count / 2 for an SCC of
  // kParallelBuildFrom states or more when SolverOptions::threads allows a second, else 0.
  static constexpr std::uint32_t kParallelBuildFrom = 1u << 16;
  [[nodiscard]] std::uint32_t build_split(std::uint32_t count) const {
    return count < kParallelBuildFrom ? 0 : split_for_second_thread(count);
  }
  [[nodiscard]] std::uint32_t split_for_second_thread(std::uint32_t count) const;
  void order_from_exits(std::uint32_t* states, std::uint32_t count);
  void iterate_values(bool policy_start) {
    iterate_values(policy_start, query.closeness(), query.options.max_iterations);
  }
  // The same to another stopping test and sweep cap (bound_estimate_in_place's estimate).
  void iterate_values(bool policy_start, Closeness close, std::uint64_t max_sweeps);
  bool start_from_greedy_policy();
  void find_policy_chain(const std::uint32_t* policy);
  bool solve_policy_chain(const std::uint32_t* policy, double* x);
  void swap_chain_search_arrays();
  bool bound_estimate_in_place();
  void iterate_intervals();
  void sweep_both_bounds(std::uint64_t& sweeps);
  bool guess_upper_bound(std::uint64_t& single_sweeps);
  bool certify_upper_guess(std::uint64_t& single_sweeps);
  [[nodiscard]] bool gaps_within() const;
  template <bool Maximize>
  bool sweep(std::vector<double>& x, const std::vector<double>& b, Closeness close) const;
  template <bool Maximize>
  bool sweep_bounds(std::vector<Bounds>& x) const;
  bool sweep_any(std::vector<double>& x, const std::vector<double>& b, Closeness close) const {
    return query.maximize() ? sweep<true>(x, b, close) : sweep<false>(x, b, close);
  }
  bool sweep_any(std::vector<double>& x, const std::vector<double>& b) const {
    return sweep_any(x, b, query.closeness());
  }
  double choice_value(const LocalSystem& q, std::uint32_t c, const std::vector<double>& x,
                      const std::vector<double>& b) const;
  void greedy_policy(const std::vector<double>& x);
  void write_back(const std::uint32_t* states, std::uint32_t count);
};

}  // namespace carepath::mdp
