// Work on a model that does not depend on the property: its predecessor lists, the Prob0/Prob1 sets of each
// target and the SCC decompositions of the undecided states, kept for every later query on the same model.
#pragma once

#include <carepath/mdp/model.hpp>

#include <cstdint>
#include <memory>

namespace carepath::mdp {

namespace detail {
struct AnalysisState;
}

/// Per-model analysis reused across queries (a properties file's properties, repeated checks): the
/// predecessor lists (built once for a model that has none of its own), the state-level transition offsets
/// the SCC search follows, the last few Prob0/Prob1 sets (per algorithm, target, avoid set and allowed
/// choices) and SCC decompositions (per set of undecided states). Every entry is keyed by the exact sets it
/// was computed from, so a query gets an entry only when it would compute the same thing again: values and
/// iteration counts are those of a solve without the analysis.
///
/// The model must outlive the analysis and not change while it lives (models are immutable once built;
/// one rebuilt in place needs a new analysis). Like a Solver, one analysis is used by one thread at a time.
class ModelAnalysis {
 public:
  explicit ModelAnalysis(const Model& model);
  ~ModelAnalysis();
  ModelAnalysis(ModelAnalysis&&) noexcept;
  ModelAnalysis& operator=(ModelAnalysis&&) noexcept;

  [[nodiscard]] const Model& model() const noexcept { return *model_; }

  /// How often a query found its graph set or decomposition here (hits) or computed and kept it (misses).
  struct Counters {
    std::uint64_t graph_hits = 0, graph_misses = 0;
    std::uint64_t decomposition_hits = 0, decomposition_misses = 0;
  };
  [[nodiscard]] const Counters& counters() const noexcept;

  /// Drops every kept entry (the predecessor lists too); the counters stay.
  void clear();

  /// The solver's view (mdp/src/solver/analysis_state.hpp); not for callers.
  [[nodiscard]] detail::AnalysisState& state() noexcept { return *state_; }

 private:
  const Model* model_;
  std::unique_ptr<detail::AnalysisState> state_;
};

}  // namespace carepath::mdp
