// Step-bounded reachability, P{max,min} of (!avoid U<=k target): k Jacobi steps from the target's
// indicator (PRISM's step-bounded semantics), stopping early at a fixpoint.
#include "workspace.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace carepath::mdp {

namespace {

// Sound mode: each step's sums of m non-negative products carry a relative error of at most
// g = (m + 1) u (u = 2^-53), so after k steps the values are within (1 + g)^k - 1 <= k g / (1 - k g) of
// the exact ones, relatively; where that is not small, [0, 1].
void widen_steps(const Model& model, std::uint64_t steps, Result& result) {
  const auto rs = model.row_start();
  std::uint32_t widest = 0;
  for (std::size_t c = 0; c + 1 < rs.size(); ++c) widest = std::max(widest, rs[c + 1] - rs[c]);
  const double per_step = (widest + 1.0) * kUnitRoundoff;
  const double accumulated = static_cast<double>(steps) * per_step;
  const double relative = accumulated < 0.5 ? accumulated / (1.0 - accumulated) : kInfinity;
  result.lower_values.resize(result.values.size());
  result.upper_values.resize(result.values.size());
  for (std::size_t s = 0; s < result.values.size(); ++s) {
    const double v = result.values[s];
    result.lower_values[s] = std::isfinite(relative) ? std::max(0.0, v * (1.0 - 2 * relative)) : 0.0;
    result.upper_values[s] = std::isfinite(relative) ? std::min(1.0, v * (1.0 + 2 * relative)) : 1.0;
  }
  result.lower = result.lower_values[model.initial_state()];
  result.upper = result.upper_values[model.initial_state()];
  result.guarantee = Guarantee::kSoundBounds;
}

}  // namespace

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
    if (detail::past_deadline_or_cancelled(options)) {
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
  result.policy.clear();
  result.value = result.lower = result.upper = x[model.initial_state()];
  if (result.status == SolveStatus::kCancelled) {
    result.guarantee = Guarantee::kEstimate;
  } else if (options.sound) {
    widen_steps(model, done, result);
  } else {
    result.guarantee = Guarantee::kDirect;
  }
  if (!options.sound || result.status == SolveStatus::kCancelled) {
    result.lower_values.clear();
    result.upper_values.clear();
  }
  result.iterations = done;
  result.nonzero_sweeps = done * model.transition_count();
  result.methods = kUsedStepBounded;
  result.precompute_seconds = 0.0;
  result.solve_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  result.sweep_seconds = result.solve_seconds;
}

}  // namespace carepath::mdp
