// HumanModel: prediction by distance Dijkstra; the step rule of framework-spec §5.
#include <carepath/planner/human.hpp>

#include <algorithm>

namespace carepath::planner {

const Path& HumanModel::predict(core::NodeId at, std::optional<core::NodeId> task) {
  if (at == predicted_at_ && task == predicted_task_) return prediction_;
  predicted_at_ = at;
  predicted_task_ = task;
  if (!task || *task == at) {
    prediction_.reset();
    prediction_.nodes.assign(2, at);
    prediction_.found = true;
    return prediction_;
  }
  finder_.shortest_distance(at, *task, prediction_);
  return prediction_;
}

HumanMove HumanModel::step(core::NodeId at, std::optional<core::NodeId> task, double uncertainty, double wander,
                           double pick) {
  HumanMove move;
  move.to = at;
  const std::size_t degree = env_->degree(at);
  if (wander < uncertainty && degree > 0) {
    const auto k = std::min(degree - 1, static_cast<std::size_t>(pick * static_cast<double>(degree)));
    move.to = env_->out_edges(at)[k].to;
    move.kind = HumanMoveKind::kCreative;
    return move;
  }
  if (task) {
    const Path& p = predict(at, task);
    if (p.found && p.nodes.size() >= 2) {
      move.to = p.nodes[1];
      move.kind = HumanMoveKind::kPredicted;
      move.task_done = move.to == *task;
      return move;
    }
  }
  move.kind = HumanMoveKind::kHold;
  return move;
}

}  // namespace carepath::planner
