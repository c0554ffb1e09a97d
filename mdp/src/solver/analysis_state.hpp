// Internal: what a ModelAnalysis keeps for the solver — the predecessor lists (in a GraphScratch never
// forgotten), state-level transition offsets, and small LRU caches of graph sets and SCC decompositions.
#pragma once

#include <carepath/mdp/graph.hpp>
#include <carepath/mdp/model_analysis.hpp>

#include <cstdint>
#include <vector>

namespace carepath::mdp::detail {

// The graph algorithms whose results are kept, each a function of (avoid, target, allowed choices) alone.
enum class GraphAlgorithm : std::uint8_t { kProb0A, kProb0E, kProb1E, kProb1A };

struct GraphEntry {
  GraphAlgorithm algorithm = GraphAlgorithm::kProb0A;
  bool has_avoid = false, has_choices = false;
  BitSet avoid, target, choices;  // the key, exactly
  BitSet result;
  std::uint64_t last_used = 0;
};

struct DecompositionEntry {
  BitSet maybe;  // the key: the states decomposed
  std::vector<std::uint32_t> start, nodes;
  std::uint64_t last_used = 0;
};

struct AnalysisState {
  static constexpr std::size_t kGraphEntries = 8, kDecompositionEntries = 4;
  GraphScratch graph;                          // predecessor lists built once (a model without its own)
  std::vector<std::uint32_t> state_row_start;  // n + 1 once built: state v's transitions, for the SCC search
  std::vector<GraphEntry> graph_sets;
  std::vector<DecompositionEntry> decompositions;
  std::uint64_t clock = 0;  // use counter for least-recently-used replacement
  ModelAnalysis::Counters counters;

  // The entry for this key, or nullptr.
  GraphEntry* find_graph(GraphAlgorithm algorithm, const BitSet* avoid, const BitSet& target, const BitSet* choices) {
    for (GraphEntry& e : graph_sets) {
      if (e.algorithm != algorithm || e.has_avoid != (avoid != nullptr) || e.has_choices != (choices != nullptr))
        continue;
      if (e.target != target || (avoid != nullptr && e.avoid != *avoid) ||
          (choices != nullptr && e.choices != *choices))
        continue;
      e.last_used = ++clock;
      return &e;
    }
    return nullptr;
  }
  // A slot for a new entry: a fresh one while there is room, else the least recently used.
  template <class Entry>
  static Entry& slot(std::vector<Entry>& entries, std::size_t capacity) {
    if (entries.size() < capacity) return entries.emplace_back();
    Entry* oldest = &entries.front();
    for (Entry& e : entries) {
      if (e.last_used < oldest->last_used) oldest = &e;
    }
    return *oldest;
  }
  void keep_graph(GraphAlgorithm algorithm, const BitSet* avoid, const BitSet& target, const BitSet* choices,
                  const BitSet& result) {
    GraphEntry& e = slot(graph_sets, kGraphEntries);
    e.algorithm = algorithm;
    e.has_avoid = avoid != nullptr;
    e.has_choices = choices != nullptr;
    if (avoid != nullptr) e.avoid = *avoid;
    e.target = target;
    if (choices != nullptr) e.choices = *choices;
    e.result = result;
    e.last_used = ++clock;
  }
  DecompositionEntry* find_decomposition(const BitSet& maybe) {
    for (DecompositionEntry& e : decompositions) {
      if (e.maybe != maybe) continue;
      e.last_used = ++clock;
      return &e;
    }
    return nullptr;
  }
  DecompositionEntry& new_decomposition(const BitSet& maybe) {
    DecompositionEntry& e = slot(decompositions, kDecompositionEntries);
    e.maybe = maybe;
    e.last_used = ++clock;
    return e;
  }
  void clear() {
    graph.forget();
    state_row_start.clear();
    graph_sets.clear();
    decompositions.clear();
  }
};

}  // namespace carepath::mdp::detail
