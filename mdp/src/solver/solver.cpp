// The solver's entry points (Solver::reachability, total_reward and the wrappers) and the filling of their
// Result: values, bounds, policy and times, from the workspace the stages left.
#include "workspace.hpp"

#include <algorithm>

#include <string>

namespace carepath::mdp {

std::string method_names(std::uint32_t methods) {
  static constexpr std::pair<std::uint32_t, const char*> kNames[] = {{kUsedGraph, "graph"},
                                                                     {kUsedClosedForm, "closed-form"},
                                                                     {kUsedLinearSolve, "lu"},
                                                                     {kUsedPolicyIteration, "policy-iteration"},
                                                                     {kUsedGaussSeidel, "gauss-seidel"},
                                                                     {kUsedIntervalIteration, "interval-iteration"},
                                                                     {kUsedStepBounded, "bounded-steps"},
                                                                     {kUsedUniformisation, "uniformisation"},
                                                                     {kUsedSteadyState, "steady-state"},
                                                                     {kUsedPolicyEvaluation, "policy-evaluation"},
                                                                     {kUsedCertifiedBounds, "certified-bounds"}};
  std::string out;
  for (const auto& [bit, name] : kNames) {
    if ((methods & bit) != 0) {
      if (!out.empty()) out += '+';
      out += name;
    }
  }
  return out.empty() ? "none" : out;
}

std::string_view guarantee_name(Guarantee guarantee) {
  switch (guarantee) {
    case Guarantee::kDirect:
      return "direct";
    case Guarantee::kSoundBounds:
      return "sound-bounds";
    case Guarantee::kEstimate:
      return "estimate";
  }
  return "unknown";
}

std::string_view status_name(SolveStatus status) {
  switch (status) {
    case SolveStatus::kConverged:
      return "converged";
    case SolveStatus::kIterationCap:
      return "iteration-cap";
    case SolveStatus::kCancelled:
      return "cancelled";
  }
  return "unknown";
}

// The result of a topological pass (outside sound mode only): exact values, lower = upper.
void Solver::Workspace::fill_exact_result(Clock::time_point t0) {
  const Model& m = *query.model;
  Result& r = *query.result;
  // Hand lo's vector over by swap when the result's own can take the next solve's values (its storage then
  // comes back as workspace); into a fresh result, copy — a swap would leave the workspace empty.
  if (r.values.capacity() >= lo.size()) {
    r.values.swap(lo);
  } else {
    r.values.assign(lo.begin(), lo.end());
  }
  r.value = r.values[m.initial_state()];
  r.lower = r.upper = r.value;
  r.guarantee = Guarantee::kDirect;
  r.lower_values.clear();
  r.upper_values.clear();
  if (query.options.produce_policy) {
    const auto gs = m.group_start();
    const auto n = static_cast<std::uint32_t>(m.state_count());
    r.policy.resize(n);
    for (std::uint32_t s = 0; s < n; ++s) r.policy[s] = chosen[s] - gs[s];
  } else {
    r.policy.clear();
  }
  r.precompute_seconds = 0.0;
  r.solve_seconds = query.options.measure_time ? std::chrono::duration<double>(Clock::now() - t0).count() : 0.0;
}

// Sound mode's bounds hold, cancelled or not (a cancelled solve widens what it did not solve: solve_sccs);
// outside it, the values are exact when only direct methods ran and converged, else estimates.
Guarantee Solver::Workspace::guarantee_of(const Result& r) const {
  if (query.sound) return Guarantee::kSoundBounds;
  const bool direct = (r.methods & (kUsedGaussSeidel | kUsedIntervalIteration)) == 0;
  return direct && r.status == SolveStatus::kConverged ? Guarantee::kDirect : Guarantee::kEstimate;
}

void Solver::Workspace::fill_result(Clock::time_point t0, Clock::time_point t1, Clock::time_point t2) {
  const Model& m = *query.model;
  const auto n = static_cast<std::uint32_t>(m.state_count());
  const auto gs = m.group_start();
  Result& r = *query.result;
  r.values.resize(n);
  // A probability is in [0, 1]: a direct solve's rounding can land an ulp outside (LU gave 1.0000000000000002
  // on a fuzzed MDP with 1e-9 probabilities), and moving it back only brings it nearer the true value.
  if (!query.has_reward()) {
    for (std::uint32_t s = 0; s < n; ++s) {
      lo[s] = std::clamp(lo[s], 0.0, 1.0);
      if (query.sound) hi[s] = std::clamp(hi[s], 0.0, 1.0);
    }
  }
  if (query.sound) {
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
  r.guarantee = guarantee_of(r);
  r.lower = query.sound ? lo[init] : r.value;
  r.upper = query.sound ? hi[init] : r.value;
  if (query.options.produce_policy) {
    r.policy.resize(n);
    for (std::uint32_t s = 0; s < n; ++s) r.policy[s] = chosen[s] == kNone ? 0 : chosen[s] - gs[s];
  } else {
    r.policy.clear();
  }
  r.precompute_seconds = std::chrono::duration<double>(t1 - t0).count();
  r.solve_seconds = std::chrono::duration<double>(t2 - t1).count();
}

std::size_t Solver::workspace_bytes_hint(std::uint64_t states, std::uint64_t choices, std::uint64_t transitions,
                                         bool sound) {
  // Per state: lo, the result's copy, the iterate (8 bytes each); chosen, the local numbering, the three
  // arrays Tarjan's search and the peeling share, the per-state row starts, the SCC starts, the normalized
  // equations' state starts, the iterate's policy and the greedy policy's evaluation (4 each, the last 12).
  // Per choice: the normalized constants (8), choice starts and model choices (4 each). Per transition:
  // the normalized targets and probabilities. And the predecessor lists a model's first query builds (its
  // ModelAnalysis's, by state and by choice: 8 per transition, 8 per state): left out, zeroconf_N1000_K6's
  // first check (Pmin) faulted them in itself, 0.105 -> 0.100 s with them. Sound mode: hi and the upper
  // iterate, the upper constants.
  const std::uint64_t per_state = 80 + (sound ? 16 : 0), per_choice = 16 + (sound ? 8 : 0), per_transition = 20;
  const std::uint64_t bytes = states * per_state + choices * per_choice + transitions * per_transition;
  return static_cast<std::size_t>(std::min<std::uint64_t>(bytes, std::numeric_limits<std::size_t>::max()));
}

Solver::Solver() : ws_(std::make_unique<Workspace>()) {}
Solver::~Solver() = default;
Solver::Solver(Solver&&) noexcept = default;
Solver& Solver::operator=(Solver&&) noexcept = default;

void Solver::reachability(const Model& model, const BitSet* avoid, const BitSet& target, Objective objective,
                          const SolverOptions& options, Result& result) {
  ws_->start(model, nullptr, objective, options, result);
  ws_->run(avoid, target);
}

void Solver::total_reward(const Model& model, const RewardStructure& reward, const BitSet& target, Objective objective,
                          const SolverOptions& options, Result& result) {
  ws_->start(model, &reward.choice_reward, objective, options, result);
  ws_->run(nullptr, target);
}

void Solver::reachability(ModelAnalysis& analysis, const BitSet* avoid, const BitSet& target, Objective objective,
                          const SolverOptions& options, Result& result) {
  ws_->start(analysis.model(), nullptr, objective, options, result, &analysis.state());
  ws_->run(avoid, target);
}

void Solver::total_reward(ModelAnalysis& analysis, const RewardStructure& reward, const BitSet& target,
                          Objective objective, const SolverOptions& options, Result& result) {
  ws_->start(analysis.model(), &reward.choice_reward, objective, options, result, &analysis.state());
  ws_->run(nullptr, target);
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
