// Validator: York-shaped fixed-policy model into the engine's arrays, two solves.
#include <carepath/planner/validation.hpp>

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
  builder_.clear();
  builder_.reserve(k + 3, k + 3, 3 * k + 3);
  distance_.choice_reward.clear();
  Validation v;
  for (mdp::StateIndex i = 0; i + 1 < k; ++i) {
    const Move& m = moves[i];
    const core::OutcomeTriple t = core::normalised(m.outcome);
    builder_.add_state();
    builder_.add_choice();
    if (t.success > 0.0) builder_.add_transition(i + 1, t.success);
    if (t.retry > 0.0) builder_.add_transition(i, t.retry);
    if (t.fail > 0.0) builder_.add_transition(fail, t.fail);
    distance_.choice_reward.push_back(m.distance);
  }
  builder_.add_state();  // final: [end]
  builder_.add_choice();
  builder_.add_transition(end_final, 1.0);
  distance_.choice_reward.push_back(0.0);
  builder_.add_state();  // s = 0 of the York model: [end]
  builder_.add_choice();
  builder_.add_transition(end_fail, 1.0);
  distance_.choice_reward.push_back(0.0);
  for (mdp::StateIndex s : {end_fail, end_final}) {
    builder_.add_state();
    builder_.add_choice();
    builder_.add_transition(s, 1.0);
    distance_.choice_reward.push_back(0.0);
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
  v.exact = result_.exact;
  v.status = result_.status;
  solver_.total_reward(model_, distance_, end_, mdp::Objective::kMinimize, options_, result_);
  v.expected_distance = result_.value;
  v.exact = v.exact && result_.exact;
  if (result_.status != mdp::SolveStatus::kConverged) v.status = result_.status;
  v.states = static_cast<std::uint32_t>(model_.state_count());
  return v;
}

Validation Validator::validate(const core::Environment& env, const core::HeatOverlay* overlay,
                               std::span<const core::NodeId> path) {
  moves_.clear();
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const core::EdgeId e = env.find_edge(path[i], path[i + 1]);
    if (e == core::kNoEdge) return Validation::unreachable();
    moves_.push_back(Move{env.edge(e).distance, core::outcome_of(env, overlay, e)});
  }
  return validate(moves_);
}

}  // namespace carepath::planner
