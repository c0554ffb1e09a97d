// Planner::plan: Algorithm 1 with both profiles' selection rules.
#include <carepath/planner/planner.hpp>

#include <cmath>

namespace carepath::planner {

Planner::Planner(const core::Environment& environment, PlannerOptions options)
    : env_(&environment), options_(options), finder_(environment), synthesiser_(environment) {
  if (options_.select_optimal) options_.synthesise = true;
}

const Plan& Planner::plan(core::NodeId from, core::NodeId to, const core::HeatOverlay* heat) {
  const bool york = options_.profile == Profile::kYork2022;
  finder_.shortest_distance(from, to, plan_.distance.path);
  finder_.max_probability(from, to, heat, options_.profile, plan_.probability.path);
  // york2022 validates on the base map whatever map the paths came from (framework-spec §3.4 b).
  const core::HeatOverlay* validation_map = york ? nullptr : heat;
  auto validate = [&](Candidate& c) {
    c.validation = c.path.found ? validator_.validate(*env_, validation_map, c.path.nodes) : Validation::unreachable();
  };
  validate(plan_.distance);
  validate(plan_.probability);
  const double v_dist = plan_.distance.validation.success_probability;
  const double v_prob = plan_.probability.validation.success_probability;
  bool keep_distance;
  if (york) {
    keep_distance = plan_.distance.path.found && numpy_round(v_dist, 5) >= numpy_round(v_prob, 5);
  } else {
    keep_distance = plan_.distance.path.found && (v_dist > v_prob || !plan_.probability.path.found);
  }
  plan_.selected = keep_distance ? Selection::kDistance : Selection::kProbability;
  plan_.optimal.reset();
  plan_.optimal_value = 0.0;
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
