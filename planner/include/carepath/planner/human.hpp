// The human model (paper Section 2.2; framework-spec §5): the predicted path is the human's own plan, the
// shortest-distance path to its task; with probability `uncertainty` per step it wanders to a uniformly
// random neighbour instead ("creative"), else it follows the plan ("predicted"), or holds without a task.
#pragma once

#include <carepath/core/environment.hpp>
#include <carepath/planner/path_finding.hpp>

#include <optional>
#include <string_view>

namespace carepath::planner {

enum class HumanMoveKind { kCreative, kPredicted, kHold };
[[nodiscard]] constexpr std::string_view human_move_name(HumanMoveKind k) noexcept {
  return k == HumanMoveKind::kCreative ? "creative" : k == HumanMoveKind::kPredicted ? "predicted" : "hold";
}

struct HumanMove {
  core::NodeId to = 0;
  HumanMoveKind kind = HumanMoveKind::kHold;
  bool task_done = false;  ///< a predicted step reached the task (a creative step onto it does not count)
};

/// Prediction and one step of the human. Random draws are passed in (two uniforms in [0, 1)), so the model
/// is deterministic and any generator can drive it (the simulation's counter-based streams, a test's list).
class HumanModel {
 public:
  explicit HumanModel(const core::Environment& environment) : env_(&environment), finder_(environment) {}

  /// The predicted path from `at` to `task` (shortest distance); [at, at] without a task. The last answer is
  /// kept: asking again for the same (at, task) — the heat map and the step of one simulation step do —
  /// costs no search.
  const Path& predict(core::NodeId at, std::optional<core::NodeId> task);

  /// One step from `at` (Coop_Task.py): `wander` < uncertainty (the original's r > 1 - u, the same
  /// probability) picks neighbour floor(pick * degree) of the ascending list; else one step along the
  /// prediction if there is a task; else hold.
  HumanMove step(core::NodeId at, std::optional<core::NodeId> task, double uncertainty, double wander, double pick);

 private:
  const core::Environment* env_;
  PathFinder finder_;
  Path prediction_;
  core::NodeId predicted_at_ = 0;  // 0: nothing predicted yet
  std::optional<core::NodeId> predicted_task_;
};

}  // namespace carepath::planner
