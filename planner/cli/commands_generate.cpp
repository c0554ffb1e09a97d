// `carepath generate-home` (seeded grid / corridor-and-rooms homes for scaling studies) and
// `carepath generate-missions` (seeded random multi-phase missions added to a home's file).
#include "commands.hpp"
#include "common.hpp"

#include <carepath/core/environment_io.hpp>
#include <carepath/core/home_generator.hpp>
#include <carepath/planner/mission_generator.hpp>

#include <fmt/core.h>

#include <memory>

namespace carepath::cli {
namespace {

struct HomeOptions {
  std::string layout = "grid";
  std::uint32_t nodes = 100;
  std::uint64_t seed = 1;
  std::string out;
};

int run_generate_home(const HomeOptions& o) {
  core::HomeOptions options;
  options.layout = o.layout == "grid" ? core::HomeLayout::kGrid : core::HomeLayout::kCorridorRooms;
  options.nodes = o.nodes;
  options.seed = o.seed;
  const core::Environment env = core::generate_home(options);
  core::save_environment(o.out, env);
  fmt::print("wrote {}: {} ({} nodes, {} edges, {} safe nodes, mission 'generated')\n", o.out, env.name(),
             env.node_count(), env.edge_count(), env.safe_nodes().size());
  return 0;
}

struct MissionsOptions {
  std::string environment;
  std::uint32_t count = 1;
  std::uint64_t seed = 1;
  planner::RandomMissionOptions mission;
  bool with_replacement = false;
  std::string out;
};

int run_generate_missions(const MissionsOptions& o) {
  const auto loaded = load_environment(o.environment);
  planner::RandomMissionOptions options = o.mission;
  options.distinct = !o.with_replacement;
  core::EnvironmentBuilder builder(loaded.environment);
  std::vector<std::string> names;
  for (std::uint32_t i = 0; i < o.count; ++i) {
    core::Mission m = planner::random_mission(loaded.environment, options, o.seed, i);
    if (loaded.environment.find_mission(m.name) != nullptr) {
      throw std::invalid_argument(
          fmt::format("{}: already has a mission '{}' (choose another --seed)", o.environment, m.name));
    }
    names.push_back(m.name);
    builder.add_mission(std::move(m));
  }
  const core::Environment env = builder.build();
  core::save_environment(o.out, env);
  fmt::print("wrote {}: {} with {} random mission{} ({}{})\n", o.out, env.name(), o.count, o.count == 1 ? "" : "s",
             names.front(), o.count > 1 ? " .. " + names.back() : std::string());
  return 0;
}

}  // namespace

Command register_generate_home(CLI::App& app) {
  auto o = std::make_shared<HomeOptions>();
  auto* sub = app.add_subcommand("generate-home", "Write a seeded generated home (grid or corridor-and-rooms)");
  sub->add_option("--layout", o->layout, "grid (default) | corridor-rooms")
      ->check(CLI::IsMember({"grid", "corridor-rooms"}));
  sub->add_option("--nodes", o->nodes, "Number of nodes (default 100)")
      ->check(whole_number())
      ->check(CLI::Range(4u, static_cast<std::uint32_t>(core::kMaxNodeId)));
  sub->add_option("--seed", o->seed, "Seed (default 1)")->check(whole_number());
  sub->add_option("--out", o->out, "Environment file to write (york-env/1)")->required();
  return {sub, [o] { return run_generate_home(*o); }};
}

Command register_generate_missions(CLI::App& app) {
  auto o = std::make_shared<MissionsOptions>();
  auto* sub = app.add_subcommand("generate-missions",
                                 "Add seeded random multi-phase missions (random_SEED_I) to a copy of a home's file");
  sub->add_option("environment", o->environment, "Environment JSON file")->required();
  sub->add_option("--count", o->count, "Missions to add (default 1)")
      ->check(whole_number())
      ->check(CLI::Range(1u, 100000u));
  sub->add_option("--seed", o->seed, "Seed (default 1)")->check(whole_number());
  sub->add_option("--tasks", o->mission.tasks, "Tasks drawn per mission, the last closing it (default 8)")
      ->check(whole_number())
      ->check(CLI::Range(1u, 1000u));
  sub->add_option("--unordered-rate", o->mission.unordered_rate,
                  "Probability that a task is unordered, else it closes a phase (default 0.8)")
      ->check(finite_number())
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--max-unordered", o->mission.max_unordered, "Unordered tasks per phase at most (default 8)")
      ->check(whole_number())
      ->check(CLI::Range(1u, 20u));
  sub->add_option("--human-rate", o->mission.human_rate, "Probability that a task is the human's (default 0)")
      ->check(finite_number())
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--max-human", o->mission.max_human, "Human tasks per phase at most (default 1)")
      ->check(whole_number());
  sub->add_flag("--with-replacement", o->with_replacement, "Draw task nodes with replacement, as the original");
  sub->add_option("--out", o->out, "Environment file to write, with the missions added")->required();
  return {sub, [o] { return run_generate_missions(*o); }};
}

}  // namespace carepath::cli
