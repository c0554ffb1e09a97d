// End components of an SCC's equations (de Alfaro 1997; Baier & Katoen §10.6.3): whether there may be one,
// and the quotient system with each maximal end component collapsed to one state.
#include "workspace.hpp"

#include <numeric>
#include <ranges>

namespace carepath::mdp {

// Maximal end components of `sys` restricted to candidate choices (no exit, no constant part), found by
// repeated SCC refinement; each becomes one quotient state whose choices are its members' other choices.
void Solver::Workspace::collapse_end_components() {
  const std::uint32_t n = eq.sys.n;
  ec.active.assign(eq.sys.choices(), 0);
  bool any_active = false;
  for (std::uint32_t c = 0; c < eq.sys.choices(); ++c) {
    ec.active[c] = (!eq.sys.exits[c] && eq.sys.b_lo[c] == 0.0) ? 1 : 0;
    any_active = any_active || ec.active[c] != 0;
  }
  std::vector<std::uint32_t>& comp = ec.component;  // SCC id per local state
  comp.assign(n, 0);
  // Without a candidate choice (every choice rewarded, as leader_async's step counts) each state is its own
  // component and none is an end component: no search needed.
  if (!any_active) std::iota(comp.begin(), comp.end(), 0u);
  for (; any_active;) {
    ec.adj_start.assign(n + 1, 0);
    ec.adj_target.clear();
    for (std::uint32_t i = 0; i < n; ++i) {
      for (std::uint32_t c = eq.sys.state_choice_start[i]; c < eq.sys.state_choice_start[i + 1]; ++c) {
        if (!ec.active[c]) continue;
        for (std::uint32_t j = eq.sys.trans_start[c]; j < eq.sys.trans_start[c + 1]; ++j) ec.adj_target.push_back(eq.sys.trans_target[j]);
      }
      ec.adj_start[i + 1] = static_cast<std::uint32_t>(ec.adj_target.size());
    }
    detail::tarjan(
        n, ec.adj_target.data(), [&](std::uint32_t v) { return std::pair{ec.adj_start[v], ec.adj_start[v + 1]}; },
        [](std::uint32_t) { return true; }, std::views::iota(0u, n), ec.tarjan);
    for (std::uint32_t k = 0; k + 1 < ec.tarjan.start.size(); ++k) {
      for (std::uint32_t j = ec.tarjan.start[k]; j < ec.tarjan.start[k + 1]; ++j) comp[ec.tarjan.nodes[j]] = k;
    }
    bool changed = false;
    for (std::uint32_t c = 0; c < eq.sys.choices(); ++c) {
      if (!ec.active[c]) continue;
      const std::uint32_t own = comp[eq.sys.choice_owner[c]];
      for (std::uint32_t j = eq.sys.trans_start[c]; j < eq.sys.trans_start[c + 1]; ++j) {
        if (comp[eq.sys.trans_target[j]] != own) {
          ec.active[c] = 0;
          changed = true;
          break;
        }
      }
    }
    // All singletons: the next round could only find them again (the usual outcome inside an SCC whose
    // zero-reward choices form no cycle, every one of leader_async6's 57 for Rmin).
    if (!changed || ec.tarjan.start.size() - 1 == n) break;
  }
  // A component is an end component if each member keeps an active choice (singletons: a pure loop).
  // Members of other components become quotient states of their own.
  const std::uint32_t comps = any_active ? static_cast<std::uint32_t>(ec.tarjan.start.size() - 1) : n;
  std::vector<std::uint32_t>& qid = ec.component_quotient;  // per component: quotient id
  qid.assign(comps, kNone);
  std::vector<std::uint32_t>& has_active = ec.has_active;  // per state, 1 if it has an active choice
  has_active.assign(n, 0);
  for (std::uint32_t c = 0; c < eq.sys.choices(); ++c) {
    if (ec.active[c]) has_active[eq.sys.choice_owner[c]] = 1;
  }
  ec.is_ec.assign(comps, 1);
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!has_active[i]) ec.is_ec[comp[i]] = 0;
  }
  // No end component, and no choice that only loops (the quotient would drop it): the quotient is sys
  // itself, so take it over instead of copying it (half the memory written on large SCCs).
  bool any_ec = false;
  for (std::uint32_t k = 0; k < comps && !any_ec; ++k) any_ec = ec.is_ec[k] != 0;
  bool any_loop_only = false;
  for (std::uint32_t c = 0; c < eq.sys.choices() && !any_ec && !any_loop_only; ++c) {
    if (eq.sys.exits[c]) continue;
    bool loops = true;
    for (std::uint32_t j = eq.sys.trans_start[c]; j < eq.sys.trans_start[c + 1] && loops; ++j) loops = eq.sys.trans_target[j] == eq.sys.choice_owner[c];
    any_loop_only = loops;
  }
  eq.collapsed = any_ec || any_loop_only;
  if (!eq.collapsed) {
    eq.quotient_of.resize(n);
    for (std::uint32_t i = 0; i < n; ++i) eq.quotient_of[i] = i;
    std::swap(eq.quotient, eq.sys);  // sys is not read again for this SCC
    return;
  }
  ec.state_q.resize(n);
  std::uint32_t q_count = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t k = comp[i];
    if (ec.is_ec[k]) {
      if (qid[k] == kNone) qid[k] = q_count++;
      ec.state_q[i] = qid[k];
    } else {
      ec.state_q[i] = q_count++;
    }
  }
  // Local states grouped by quotient state, in local order within each (a counting sort).
  ec.order_start.assign(q_count + 1, 0);
  for (std::uint32_t i = 0; i < n; ++i) ++ec.order_start[ec.state_q[i] + 1];
  for (std::uint32_t q = 0; q < q_count; ++q) ec.order_start[q + 1] += ec.order_start[q];
  ec.order.resize(n);
  ec.cursor.assign(ec.order_start.begin(), ec.order_start.end() - 1);
  for (std::uint32_t i = 0; i < n; ++i) ec.order[ec.cursor[ec.state_q[i]]++] = i;
  // Quotient system: group choices by quotient state; drop choices that stay inside their own EC. Sized
  // for every choice and transition of sys (an upper bound), filled by index, trimmed at the end.
  eq.quotient.resize(q_count, eq.sys.choices(), eq.sys.trans_target.size());
  std::uint32_t k = 0, kept = 0;
  eq.quotient.trans_start[0] = 0;
  for (std::uint32_t q = 0; q < q_count; ++q) {
    eq.quotient.state_choice_start[q] = k;
    for (std::uint32_t pos = ec.order_start[q]; pos < ec.order_start[q + 1]; ++pos) {
      const std::uint32_t i = ec.order[pos];
      for (std::uint32_t c = eq.sys.state_choice_start[i]; c < eq.sys.state_choice_start[i + 1]; ++c) {
        // Mass not returning to the quotient state: leaving the SCC, or to another quotient state.
        bool stays = !eq.sys.exits[c];
        double internal_other = 0.0;
        for (std::uint32_t j = eq.sys.trans_start[c]; j < eq.sys.trans_start[c + 1]; ++j) {
          if (ec.state_q[eq.sys.trans_target[j]] != q) {
            stays = false;
            internal_other += eq.sys.trans_p[j];
          }
        }
        if (stays) continue;
        for (std::uint32_t j = eq.sys.trans_start[c]; j < eq.sys.trans_start[c + 1]; ++j) {
          eq.quotient.trans_target[kept] = ec.state_q[eq.sys.trans_target[j]];
          eq.quotient.trans_p[kept] = eq.sys.trans_p[j];
          ++kept;
        }
        eq.quotient.choice_global[k] = eq.sys.choice_global[c];
        eq.quotient.choice_owner[k] = q;
        eq.quotient.b_lo[k] = eq.sys.b_lo[c];
        eq.quotient.b_hi[k] = eq.sys.b_hi[c];
        eq.quotient.non_self[k] = eq.sys.external[c] + internal_other;
        eq.quotient.external[k] = eq.sys.external[c];
        eq.quotient.exits[k] = eq.sys.exits[c];
        eq.quotient.trans_start[++k] = kept;
      }
    }
  }
  eq.quotient.state_choice_start[q_count] = k;
  eq.quotient.trim(k, kept);
  eq.quotient_of.assign(ec.state_q.begin(), ec.state_q.end());
}

// Whether the SCC may hold an end component of the choices collapsing would consider (candidates that
// never leave it and, for Rmin, collect no reward): a cycle of such choices, or one that only loops. Read
// from the model by scan_local(..., true), so that an SCC with none — zeroconf's Pmax and Rmin SCCs of
// 450,000 and 520,000 states — is iterated on equations built straight from the model, without the
// LocalSystem the collapse works on (60 MB there).
bool Solver::Workspace::may_have_end_component(std::uint32_t count) {
  if (eq.candidate_loops_only) return true;
  if (eq.candidate_target.empty()) return false;
  for (std::uint32_t& t : eq.candidate_target) t = scc.local[t];
  const std::uint32_t* start = eq.candidate_start.data();
  detail::tarjan(
      count, eq.candidate_target.data(), [start](std::uint32_t v) { return std::pair{start[v], start[v + 1]}; },
      [](std::uint32_t) { return true; }, std::views::iota(0u, count), ec.tarjan);
  return ec.tarjan.start.size() - 1 != count;  // some cycle: look closer (collapse_end_components)
}

}  // namespace carepath::mdp
