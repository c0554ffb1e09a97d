// The equations of one SCC built from the model: its shape (scan_local), the LocalSystem (build_local), the
// normalized system in place (build_normalized), and the values written back to the model's states.
#include "workspace.hpp"

#include <exception>
#include <optional>
#include <system_error>
#include <thread>

namespace carepath::mdp {

// Loops over an SCC's states (in Tarjan's order, which jumps around the model's arrays) call this at
// position i: it prefetches in three stages, each reading what the one before brought in — the choice
// offset of the state 12 on, the transition offset of the state 8 on, the targets and probabilities of
// the state 4 on (leader_async6's 57 policy-iteration SCCs waited on these loads).
void Solver::Workspace::prefetch_ahead(const std::uint32_t* states, std::uint32_t count, std::uint32_t i) const {
  const std::uint32_t* gs = query.model->group_start().data();
  const std::uint32_t* rs = query.model->row_start().data();
  if (i + 12 < count) __builtin_prefetch(gs + states[i + 12]);
  if (i + 8 < count) {
    const std::uint32_t c = gs[states[i + 8]];
    __builtin_prefetch(rs + c);
    if (query.has_reward()) __builtin_prefetch(query.reward->data() + c);
  }
  if (i + 4 < count) {
    const std::uint32_t j = rs[gs[states[i + 4]]];
    __builtin_prefetch(query.model->columns().data() + j);
    __builtin_prefetch(query.model->values().data() + j);
  }
}

namespace {

// Runs `tail` on a second thread while this one runs `head`, or both on this one where no thread is to be
// had; an exception of the tail's passes on once both have ended.
template <class Head, class Tail>
void run_beside(Head&& head, Tail&& tail) {
  std::exception_ptr tail_failed;
  {
    std::optional<std::jthread> second;
    try {
      second.emplace([&] {
        try {
          tail();
        } catch (...) {
          tail_failed = std::current_exception();
        }
      });
    } catch (const std::system_error&) {
      tail();
    }
    head();
  }
  if (tail_failed) std::rethrow_exception(tail_failed);
}

}  // namespace

// After a split scan or build: the tail's end-component candidates after the head's, its states' offsets
// with them.
void Solver::Workspace::append_tail_candidates(std::uint32_t from, std::uint32_t count) {
  const auto offset = static_cast<std::uint32_t>(eq.candidate_target.size());
  for (std::uint32_t i = from; i < count; ++i) eq.candidate_start[i] += offset;
  eq.candidate_target.insert(eq.candidate_target.end(), eq.tail_candidate_target.begin(),
                             eq.tail_candidate_target.end());
}

// Numbers the SCC's states locally and counts their candidate choices and transitions, so that the
// systems below are sized first and filled by index (growing them by push_back copied and faulted in each
// array about twice over on large SCCs). Where build_split marks a split, the two halves are scanned at
// once, the second on a thread of its own, and the first half's counts are kept for build_normalized.
LocalShape Solver::Workspace::scan_local(const std::uint32_t* states, std::uint32_t count, bool ec_candidates) {
  if (ec_candidates) {
    eq.candidate_start.resize(std::size_t{count} + 1);
    eq.candidate_target.clear();
  }
  LocalShape shape;
  shape.split_state = build_split(count);
  detail::ScanPart head{0, count, &eq.candidate_target};
  if (shape.split_state == 0) {
    scan_local_part(states, ec_candidates, head);
    shape.choices = head.choices;
    shape.transitions = head.transitions;
    shape.dtmc = head.dtmc;
  } else {
    head.to = shape.split_state;
    // Room for the tail's candidates taken here, as in build_normalized, at the model's mean transitions per
    // state (a guess: the vector grows on where it is short).
    eq.tail_candidate_target.clear();
    if (ec_candidates) {
      const Model& m = *query.model;
      const std::size_t per_state = (m.transition_count() + m.state_count() - 1) / m.state_count();
      eq.tail_candidate_target.reserve((count - shape.split_state) * per_state);
    }
    detail::ScanPart tail{shape.split_state, count, &eq.tail_candidate_target};
    run_beside([&] { scan_local_part(states, ec_candidates, head); },
               [&] { scan_local_part(states, ec_candidates, tail); });
    shape.choices = head.choices + tail.choices;
    shape.transitions = head.transitions + tail.transitions;
    shape.dtmc = head.dtmc && tail.dtmc;
    shape.split_choices = head.choices;
    shape.split_transitions = head.transitions;
    if (ec_candidates) append_tail_candidates(tail.from, count);
    head.candidate_loops_only = head.candidate_loops_only || tail.candidate_loops_only;
  }
  if (ec_candidates) {
    eq.candidate_loops_only = head.candidate_loops_only;
    eq.candidate_start[count] = static_cast<std::uint32_t>(eq.candidate_target.size());
  }
  return shape;
}

// scan_local's work on states [part.from, part.to); their candidates' offsets into part.candidate_target.
void Solver::Workspace::scan_local_part(const std::uint32_t* states, bool ec_candidates, detail::ScanPart& part) {
  const std::uint32_t* rs = query.model->row_start().data();
  const StateIndex* cols = query.model->columns().data();
  const double* rew = query.has_reward() ? query.reward->data() : nullptr;
  // Moved out for the scan where it gathers any, and its counts kept here: two parts write no cache line
  // in common.
  std::vector<std::uint32_t> candidates;
  if (ec_candidates) candidates = std::move(*part.candidate_target);
  std::uint32_t choices = 0, transitions = 0;
  bool dtmc = true, loops_only = false;
  std::uint32_t ok = 1;  // candidate choices of the state before
  for_each_candidate(
      states + part.from, part.to - part.from,
      [&](std::uint32_t local, StateIndex s) {
        const std::uint32_t i = part.from + local;
        scc.local[s] = i;
        dtmc = dtmc && ok == 1;
        ok = 0;
        if (ec_candidates) eq.candidate_start[i] = static_cast<std::uint32_t>(candidates.size());
      },
      [&](std::uint32_t, StateIndex s, std::uint32_t c) {
        ++ok;
        ++choices;
        transitions += rs[c + 1] - rs[c];
        // The choices collapsing would consider: never leaving the SCC and, for Rmin, collecting nothing.
        // Their targets go in as model states (not all have a local index yet); see may_have_end_component.
        if (!ec_candidates || (rew != nullptr && rew[c] != 0.0)) return;
        bool inside = true, loops = true;
        for (std::uint32_t j = rs[c]; j < rs[c + 1] && inside; ++j) {
          inside = scc.in_scc.test(cols[j]);
          loops = loops && cols[j] == s;
        }
        if (!inside) return;
        loops_only = loops_only || loops;
        for (std::uint32_t j = rs[c]; j < rs[c + 1]; ++j) {
          if (cols[j] != s) candidates.push_back(cols[j]);
        }
      });
  part.choices = choices;
  part.transitions = transitions;
  part.dtmc = dtmc && ok == 1;
  part.candidate_loops_only = loops_only;
  if (ec_candidates) *part.candidate_target = std::move(candidates);
}

void Solver::Workspace::build_local(const std::uint32_t* states, std::uint32_t count, const LocalShape& shape) {
  const Model& m = *query.model;
  const std::uint32_t* rs = m.row_start().data();
  const StateIndex* cols = m.columns().data();
  const double* vals = m.values().data();
  const double* rew = query.has_reward() ? query.reward->data() : nullptr;
  eq.sys.resize(count, shape.choices,
                shape.transitions);  // transitions: an upper bound (those leaving the SCC are not kept)
  std::uint32_t* trans_target = eq.sys.trans_target.data();
  double* trans_p = eq.sys.trans_p.data();
  const double* xlo = lo.data();
  const double* xhi = hi.data();
  std::uint32_t k = 0, kept = 0;
  eq.sys.trans_start[0] = 0;
  for_each_candidate(
      states, count, [&](std::uint32_t i, StateIndex) { eq.sys.state_choice_start[i] = k; },
      [&](std::uint32_t i, StateIndex s, std::uint32_t c) {
        double b_lo = rew != nullptr ? rew[c] : 0.0;
        double b_hi = b_lo, non_self = 0.0, external = 0.0;
        bool exits = false;
        for (std::uint32_t j = rs[c]; j < rs[c + 1]; ++j) {
          const StateIndex t = cols[j];
          if (t != s) non_self += vals[j];
          if (scc.in_scc.test(t)) {
            trans_target[kept] = scc.local[t];
            trans_p[kept] = vals[j];
            ++kept;
          } else {
            exits = true;
            external += vals[j];
            b_lo += vals[j] * xlo[t];
            if (query.sound) b_hi += vals[j] * xhi[t];
          }
        }
        eq.sys.choice_global[k] = c;
        eq.sys.choice_owner[k] = i;
        eq.sys.b_lo[k] = b_lo;
        eq.sys.b_hi[k] = query.sound ? b_hi : b_lo;
        eq.sys.non_self[k] = non_self;
        eq.sys.external[k] = external;
        eq.sys.exits[k] = exits ? 1 : 0;
        eq.sys.trans_start[++k] = kept;
      });
  eq.sys.state_choice_start[count] = k;
  eq.sys.trim(k, kept);
}

std::uint32_t Solver::Workspace::split_for_second_thread(std::uint32_t count) const {
  const unsigned threads = query.options.threads == 0 ? std::thread::hardware_concurrency() : query.options.threads;
  return threads > 1 ? count / 2 : 0;
}

// The normalized equations of the SCC, from the model: per candidate choice b' = (reward + mass to solved
// states x their values) / non_self and p' = p / non_self for the transitions to other states of the SCC.
// With ec_candidates, also what scan_local(..., true) gathers for may_have_end_component — the choices that
// never leave the SCC and, for Rmin, collect nothing — from the transitions this walk reads anyway.
// Where the shape marks a split (build_split), a second thread builds the states from there on: their
// choices' place is known from scan_local's counts, their transitions go after the first half's bound and
// move down to where the first half's end after both finish (zeroconf_N1000_K6's 522,121-state SCC:
// docs/benchmarks.md). The arrays are those of the build on one thread, whatever the thread count.
void Solver::Workspace::build_normalized(const std::uint32_t* states, std::uint32_t count, const LocalShape& shape,
                                         bool ec_candidates) {
  eq.norm.n = count;
  eq.norm.state_start.resize(count + 1);
  eq.norm.choice_start.resize(shape.choices + 1);
  eq.norm.choice_global.resize(shape.choices);
  eq.norm.b_lo.resize(shape.choices);
  eq.norm.b_hi.resize(query.sound ? shape.choices : 0);
  // shape.transitions, every transition of the candidate choices, bounds what is kept: a padding
  // transition stands in for at least one that leaves the SCC or loops.
  eq.norm.target.resize(shape.transitions + Normalized::kPrefetchDistance);
  eq.norm.p.resize(shape.transitions);
  eq.norm.choice_start[0] = 0;
  if (ec_candidates) {
    eq.candidate_start.resize(std::size_t{count} + 1);
    eq.candidate_target.clear();
  }
  detail::NormalizedPart head{0, count, 0, 0, &eq.candidate_target};
  std::uint32_t kept = 0;
  if (shape.split_state == 0) {
    build_normalized_part(states, ec_candidates, head);
    kept = head.kept;
    eq.norm.padding_transitions = head.padding;
    if (ec_candidates) eq.candidate_loops_only = head.candidate_loops_only;
  } else {
    head.to = shape.split_state;
    // Room for the tail's candidates taken here: grown on its own thread, they came from a heap of that
    // thread's own, fresh memory (zeroconf_N1000_K6's Rmin in a new process: the tail 24 ms, the head 12).
    eq.tail_candidate_target.clear();
    if (ec_candidates) eq.tail_candidate_target.reserve(shape.transitions - shape.split_transitions);
    detail::NormalizedPart tail{shape.split_state, count, shape.split_choices, shape.split_transitions,
                                &eq.tail_candidate_target};
    run_beside([&] { build_normalized_part(states, ec_candidates, head); },
               [&] { build_normalized_part(states, ec_candidates, tail); });
    // The tail's transitions down to the end of the head's, its choice offsets with them.
    const std::uint32_t gap = tail.transition - head.kept;
    const std::uint32_t tail_transitions = tail.kept - tail.transition;
    std::copy(eq.norm.target.begin() + tail.transition, eq.norm.target.begin() + tail.kept,
              eq.norm.target.begin() + head.kept);
    std::copy(eq.norm.p.begin() + tail.transition, eq.norm.p.begin() + tail.kept, eq.norm.p.begin() + head.kept);
    for (std::uint32_t c = tail.choice + 1; c <= shape.choices; ++c) eq.norm.choice_start[c] -= gap;
    kept = head.kept + tail_transitions;
    eq.norm.padding_transitions = head.padding + tail.padding;
    if (ec_candidates) {
      append_tail_candidates(tail.from, count);
      eq.candidate_loops_only = head.candidate_loops_only || tail.candidate_loops_only;
    }
  }
  eq.norm.state_start[count] = shape.choices;
  if (ec_candidates) eq.candidate_start[count] = static_cast<std::uint32_t>(eq.candidate_target.size());
  eq.norm.p.resize(kept);
  std::fill(eq.norm.target.begin() + kept, eq.norm.target.begin() + kept + Normalized::kPrefetchDistance, 0u);
  eq.norm.target.resize(kept + Normalized::kPrefetchDistance);
}

// The rows of states [part.from, part.to): candidate choice k of the part at part.choice + k, its
// transitions from part.transition on, each choice of state i with state i - 1's product last
// (Normalized::previous_state_last).
void Solver::Workspace::build_normalized_part(const std::uint32_t* states, bool ec_candidates,
                                              detail::NormalizedPart& part) {
  const Model& m = *query.model;
  const std::uint32_t* rs = m.row_start().data();
  const StateIndex* cols = m.columns().data();
  const double* vals = m.values().data();
  const double* rew = query.has_reward() ? query.reward->data() : nullptr;
  const double loop_value = query.loop_value();
  const double* xlo = lo.data();
  const double* xhi = hi.data();
  std::uint32_t* target = eq.norm.target.data();
  double* p = eq.norm.p.data();
  // Moved out for the build where it gathers any, and its counts kept here: two parts write no cache line
  // in common.
  std::vector<std::uint32_t> candidates;
  if (ec_candidates) candidates = std::move(*part.candidate_target);
  std::uint32_t k = part.choice, kept = part.transition, padding = 0;
  bool loops_only = false;
  for_each_candidate(
      states + part.from, part.to - part.from,
      [&](std::uint32_t local, StateIndex) {
        const std::uint32_t i = part.from + local;
        eq.norm.state_start[i] = k;
        if (ec_candidates) eq.candidate_start[i] = static_cast<std::uint32_t>(candidates.size());
      },
      [&](std::uint32_t local, StateIndex s, std::uint32_t c) {
        const std::uint32_t i = part.from + local;
        double b_lo = rew != nullptr ? rew[c] : 0.0;
        double b_hi = b_lo, non_self = 0.0;
        const std::uint32_t first = kept;
        bool exits = false;
        for (std::uint32_t j = rs[c]; j < rs[c + 1]; ++j) {
          const StateIndex t = cols[j];
          if (t == s) continue;
          non_self += vals[j];
          if (scc.in_scc.test(t)) {
            target[kept] = scc.local[t];
            p[kept] = vals[j];
            ++kept;
          } else {
            exits = true;
            b_lo += vals[j] * xlo[t];
            if (query.sound) b_hi += vals[j] * xhi[t];
          }
        }
        if (ec_candidates && !exits && (rew == nullptr || rew[c] == 0.0)) {
          loops_only = loops_only || kept == first;
          candidates.insert(candidates.end(), target + first, target + kept);
        }
        eq.norm.choice_global[k] = c;
        if (non_self <= 0.0) {  // only loops: no value from iteration
          kept = first;
          eq.norm.b_lo[k] = loop_value;
          if (query.sound) eq.norm.b_hi[k] = loop_value;
        } else {
          eq.norm.b_lo[k] = b_lo / non_self;
          if (query.sound) eq.norm.b_hi[k] = b_hi / non_self;
          for (std::uint32_t j = first; j < kept; ++j) p[j] /= non_self;
        }
        eq.norm.pad_if_empty(first, kept, i, padding);
        if (i > 0) eq.norm.previous_state_last(first, kept, i);
        eq.norm.choice_start[++k] = kept;
      });
  part.kept = kept;
  part.padding = padding;
  part.candidate_loops_only = loops_only;
  if (ec_candidates) *part.candidate_target = std::move(candidates);
}

void Solver::Workspace::write_back(const std::uint32_t* states, std::uint32_t count) {
  for (std::uint32_t i = 0; i < count; ++i) {
    lo[states[i]] = sol.xl[eq.quotient_of[i]];
    if (query.sound) hi[states[i]] = sol.xu[eq.quotient_of[i]];
  }
}

}  // namespace carepath::mdp
