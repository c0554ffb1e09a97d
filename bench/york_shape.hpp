// Builds York-shaped validation models (Prism.py's Create_Model with a fixed policy: a path of moves, each
// with success / stay / fail outcomes, a failure state, and the [end] step) straight into mdp arrays.
// Shared by the benchmarks and the allocation test; planner/ will own the production version.
#pragma once

#include <carepath/mdp/model.hpp>

#include <cstdint>
#include <vector>

namespace carepath::bench {

struct MoveOutcome {
  double success, retry, fail;
};

/// States: 0 = failure (s=0, !end), 1..k = path nodes (!end, the last is the final node), k+1 = end at
/// failure, k+2 = end at final. Node i < k moves to i+1; the final node may take [end] (or move back,
/// as the York models do for the node's fixed action). Returns the target (end & s=final).
inline mdp::StateIndex build_york_path(mdp::ModelBuilder& b, mdp::Model& model, const std::vector<MoveOutcome>& moves) {
  const auto k = static_cast<mdp::StateIndex>(moves.size() + 1);  // path nodes
  const mdp::StateIndex end_fail = k + 1, end_final = k + 2;
  b.clear();
  b.reserve(k + 3, k + 4, 3 * k + 6);
  b.add_state();  // failure state: [end]
  b.add_choice();
  b.add_transition(end_fail, 1.0);
  for (mdp::StateIndex i = 1; i <= k; ++i) {
    b.add_state();
    if (i == k) {  // final: [end] or its fixed move back
      b.add_choice();
      b.add_transition(end_final, 1.0);
      const MoveOutcome& m = moves.back();
      b.add_choice();
      b.add_transition(0, m.fail);
      b.add_transition(i - 1, m.success);
      b.add_transition(i, m.retry);
      continue;
    }
    const MoveOutcome& m = moves[i - 1];
    b.add_choice();
    if (m.fail > 0.0) b.add_transition(0, m.fail);
    b.add_transition(i + 1, m.success);
    if (m.retry > 0.0) b.add_transition(i, m.retry);
  }
  for (mdp::StateIndex s : {end_fail, end_final}) {
    b.add_state();
    b.add_choice();
    b.add_transition(s, 1.0);
  }
  b.set_initial_state(1);
  b.finish_into(model);
  return end_final;
}

/// Moves with York-like triples (Ps from the active risk table, the rest split 2:1 into stay and fail).
inline std::vector<MoveOutcome> york_moves(std::size_t count) {
  static constexpr double kSuccess[] = {0.999, 0.995, 0.99, 0.985, 0.975, 0.97, 0.95, 0.93, 0.92};
  std::vector<MoveOutcome> moves;
  for (std::size_t i = 0; i < count; ++i) {
    const double ps = kSuccess[(i * 5 + 3) % 9];
    moves.push_back({ps, (1.0 - ps) * 2.0 / 3.0, (1.0 - ps) / 3.0});
    moves.back().retry = 1.0 - ps - moves.back().fail;
  }
  return moves;
}

}  // namespace carepath::bench
