// Reads an environment through the installed carepath libraries, plans and validates on it (Algorithm 1 and
// a refused path), and builds a one-state MDP: every library is linked and used.
#include <carepath/core/environment_io.hpp>
#include <carepath/mdp/model.hpp>
#include <carepath/planner/planner.hpp>
#include <carepath/planner/summary.hpp>
#include <carepath/planner/validation.hpp>
#include <carepath/version.hpp>

#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const auto loaded = carepath::core::read_environment(argv[1]);
  const auto summary = carepath::planner::summarize(loaded.environment);
  carepath::planner::Planner planner(loaded.environment);
  const carepath::planner::Plan& plan = planner.plan(25, 17, nullptr);
  carepath::planner::Validator validator;
  const carepath::core::NodeId not_a_walk[] = {25, 17};
  const auto refused = validator.validate(loaded.environment, nullptr, not_a_walk);
  carepath::mdp::ModelBuilder builder;
  builder.add_state();
  builder.add_choice();
  builder.add_transition(0, 1.0);
  const auto model = builder.finish();
  std::cout << "nodes=" << summary.nodes << " moves=" << summary.directed_edges << " version=" << carepath::kVersion
            << " commit=" << carepath::source_commit() << " plan=";
  for (std::size_t i = 0; i < plan.chosen().path.nodes.size(); ++i)
    std::cout << (i > 0 ? "," : "") << plan.chosen().path.nodes[i];
  std::cout << " p=" << plan.chosen().validation.success_probability
            << " refused=" << carepath::planner::validation_status_name(refused.status)
            << " states=" << model.state_count() << "\n";
  return plan.has_path() && !refused.valid() ? 0 : 1;
}
