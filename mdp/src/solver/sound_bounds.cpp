// Sound mode's bounds around the answers of direct methods (closed form, LU, policy iteration), each a
// bound on their rounding error or a fixpoint inequality checked with outward rounding. Interval iteration
// (iteration.cpp) is the fallback where none is tight enough.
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
      std::uint32_t wrong_way = sweep();
      for (std::uint32_t k = 1; wrong_way > 0 && k < kSettlingSweeps; ++k) {
        const std::uint32_t next = sweep();
        const bool fewer = next < wrong_way;
        wrong_way = next;
        if (!fewer) break;
      }
      if (wrong_way == 0) return gaps_within();
    }
  }
  return false;
}

}  // namespace carepath::mdp
