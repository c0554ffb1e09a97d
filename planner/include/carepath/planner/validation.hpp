// Path validation in process (the paper's Algorithm 1, lines 5-6, and framework-spec §3): a path becomes a
// fixed policy, the policy a York-shaped MDP written straight into carepath::mdp's arrays, and the engine
// computes Pmax=? [F (end & s=final)] and the expected distance R{"distance"}min=? [F end].
#pragma once

#include <carepath/core/environment.hpp>
#include <carepath/core/heat_overlay.hpp>
#include <carepath/mdp/solver.hpp>

#include <span>

namespace carepath::planner {

/// One move of a path: its distance and outcome triple.
struct Move {
  double distance = 0.0;
  core::OutcomeTriple outcome;
};

/// What validation says of a path.
struct Validation {
  double success_probability = 0.0;  ///< Pmax=? [F (end & s=final)]
  double expected_distance = 0.0;    ///< R{"distance"}min=? [F end]: distance walked, stays included
  mdp::SolveStatus status = mdp::SolveStatus::kConverged;
  mdp::Guarantee guarantee = mdp::Guarantee::kDirect;  ///< the weaker of the two values' (mdp::weaker)
  std::uint32_t states = 0;                            ///< states of the validation model

  /// What a path that does not exist is worth: probability 0, infinite distance (exactly so).
  [[nodiscard]] static Validation unreachable() noexcept {
    Validation v;
    v.expected_distance = mdp::kInfinity;
    return v;
  }
};

/// Builds and solves validation models. One per thread; after the first path of a given length it
/// allocates nothing, and it never throws on the hot path (invalid paths give probability 0).
class Validator {
 public:
  Validator();

  /// The model of framework-spec §3.2 restricted to what the fixed policy reaches, numbered in topological
  /// order: 0..k-1 the path's nodes (k = moves + 1; k-1 is `final`), k the failure state (York's s=0), then
  /// (end, fail) and (end, final). Each node's fixed move: success to the next node, stay, fail; `[end]` from
  /// the failure state and from final. (York's final node also keeps its own move, which neither Pmax nor
  /// Rmin ever takes.)
  Validation validate(std::span<const Move> moves);

  /// Validates a node path on the environment (through the overlay's triples when given). An edge that
  /// does not exist makes the path invalid: probability 0, infinite distance.
  Validation validate(const core::Environment& environment, const core::HeatOverlay* overlay,
                      std::span<const core::NodeId> path);

  /// The last model built (for inspection and export).
  [[nodiscard]] const mdp::Model& model() const noexcept { return model_; }

 private:
  mdp::ModelBuilder builder_;
  mdp::Model model_;
  mdp::Solver solver_;
  mdp::Result result_;
  mdp::BitSet goal_, end_;
  mdp::RewardStructure distance_;
  std::vector<Move> moves_;
  mdp::SolverOptions options_;
};

}  // namespace carepath::planner
