// Reads an environment through the installed carepath libraries and builds a one-state MDP.
#include <carepath/core/environment_io.hpp>
#include <carepath/mdp/model.hpp>
#include <carepath/planner/summary.hpp>
#include <carepath/version.hpp>

#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const auto loaded = carepath::core::read_environment(argv[1]);
  const auto summary = carepath::planner::summarize(loaded.environment);
  carepath::mdp::ModelBuilder builder;
  builder.add_state();
  builder.add_choice();
  builder.add_transition(0, 1.0);
  const auto model = builder.finish();
  std::cout << "nodes=" << summary.nodes << " moves=" << summary.directed_edges << " version=" << carepath::kVersion
            << " states=" << model.state_count() << "\n";
  return 0;
}
