// Planner::plan: Algorithm 1 with both profiles' selection rules.
#include <carepath/planner/planner.hpp>

#include <cmath>

namespace carepath::planner {

Planner::Planner(const core::Environment& environment, PlannerOptions options)
    : env_(&environment), options_(options), finder_(environment), synthesiser_(environment) {
  if (options_.select_optimal) options_.synthesise = true;
}

const Plan& Planner::plan(core::NodeId from, core::NodeId to, const core::HeatOverlay* heat) {
  const ProfileRules& rules = options_.rules;
  plan_.optimal.reset();
  plan_.optimal_value = 0.0;
  plan_.selected = Selection::kDistance;
  plan_.status = !env_->has_node(from) ? PlanStatus::kUnknownStart
                 : !env_->has_node(to) ? PlanStatus::kUnknownGoal
                                       : PlanStatus::kPlanned;
  if (plan_.status != PlanStatus::kPlanned) {
    const auto at = static_cast<std::uint32_t>(plan_.status == PlanStatus::kUnknownStart ? 0 : 1);
    for (Candidate* c : {&plan_.distance, &plan_.probability}) {
      c->path.reset();
      c->validation = Validation::refused(ValidationStatus::kUnknownNode, at);
    }
    return plan_;
  }
  finder_.shortest_distance(from, to, plan_.distance.path);
  finder_.max_probability(from, to, heat, rules.probability_search, plan_.probability.path);
  const core::HeatOverlay* validation_map = rules.validate_on_base_map ? nullptr : heat;
  auto validate = [&](Candidate& c) {
    c.validation = c.path.found ? validator_.validate(*env_, validation_map, c.path.nodes)
                                : Validation::refused(ValidationStatus::kNoPath);
  };
  validate(plan_.distance);
  validate(plan_.probability);
  auto compared = [&](double v) {
    return rules.selection_rounding_digits >= 0 ? numpy_round(v, rules.selection_rounding_digits) : v;
  };
  const double v_dist = compared(plan_.distance.validation.success_probability);
  const double v_prob = compared(plan_.probability.validation.success_probability);
  // paper: equal probabilities go to the shorter path (the distance path unless the two are as long).
  const bool distance_wins = rules.keep_distance_on_ties
                                 ? v_dist >= v_prob
                                 : v_dist > v_prob || !plan_.probability.path.found ||
                                       (rules.shorter_path_on_ties && v_dist == v_prob &&
                                        plan_.distance.path.length <= plan_.probability.path.length);
  const bool keep_distance = plan_.distance.path.found && distance_wins;
  plan_.selected = keep_distance ? Selection::kDistance : Selection::kProbability;
  if (options_.synthesise) {
    Synthesis s = synthesiser_.synthesise(from, to, heat);
    plan_.optimal_value = s.success_probability;
    Candidate c;
    c.path = std::move(s.path);
    validate(c);
    plan_.optimal = std::move(c);
    if (options_.select_optimal && plan_.optimal->path.found) plan_.selected = Selection::kOptimal;
  }
  return plan_;
}

}  // namespace carepath::planner
