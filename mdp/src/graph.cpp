// Prob0A/Prob0E/Prob1E/Prob1A by backward search over the model's predecessor lists.
#include <carepath/mdp/graph.hpp>

#include "graph_internals.hpp"

#include <limits>
#include <span>

namespace carepath::mdp {
namespace {

bool passable(const BitSet* avoid, const BitSet& target, StateIndex s) {
  return !target.test(s) && (avoid == nullptr || !avoid->test(s));
}

// The searches' worklist. Large models (by_levels) take it first in first out, which goes breadth first,
// level by level, each level put in index order where that pays (detail::order_level), and the next states'
// lists are prefetched (prefetch_lists_ahead). Small models take it as a stack (pop_last;
// kPrefetchFromStates). Which states a search reaches does not depend on the order.
class Worklist {
 public:
  Worklist(std::vector<StateIndex>& items, BitSet& level, std::size_t states, bool by_levels)
      : items_(items), level_(level), states_(states), by_levels_(by_levels) {
    items_.clear();
  }
  void push(StateIndex s) { items_.push_back(s); }
  [[nodiscard]] bool empty() const { return head_ == items_.size(); }
  // The next state, first in first out (by_levels).
  StateIndex pop() {
    if (head_ == level_end_) next_level();
    return items_[head_++];
  }
  // Or the last pushed (a stack), where nothing is prefetched.
  StateIndex pop_last() {
    const StateIndex s = items_.back();
    items_.pop_back();
    return s;
  }
  // After pop(): the predecessor lists of the states that follow the one popped, prefetched.
  template <class... Lists>
  void prefetch_ahead(const std::uint32_t* start, const Lists*... lists) const {
    detail::prefetch_lists_ahead(items_.data(), head_ - 1, items_.size(), start, lists...);
  }

