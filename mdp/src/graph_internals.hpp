// Internal: the scratch of the graph algorithms that is no part of their interface — prob1e's decremental
// search and the predecessor lists' build — held by GraphScratch::internals and by ModelBuilder. Not public.
#pragma once

#include <carepath/mdp/graph.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace carepath::mdp::detail {

// A breadth-first queue reads its states' predecessor lists in turn, and which states come next is known:
// with queue[current] being handled, the offsets of the state 2 kListsAhead places on and the lists (one or
// more arrays indexed by the offsets) of the one kListsAhead places on are prefetched. On large models each
// is a cache miss, which a depth-first search or a stack discovers one at a time (graph.cpp's searches, the
// SCC decomposition's peeling from the bottom, the exits-first Gauss–Seidel order).
inline constexpr std::size_t kListsAhead = 8;
template <class... Lists>
[[gnu::always_inline]] inline void prefetch_lists_ahead(const std::uint32_t* queue, std::size_t current,
                                                        std::size_t size, const std::uint32_t* start,
                                                        const Lists*... lists) {
  if (current + 2 * kListsAhead < size) __builtin_prefetch(start + queue[current + 2 * kListsAhead]);
  if (current + kListsAhead < size) {
    const std::uint32_t at = start[queue[current + kListsAhead]];
    (__builtin_prefetch(lists + at), ...);
  }
}

// A breadth-first search's next level, states[0, count) of a model of `states` states, put in index order
// where that is likely to pay: where the level is dense enough that a scan of a bit set of all states costs
// less than its states (one state or more per 8 words) and not nearly in order already (a descent at most
// one step in 16, where the order would gain nothing). A model's neighbouring states' predecessor lists lie
// together, so a level in index order streams through them where the order found jumps (leader_async6's
// Prob0E, 62 levels: 7.6 -> 4.8 ms). Not every model gains: brp_N4096_MAX5's levels, found in an order as
// good, lose the reordering's cost (its precomputation 1.2 -> 1.6 ms).
// `scratch` is all clear on entry and on return. The level's states are distinct.
inline void order_level(StateIndex* level, std::size_t count, std::size_t states, BitSet& scratch) {
  if (count * 512 < states) return;
  std::size_t descents = 0;
  for (std::size_t i = 1; i < count; ++i) descents += level[i] < level[i - 1] ? 1u : 0u;
  if (descents * 16 <= count) return;
  if (scratch.size() != states) scratch.assign(states, false);
  for (std::size_t i = 0; i < count; ++i) scratch.set(level[i]);
  std::size_t at = 0;
  scratch.for_each([&](std::size_t s) { level[at++] = static_cast<StateIndex>(s); });
  scratch.fill(false);
}

// What building predecessor lists reuses: per state the last source seen (to count each once) and the
// fill cursors. ModelBuilder keeps its own two vectors; GraphScratch keeps one of these.
struct BackwardBuildScratch {
  std::vector<std::uint32_t> last, cursor;
};

// (Re)builds the state-level predecessor lists of m into `out`, and with `choices` the choice-level ones,
// reusing out's storage and the scratch vectors' (no allocation for same-size models).
void build_backward_graph(const Model& m, bool choices, BackwardGraph& out, std::vector<std::uint32_t>& last,
                          std::vector<std::uint32_t>& cursor);
// (Re)builds the choice-level lists only.
void build_backward_choices(const Model& m, BackwardGraph& out, std::vector<std::uint32_t>& last,
                            std::vector<std::uint32_t>& cursor);

// prob1e's decremental search: per choice whether all successors are still candidates; per state its
// status, the successor and choice it joined by, and its children (links, lazily deleted).
struct Prob1eSearch {
  BitSet usable;
  struct ChildLink {
    StateIndex child;
    std::uint32_t next;
  };
  std::vector<std::uint8_t> status;
  std::vector<StateIndex> parent, orphans, leaving, work;
  std::vector<ChoiceIndex> via;
  std::vector<std::uint32_t> child_head;
  std::vector<ChildLink> child_links;
};

struct GraphInternals {
  BitSet level;  // a backward search's level, put in index order (graph.cpp's Worklist)
  Prob1eSearch prob1e;
  BackwardBuildScratch build;
};

}  // namespace carepath::mdp::detail
