// Step-bounded analyses by repeated Jacobi steps over every state (PRISM's explicit engine's
// computeBoundedUntilProbs, computeNextProbs, computeCumulativeRewards, computeInstantaneousRewards).
#include <carepath/mdp/analysis.hpp>

#include "../cancellation.hpp"

#include <algorithm>
#include <cmath>

namespace carepath::mdp {
namespace {

// The best (or worst) over the choices of s of reward(c) + sum_t p(c,t) x[t].
template <class ChoiceReward>
double choice_optimum(const Model& model, StateIndex s, const std::vector<double>& x, Objective objective,
                      ChoiceReward&& reward) {
  const auto groups = model.group_start();
  const auto rows = model.row_start();
  const auto columns = model.columns();
  const auto values = model.values();
  double best = 0.0;
  for (std::uint32_t c = groups[s]; c < groups[s + 1]; ++c) {
    double sum = reward(c);
    for (std::uint32_t j = rows[c]; j < rows[c + 1]; ++j) sum += values[j] * x[columns[j]];
    if (c == groups[s] || (objective == Objective::kMaximize ? sum > best : sum < best)) best = sum;
  }
  return best;
}

}  // namespace

StepsTaken bounded_steps(const Model& model, std::vector<double>& x, std::uint64_t steps, const BitSet* keep,
                         const BitSet* one, Objective objective, const SolverOptions& options) {
  const std::size_t n = model.state_count();
  std::vector<double> next(n);
  StepsTaken taken;
  while (taken.steps < steps) {
    if (detail::past_deadline_or_cancelled(options)) {
      taken.status = SolveStatus::kCancelled;
      break;
    }
    for (StateIndex s = 0; s < n; ++s) {
      if (one != nullptr && one->test(s))
        next[s] = 1.0;
      else if (keep != nullptr && !keep->test(s))
        next[s] = 0.0;
      else
        next[s] = choice_optimum(model, s, x, objective, [](std::uint32_t) { return 0.0; });
    }
    const bool fixed_point = next == x;  // every later step gives the same vector: the rest are done
    x.swap(next);
    ++taken.steps;
    if (fixed_point) break;
  }
  return taken;
}

std::vector<double> next_probabilities(const Model& model, const BitSet& target, Objective objective) {
  const std::size_t n = model.state_count();
  std::vector<double> x(n, 0.0);
  target.for_each([&](std::size_t s) { x[s] = 1.0; });
  std::vector<double> out(n);
  for (StateIndex s = 0; s < n; ++s) out[s] = choice_optimum(model, s, x, objective, [](std::uint32_t) { return 0.0; });
  return out;
}

StepResult cumulative_reward(const Model& model, const RewardStructure& reward, std::uint64_t steps,
                             Objective objective, const SolverOptions& options) {
  const std::size_t n = model.state_count();
  StepResult out;
  out.values.assign(n, 0.0);
  std::vector<double> next(n);
  const auto& r = reward.choice_reward;
  while (out.taken.steps < steps) {
    if (detail::past_deadline_or_cancelled(options)) {
      out.taken.status = SolveStatus::kCancelled;
      break;
    }
    for (StateIndex s = 0; s < n; ++s)
      next[s] = choice_optimum(model, s, out.values, objective, [&](std::uint32_t c) { return r[c]; });
    const bool fixed_point = next == out.values;  // only where no reward is earned any more
    out.values.swap(next);
    ++out.taken.steps;
    if (fixed_point) break;
  }
  return out;
}

IterationResult max_total_reward(const Model& model, const RewardStructure& reward, const BitSet& infinite,
                                 const SolverOptions& options) {
  const std::size_t n = model.state_count();
  IterationResult out;
  out.values.assign(n, 0.0);
  out.taken.status = SolveStatus::kIterationCap;
  infinite.for_each([&](std::size_t s) { out.values[s] = kInfinity; });
  const auto& r = reward.choice_reward;
  while (out.taken.steps < options.max_iterations) {
    if (detail::past_deadline_or_cancelled(options)) {
      out.taken.status = SolveStatus::kCancelled;
      break;
    }
    ++out.taken.steps;
    double change = 0.0;
    for (StateIndex s = 0; s < n; ++s) {
      if (infinite.test(s)) continue;
      const double v =
          choice_optimum(model, s, out.values, Objective::kMaximize, [&](std::uint32_t c) { return r[c]; });
      const double d = std::abs(v - out.values[s]);
      change = std::max(change, options.relative && v != 0.0 ? d / std::abs(v) : d);
      out.values[s] = v;  // Gauss–Seidel: later states see this sweep's values
    }
    if (change <= options.epsilon) {
      out.taken.status = SolveStatus::kConverged;
      break;
    }
  }
  return out;
}

StepResult instantaneous_reward(const Model& model, std::span<const double> state_reward, std::uint64_t steps,
                                Objective objective, const SolverOptions& options) {
  StepResult out;
  out.values.assign(state_reward.begin(), state_reward.end());
  out.taken = bounded_steps(model, out.values, steps, nullptr, nullptr, objective, options);
  return out;
}

}  // namespace carepath::mdp
