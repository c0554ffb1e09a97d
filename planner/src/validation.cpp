// Validator: York-shaped fixed-policy model into the engine's arrays, two solves.
#include <carepath/planner/validation.hpp>

#include <fmt/core.h>

namespace carepath::planner {

Validator::Validator() {
  options_.measure_time = false;
  builder_.set_backward_graph(false);  // the topological pass never needs it; the solver builds it if it must
  distance_.name = "distance";
}

Validation Validator::validate(std::span<const Move> moves) {
  // Numbered in topological order (path nodes 0..k-1, then the failure state, then the two end states),
  // so the engine solves it in one closed-form pass without graph analysis.
  const auto k = static_cast<mdp::StateIndex>(moves.size() + 1);  // path nodes; k-1 is final
  const mdp::StateIndex fail = k, end_fail = k + 1, end_final = k + 2;
  auto outcomes = [](const core::OutcomeTriple& t) {
    return (t.success > 0.0 ? 1u : 0u) + (t.retry > 0.0 ? 1u : 0u) + (t.fail > 0.0 ? 1u : 0u);
  };
  std::size_t transitions = 4;  // final's [end], the failure state's [end], the two end loops
  for (const Move& m : moves) transitions += outcomes(core::normalised(m.outcome));
  // Written by index (ModelBuilder::fill): one choice per state, in state order.
  const mdp::ModelBuilder::Arrays a = builder_.fill(k + 3, k + 3, transitions);
  distance_.choice_reward.resize(k + 3);
  Validation v;
  std::uint32_t j = 0;
  auto add = [&](mdp::StateIndex to, double p) {
    a.columns[j] = to;
    a.values[j++] = p;
  };
  for (mdp::StateIndex i = 0; i + 1 < k; ++i) {
    const Move& m = moves[i];
    const core::OutcomeTriple t = core::normalised(m.outcome);
    a.group_start[i] = i;
    a.row_start[i] = j;
    if (t.success > 0.0) add(i + 1, t.success);
    if (t.retry > 0.0) add(i, t.retry);
    if (t.fail > 0.0) add(fail, t.fail);
    distance_.choice_reward[i] = m.distance;
  }
  // final: [end]; s = 0 of the York model: [end]; the two end states loop.
  const mdp::StateIndex last_step[] = {end_final, end_fail, end_fail, end_final};
  for (mdp::StateIndex s = k - 1; s < k + 3; ++s) {
    a.group_start[s] = s;
    a.row_start[s] = j;
    add(last_step[s - (k - 1)], 1.0);
    distance_.choice_reward[s] = 0.0;
  }
  builder_.set_initial_state(0);
  builder_.finish_into(model_);
  goal_.assign(model_.state_count(), false);
  goal_.set(end_final);
  end_.assign(model_.state_count(), false);
  end_.set(end_fail);
  end_.set(end_final);
  solver_.reachability(model_, nullptr, goal_, mdp::Objective::kMaximize, options_, result_);
  v.success_probability = result_.value;
  v.guarantee = result_.guarantee;
  v.status = validation_status_of(result_.status);
  solver_.total_reward(model_, distance_, end_, mdp::Objective::kMinimize, options_, result_);
  v.expected_distance = result_.value;
  v.guarantee = mdp::weaker(v.guarantee, result_.guarantee);
  if (result_.status != mdp::SolveStatus::kConverged) v.status = validation_status_of(result_.status);
  v.states = static_cast<std::uint32_t>(model_.state_count());
  return v;
}

Validation Validator::validate(const core::Environment& env, const core::HeatOverlay* overlay,
                               std::span<const core::NodeId> path) {
  if (path.empty()) return Validation::refused(ValidationStatus::kEmptyPath);
  moves_.clear();
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!env.has_node(path[i]))
      return Validation::refused(ValidationStatus::kUnknownNode, static_cast<std::uint32_t>(i));
  }
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const core::EdgeId e = env.find_edge(path[i], path[i + 1]);
    if (e == core::kNoEdge) return Validation::refused(ValidationStatus::kNotAWalk, static_cast<std::uint32_t>(i));
    moves_.push_back(Move{env.edge(e).distance, core::outcome_of(env, overlay, e)});
  }
  return validate(moves_);
}

std::string_view validation_status_name(ValidationStatus s) noexcept {
  switch (s) {
    case ValidationStatus::kConverged:
      return "converged";
    case ValidationStatus::kIterationCap:
      return "iteration-cap";
    case ValidationStatus::kCancelled:
      return "cancelled";
    case ValidationStatus::kEmptyPath:
      return "empty-path";
    case ValidationStatus::kUnknownNode:
      return "unknown-node";
    case ValidationStatus::kNotAWalk:
      return "not-a-walk";
    case ValidationStatus::kNoPath:
      return "no-path";
  }
  return "unknown";
}

std::string describe_refusal(const Validation& v, std::span<const core::NodeId> path) {
  const std::size_t i = v.invalid_at;
  switch (v.status) {
    case ValidationStatus::kEmptyPath:
      return "the path holds no node";
    case ValidationStatus::kUnknownNode:
      return i < path.size() ? fmt::format("node {} (path[{}]) is not in the environment", path[i], i)
                             : fmt::format("path[{}] is not a node of the environment", i);
    case ValidationStatus::kNotAWalk:
      return i + 1 < path.size() ? fmt::format("{} -> {} (path[{}..{}]) is not an edge of the environment", path[i],
                                               path[i + 1], i, i + 1)
                                 : fmt::format("path[{}..{}] is not an edge of the environment", i, i + 1);
    case ValidationStatus::kNoPath:
      return "no path between the two nodes";
    default:
      return {};
  }
}

}  // namespace carepath::planner
