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

/// States in topological order: 0..k-1 the path nodes (k-1 is final), k the failure state (York's s=0),
/// k+1 end at failure, k+2 end at final. Node i < k-1 moves to i+1 with success, stays, or fails; final
/// takes [end]. With `final_moves_back`, final also keeps its own fixed move (back to k-2), as York's
/// Create_Model writes it: a two-state SCC that Pmax never uses but the solver must analyse.
/// Returns the target state (end & s=final).
inline mdp::StateIndex build_york_path(mdp::ModelBuilder& b, mdp::Model& model, const std::vector<MoveOutcome>& moves,
                                       bool final_moves_back = false) {
  const auto k = static_cast<mdp::StateIndex>(moves.size() + 1);
  const mdp::StateIndex fail = k, end_fail = k + 1, end_final = k + 2;
  const bool back = final_moves_back && k >= 2;
  auto outcomes = [](const MoveOutcome& m) { return 1u + (m.retry > 0.0 ? 1u : 0u) + (m.fail > 0.0 ? 1u : 0u); };
  std::size_t transitions = 4;  // final's [end], failure's [end], the two end loops
  for (const MoveOutcome& m : moves) transitions += outcomes(m);
  if (back) transitions += outcomes(moves.back());
  // Written by index (ModelBuilder::fill), choices and transitions in state order.
  const mdp::ModelBuilder::Arrays a = b.fill(k + 3, k + 3 + (back ? 1 : 0), transitions);
  std::uint32_t c = 0, j = 0;
  auto add_move = [&](mdp::StateIndex next, mdp::StateIndex self, const MoveOutcome& m) {
    a.row_start[c++] = j;
    a.columns[j] = next;
    a.values[j++] = m.success;
    if (m.retry > 0.0) {
      a.columns[j] = self;
      a.values[j++] = m.retry;
    }
    if (m.fail > 0.0) {
      a.columns[j] = fail;
      a.values[j++] = m.fail;
    }
  };
  auto add_certain = [&](mdp::StateIndex next) {
    a.row_start[c++] = j;
    a.columns[j] = next;
    a.values[j++] = 1.0;
  };
  for (mdp::StateIndex i = 0; i + 1 < k; ++i) {
    a.group_start[i] = c;
    add_move(i + 1, i, moves[i]);
  }
  a.group_start[k - 1] = c;  // final
  add_certain(end_final);
  if (back) add_move(k - 2, k - 1, moves.back());
  a.group_start[fail] = c;  // failure: [end]
  add_certain(end_fail);
  a.group_start[end_fail] = c;
  add_certain(end_fail);
  a.group_start[end_final] = c;
  add_certain(end_final);
  b.set_initial_state(0);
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
