// Value iteration (Gauss–Seidel, an estimate) and interval iteration (sound bounds) of an SCC's normalized
// equations, with the stopping test, the iteration cap and cancellation.
#include "workspace.hpp"

namespace carepath::mdp {

// Gauss–Seidel from 0 until no state moves by more than epsilon (PRISM's stopping test). With policy_start
// (SccPlan), after the first sweep the policy greedy for its iterate is evaluated exactly and the sweeps
// go on from its values; the stopping test is the same.
void Solver::Workspace::iterate_values(bool policy_start, Closeness close, std::uint64_t max_sweeps) {
  query.result->methods |= kUsedGaussSeidel;
  sol.xl.assign(eq.norm.n, 0.0);
  std::uint64_t sweeps = 0;
  double sweep_seconds = 0.0;
  auto t0 = query.options.measure_time ? Clock::now() : Clock::time_point{};
  for (;;) {
    if (query.cancelled()) {
      query.result->status = SolveStatus::kCancelled;
      break;
    }
    ++sweeps;
    if (sweep_any(sol.xl, eq.norm.b_lo, close)) break;
    if (sweeps >= max_sweeps) {
      query.result->status = SolveStatus::kIterationCap;
      break;
    }
    if (policy_start && sweeps == 1) {
      if (query.options.measure_time) sweep_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
      if (start_from_greedy_policy()) {
        query.result->methods |= kUsedPolicyEvaluation;
        ++query.result->iterations;  // a policy-iteration round, as iterations counts them
      }
      if (query.options.measure_time) t0 = Clock::now();
    }
  }
  query.result->iterations += sweeps;
  query.result->nonzero_sweeps += sweeps * eq.norm.nonzeros();
  if (query.options.measure_time)
    query.result->sweep_seconds += sweep_seconds + std::chrono::duration<double>(Clock::now() - t0).count();
  greedy_policy(sol.xl);  // (value iteration runs outside sound mode only, where xu is never read)
}

// Interval iteration (Haddad & Monmege 2018; Baier et al. CAV 2017): Gauss–Seidel from a lower and an
// upper bound until they meet within epsilon. Probabilities start from [0, 1]; rewards from 0 and an
// upper bound guessed and verified inductively (optimistic value iteration, Hartmanns & Kaminski 2020).
void Solver::Workspace::iterate_intervals() {
  Result& r = *query.result;
  r.methods |= kUsedIntervalIteration;
  const std::uint32_t n = eq.norm.n;
  sol.xl.assign(n, 0.0);
  sol.xu.assign(n, query.has_reward() ? kInfinity : 1.0);
  it.guess.resize(n);
  std::uint64_t sweeps = 0;
  bool upper_known = !query.has_reward();
  int certifications_left = 4;      // failed ones, after which no more guesses are made
  std::uint64_t single_sweeps = 0;  // of one iterate: the lower bound's before an upper one is known, and the guesses'
  const auto t0 = query.options.measure_time ? Clock::now() : Clock::time_point{};
  bool stop = false;
  while (!stop) {
    if (query.cancelled()) {
      r.status = SolveStatus::kCancelled;
      break;
    }
    if (upper_known) {
      sweep_both_bounds(sweeps);
      break;
    }
    ++sweeps;
    ++single_sweeps;
    const bool lower_settled = sweep_any(sol.xl, eq.norm.b_lo);
    if (certifications_left > 0 && (lower_settled || sweeps % 64 == 0)) {
      upper_known = guess_upper_bound(single_sweeps);
      if (upper_known && !certify_upper_guess(single_sweeps)) {
        upper_known = false;  // the allowance did not settle: a guess may be below the value here
        --certifications_left;
      }
      if (!upper_known)
        sol.xu.assign(n, kInfinity);
      else
        stop = gaps_within();
    }
    if (!stop && sweeps >= query.options.max_iterations) {
      r.status = SolveStatus::kIterationCap;
      break;
    }
  }
  r.iterations += sweeps;
  r.nonzero_sweeps += single_sweeps * eq.norm.nonzeros();
  if (query.options.measure_time) r.sweep_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
  greedy_policy(sol.xl);
}

// Both bounds in one pass each sweep, from sol.xl and sol.xu, until every gap is within epsilon, the
// iteration cap (counted on from `sweeps`) or cancellation.
void Solver::Workspace::sweep_both_bounds(std::uint64_t& sweeps) {
  Result& r = *query.result;
  const std::uint32_t n = eq.norm.n;
  it.bounds.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) it.bounds[i] = Bounds{sol.xl[i], sol.xu[i]};
  const std::uint64_t first = sweeps;
  for (;;) {
    if (query.cancelled()) {
      r.status = SolveStatus::kCancelled;
      break;
    }
    ++sweeps;
    if (query.maximize() ? sweep_bounds<true>(it.bounds) : sweep_bounds<false>(it.bounds)) break;
    if (sweeps >= query.options.max_iterations) {
      r.status = SolveStatus::kIterationCap;
      break;
    }
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    sol.xl[i] = it.bounds[i].lo;
    sol.xu[i] = it.bounds[i].hi;
  }
  r.nonzero_sweeps += 2 * (sweeps - first) * eq.norm.nonzeros();
}

