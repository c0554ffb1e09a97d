// End components of an SCC's equations (de Alfaro 1997; Baier & Katoen §10.6.3): whether there may be one,
// and the quotient system with each maximal end component collapsed to one state.
#include "workspace.hpp"

#include <numeric>
#include <ranges>

namespace carepath::mdp {

// Maximal end components of `sys` restricted to candidate choices (no exit, no constant part), found by
// repeated SCC refinement; each becomes one quotient state whose choices are its members' other choices.
void Solver::Workspace::collapse_end_components() {
  const std::uint32_t n = sys.n;
  active.assign(sys.choices(), 0);
  bool any_active = false;
  for (std::uint32_t c = 0; c < sys.choices(); ++c) {
    active[c] = (!sys.exits[c] && sys.b_lo[c] == 0.0) ? 1 : 0;
    any_active = any_active || active[c] != 0;
  }
  std::vector<std::uint32_t>& comp = quotient_of;  // reused: SCC id per local state
  comp.assign(n, 0);
  // Without a candidate choice (every choice rewarded, as leader_async's step counts) each state is its own
  // component and none is an end component: no search needed.
  if (!any_active) std::iota(comp.begin(), comp.end(), 0u);
  for (; any_active;) {
    adj_start.assign(n + 1, 0);
    adj_target.clear();
    for (std::uint32_t i = 0; i < n; ++i) {
      for (std::uint32_t c = sys.state_choice_start[i]; c < sys.state_choice_start[i + 1]; ++c) {
        if (!active[c]) continue;
        for (std::uint32_t j = sys.trans_start[c]; j < sys.trans_start[c + 1]; ++j) adj_target.push_back(sys.trans_target[j]);
      }
      adj_start[i + 1] = static_cast<std::uint32_t>(adj_target.size());
    }
    detail::tarjan(
        n, adj_target.data(), [&](std::uint32_t v) { return std::pair{adj_start[v], adj_start[v + 1]}; },
        [](std::uint32_t) { return true; }, std::views::iota(0u, n), local_tarjan);
    for (std::uint32_t k = 0; k + 1 < local_tarjan.start.size(); ++k) {
      for (std::uint32_t j = local_tarjan.start[k]; j < local_tarjan.start[k + 1]; ++j) comp[local_tarjan.nodes[j]] = k;
    }
    bool changed = false;
    for (std::uint32_t c = 0; c < sys.choices(); ++c) {
      if (!active[c]) continue;
      const std::uint32_t own = comp[sys.choice_owner[c]];
      for (std::uint32_t j = sys.trans_start[c]; j < sys.trans_start[c + 1]; ++j) {
        if (comp[sys.trans_target[j]] != own) {
          active[c] = 0;
          changed = true;
          break;
        }
      }
    }
    // All singletons: the next round could only find them again (the usual outcome inside an SCC whose
    // zero-reward choices form no cycle, every one of leader_async6's 57 for Rmin).
    if (!changed || local_tarjan.start.size() - 1 == n) break;
  }
  // A component is an end component if each member keeps an active choice (singletons: a pure loop).
  // Members of other components become quotient states of their own.
  const std::uint32_t comps = any_active ? static_cast<std::uint32_t>(local_tarjan.start.size() - 1) : n;
  std::vector<std::uint32_t>& qid = queue;  // per component: quotient id, or per state when not an EC
  qid.assign(comps, kNone);
  std::vector<std::uint32_t>& has_active = rev_choice;  // scratch: per state, 1 if it has an active choice
  has_active.assign(n, 0);
  for (std::uint32_t c = 0; c < sys.choices(); ++c) {
    if (active[c]) has_active[sys.choice_owner[c]] = 1;
  }
  is_ec.assign(comps, 1);
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!has_active[i]) is_ec[comp[i]] = 0;
  }
  // No end component, and no choice that only loops (the quotient would drop it): the quotient is sys
  // itself, so take it over instead of copying it (half the memory written on large SCCs).
  bool any_ec = false;
  for (std::uint32_t k = 0; k < comps && !any_ec; ++k) any_ec = is_ec[k] != 0;
  bool any_loop_only = false;
  for (std::uint32_t c = 0; c < sys.choices() && !any_ec && !any_loop_only; ++c) {
    if (sys.exits[c]) continue;
    bool loops = true;
    for (std::uint32_t j = sys.trans_start[c]; j < sys.trans_start[c + 1] && loops; ++j) loops = sys.trans_target[j] == sys.choice_owner[c];
    any_loop_only = loops;
  }
  collapsed = any_ec || any_loop_only;
  if (!collapsed) {
    for (std::uint32_t i = 0; i < n; ++i) quotient_of[i] = i;
    std::swap(quotient, sys);  // sys is not read again for this SCC
    return;
  }
  state_q.resize(n);
  std::uint32_t q_count = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t k = comp[i];
    if (is_ec[k]) {
      if (qid[k] == kNone) qid[k] = q_count++;
      state_q[i] = qid[k];
    } else {
      state_q[i] = q_count++;
    }
  }
  // Local states grouped by quotient state, in local order within each (a counting sort).
  order_start.assign(q_count + 1, 0);
  for (std::uint32_t i = 0; i < n; ++i) ++order_start[state_q[i] + 1];
  for (std::uint32_t q = 0; q < q_count; ++q) order_start[q + 1] += order_start[q];
  order.resize(n);
  adj_start.assign(order_start.begin(), order_start.end() - 1);  // reused as fill cursors
  for (std::uint32_t i = 0; i < n; ++i) order[adj_start[state_q[i]]++] = i;
  // Quotient system: group choices by quotient state; drop choices that stay inside their own EC. Sized
  // for every choice and transition of sys (an upper bound), filled by index, trimmed at the end.
  quotient.resize(q_count, sys.choices(), sys.trans_target.size());
  std::uint32_t k = 0, kept = 0;
  quotient.trans_start[0] = 0;
  for (std::uint32_t q = 0; q < q_count; ++q) {
    quotient.state_choice_start[q] = k;
    for (std::uint32_t pos = order_start[q]; pos < order_start[q + 1]; ++pos) {
      const std::uint32_t i = order[pos];
      for (std::uint32_t c = sys.state_choice_start[i]; c < sys.state_choice_start[i + 1]; ++c) {
        // Mass not returning to the quotient state: leaving the SCC, or to another quotient state.
        bool stays = !sys.exits[c];
        double internal_other = 0.0;
        for (std::uint32_t j = sys.trans_start[c]; j < sys.trans_start[c + 1]; ++j) {
          if (state_q[sys.trans_target[j]] != q) {
            stays = false;
            internal_other += sys.trans_p[j];
          }
        }
        if (stays) continue;
        for (std::uint32_t j = sys.trans_start[c]; j < sys.trans_start[c + 1]; ++j) {
          quotient.trans_target[kept] = state_q[sys.trans_target[j]];
          quotient.trans_p[kept] = sys.trans_p[j];
          ++kept;
        }
        quotient.choice_global[k] = sys.choice_global[c];
        quotient.choice_owner[k] = q;
        quotient.b_lo[k] = sys.b_lo[c];
        quotient.b_hi[k] = sys.b_hi[c];
        quotient.non_self[k] = sys.external[c] + internal_other;
        quotient.external[k] = sys.external[c];
        quotient.exits[k] = sys.exits[c];
        quotient.trans_start[++k] = kept;
      }
    }
  }
  quotient.state_choice_start[q_count] = k;
  quotient.trim(k, kept);
  quotient_of.assign(state_q.begin(), state_q.end());
}

// Whether the SCC may hold an end component of the choices collapsing would consider (candidates that
// never leave it and, for Rmin, collect no reward): a cycle of such choices, or one that only loops. Read
// from the model by scan_local(..., true), so that an SCC with none — zeroconf's Pmax and Rmin SCCs of
// 450,000 and 520,000 states — is iterated on equations built straight from the model, without the
// LocalSystem the collapse works on (60 MB there).
bool Solver::Workspace::may_have_end_component(std::uint32_t count) {
  if (candidate_loops_only) return true;
  if (adj_target.empty()) return false;
  for (std::uint32_t& t : adj_target) t = local[t];
  const std::uint32_t* start = adj_start.data();
  detail::tarjan(
      count, adj_target.data(), [start](std::uint32_t v) { return std::pair{start[v], start[v + 1]}; },
      [](std::uint32_t) { return true; }, std::views::iota(0u, count), local_tarjan);
  return local_tarjan.start.size() - 1 != count;  // some cycle: look closer (collapse_end_components)
}

}  // namespace carepath::mdp
