// The plan of an SCC: which method solves it and whether its equations are built in place (normalized,
// straight from the model) or as a LocalSystem first.
#include "workspace.hpp"

namespace carepath::mdp {

// Whether the SCC is solved by iteration on its own equations — no end components to collapse, no LU,
// no policy iteration — in which case its normalized system is built straight from the model
// (build_normalized), skipping the LocalSystem: half the memory written on large SCCs. Mirrors the
// choices of run() and solve_mdp_scc(); run() also iterates in place an SCC that needs collapsing in
// principle but holds no end component (may_have_end_component).
bool Solver::Workspace::iterates_in_place(std::uint32_t count, bool dtmc, bool upstream_exact) const {
  if (dtmc) {
    if (query.options.method == Method::kAuto || query.options.method == Method::kExact) return false;  // LU
    if (query.options.method == Method::kValueIteration && !query.sound) return true;
  }
  return !query.needs_collapse() && mdp_scc_method(count, upstream_exact) != Method::kExact;
}

// The method for an MDP SCC (or a DTMC SCC not given to LU): options.method, with kAuto resolved by size,
// and in sound mode interval iteration wherever the result could not be exact.
Method Solver::Workspace::mdp_scc_method(std::uint32_t count, bool upstream_exact) const {
  Method method = query.options.method;
  if (method == Method::kAuto) method = count <= query.options.exact_scc_limit ? Method::kExact : Method::kValueIteration;
  if (query.sound && method == Method::kExact && !upstream_exact) method = Method::kIntervalIteration;
  if (query.sound && method == Method::kValueIteration) method = Method::kIntervalIteration;
  return method;
}

}  // namespace carepath::mdp