 private:
  // The states waiting are the next level, put in index order where that pays (detail::order_level).
  void next_level() {
    if (head_ >= kCompactFrom && 2 * head_ >= items_.size()) {  // drop the handled prefix
      items_.erase(items_.begin(), items_.begin() + static_cast<std::ptrdiff_t>(head_));
      head_ = 0;
    }
    level_end_ = items_.size();
    if (by_levels_) detail::order_level(items_.data() + head_, level_end_ - head_, states_, level_);
  }
  static constexpr std::size_t kCompactFrom = 4096;
  std::vector<StateIndex>& items_;
  BitSet& level_;  // by_levels: a level's states as a set, to put them in order (empty between levels)
  std::size_t states_;
  std::size_t head_ = 0, level_end_ = 0;
  bool by_levels_;
};

// Below this many states the lists are in cache and the queue and its prefetches only cost their
// instructions (the 57-move York model's general path: 10% more a query): there the list is a stack.
constexpr std::size_t kPrefetchFromStates = 4096;

// Backward worklist search from the states already in `reached`: a passable predecessor s of a newly
// reached state t joins when joins(s, t) holds. With joins = true: existential backward reachability.
template <bool Prefetch, class Joins>
void backward_reach_from(const BackwardGraph& b, const BitSet* avoid, const BitSet& target, BitSet& reached,
                         Worklist& work, Joins&& joins) {
  const std::uint32_t* ps = b.start.data();
  const StateIndex* pred = b.sources.data();
  while (!work.empty()) {
    const StateIndex t = Prefetch ? work.pop() : work.pop_last();
    if constexpr (Prefetch) work.prefetch_ahead(ps, pred);
    for (std::uint32_t i = ps[t]; i < ps[t + 1]; ++i) {
      const StateIndex s = pred[i];
      if (!reached.test(s) && passable(avoid, target, s) && joins(s, t)) {
        reached.set(s);
        work.push(s);
      }
    }
  }
}

template <class Joins>
void backward_reach(const Model& m, const BitSet* avoid, const BitSet& target, BitSet& reached, GraphScratch& g,
                    Joins&& joins) {
  const bool large = m.state_count() >= kPrefetchFromStates;
  Worklist work(g.stack, g.internals->level, m.state_count(), large);
  reached.for_each([&](std::size_t s) { work.push(static_cast<StateIndex>(s)); });
  const BackwardGraph& b = backward_graph(m, g);
  if (large)
    backward_reach_from<true>(b, avoid, target, reached, work, joins);
  else
    backward_reach_from<false>(b, avoid, target, reached, work, joins);
}

// The same over choice-level predecessor lists: a passable state s owning a choice c into a newly reached
// state joins when joins(c, s) holds.
template <bool Prefetch, class Joins>
void backward_reach_choices_from(const BackwardGraph& b, const BitSet* avoid, const BitSet& target, BitSet& reached,
                                 Worklist& work, Joins&& joins) {
  const std::uint32_t* cps = b.choice_start.data();
  const ChoiceIndex* cpred = b.choice_sources.data();
  const StateIndex* cpred_state = b.choice_source_states.data();
  while (!work.empty()) {
    const StateIndex t = Prefetch ? work.pop() : work.pop_last();
    if constexpr (Prefetch) work.prefetch_ahead(cps, cpred, cpred_state);
    for (std::uint32_t i = cps[t]; i < cps[t + 1]; ++i) {
      const ChoiceIndex c = cpred[i];
      const StateIndex s = cpred_state[i];
      if (!reached.test(s) && passable(avoid, target, s) && joins(c, s)) {
        reached.set(s);
        work.push(s);
      }
    }
  }
}

template <class Joins>
void backward_reach_choices(const BitSet* avoid, const BitSet& target, const BackwardGraph& b, BitSet& reached,
                            GraphScratch& g, Joins&& joins) {
  const bool large = b.choice_start.size() > kPrefetchFromStates;
  Worklist work(g.stack, g.internals->level, b.choice_start.size() - 1, large);
  reached.for_each([&](std::size_t s) { work.push(static_cast<StateIndex>(s)); });
  if (large)
    backward_reach_choices_from<true>(b, avoid, target, reached, work, joins);
  else
    backward_reach_choices_from<false>(b, avoid, target, reached, work, joins);
}

// Prob1E's nested fixpoint as plain rounds: each round one backward search that checks a predecessor's
// choices when a successor joins. Cheap to set up, so the better choice for small models.
void prob1e_rounds(const Model& m, const BitSet* avoid, const BitSet& target, BitSet& out, GraphScratch& g,
                   const BitSet* choices) {
  const auto gs = m.group_start();
  const auto rs = m.row_start();
  const auto cols = m.columns();
  BitSet& u = g.other;
  u = target;
  backward_reach(m, avoid, target, u, g, [](StateIndex, StateIndex) { return true; });
  for (;;) {
    // s joins V if it has a choice with all successors in U and one in V: checked when a successor enters V.
    out = target;
    backward_reach(m, avoid, target, out, g, [&](StateIndex s, StateIndex) {
      if (!u.test(s)) return false;
      for (std::uint32_t c = gs[s]; c < gs[s + 1]; ++c) {
        if (choices != nullptr && !choices->test(c)) continue;
        bool all_in_u = true, hits_v = false;
        for (std::uint32_t j = rs[c]; j < rs[c + 1]; ++j) {
          all_in_u = all_in_u && u.test(cols[j]);
          hits_v = hits_v || out.test(cols[j]);
        }
        if (all_in_u && hits_v) return true;
      }
      return false;
    });
    if (out == u) return;
    u = out;
  }
}

}  // namespace

GraphScratch::GraphScratch() : internals(std::make_unique<detail::GraphInternals>()) {}
GraphScratch::~GraphScratch() = default;
GraphScratch::GraphScratch(GraphScratch&&) noexcept = default;
GraphScratch& GraphScratch::operator=(GraphScratch&&) noexcept = default;

const BackwardGraph& backward_graph(const Model& m, GraphScratch& g) {
  if (m.has_backward_graph() || m.state_count() == 0) return m.backward_graph();
  if (g.backward_of != &m) {
    detail::build_backward_graph(m, false, g.backward, g.internals->build.last, g.internals->build.cursor);
    g.backward_of = &m;
  }
  return g.backward;
}

const BackwardGraph& backward_choice_graph(const Model& m, GraphScratch& g) {
  if (m.has_backward_graph() || m.state_count() == 0) return m.backward_graph();
  if (g.backward_choices_of != &m) {
    detail::build_backward_choices(m, g.backward, g.internals->build.last, g.internals->build.cursor);
    g.backward_choices_of = &m;
  }
  return g.backward;
}

void prob0a(const Model& m, const BitSet* avoid, const BitSet& target, BitSet& out, GraphScratch& g) {
  out = target;
  backward_reach(m, avoid, target, out, g, [](StateIndex, StateIndex) { return true; });
  out.flip();
}

void prob0e(const Model& m, const BitSet* avoid, const BitSet& target, BitSet& out, GraphScratch& g) {
  // Least fixpoint of Y = target ∪ {s passable : every choice of s has a successor in Y} (Pmin > 0):
  // each choice is counted once, when its first successor joins Y. O(transitions).
  const std::uint32_t* gs = m.group_start().data();
  const std::size_t n = m.state_count();
  g.marked.assign(m.choice_count(), false);  // choice already known to hit Y
  g.counter.resize(n);                       // per state: choices not yet known to hit Y
  std::uint32_t* missing = g.counter.data();
  for (std::size_t s = 0; s < n; ++s) missing[s] = gs[s + 1] - gs[s];
  out = target;
  backward_reach_choices(avoid, target, backward_choice_graph(m, g), out, g, [&](ChoiceIndex c, StateIndex s) {
    if (g.marked.test(c)) return false;
    g.marked.set(c);
    return --missing[s] == 0;
  });
  out.flip();
}

namespace {

// Prob1E's decremental search (see prob1e): V is a forest of discovery paths towards the target, each
// state recording the choice and successor it joined by; when states leave U, the states that had joined
// through them are orphaned with everything discovered through them, and only the orphans search again.
class DecrementalProb1e {
 public:
  DecrementalProb1e(const Model& m, const BitSet& target, GraphScratch& g)
      : gs_(m.group_start()),
        rs_(m.row_start()),
        cols_(m.columns()),
        backward_(backward_choice_graph(m, g)),
        target_(target),
        search_(g.internals->prob1e),
        stack_(g.stack) {}

