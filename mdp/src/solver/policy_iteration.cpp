// Direct solves of an SCC: a DTMC SCC by LU, an MDP SCC by policy iteration with exact (LU) evaluations of
// each policy and Gauss–Seidel sweeps ahead when the policy keeps switching.
#include "workspace.hpp"

#include <cmath>

namespace carepath::mdp {

// Solves x = Q x + b for one fixed choice per local state (a DTMC SCC, or a policy's chain).
bool Solver::Workspace::solve_fixed_choices(const LocalSystem& q, const std::vector<std::uint32_t>& choice_of,
                                            const std::vector<double>& b, std::vector<double>& x, bool by_blocks) {
  pi.absorbing.clear(q.n);
  for (std::uint32_t i = 0; i < q.n; ++i) {
    const std::uint32_t c = choice_of[i];
    for (std::uint32_t j = q.trans_start[c]; j < q.trans_start[c + 1]; ++j) {
      if (q.trans_target[j] != i) pi.absorbing.add(i, q.trans_target[j], q.trans_p[j]);
    }
    pi.absorbing.exit[i] = q.external[c];
    pi.absorbing.rhs[i] = b[c];
  }
  if (by_blocks ? !detail::solve_absorbing_by_blocks(pi.absorbing, pi.linear, pi.dense, pi.blocks)
                : !detail::solve_absorbing(pi.absorbing, pi.linear, pi.dense)) {
    return false;
  }
  x.assign(pi.absorbing.rhs.begin(), pi.absorbing.rhs.end());
  return true;
}

void Solver::Workspace::solve_dtmc_scc(const std::uint32_t* states, std::uint32_t count, const SccPlan& plan) {
  pi.linear.forget_ordering();
  eq.quotient_of.resize(count);
  for (std::uint32_t i = 0; i < count; ++i) eq.quotient_of[i] = i;
  sol.policy.resize(count);
  for (std::uint32_t i = 0; i < count; ++i) sol.policy[i] = eq.sys.state_choice_start[i];
  // A DTMC's SCC is one block already.
  bool ok = solve_fixed_choices(eq.sys, sol.policy, eq.sys.b_lo, sol.xl, false);
  // Sound mode: the solution widened by a bound on its error, where that is within epsilon; else interval
  // iteration (the fallback).
  if (ok && query.sound) {
    ok = solve_fixed_choices(eq.sys, sol.policy, eq.sys.b_hi, sol.xu, false) &&
         widen_direct_solution(eq.sys, sol.policy);
  }
  if (!ok) {  // numerically singular: fall back to iteration on the same equations
    eq.quotient = eq.sys;
    iterate(plan.fallback, eq.quotient);
  } else {
    query.result->methods |= kUsedLinearSolve;  // outside sound mode the upper values (xu) are never read
  }
  write_back(states, count);
  for (std::uint32_t c = 0; c < eq.sys.choices(); ++c) chosen[states[eq.sys.choice_owner[c]]] = eq.sys.choice_global[c];
}

double Solver::Workspace::choice_value(const LocalSystem& q, std::uint32_t c, const std::vector<double>& x,
                                       const std::vector<double>& b) const {
  // Self-loop divided out: (b + sum_{t != owner} p x_t) / non_self.
  const std::uint32_t owner = q.choice_owner[c];
  if (q.non_self[c] <= 0.0) return query.loop_value();
  double acc = b[c];
  for (std::uint32_t j = q.trans_start[c]; j < q.trans_start[c + 1]; ++j) {
    if (q.trans_target[j] != owner) acc += q.trans_p[j] * x[q.trans_target[j]];
  }
  return acc / q.non_self[c];
}

void Solver::Workspace::build_reverse(const LocalSystem& q) {
  pi.rev_start.assign(q.n + 1, 0);
  for (std::uint32_t t : q.trans_target) ++pi.rev_start[t + 1];
  for (std::uint32_t i = 1; i <= q.n; ++i) pi.rev_start[i] += pi.rev_start[i - 1];
  pi.rev_choice.resize(q.trans_target.size());
  pi.reverse_cursor.assign(pi.rev_start.begin(), pi.rev_start.end() - 1);
  for (std::uint32_t c = 0; c < q.choices(); ++c) {
    for (std::uint32_t j = q.trans_start[c]; j < q.trans_start[c + 1]; ++j)
      pi.rev_choice[pi.reverse_cursor[q.trans_target[j]]++] = c;
  }
}

// A proper initial policy: exit where possible, else move towards a state that can exit.
bool Solver::Workspace::attractor_policy(const LocalSystem& q) {
  build_reverse(q);
  sol.policy.assign(q.n, kNone);
  pi.frontier.clear();
  for (std::uint32_t i = 0; i < q.n; ++i) {
    double best = query.worst();
    for (std::uint32_t c = q.state_choice_start[i]; c < q.state_choice_start[i + 1]; ++c) {
      if (q.exits[c] && (sol.policy[i] == kNone || query.better(q.b_lo[c], best))) {
        sol.policy[i] = c;
        best = q.b_lo[c];
      }
    }
    if (sol.policy[i] != kNone) pi.frontier.push_back(i);
  }
  for (std::size_t head = 0; head < pi.frontier.size(); ++head) {
    const std::uint32_t t = pi.frontier[head];
    for (std::uint32_t r = pi.rev_start[t]; r < pi.rev_start[t + 1]; ++r) {
      const std::uint32_t c = pi.rev_choice[r];
      const std::uint32_t s = q.choice_owner[c];
      if (sol.policy[s] == kNone) {
        sol.policy[s] = c;
        pi.frontier.push_back(s);
      }
    }
  }
  for (std::uint32_t i = 0; i < q.n; ++i) {
    if (sol.policy[i] == kNone) {
      sol.policy[i] = q.state_choice_start[i];
      return false;
    }
  }
  return true;
}

bool Solver::Workspace::evaluate_policy(const LocalSystem& q, const std::vector<double>& b, std::vector<double>& x) {
  return solve_fixed_choices(q, sol.policy, b, x, true);
}

// A choice per local state that is best for x, by the normalized equations (self-loops divided out);
// policy_local then holds indices of norm's choices, which are the system's choices in the same order.
void Solver::Workspace::greedy_policy(const std::vector<double>& x) {
  sol.policy.resize(eq.norm.n);
  for (std::uint32_t i = 0; i < eq.norm.n; ++i) {
    double best = query.worst();
    for (std::uint32_t c = eq.norm.state_start[i]; c < eq.norm.state_start[i + 1]; ++c) {
      const double v = eq.norm.choice_value(c, x);
      if (c == eq.norm.state_start[i] || query.better(v, best)) {
        best = v;
        sol.policy[i] = c;
      }
    }
  }
}

// Gauss–Seidel's start for a minimizing SCC (SccPlan::policy_start): the policy greedy for the iterate in
// sol.xl, evaluated exactly and its values put in sol.xl. Every policy of such an SCC leaves it (no end
// components there), so the fixpoint is unique and the sweeps reach it from any start; this one is a
// policy's own value, at or above the minimum, and mostly far nearer than 0: on zeroconf_N1000_K6 the policy
// greedy after one sweep is optimal but for near-ties, and its chain almost acyclic (549,448 blocks of
// 550,097 states), where the sweeps from 0 spent 73 passes carrying the values round the model's retry loops
// (Pmin: 73 sweeps -> 1 + 7 after the evaluation, Rmin 53 -> 1 + 12).
// The chain is read where it lies, the policy's rows of the normalized equations (self-loops divided out,
// so a row's mass out of the SCC is 1 minus its coefficients), and solved block by block, successors
// first, into sol.xl by the step policy iteration's evaluations take (detail::solve_found_blocks). Its search borrows
// the decomposition's search arrays, free once the SCCs are known (on zeroconf_N1000_K6 a copy of the chain and its own
// arrays were 35 MB of fresh memory, which this VM faults in at up to 1.8 ms per MB). False where the chain is singular
// in floating point or a value is not finite: sol.xl is then 0 again (the sweeps start over from there).
bool Solver::Workspace::start_from_greedy_policy() {
  greedy_policy(sol.xl);
  const std::uint32_t n = eq.norm.n;
  const double* b = eq.norm.b_lo.data();
  const std::uint32_t* policy = sol.policy.data();
  find_policy_chain(policy);
  double* x = sol.xl.data();  // the right-hand sides into the iterate (read only by greedy_policy)
  for (std::uint32_t i = 0; i < n; ++i) x[i] = b[policy[i]];
  const bool ok = solve_policy_chain(policy, x);
  const double top = query.has_reward() ? kInfinity : 1.0;
  for (std::uint32_t i = 0; i < n && ok; ++i) x[i] = std::clamp(x[i], 0.0, top);  // rounding aside
  swap_chain_search_arrays();                                                     // handed back
  if (!ok) std::fill(sol.xl.begin(), sol.xl.end(), 0.0);
  return ok;
}

// The blocks of the chain of `policy` (a choice of the normalized equations per state), found into
// pi.blocks.tarjan with the decomposition's search arrays (free once the SCCs are known), borrowed until
// the caller hands them back by swap_chain_search_arrays().
void Solver::Workspace::find_policy_chain(const std::uint32_t* policy) {
  const std::uint32_t* choice_start = eq.norm.choice_start.data();
  const auto row = [choice_start, policy](std::uint32_t i) {
    return std::pair{choice_start[policy[i]], choice_start[policy[i] + 1]};
  };
  swap_chain_search_arrays();  // borrowed
  detail::tarjan(
      eq.norm.n, eq.norm.target.data(), row, [](std::uint32_t) { return true; }, detail::AllNodes{eq.norm.n},
      pi.blocks.tarjan);
}

// The search arrays find_policy_chain borrows from the decomposition: one call lends them, the next hands
// them back.
void Solver::Workspace::swap_chain_search_arrays() {
  detail::TarjanScratch& search = pi.blocks.tarjan;
  std::swap(search.rindex, scc.tarjan.rindex);
  std::swap(search.finished, scc.tarjan.finished);
  std::swap(search.stack, scc.tarjan.stack);
  std::swap(search.frames, scc.tarjan.frames);
}

// x = P x + x_in along the chain find_policy_chain found, block by block (x holds the right-hand sides on
// entry); each row's exit is its mass out of the SCC, 1 minus its coefficients. After the search every word
// of rindex is kDone, and after a solve any value: free to be the map of states to their places in their
// blocks. False where the chain is singular in floating point or a value is not finite.
bool Solver::Workspace::solve_policy_chain(const std::uint32_t* policy, double* x) {
  const std::uint32_t* choice_start = eq.norm.choice_start.data();
  const std::uint32_t* target = eq.norm.target.data();
  const double* p = eq.norm.p.data();
  const auto row = [choice_start, policy](std::uint32_t i) {
    return std::pair{choice_start[policy[i]], choice_start[policy[i] + 1]};
  };
  const auto exit = [&](std::uint32_t i) {
    double inside = 0.0;
    const auto [first, last] = row(i);
    for (std::uint32_t j = first; j < last; ++j) inside += target[j] == i ? 0.0 : p[j];
    return std::max(0.0, 1.0 - inside);
  };
  detail::TarjanScratch& search = pi.blocks.tarjan;
  const bool ok = detail::solve_found_blocks(search, target, p, row, exit, x, search.rindex.data(), pi.blocks.block,
                                             pi.linear, pi.dense, false);
  pi.linear.forget_ordering();
  return ok;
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
  pi.policy_before.assign(sol.policy.begin(), sol.policy.end());
  pi.values_before.assign(sol.xl.begin(), sol.xl.end());  // the current policy's exact values, to return to
  // The improvement step on the swept values: a state keeps its choice unless another beats it clearly
  // (as in the rounds, so that ties do not cost a factorization).
  auto improve = [&] {
    for (std::uint32_t i = 0; i < eq.norm.n; ++i) {
      std::uint32_t best_c = pi.policy_before[i];
      double best = eq.norm.choice_value(best_c, sol.xl);
      const double tolerance = 1e-14 * std::max(1.0, std::abs(best));
      for (std::uint32_t c = eq.norm.state_start[i]; c < eq.norm.state_start[i + 1]; ++c) {
        const double v = eq.norm.choice_value(c, sol.xl);
        if (query.maximize() ? v > best + tolerance : v < best - tolerance) {
          best = v;
          best_c = c;
        }
      }
      sol.policy[i] = best_c;
    }
  };
  // Sweep in chunks until the improved policy stops changing from one chunk to the next (long before
  // the values converge, where the rounds would have gone on), the values converge, or the cap.
  std::uint64_t sweeps = 0;
  bool converged = false;
  pi.policy_chunk.assign(pi.policy_before.begin(), pi.policy_before.end());
  while (!converged && sweeps < kSweepsAhead) {
    const auto t0 = query.options.measure_time ? Clock::now() : Clock::time_point{};
    for (std::uint64_t k = 0; k < kSweepChunk && !converged; ++k) {
      ++sweeps;
      converged = sweep_any(sol.xl, eq.norm.b_lo);
    }
    if (query.options.measure_time)
      query.result->sweep_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    improve();
    if (sol.policy == pi.policy_chunk) break;
    pi.policy_chunk.assign(sol.policy.begin(), sol.policy.end());
  }
  query.result->iterations += sweeps;
  query.result->nonzero_sweeps += sweeps * eq.norm.nonzeros();
  if (sol.policy != pi.policy_before && evaluate_policy(q, q.b_lo, sol.xl)) return true;
  sol.policy.swap(pi.policy_before);  // nothing gained (or a singular system): as a round ago
  sol.xl.swap(pi.values_before);
  return false;
}

void Solver::Workspace::policy_iteration(const LocalSystem& q, SccMethod fallback) {
  query.result->methods |= kUsedPolicyIteration;
  pi.linear.forget_ordering();  // a new system: its rounds share one fill-reducing ordering
  if (!attractor_policy(q) || !evaluate_policy(q, q.b_lo, sol.xl)) {
    // No proper policy found (numerically): iterate instead, and report that method.
    iterate(fallback, q);
    return;
  }
  for (std::uint64_t round = 0;; ++round) {
    ++query.result->iterations;
    if (round == kRoundsBeforeSweeps && sweep_ahead(q)) continue;
    bool switched = false;
    for (std::uint32_t i = 0; i < q.n; ++i) {
      const double current = sol.xl[i];
      const double tolerance = 1e-14 * std::max(1.0, std::abs(current));
      double best = current;
      std::uint32_t best_c = sol.policy[i];
      for (std::uint32_t c = q.state_choice_start[i]; c < q.state_choice_start[i + 1]; ++c) {
        const double v = choice_value(q, c, sol.xl, q.b_lo);
        if (query.maximize() ? v > best + tolerance : v < best - tolerance) {
          best = v;
          best_c = c;
        }
      }
      if (best_c != sol.policy[i]) {
        sol.policy[i] = best_c;
        switched = true;
      }
    }
    if (!switched) break;
    if (round + 1 >= query.options.max_iterations) {
      query.result->status = SolveStatus::kIterationCap;
      break;
    }
    if (!evaluate_policy(q, q.b_lo, sol.xl)) {
      iterate(fallback, q);
      return;
    }
  }
  // Sound mode: bounds around the policy's values, else interval iteration.
  if (query.sound && !bound_policy_values(q)) iterate(SccMethod::kIntervalIteration, q);
}

}  // namespace carepath::mdp
