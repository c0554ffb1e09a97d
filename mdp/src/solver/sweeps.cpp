// The sweep kernels: one Gauss–Seidel sweep of the normalized equations, of one iterate or of both bounds,
// compiled plain and (x86-64) with fused multiply-adds, picked at run time.
#include "workspace.hpp"

#include <type_traits>

namespace carepath::mdp {

// The loop both Gauss–Seidel passes share: for each state, the best value of its choices, then
// close(state, best). Value is a double (one iterate) or Bounds (both, compared component by component);
// value_of(c, j, end) is choice c's value on the iterate from its transitions [j, end), leaving j at end
// (a choice's transitions follow the previous choice's, so the index runs on and each choice reads one
// offset). States without choices are skipped, never closed. The shape — 64-bit indices, the transition
// index carried on, states outside and their choices inside, always inlined — is the fastest measured
// (docs/benchmarks.md, "Why the solver's code is shaped so").
template <bool Maximize, class Value, class ValueOf, class Close>
[[gnu::always_inline]] inline void for_each_state_best(const Normalized& norm, ValueOf&& value_of, Close&& close) {
  // best op v, written so that the compiler keeps best in its register (maxsd/minsd v into it, no copy).
  auto keep_better = [](double v, double best) { return Maximize ? (best > v ? best : v) : (best < v ? best : v); };
  const std::uint32_t* state_start = norm.state_start.data();
  const std::uint32_t* choice_start = norm.choice_start.data();
  const std::size_t states = norm.n;
  std::size_t c = 0;  // the next choice (state_start[0] == 0)
  std::size_t j = 0;  // the next transition (choice_start[0] == 0)
  for (std::size_t i = 0; i < states; ++i) {
    const std::size_t state_end = state_start[i + 1];
    if (c == state_end) continue;
    // The first choice's value is the best so far: keep_better(v, -inf or +inf) is v for every v, without the
    // load of that bound and one compare a state (same iterates bit for bit; docs/benchmarks.md).
    Value best = value_of(c, j, std::size_t{choice_start[c + 1]});
    while (++c < state_end) {
      const Value v = value_of(c, j, std::size_t{choice_start[c + 1]});
      if constexpr (std::is_same_v<Value, Bounds>) {
        best = Bounds{keep_better(v.lo, best.lo), keep_better(v.hi, best.hi)};
      } else {
        best = keep_better(v, best);
      }
    }
    close(i, best);
  }
}

namespace {

// p x + v: fused (rounded once) where the sweep is compiled for FMA: in Gauss–Seidel order a state often
// reads the one updated just before it, and the wait on that write is one instruction shorter fused.
template <bool Fused>
[[gnu::always_inline]] inline double multiply_add(double p, double x, double v) {
  if constexpr (Fused)
    return __builtin_fma(p, x, v);
  else
    return v + p * x;
}

// One Gauss–Seidel sweep in place; returns true when no state moved by more than epsilon.
template <bool Maximize, bool Fused>
[[gnu::always_inline]] inline bool sweep_values(const Normalized& norm, double* xx, const double* bb, Closeness close) {
  const std::uint32_t* tg = norm.target.data();
  const double* pp = norm.p.data();
  const double eps = close.epsilon;
  const bool relative = close.relative;
  bool done = true;
  for_each_state_best<Maximize, double>(
      norm,
      [&](std::size_t c, std::size_t& j, std::size_t end) {
        double v = bb[c];
        do {  // every choice has a transition (Normalized::padding_transitions)
          __builtin_prefetch(xx + tg[j + Normalized::kPrefetchDistance]);
          v = multiply_add<Fused>(pp[j], xx[tg[j]], v);
        } while (++j < end);
        return v;
      },
      [&](std::size_t i, double best) {
        if (done) {  // once a state has moved, the sweep's answer is known: no more reads of the old value
          const double diff = std::abs(best - xx[i]);
          if (diff > (relative ? eps * std::abs(best) : eps)) done = false;
        }
        xx[i] = best;
      });
  return done;
}

// One Gauss–Seidel pass that updates both bounds, each exactly as its own sweep would (the lower iterate's
// updates never read the upper's, nor the other way round), over the choices' transitions once: the
// structure is streamed once for two iterates, and a state's two bounds share the cache line the gather
// brings in. True when every state's gap is within ε (what interval iteration stops on).
template <bool Maximize, bool Fused>
[[gnu::always_inline]] inline bool sweep_both_bounds(const Normalized& norm, Bounds* xx, Closeness close) {
  const std::uint32_t* tg = norm.target.data();
  const double* pp = norm.p.data();
  const double* lo_constant = norm.b_lo.data();
  const double* hi_constant = norm.b_hi.data();
  bool close_enough = true;
  for_each_state_best<Maximize, Bounds>(
      norm,
      [&](std::size_t c, std::size_t& j, std::size_t end) {
        double lower = lo_constant[c], upper = hi_constant[c];
        do {  // every choice has a transition (Normalized::padding_transitions)
          __builtin_prefetch(xx + tg[j + Normalized::kPrefetchDistance]);
          const Bounds& t = xx[tg[j]];
          lower = multiply_add<Fused>(pp[j], t.lo, lower);
          upper = multiply_add<Fused>(pp[j], t.hi, upper);
        } while (++j < end);
        return Bounds{lower, upper};
      },
      [&](std::size_t i, Bounds best) {
        if (close_enough)
          close_enough = close.gap_within(best.lo, best.hi);  // once a gap is too wide, the answer is known
        xx[i] = best;
      });
  return close_enough;
}

// The sweeps as compiled: for the machine's baseline, and (x86-64) with FMA, chosen when the CPU has it
// and SolverOptions::fused_multiply_add allows it.
template <bool Maximize>
bool sweep_values_plain(const Normalized& norm, double* x, const double* b, Closeness close) {
  return sweep_values<Maximize, false>(norm, x, b, close);
}
template <bool Maximize>
bool sweep_both_bounds_plain(const Normalized& norm, Bounds* x, Closeness close) {
  return sweep_both_bounds<Maximize, false>(norm, x, close);
}
#if CAREPATH_FMA_CLONES
template <bool Maximize>
[[gnu::target("fma")]] bool sweep_values_fused(const Normalized& norm, double* x, const double* b, Closeness close) {
  return sweep_values<Maximize, true>(norm, x, b, close);
}
template <bool Maximize>
[[gnu::target("fma")]] bool sweep_both_bounds_fused(const Normalized& norm, Bounds* x, Closeness close) {
  return sweep_both_bounds<Maximize, true>(norm, x, close);
}
#endif

}  // namespace

template <bool Maximize>
bool Solver::Workspace::sweep(std::vector<double>& x, const std::vector<double>& b, Closeness close) const {
#if CAREPATH_FMA_CLONES
  if (query.fused()) return sweep_values_fused<Maximize>(eq.norm, x.data(), b.data(), close);
#endif
  return sweep_values_plain<Maximize>(eq.norm, x.data(), b.data(), close);
}

template <bool Maximize>
bool Solver::Workspace::sweep_bounds(std::vector<Bounds>& x) const {
  const Closeness close = query.closeness();
#if CAREPATH_FMA_CLONES
  if (query.fused()) return sweep_both_bounds_fused<Maximize>(eq.norm, x.data(), close);
#endif
  return sweep_both_bounds_plain<Maximize>(eq.norm, x.data(), close);
}

template bool Solver::Workspace::sweep<true>(std::vector<double>&, const std::vector<double>&, Closeness) const;
template bool Solver::Workspace::sweep<false>(std::vector<double>&, const std::vector<double>&, Closeness) const;
template bool Solver::Workspace::sweep_bounds<true>(std::vector<Bounds>&) const;
template bool Solver::Workspace::sweep_bounds<false>(std::vector<Bounds>&) const;

}  // namespace carepath::mdp
