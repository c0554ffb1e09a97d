// Graph precomputation for reachability (Baier & Katoen, Principles of Model Checking, §10.6; PRISM's
// and Storm's Prob0A/Prob0E/Prob1E/Prob1A): the states whose optimal probability is exactly 0 or 1.
#pragma once

#include <carepath/mdp/bit_set.hpp>
#include <carepath/mdp/model.hpp>

#include <cstdint>
#include <memory>
#include <vector>

namespace carepath::mdp {

namespace detail {
struct GraphInternals;
}

/// Scratch storage for the graph algorithms; reuse it to avoid allocation. For a model built without
/// predecessor lists (ModelBuilder::set_backward_graph(false)) it holds the lists it built, for that model
/// object until forget(): call forget() when such a model has been rebuilt in place.
struct GraphScratch {
  GraphScratch();
  ~GraphScratch();
  GraphScratch(GraphScratch&&) noexcept;
  GraphScratch& operator=(GraphScratch&&) noexcept;

  std::vector<StateIndex> stack;
  std::vector<std::uint32_t> counter;
  BitSet marked;
  BitSet other;
  BackwardGraph backward;
  const Model* backward_of = nullptr;          // state-level lists in `backward` are this model's
  const Model* backward_choices_of = nullptr;  // choice-level lists in `backward` are this model's
  /// prob1e uses its decremental search from this many states on; smaller models take plain rounds, which
  /// cost less to set up (the decremental search made a 61-state model's solve 25% slower).
  std::size_t decremental_prob1e_from = 2048;
  /// What the algorithms reuse that is no part of their interface (mdp/src/graph_internals.hpp).
  std::unique_ptr<detail::GraphInternals> internals;
  void forget() noexcept { backward_of = backward_choices_of = nullptr; }
};

/// The predecessor lists of `m`: its own, or built into `g` once (see GraphScratch). The first gives the
/// state-level lists only (the choice-level ones are there when the model has its own).
const BackwardGraph& backward_graph(const Model& m, GraphScratch& g);
/// The same with the choice-level lists.
const BackwardGraph& backward_choice_graph(const Model& m, GraphScratch& g);

// In all four, `avoid` may be nullptr; paths may only pass through states outside avoid ∪ target.

/// States with Pmax(!avoid U target) = 0 (no path reaches target).
void prob0a(const Model& m, const BitSet* avoid, const BitSet& target, BitSet& out, GraphScratch& g);
/// States with Pmin(!avoid U target) = 0 (some scheduler surely avoids target).
void prob0e(const Model& m, const BitSet* avoid, const BitSet& target, BitSet& out, GraphScratch& g);
/// States with Pmax(!avoid U target) = 1. With `choices`, only the choices in that set may be used.
void prob1e(const Model& m, const BitSet* avoid, const BitSet& target, BitSet& out, GraphScratch& g,
            const BitSet* choices = nullptr);
/// States with Pmin(!avoid U target) = 1, given `prob0e_states` computed by prob0e for the same query.
void prob1a(const Model& m, const BitSet* avoid, const BitSet& target, const BitSet& prob0e_states, BitSet& out,
            GraphScratch& g);

}  // namespace carepath::mdp
