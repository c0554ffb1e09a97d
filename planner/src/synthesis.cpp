// Synthesiser: the full MDP of the home into the engine's arrays, Pmax with the optimal policy.
#include <carepath/planner/synthesis.hpp>

namespace carepath::planner {

Synthesiser::Synthesiser(const core::Environment& environment) : env_(&environment) {
  options_.produce_policy = true;
  options_.measure_time = false;
}

Synthesis Synthesiser::synthesise(core::NodeId from, core::NodeId to, const core::HeatOverlay* overlay) {
  Synthesis out;
  if (!env_->has_node(from) || !env_->has_node(to)) return out;
  const auto n = static_cast<mdp::StateIndex>(env_->node_count());
  builder_.clear();
  builder_.reserve(n + 1, env_->directed_edge_count() + 2, 3 * env_->directed_edge_count() + 2);
  builder_.add_state();  // failure
  builder_.add_choice();
  builder_.add_transition(0, 1.0);
  for (core::NodeId u = 1; u <= n; ++u) {
    builder_.add_state();
    if (u == to || env_->degree(u) == 0) {
      builder_.add_choice();
      builder_.add_transition(u, 1.0);
      continue;
    }
    const core::EdgeId first = env_->first_out_edge(u);
    for (core::EdgeId e = first; e < first + env_->degree(u); ++e) {
      const core::OutcomeTriple t = core::normalised(core::outcome_of(*env_, overlay, e));
      builder_.add_choice();
      if (t.fail > 0.0) builder_.add_transition(0, t.fail);
      if (t.success > 0.0) builder_.add_transition(env_->edge(e).to, t.success);
      if (t.retry > 0.0) builder_.add_transition(u, t.retry);
    }
  }
  builder_.set_initial_state(from);
  builder_.finish_into(model_);
  goal_.assign(model_.state_count(), false);
  goal_.set(to);
  solver_.reachability(model_, nullptr, goal_, mdp::Objective::kMaximize, options_, result_);
  out.success_probability = result_.value;
  out.guarantee = result_.guarantee;
  out.status = result_.status;
  out.policy.assign(n + 1, 0);
  for (core::NodeId u = 1; u <= n; ++u) {
    if (u != to && env_->degree(u) > 0) out.policy[u] = env_->edge(env_->first_out_edge(u) + result_.policy[u]).to;
  }
  if (out.success_probability <= 0.0) return out;
  // Follow the policy's moves; an optimal policy for Pmax never cycles on the way (each move's success
  // leads to a state of no smaller value), but guard against it anyway.
  out.path.nodes.push_back(from);
  for (core::NodeId u = from; u != to;) {
    if (out.path.nodes.size() > env_->node_count()) {
      out.path.nodes.clear();
      return out;
    }
    const core::EdgeId e = env_->first_out_edge(u) + result_.policy[u];
    u = env_->edge(e).to;
    out.path.nodes.push_back(u);
  }
  measure_path(*env_, overlay, out.path);
  return out;
}

}  // namespace carepath::planner