// Guesses an upper bound a little above the lower iterate, from tight to loose, and keeps the first that a
// Gauss–Seidel sweep raises at no state by more than 4 ulps: into sol.xu, returning true. That allowance
// makes it a candidate only; certify_upper_guess makes it a bound.
// A guess one sweep raises is swept on while each sweep raises fewer states than the one before (at most
// kSettlingSweeps, and twice that over all the guesses of a call, which interval iteration repeats after
// every sweep of the lower iterate until one holds): where the lower iterate still climbs at a state whose
// moves collect nothing (so the guess has no slack there), its neighbours' guesses come down first.
// zeroconf_N1000_K6's Rmin in sound mode failed 13 rounds of five guesses (65 sweeps) while the lower
// iterate crept to machine precision.
bool Solver::Workspace::guess_upper_bound(std::uint64_t& single_sweeps) {
  constexpr int kSettlingSweeps = 8;
  int settling_left = 2 * kSettlingSweeps;  // over all the guesses: at most this many sweeps more than one each
  const std::uint32_t n = eq.norm.n;
  // Zero-reward moves make the inequality tight (B(u) = u exactly in real arithmetic): allow the rounding of
  // one sweep, 4 ulps. The states `after` is above `before` by more (or not comparable: a NaN counts).
  auto raised = [&](const std::vector<double>& after, const std::vector<double>& before) {
    std::uint32_t count = 0;
    for (std::uint32_t i = 0; i < n; ++i) count += after[i] <= before[i] + 4 * kUlp * std::abs(before[i]) ? 0u : 1u;
    return count;
  };
  for (double delta = std::max(query.options.epsilon, 1e-14); delta <= 1e-2; delta *= 10.0) {
    // u = l + delta (l + 1): for non-negative rewards one sweep from u raises no state when l is exact.
    for (std::uint32_t i = 0; i < n; ++i) sol.xu[i] = sol.xl[i] + delta * (std::abs(sol.xl[i]) + 1.0);
    std::copy(sol.xu.begin(), sol.xu.end(), it.guess.begin());
    sweep_any(it.guess, eq.norm.b_hi);
    ++single_sweeps;
    std::uint32_t up = raised(it.guess, sol.xu);
    for (int k = 1; up > 0 && k < kSettlingSweeps && settling_left > 0; ++k, --settling_left) {
      std::copy(it.guess.begin(), it.guess.end(), sol.xu.begin());  // the sweep's start, to compare with
      sweep_any(it.guess, eq.norm.b_hi);
      ++single_sweeps;
      const std::uint32_t next = raised(it.guess, sol.xu);
      const bool fewer = next < up;
      up = next;
      if (!fewer) break;
    }
    if (up == 0) {
      sol.xu.swap(it.guess);
      return true;
    }
  }
  return false;
}

// Sound mode: the guess in sol.xu, accepted by guess_upper_bound's sweeps with an allowance for rounding,
// made a bound that holds in exact arithmetic: swept with outward rounding (each new value rounded up by a
// bound on its rounding, as rounded_sweep_wrong_way), a state taking its new value only where it rises,
// until a sweep raises none. Such a sweep evaluated B at the final vector w, rounded up, and found
// B(w) <= w: w is above the least fixpoint, the value. A state the allowance let through rises by its
// rounding only, and the rise runs back along moves that collect nothing until it meets a state with slack
// (zeroconf_N1000_K6: 6 sweeps for Rmin, 4 for Rmax; the first raises most states, by their rounding).
// Where it never stops within kCertifyingSweeps, the SCC leaves too slowly for the allowance to be a bound —
// Haddad–Monmege's chain, about 2^99 steps, where a reward of 1e-23 made [2e-19, 1e-6] of a value of 6.3e6
// before this check — and false is returned (sol.xu is then the caller's to reset).
bool Solver::Workspace::certify_upper_guess(std::uint64_t& single_sweeps) {
  constexpr int kCertifyingSweeps = 32;
  for (int k = 0; k < kCertifyingSweeps; ++k) {
    ++single_sweeps;
    const std::uint32_t rose = query.maximize()
                                   ? rounded_sweep_wrong_way<true, true, true>(eq.norm, eq.norm.b_hi, sol.xu)
                                   : rounded_sweep_wrong_way<true, false, true>(eq.norm, eq.norm.b_hi, sol.xu);
    if (rose == 0) return true;
    if (query.cancelled()) return false;
  }
  return false;
}

// Whether every state's bounds are within epsilon of each other.
bool Solver::Workspace::gaps_within() const {
  const Closeness close = query.closeness();
  for (std::uint32_t i = 0; i < eq.norm.n; ++i) {
    if (!close.gap_within(sol.xl[i], sol.xu[i])) return false;
  }
  return true;
}

}  // namespace carepath::mdp