  // U: the states that reach the target by allowed choices. Marks the usable choices (allowed, every
  // successor in U); true when every choice of U is usable, and U is the answer.
  bool usable_choices(const BitSet& u, const BitSet* choices, std::size_t choice_count) {
    search_.usable.assign(choice_count, false);
    bool all_usable = true;
    u.for_each([&](std::size_t s) {
      if (target_.test(s)) return;
      for (std::uint32_t c = gs_[s]; c < gs_[s + 1]; ++c) {
        bool ok = choices == nullptr || choices->test(c);
        for (std::uint32_t j = rs_[c]; j < rs_[c + 1] && ok; ++j) ok = u.test(cols_[j]);
        if (ok)
          search_.usable.set(c);
        else
          all_usable = false;
      }
    });
    return all_usable;
  }

  // The greatest fixpoint from U, into out.
  void run(const BitSet& u, std::size_t n, BitSet& out) {
    start(u, n);
    stack_.clear();
    target_.for_each([&](std::size_t s) { stack_.push_back(static_cast<StateIndex>(s)); });
    grow();
    while (remove_leaving()) {
      rejoin();
      grow();
    }
    out.assign(n, false);
    for (std::size_t s = 0; s < n; ++s) {
      if (search_.status[s] == kIn) out.set(s);
    }
  }

 private:
  // status: kOut (not in U), kIn (in V, attached), kOrphan (in U, not attached yet)
  static constexpr std::uint8_t kOut = 0, kIn = 1, kOrphan = 2;
  static constexpr std::uint32_t kNil = std::numeric_limits<std::uint32_t>::max();

  void start(const BitSet& u, std::size_t n) {
    search_.status.assign(n, kOut);
    search_.parent.resize(n);
    search_.via.resize(n);
    search_.child_head.assign(n, kNil);
    search_.child_links.clear();
    search_.orphans.clear();
    u.for_each([&](std::size_t s) {
      if (target_.test(s)) {
        search_.status[s] = kIn;
        search_.via[s] = kNil;
        return;
      }
      search_.status[s] = kOrphan;
      search_.orphans.push_back(static_cast<StateIndex>(s));
    });
  }

  void attach(StateIndex s, ChoiceIndex c, StateIndex t) {
    search_.status[s] = kIn;
    search_.parent[s] = t;
    search_.via[s] = c;
    search_.child_links.push_back({s, search_.child_head[t]});
    search_.child_head[t] = static_cast<std::uint32_t>(search_.child_links.size() - 1);
    stack_.push_back(s);
  }

  // Backward search from the attached states on the stack into orphans, through usable choices.
  void grow() {
    const std::uint32_t* cps = backward_.choice_start.data();
    while (!stack_.empty()) {
      const StateIndex t = stack_.back();
      stack_.pop_back();
      for (std::uint32_t i = cps[t]; i < cps[t + 1]; ++i) {
        const ChoiceIndex c = backward_.choice_sources[i];
        const StateIndex s = backward_.choice_source_states[i];
        if (search_.status[s] == kOrphan && search_.usable.test(c)) attach(s, c, t);
      }
    }
  }

  // Orphans s and every state discovered through it (children whose parent is still that state).
  void orphan(StateIndex s) {
    search_.status[s] = kOrphan;
    search_.orphans.push_back(s);
    auto& work = search_.work;
    work.clear();
    work.push_back(s);
    while (!work.empty()) {
      const StateIndex x = work.back();
      work.pop_back();
      for (std::uint32_t l = search_.child_head[x]; l != kNil; l = search_.child_links[l].next) {
        const StateIndex child = search_.child_links[l].child;
        if (search_.status[child] == kIn && search_.parent[child] == x) {
          search_.status[child] = kOrphan;
          search_.orphans.push_back(child);
          work.push_back(child);
        }
      }
      search_.child_head[x] = kNil;  // all its children are orphans now
    }
  }

