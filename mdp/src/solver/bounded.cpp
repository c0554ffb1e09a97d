// Step-bounded reachability, P{max,min} of (!avoid U<=k target): k Jacobi steps from the target's
// indicator (PRISM's step-bounded semantics), stopping early at a fixpoint.
#include "workspace.hpp"

#include <bit>

namespace carepath::mdp {

void Solver::bounded_reachability(const Model& model, const BitSet* avoid, const BitSet& target, std::uint64_t steps,
                                  Objective objective, const SolverOptions& options, Result& result) {
  const auto t0 = Clock::now();
  const auto n = static_cast<std::uint32_t>(model.state_count());
  const auto gs = model.group_start();
  const auto rs = model.row_start();
  const auto cols = model.columns();
  const auto vals = model.values();
  std::vector<double>& x = ws_->bounded.x;
  std::vector<double>& next = ws_->bounded.next;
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

}  // namespace carepath::mdp
