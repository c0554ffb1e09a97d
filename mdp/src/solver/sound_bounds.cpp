// Sound mode's bounds around the answers of direct methods (closed form, LU, policy iteration) and around
// the estimate of a minimizing SCC iterated from a greedy policy's values, each a bound on their rounding
// error or a fixpoint inequality checked with outward rounding. Interval iteration (iteration.cpp) is the
// fallback where none is tight enough.
#include "workspace.hpp"

namespace carepath::mdp {

namespace {

// The largest residual |b'_c + sum p' x_t - x_i| of the normalized equations of the chain choice_of picks,
// plus the rounding of computing it (every term non-negative: (m + 3) u of the sum).
double largest_residual(const LocalSystem& q, const std::vector<std::uint32_t>& choice_of, const std::vector<double>& b,
                        const std::vector<double>& x) {
  double largest = 0.0;
  for (std::uint32_t i = 0; i < q.n; ++i) {
    const std::uint32_t c = choice_of[i];
    double sum = b[c];
    std::uint32_t terms = 1;
    for (std::uint32_t j = q.trans_start[c]; j < q.trans_start[c + 1]; ++j) {
      if (q.trans_target[j] == i) continue;
      sum += q.trans_p[j] * x[q.trans_target[j]];
      ++terms;
    }
    const double image = sum / q.non_self[c];
    const double rounding = (terms + 3.0) * kUnitRoundoff * (image + x[i]);
    largest = std::max(largest, std::abs(image - x[i]) + rounding);
  }
  return largest;
}

// A guess swept (sweep() returns how many states it moved the wrong way) until a sweep moves none — its
// certificate — while each moves fewer than the one before, `most` sweeps at most. True when certified.
template <class Sweep>
bool settle(Sweep&& sweep, std::uint32_t most) {
  std::uint32_t wrong_way = sweep();
  for (std::uint32_t k = 1; wrong_way > 0 && k < most; ++k) {
    const std::uint32_t next = sweep();
    const bool fewer = next < wrong_way;
    wrong_way = next;
    if (!fewer) break;
  }
  return wrong_way == 0;
}

}  // namespace

// Sound mode: the closed form's rounding, bounded. Every term is non-negative, so the computed sums of m
// products carry a relative error of at most m u / (1 - m u) (u = 2^-53) each, the division one more u:
// (2m + 2) u in all, (2m + 5) u with the widening's own multiplication and some room. Probabilities stay
// in [0, 1].
void Solver::Workspace::widen_closed_form(StateIndex s, std::uint32_t transitions) {
  const double relative = (2.0 * transitions + 5.0) * kUnitRoundoff;
  lo[s] *= 1.0 - relative;
  hi[s] *= 1.0 + relative;
  if (!query.has_reward()) hi[s] = std::min(hi[s], 1.0);
}

// Sound mode: sol.xl and sol.xu, solved by LU for the constants b_lo and b_hi of a chain (choice_of: one
// choice per state), widened into bounds. In the normalized equations x = P x + b' the true solution differs
// from the computed x by e = (I - P)^-1 r, r the residual b' + P x - x; so |e_i| <= T_i max_j |r_j|, where
// T = (I - P)^-1 1, the expected steps before leaving the SCC, is solved by the same method. The residual's
// own rounding is added (every term non-negative: (m + 3) u of the sum), and T doubled for its error.
bool Solver::Workspace::widen_direct_solution(const LocalSystem& q, const std::vector<std::uint32_t>& choice_of) {
  if (!solve_fixed_choices(q, choice_of, q.non_self, pi.steps, false)) return false;
  const double residual_lo = largest_residual(q, choice_of, q.b_lo, sol.xl);
  const double residual_hi = largest_residual(q, choice_of, q.b_hi, sol.xu);
  if (!std::isfinite(residual_lo) || !std::isfinite(residual_hi)) return false;
  // Only where the bounds come out within epsilon (a chain that takes ~2^100 steps to leave, as Haddad and
  // Monmege's, gets [0, 1] from this): otherwise false, and interval iteration runs.
  const Closeness close = query.closeness();
  for (std::uint32_t i = 0; i < q.n; ++i) {
    const double margin = 2.0 * pi.steps[i];
    const double upper = sol.xu[i] + margin * residual_hi;
    if (!close.gap_within(sol.xl[i] - margin * residual_lo, query.has_reward() ? upper : std::min(upper, 1.0)))
      return false;
  }
  for (std::uint32_t i = 0; i < q.n; ++i) {
    const double margin = 2.0 * pi.steps[i];
    sol.xl[i] = std::max(0.0, sol.xl[i] - margin * residual_lo);
    sol.xu[i] += margin * residual_hi;
    if (!query.has_reward()) sol.xu[i] = std::min(sol.xu[i], 1.0);
  }
  return true;
}

// Sound mode after policy iteration (sol.xl: the policy's values for the lower constants, sol.policy its
// choices). The policy's side is rigorous from its chain: its value bounds the optimum (from below for max,
// above for min), and the computed values are within 2 T_i rho of its value (widen_direct_solution's bound,
// rho the residual, T the expected steps before leaving). The other side is a guess x + delta s (T + 1)
// (s = max |x| + 1: under the policy it falls by delta s a step), swept rounded outward until a sweep moves
// no state the wrong way (below): its result is then a pre-fixpoint (max: above the least fixpoint,
// Knaster–Tarski) or a post-fixpoint (min: below the fixpoint, unique once Prob0E and the end-component
// collapse have run). False where no delta up to the stopping threshold gives bounds within it: interval
// iteration runs instead.
bool Solver::Workspace::bound_policy_values(const LocalSystem& q) {
  constexpr std::uint32_t kSettlingSweeps = 8;  // per guess, at most
  const std::uint32_t n = q.n;
  std::vector<double>& x_lo = pi.policy_lo;
  std::vector<double>& x_hi = pi.policy_hi;
  x_lo.assign(sol.xl.begin(), sol.xl.end());
  if (!solve_fixed_choices(q, sol.policy, q.non_self, pi.steps, true)) return false;
  if (!solve_fixed_choices(q, sol.policy, q.b_hi, x_hi, true)) return false;
  const double residual_lo = largest_residual(q, sol.policy, q.b_lo, x_lo);
  const double residual_hi = largest_residual(q, sol.policy, q.b_hi, x_hi);
  if (!std::isfinite(residual_lo) || !std::isfinite(residual_hi)) return false;
  sol.xu.resize(n);
  double scale = 1.0;
  for (std::uint32_t i = 0; i < n; ++i) scale = std::max(scale, std::abs(x_hi[i]) + 1.0);
  normalize(q);
  Result& r = *query.result;
  const bool max = query.maximize();
  auto clamp_upper = [&](double v) { return query.has_reward() ? v : std::min(v, 1.0); };
  // Two shapes of the guess: delta s (T + 1), which falls along the policy's steps, and delta (|x| + 1),
  // which rewards and exits keep apart from the fixpoint where the policy's steps do not.
  // A guess is swept until a sweep moves no state the wrong way — its certificate — while each sweep moves
  // fewer states the wrong way than the one before, at most kSettlingSweeps times: a state whose other
  // choice ties with the policy's, towards states of a longer stay, needs its neighbours' guesses moved
  // first (consensus_coin4_K2's Pmin: 36 states of a 3767-state SCC, then 3, then none, where interval
  // iteration took 1290 sweeps).
  auto sweep = [&] {
    ++r.iterations;
    r.nonzero_sweeps += eq.norm.nonzeros();
    return max ? rounded_sweep_wrong_way<true, true>(eq.norm, eq.norm.b_hi, sol.xu)
               : rounded_sweep_wrong_way<false, false>(eq.norm, eq.norm.b_lo, sol.xl);
  };
  for (double delta = 1e-14; delta <= std::max(query.options.epsilon, 1e-14); delta *= 10.0) {
    for (const bool by_steps : {true, false}) {
      for (std::uint32_t i = 0; i < n; ++i) {
        const double guess = by_steps ? delta * scale * (pi.steps[i] + 1.0) : delta * (std::abs(x_hi[i]) + 1.0);
        if (max) {
          sol.xl[i] = std::max(0.0, x_lo[i] - 2.0 * pi.steps[i] * residual_lo);
          sol.xu[i] = clamp_upper(x_hi[i] + guess);
        } else {
          sol.xl[i] = std::max(0.0, x_lo[i] - guess);
          sol.xu[i] = clamp_upper(x_hi[i] + 2.0 * pi.steps[i] * residual_hi);
        }
      }
      if (settle(sweep, kSettlingSweeps)) return gaps_within();
    }
  }
  return false;
}

// Sound mode, a minimizing SCC iterated in place from a greedy policy's values (SccPlan::policy_start; every
// policy there leaves the SCC, so the fixpoint is unique): Gauss–Seidel's estimate as outside sound mode
// (iterate_values), then bounds around the values x of the policy greedy for it, x -+ delta z, where z = x +
// P z along a chain of choices at least as good at x (below): in exact arithmetic every choice c raises the
// lower guess by (B_c(x) - x_i) + delta (z_i - P_c z) >= delta x_i, and the policy's step lowers the upper
// one by delta x_i. So guessed, each is swept rounded outward (rounded_sweep_wrong_way) until a sweep moves
// no state the wrong way, which makes it a post-fixpoint (below the fixpoint) or a pre-fixpoint (above it).
// delta = epsilon / (4 max z / x) keeps the gap within epsilon. z's chain starts as the policy's and takes,
// for a few rounds, the choice of largest P_c z among those that would otherwise lower the lower guess —
// near-ties: zeroconf_N1000_K6's Pmin has 448,081 choices tied with the policy's at x, and with the policy's
// own chain 141 states went the wrong way after three sweeps (26 sweeps before none did). There interval
// iteration from [0, 1] took 79 sweeps of both bounds, the lower one creeping up the model's retry loops.
// False where the estimate stops short, a solve fails, a guess is not certified within kSettlingSweeps or
// the bounds are not within epsilon: solve_scc then runs interval iteration from [0, 1] as planned without
// the estimate (exits-first order, equations built again).
bool Solver::Workspace::bound_estimate_in_place() {
  constexpr std::uint32_t kSettlingSweeps = 8;  // per side and guess, at most
  constexpr int kFirstImprovements = 2;         // of z's chain, before the first guess (at most)
  constexpr int kGuesses = 3;                   // at most; z's chain improved again after a failed one
  // The estimate only picks the policy: to at most 1e-10 (below that the guesses fall within the sweeps'
  // rounding anyway, and Gauss–Seidel may never meet the test: at 1e-15, zeroconf_N1000_K2's ran on towards
  // the million-sweep cap), in at most 1000 sweeps.
  constexpr double kEstimateEpsilon = 1e-10;
  constexpr std::uint64_t kEstimateSweeps = 1000;
  Result& r = *query.result;
  const SolveStatus status_before = r.status;
  const Closeness close = query.closeness();
  // the estimate in sol.xl, the policy greedy for it in sol.policy
  iterate_values(true, Closeness(std::max(close.epsilon, kEstimateEpsilon), close.relative),
                 std::min(kEstimateSweeps, query.options.max_iterations));
  if (r.status != SolveStatus::kConverged) {
    if (r.status == SolveStatus::kIterationCap) r.status = status_before;  // interval iteration's own cap
    return false;
  }
  const Normalized& norm = eq.norm;
  const std::uint32_t n = norm.n;
  std::vector<double>& x = pi.policy_lo;
  std::vector<double>& z = pi.steps;
  std::vector<std::uint32_t>& along = pi.policy_chunk;  // z's chain
  x.resize(n);
  z.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) x[i] = norm.b_lo[sol.policy[i]];
  find_policy_chain(sol.policy.data());
  bool ok = solve_policy_chain(sol.policy.data(), x.data());
  std::copy(x.begin(), x.end(), z.begin());
  ok = ok && solve_policy_chain(sol.policy.data(), z.data());
  swap_chain_search_arrays();  // handed back
  along.assign(sol.policy.begin(), sol.policy.end());
  const double top = query.has_reward() ? kInfinity : 1.0;
  auto moved = [&](std::uint32_t c, const std::vector<double>& v) {  // P_c v
    double sum = 0.0;
    for (std::uint32_t j = norm.choice_start[c]; j < norm.choice_start[c + 1]; ++j)
      sum += norm.p[j] * v[norm.target[j]];
    return sum;
  };
  double delta = 0.0;
  auto find_delta = [&] {
    double widest = 0.0;  // max z / x (relative) or max z (absolute)
    for (std::uint32_t i = 0; i < n; ++i) {
      if (!(x[i] > 0.0) || !std::isfinite(z[i])) return false;
      widest = std::max(widest, close.relative ? z[i] / x[i] : z[i]);
    }
    delta = close.epsilon / (4.0 * widest);
    return delta > 0.0 && std::isfinite(delta);
  };
  // z's chain improved: at each state, of the choices that would lower the lower guess, the one of
  // largest P_c z; z solved again. False where no state switched or a solve failed.
  auto improve_chain = [&] {
    bool switched = false;
    for (std::uint32_t i = 0; i < n; ++i) {
      std::uint32_t best = along[i];
      double best_moved = moved(best, z);
      for (std::uint32_t c = norm.state_start[i]; c < norm.state_start[i + 1]; ++c) {
        if (c == along[i]) continue;
        const double moved_c = moved(c, z);
        const double raise = (norm.choice_value(c, x) - x[i]) + delta * (z[i] - moved_c);
        if (raise < 0.5 * delta * x[i] && moved_c > best_moved) {
          best = c;
          best_moved = moved_c;
        }
      }
      switched = switched || best != along[i];
      along[i] = best;
    }
    if (!switched) return false;
    std::copy(x.begin(), x.end(), z.begin());
    find_policy_chain(along.data());
    ok = solve_policy_chain(along.data(), z.data());
    swap_chain_search_arrays();  // handed back
    return ok;
  };
  // The policy's own chain leaves near-ties that lower the lower guess (zeroconf_N1000_K6: 141 states after
  // three sweeps, 26 sweeps before none did; after one improvement 43 after three, after two none after
  // two): improved twice before the first guess, and again after a guess that fails.
  ok = ok && find_delta();
  for (int k = 0; ok && k < kFirstImprovements && improve_chain(); ++k) ok = find_delta();
  std::uint64_t sweeps = 0;
  bool certified = false;
  sol.xu.resize(n);
  const auto t0 = query.options.measure_time ? Clock::now() : Clock::time_point{};
  for (int round = 0; ok; ++round) {
    for (std::uint32_t i = 0; i < n; ++i) {
      sol.xl[i] = std::max(0.0, x[i] - delta * z[i]);
      sol.xu[i] = std::min(top, x[i] + delta * z[i]);
    }
    auto lower_sweep = [&] {
      ++sweeps;
      return rounded_sweep_wrong_way<false, false>(norm, norm.b_lo, sol.xl);
    };
    auto upper_sweep = [&] {
      ++sweeps;
      return rounded_sweep_wrong_way<true, false>(norm, norm.b_hi, sol.xu);
    };
    const bool both = settle(lower_sweep, kSettlingSweeps) && settle(upper_sweep, kSettlingSweeps);
    certified = both && gaps_within();
    if (certified || round + 1 >= kGuesses || !improve_chain()) break;
    ok = find_delta();
  }
  r.iterations += sweeps;
  r.nonzero_sweeps += sweeps * norm.nonzeros();
  if (query.options.measure_time) r.sweep_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
  if (certified) r.methods |= kUsedCertifiedBounds;
  return certified;
}

}  // namespace carepath::mdp