  // Orphans that found no way in leave U: their choices and the choices into them become unusable, and the
  // states that had joined by such a choice are orphaned. False when none left (the fixpoint).
  bool remove_leaving() {
    auto& leaving = search_.leaving;
    leaving.clear();
    for (const StateIndex s : search_.orphans) {
      if (search_.status[s] == kOrphan) {
        search_.status[s] = kOut;
        leaving.push_back(s);
      }
    }
    search_.orphans.clear();
    if (leaving.empty()) return false;
    const std::uint32_t* cps = backward_.choice_start.data();
    for (const StateIndex r : leaving) {
      for (std::uint32_t c = gs_[r]; c < gs_[r + 1]; ++c) search_.usable.reset(c);
      for (std::uint32_t i = cps[r]; i < cps[r + 1]; ++i) {
        const ChoiceIndex c = backward_.choice_sources[i];
        if (!search_.usable.test(c)) continue;
        search_.usable.reset(c);
        const StateIndex s = backward_.choice_source_states[i];
        if (search_.status[s] == kIn && search_.via[s] == c) orphan(s);
      }
    }
    return true;
  }

  // Orphans with a usable choice into an attached state rejoin (the search then grows from them).
  void rejoin() {
    stack_.clear();
    for (const StateIndex s : search_.orphans) {
      if (search_.status[s] != kOrphan) continue;
      for (std::uint32_t c = gs_[s]; c < gs_[s + 1] && search_.status[s] == kOrphan; ++c) {
        if (!search_.usable.test(c)) continue;
        for (std::uint32_t j = rs_[c]; j < rs_[c + 1]; ++j) {
          if (search_.status[cols_[j]] == kIn) {
            attach(s, c, cols_[j]);
            break;
          }
        }
      }
    }
  }

  std::span<const std::uint32_t> gs_, rs_;
  std::span<const StateIndex> cols_;
  const BackwardGraph& backward_;
  const BitSet& target_;
  detail::Prob1eSearch& search_;
  std::vector<StateIndex>& stack_;
};

}  // namespace

void prob1e(const Model& m, const BitSet* avoid, const BitSet& target, BitSet& out, GraphScratch& g,
            const BitSet* choices) {
  // Greatest fixpoint: U := states with Pmax > 0; repeat V := states that reach target using only
  // choices that stay inside U; U := V; until stable.
  if (m.is_dtmc() && choices == nullptr) {
    // One choice per state: probability 1 exactly where no probability-0 state can be reached (O(m), where the
    // nested fixpoint below may need one round per layer of a long chain).
    BitSet& zero = g.other;
    prob0a(m, avoid, target, zero, g);
    out = zero;
    backward_reach(m, avoid, target, out, g, [](StateIndex, StateIndex) { return true; });
    out.flip();
    return;
  }
  if (m.state_count() < g.decremental_prob1e_from) {
    prob1e_rounds(m, avoid, target, out, g, choices);
    return;
  }
  // Kept decrementally (DecrementalProb1e): a round then costs what it changes, not O(transitions of U)
  // again (zeroconf's 30 rounds were 90% of its Prob1E).
  DecrementalProb1e search(m, target, g);
  // U from the state-level lists where every choice counts (one entry per predecessor, not per choice: on
  // zeroconf_N1000_K6 2.7 ms less). Where U is every state no choice can leave it, so U is the answer
  // without looking at the choices (zeroconf_N1000_K6's Rmin: 4 ms).
  BitSet& u = g.other;
  u = target;
  if (choices == nullptr)
    backward_reach(m, avoid, target, u, g, [](StateIndex, StateIndex) { return true; });
  else
    backward_reach_choices(avoid, target, backward_choice_graph(m, g), u, g,
                           [&](ChoiceIndex c, StateIndex) { return choices->test(c); });
  if (u.count() == m.state_count() || search.usable_choices(u, choices, m.choice_count())) {
    out = u;
    return;
  }
  search.run(u, m.state_count(), out);
}

void prob1a(const Model& m, const BitSet* avoid, const BitSet& target, const BitSet& prob0e_states, BitSet& out,
            GraphScratch& g) {
  // Pmin < 1 exactly where some scheduler reaches a Pmin = 0 state with positive probability.
  out = prob0e_states;
  backward_reach(m, avoid, target, out, g, [](StateIndex, StateIndex) { return true; });
  out.flip();
}

}  // namespace carepath::mdp
