// Optimal path synthesis: Pmax of reaching the goal over the home's full MDP (every directed move a
// choice with its success / stay / fail outcomes), the optimal memoryless policy, and the path it induces.
#pragma once

#include <carepath/core/environment.hpp>
#include <carepath/core/heat_overlay.hpp>
#include <carepath/mdp/solver.hpp>
#include <carepath/planner/path_finding.hpp>

namespace carepath::planner {

struct Synthesis {
  double success_probability = 0.0;  ///< Pmax=? [F s=goal] from the start, over all policies
  Path path;                         ///< the path the optimal policy follows (found = false if value 0)
  std::vector<core::NodeId>
      policy;  ///< per node (index = node id, [0] unused): the neighbour it moves to; 0 at the goal
  mdp::Guarantee guarantee = mdp::Guarantee::kDirect;  ///< what success_probability is worth
  mdp::SolveStatus status = mdp::SolveStatus::kConverged;
};

/// One per thread; reuses its model and solver workspace between calls.
class Synthesiser {
 public:
  explicit Synthesiser(const core::Environment& environment);
  /// State 0 is the failure state; node v is state v; the goal is absorbing.
  Synthesis synthesise(core::NodeId from, core::NodeId to, const core::HeatOverlay* overlay);
  [[nodiscard]] const mdp::Model& model() const noexcept { return model_; }

 private:
  const core::Environment* env_;
  mdp::ModelBuilder builder_;
  mdp::Model model_;
  mdp::Solver solver_;
  mdp::Result result_;
  mdp::BitSet goal_;
  mdp::SolverOptions options_;
};

}  // namespace carepath::planner
