// The plan of an SCC — the one place where its method, the form its equations are built in, whether its end
// components are collapsed, its Gauss–Seidel order and its fallback are decided (SccPlan).
#include "workspace.hpp"

namespace carepath::mdp {

namespace {

// SolverOptions::method for an SCC of `count` states that is not given to LU whole: kAuto resolved by size
// (exact_scc_limit), and in sound mode interval iteration in place of Gauss–Seidel (policy iteration's
// values are then bounded by bound_policy_values).
Method resolved_method(const Query& query, std::uint32_t count) {
  Method method = query.options.method;
  if (method == Method::kAuto)
    method = count <= query.options.exact_scc_limit ? Method::kExact : Method::kValueIteration;
  if (query.sound && method == Method::kValueIteration) method = Method::kIntervalIteration;
  return method;
}

}  // namespace

// In order: an SCC whose states each have one candidate choice goes to LU under kAuto and kExact. Otherwise
// the resolved method decides: kExact is policy iteration, on the LocalSystem (after collapsing end
// components where the fixpoint needs it). An SCC to be iterated is iterated in place — its normalized
// equations built straight from the model, without the LocalSystem: half the memory written on large SCCs —
// unless the fixpoint needs end components collapsed and the model shows it may hold one
// (may_have_end_component: a cycle of candidate choices, or one that only loops). For Rmin that look is put
// off to build_normalized, which walks the same transitions anyway (zeroconf_N1000_K6's 522,121-state SCC:
// the scan's look was 11 of its 17 ms), and the SCC is planned again, with end_component_found, where it
// may hold one; for Pmax, whose iterated SCCs often do (consensus, csma), the scan looks first. A DTMC SCC
// under kValueIteration is iterated in place (its only end component would be the whole SCC, decided by
// Prob0). Minimizing SCCs that will be iterated get the exits-first Gauss–Seidel order.
SccPlan Solver::Workspace::plan_scc(const std::uint32_t* states, std::uint32_t count, bool end_component_found) {
  const Method method = resolved_method(query, count);
  const bool iterated = method != Method::kExact;
  const SccMethod iteration = query.sound ? SccMethod::kIntervalIteration : SccMethod::kGaussSeidel;
  SccPlan plan;
  plan.fallback = iteration;
  // An SCC to be iterated whose fixpoint may need collapsing: look for end components on the way.
  // Pmax's look is on the scan; Rmin's after the build, unless a build has found one already.
  const bool look_for_end_components = query.needs_collapse() && iterated;
  const bool look_in_scan = look_for_end_components && query.maximize();
  const bool look_after_build = look_for_end_components && !query.maximize() && !end_component_found;
  plan.shape = scan_local(states, count, look_in_scan);
  const bool lu = plan.shape.dtmc && (query.options.method == Method::kAuto || query.options.method == Method::kExact);
  if (lu) {
    plan.method = SccMethod::kLinear;
    return plan;
  }
  const bool dtmc_value_iteration = plan.shape.dtmc && query.options.method == Method::kValueIteration && !query.sound;
  const bool may_hold_end_component = end_component_found || (look_in_scan && may_have_end_component(count, false));
  plan.in_place = dtmc_value_iteration || (!query.needs_collapse() && iterated) ||
                  (look_for_end_components && !may_hold_end_component);
  plan.end_components_after_build = look_after_build && !dtmc_value_iteration;
  plan.collapse = !plan.in_place && query.needs_collapse();
  if (plan.in_place) {
    plan.method = iteration;
  } else if (method == Method::kExact) {
    plan.method = SccMethod::kPolicyIteration;
  } else {
    plan.method = method == Method::kIntervalIteration ? SccMethod::kIntervalIteration : SccMethod::kGaussSeidel;
  }
  // Minimizing SCCs that kAuto iterates in place (above exact_scc_limit states; every policy there leaves
  // the SCC, so the fixpoint is unique) start from a greedy policy's values and keep Tarjan's order, in
  // which those sweeps converge fastest (docs/semantics.md) — in sound mode too for probabilities, whose
  // estimate is then bounded (bound_estimate_in_place; interval iteration if that fails); other iterated
  // minimizing SCCs get the exits-first order. (Sound Rmin keeps interval iteration with its guessed upper
  // bound: from the estimate zeroconf_N1000_K6's took 0.224 s against 0.225.)
  plan.policy_start = plan.in_place && plan.method == iteration && !query.maximize() && !plan.shape.dtmc &&
                      query.options.method == Method::kAuto && (!query.sound || !query.has_reward());
  plan.exits_first = !query.maximize() && (plan.in_place || iterated) && !plan.policy_start;
  return plan;
}

}  // namespace carepath::mdp
