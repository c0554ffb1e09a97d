// Internal: the scratch of the graph algorithms that is no part of their interface — prob1e's decremental
// search and the predecessor lists' build — held by GraphScratch::internals and by ModelBuilder. Not public.
#pragma once

#include <carepath/mdp/graph.hpp>

#include <cstdint>
#include <vector>

namespace carepath::mdp::detail {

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
  Prob1eSearch prob1e;
  BackwardBuildScratch build;
};

}  // namespace carepath::mdp::detail
