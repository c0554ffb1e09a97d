// End components of an SCC's equations (de Alfaro 1997; Baier & Katoen §10.6.3): whether there may be one,
// and the quotient system with each maximal end component collapsed to one state.
#include "workspace.hpp"

#include <numeric>
#include <ranges>

namespace carepath::mdp {

namespace {

// The candidate choices (no exit, no constant part) refined to the maximal end components' by repeated SCC
// search: a choice with a transition leaving its owner's SCC is dropped, until none is. Fills ec.active and
// ec.component (per local state); returns the number of components.
std::uint32_t refine_components(const LocalSystem& sys, EndComponentScratch& ec) {
  const std::uint32_t n = sys.n;
  ec.active.assign(sys.choices(), 0);
  bool any_active = false;
  for (std::uint32_t c = 0; c < sys.choices(); ++c) {
    ec.active[c] = (!sys.exits[c] && sys.b_lo[c] == 0.0) ? 1 : 0;
    any_active = any_active || ec.active[c] != 0;
  }
  std::vector<std::uint32_t>& comp = ec.component;
  comp.assign(n, 0);
  // Without a candidate choice (every choice rewarded, as leader_async's step counts) each state is its own
  // component and none is an end component: no search needed.
  if (!any_active) {
    std::iota(comp.begin(), comp.end(), 0u);
    return n;
  }
  for (;;) {
    ec.adj_start.assign(n + 1, 0);
    ec.adj_target.clear();
    for (std::uint32_t i = 0; i < n; ++i) {
      for (std::uint32_t c = sys.state_choice_start[i]; c < sys.state_choice_start[i + 1]; ++c) {
        if (!ec.active[c]) continue;
        for (std::uint32_t j = sys.trans_start[c]; j < sys.trans_start[c + 1]; ++j)
          ec.adj_target.push_back(sys.trans_target[j]);
      }
      ec.adj_start[i + 1] = static_cast<std::uint32_t>(ec.adj_target.size());
    }
    detail::tarjan(
        n, ec.adj_target.data(),
        [&](std::uint32_t v) {
          return std::pair{ec.adj_start[v], ec.adj_start[v + 1]};
        },
        [](std::uint32_t) { return true; }, detail::AllNodes{n}, ec.tarjan);
    for (std::uint32_t k = 0; k + 1 < ec.tarjan.start.size(); ++k) {
      for (std::uint32_t j = ec.tarjan.start[k]; j < ec.tarjan.start[k + 1]; ++j) comp[ec.tarjan.nodes[j]] = k;
    }
    bool changed = false;
    for (std::uint32_t c = 0; c < sys.choices(); ++c) {
      if (!ec.active[c]) continue;
      const std::uint32_t own = comp[sys.choice_owner[c]];
      for (std::uint32_t j = sys.trans_start[c]; j < sys.trans_start[c + 1]; ++j) {
        if (comp[sys.trans_target[j]] != own) {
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
  return static_cast<std::uint32_t>(ec.tarjan.start.size() - 1);
}

// Whether sys surely holds no end component of its candidate choices (no exit, no constant part), in
// linear time: a state without a candidate choice all of whose successors remain is in none, so it goes,
// and with it the candidate choices into it, until nothing goes. An end component's states all remain
// (their choices stay among them), so where none remains there is none. Where some remain,
// refine_components decides. consensus_coin4_K2's Pmax: its SCCs of 235, 941 and 4206 states took
// refine_components 8–10 rounds of SCC search each to find only singletons.
bool surely_no_end_component(const LocalSystem& sys, EndComponentScratch& ec) {
  const std::uint32_t n = sys.n;
  std::vector<std::uint8_t>& candidate = ec.active;
  std::vector<std::uint32_t>& kept = ec.has_active;  // per state: its candidate choices still kept
  candidate.assign(sys.choices(), 0);
  kept.assign(n, 0);
  ec.adj_start.assign(std::size_t{n} + 1, 0);  // per state: the candidate choices with a transition into it
  for (std::uint32_t c = 0; c < sys.choices(); ++c) {
    if (sys.exits[c] || sys.b_lo[c] != 0.0) continue;
    candidate[c] = 1;
    ++kept[sys.choice_owner[c]];
    for (std::uint32_t j = sys.trans_start[c]; j < sys.trans_start[c + 1]; ++j) ++ec.adj_start[sys.trans_target[j] + 1];
  }
  std::partial_sum(ec.adj_start.begin(), ec.adj_start.end(), ec.adj_start.begin());
  ec.cursor.assign(ec.adj_start.begin(), ec.adj_start.end() - 1);
  ec.adj_target.resize(ec.adj_start[n]);
  for (std::uint32_t c = 0; c < sys.choices(); ++c) {
    if (!candidate[c]) continue;
    for (std::uint32_t j = sys.trans_start[c]; j < sys.trans_start[c + 1]; ++j)
      ec.adj_target[ec.cursor[sys.trans_target[j]]++] = c;
  }
  std::vector<std::uint32_t>& gone = ec.order;  // the states gone whose choices in are still to drop
  gone.clear();
  std::uint32_t remaining = n;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (kept[i] == 0) gone.push_back(i);
  }
  while (!gone.empty()) {
    const std::uint32_t t = gone.back();
    gone.pop_back();
    --remaining;
    for (std::uint32_t k = ec.adj_start[t]; k < ec.adj_start[t + 1]; ++k) {
      const std::uint32_t c = ec.adj_target[k];
      if (!candidate[c]) continue;
      candidate[c] = 0;
      if (--kept[sys.choice_owner[c]] == 0) gone.push_back(sys.choice_owner[c]);
    }
  }
  return remaining == 0;
}

// A component is an end component if each member keeps an active choice (singletons: a pure loop). Fills
// ec.is_ec; returns whether there is one.
bool mark_end_components(const LocalSystem& sys, std::uint32_t comps, EndComponentScratch& ec) {
  ec.has_active.assign(sys.n, 0);
  for (std::uint32_t c = 0; c < sys.choices(); ++c) {
    if (ec.active[c]) ec.has_active[sys.choice_owner[c]] = 1;
  }
  ec.is_ec.assign(comps, 1);
  for (std::uint32_t i = 0; i < sys.n; ++i) {
    if (!ec.has_active[i]) ec.is_ec[ec.component[i]] = 0;
  }
  bool any_ec = false;
  for (std::uint32_t k = 0; k < comps && !any_ec; ++k) any_ec = ec.is_ec[k] != 0;
  return any_ec;
}

// Whether some choice never leaves its state (the quotient drops such choices).
bool has_loop_only_choice(const LocalSystem& sys) {
  for (std::uint32_t c = 0; c < sys.choices(); ++c) {
    if (sys.exits[c]) continue;
    bool loops = true;
    for (std::uint32_t j = sys.trans_start[c]; j < sys.trans_start[c + 1] && loops; ++j)
      loops = sys.trans_target[j] == sys.choice_owner[c];
    if (loops) return true;
  }
  return false;
}

// The quotient states: one per end component, one per other local state. Fills ec.state_q and the local
// states grouped by quotient state, in local order within each (ec.order from ec.order_start; a counting
// sort); returns the number of quotient states.
std::uint32_t number_quotient_states(std::uint32_t n, std::uint32_t comps, EndComponentScratch& ec) {
  ec.component_quotient.assign(comps, kNone);
  ec.state_q.resize(n);
  std::uint32_t q_count = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t k = ec.component[i];
    if (ec.is_ec[k]) {
      if (ec.component_quotient[k] == kNone) ec.component_quotient[k] = q_count++;
      ec.state_q[i] = ec.component_quotient[k];
    } else {
      ec.state_q[i] = q_count++;
    }
  }
  ec.order_start.assign(q_count + 1, 0);
  for (std::uint32_t i = 0; i < n; ++i) ++ec.order_start[ec.state_q[i] + 1];
  for (std::uint32_t q = 0; q < q_count; ++q) ec.order_start[q + 1] += ec.order_start[q];
  ec.order.resize(n);
  ec.cursor.assign(ec.order_start.begin(), ec.order_start.end() - 1);
  for (std::uint32_t i = 0; i < n; ++i) ec.order[ec.cursor[ec.state_q[i]]++] = i;
  return q_count;
}

// The quotient system: choices grouped by quotient state, those that stay inside their own end component
// dropped. Sized for every choice and transition of sys (an upper bound), filled by index, trimmed.
void build_quotient(const LocalSystem& sys, std::uint32_t q_count, const EndComponentScratch& ec,
                    LocalSystem& quotient) {
  quotient.resize(q_count, sys.choices(), sys.trans_target.size());
  std::uint32_t k = 0, kept = 0;
  quotient.trans_start[0] = 0;
  for (std::uint32_t q = 0; q < q_count; ++q) {
    quotient.state_choice_start[q] = k;
    for (std::uint32_t pos = ec.order_start[q]; pos < ec.order_start[q + 1]; ++pos) {
      const std::uint32_t i = ec.order[pos];
      for (std::uint32_t c = sys.state_choice_start[i]; c < sys.state_choice_start[i + 1]; ++c) {
        // Mass not returning to the quotient state: leaving the SCC, or to another quotient state.
        bool stays = !sys.exits[c];
        double internal_other = 0.0;
        for (std::uint32_t j = sys.trans_start[c]; j < sys.trans_start[c + 1]; ++j) {
          if (ec.state_q[sys.trans_target[j]] != q) {
            stays = false;
            internal_other += sys.trans_p[j];
          }
        }
        if (stays) continue;
        for (std::uint32_t j = sys.trans_start[c]; j < sys.trans_start[c + 1]; ++j) {
          quotient.trans_target[kept] = ec.state_q[sys.trans_target[j]];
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
}

}  // namespace

// Maximal end components of `sys` restricted to candidate choices (no exit, no constant part), found by
// repeated SCC refinement; each becomes one quotient state whose choices are its members' other choices.
// Without an end component or a choice that only loops (which the quotient would drop), the quotient is
// sys itself: taken over instead of copied (half the memory written on large SCCs).
void Solver::Workspace::collapse_end_components() {
  const std::uint32_t n = eq.sys.n;
  // Without an end component the refinement's rounds would only find that (and its components' numbers go
  // unused): the linear test first.
  const bool loop_only = has_loop_only_choice(eq.sys);
  const std::uint32_t comps = loop_only || !surely_no_end_component(eq.sys, ec) ? refine_components(eq.sys, ec) : 0;
  const bool any_end_component = comps > 0 && mark_end_components(eq.sys, comps, ec);  // (fills ec.is_ec)
  eq.collapsed = any_end_component || loop_only;
  if (!eq.collapsed) {
    eq.quotient_of.resize(n);
    for (std::uint32_t i = 0; i < n; ++i) eq.quotient_of[i] = i;
    std::swap(eq.quotient, eq.sys);  // sys is not read again for this SCC
    return;
  }
  const std::uint32_t q_count = number_quotient_states(n, comps, ec);
  build_quotient(eq.sys, q_count, ec, eq.quotient);
  eq.quotient_of.assign(ec.state_q.begin(), ec.state_q.end());
}

// Whether the SCC may hold an end component of the choices collapsing would consider (candidates that
// never leave it and, for Rmin, collect no reward): a cycle of such choices, or one that only loops. Read
// from the model by scan_local(..., true) (targets_local false: model states, mapped here) or by
// build_normalized(..., true) (Rmin; local indices already), so that an SCC with none — zeroconf's Pmax and
// Rmin SCCs of 450,000 and 520,000 states — is iterated on equations built straight from the model, without
// the LocalSystem the collapse works on (60 MB there).
bool Solver::Workspace::may_have_end_component(std::uint32_t count, bool targets_local) {
  if (eq.candidate_loops_only) return true;
  if (eq.candidate_target.empty()) return false;
  if (!targets_local) {
    for (std::uint32_t& t : eq.candidate_target) t = scc.local[t];
  }
  const std::uint32_t* start = eq.candidate_start.data();
  detail::tarjan(
      count, eq.candidate_target.data(),
      [start](std::uint32_t v) {
        return std::pair{start[v], start[v + 1]};
      },
      [](std::uint32_t) { return true; }, detail::AllNodes{count}, ec.tarjan);
  return ec.tarjan.start.size() - 1 != count;  // some cycle: look closer (collapse_end_components)
}

}  // namespace carepath::mdp
