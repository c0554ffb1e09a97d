// Internal: whether a computation should stop now (SolverOptions::cancel raised, or its deadline passed),
// polled between sweeps and steps by the solver and by the step-bounded and transient analyses.
#pragma once

#include <carepath/mdp/solver.hpp>

#include <atomic>
#include <chrono>

namespace carepath::mdp::detail {

// Whether a solve should stop now: the cancel flag raised, or the deadline (when one is set) passed.
inline bool past_deadline_or_cancelled(const SolverOptions& options) {
  if (options.cancel != nullptr && options.cancel->load(std::memory_order_relaxed)) return true;
  return options.deadline != std::chrono::steady_clock::time_point::max() &&
         std::chrono::steady_clock::now() >= options.deadline;
}

}  // namespace carepath::mdp::detail
