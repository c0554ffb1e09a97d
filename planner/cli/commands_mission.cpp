// `carepath mission ENV --start N [--tasks 3,6,... --end 22]`: the order of a mission's tasks.
#include "commands.hpp"
#include "common.hpp"

#include <carepath/core/environment_io.hpp>
#include <carepath/planner/mission.hpp>

#include <fmt/core.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <memory>
#include <optional>

namespace carepath::cli {
namespace {

struct MissionOptions {
  std::string environment;
  core::NodeId start = 0;
  std::vector<core::NodeId> tasks;
  std::optional<core::NodeId> end;
  std::string mission;
  std::string profile = "paper";
  bool json = false;
};

int run_mission(const MissionOptions& o) {
  const auto loaded = load_environment(o.environment);
  const core::Environment& env = loaded.environment;
  std::vector<core::NodeId> tasks = o.tasks;
  std::optional<core::NodeId> end = o.end;
  std::string source = "--tasks";
  if (tasks.empty()) {
    // The environment's mission: the named one, or the first with unordered tasks.
    const core::Mission* m = nullptr;
    if (!o.mission.empty()) {
      m = env.find_mission(o.mission);
      if (m == nullptr) throw std::invalid_argument(fmt::format("{}: no mission '{}'", o.environment, o.mission));
    } else {
      for (const auto& candidate : env.missions()) {
        if (!candidate.unordered_tasks.empty()) {
          m = &candidate;
          break;
        }
      }
      if (m == nullptr)
        throw std::invalid_argument(fmt::format("{}: no mission with tasks; give --tasks", o.environment));
    }
    tasks = m->unordered_tasks;
    if (!end) end = m->end;
    source = "mission '" + m->name + "'";
  }
  planner::MissionPlanner planner(env, profile_option(o.profile));
  const auto plan = planner.plan(o.start, tasks, end);
  if (o.json) {
    nlohmann::ordered_json out{{"environment", o.environment},
                               {"profile", o.profile},
                               {"tasks_from", source},
                               {"start", o.start},
                               {"tasks", tasks},
                               {"plan", plan.order},
                               {"success_product", plan.success_product},
                               {"distance", plan.distance},
                               {"shortest_plan", plan.shortest_order},
                               {"shortest_distance", plan.shortest_distance}};
    out["end"] = end ? nlohmann::ordered_json(*end) : nlohmann::ordered_json(nullptr);
    fmt::print("{}\n", out.dump(2));
    return 0;
  }
  fmt::print("mission from {} ({}, profile {}){}\n", o.start, source, o.profile,
             end ? fmt::format(", ending at {}", *end)
                 : std::string(", no end node: the order ends at its last task (give --end N to end elsewhere)"));
  fmt::print("  most likely to succeed: {}  product {:.16g}  distance {:.2f}\n", fmt::join(plan.order, " "),
             plan.success_product, plan.distance);
  fmt::print("  shortest:               {}  distance {:.2f}\n", fmt::join(plan.shortest_order, " "),
             plan.shortest_distance);
  return 0;
}

}  // namespace

Command register_mission(CLI::App& app) {
  auto o = std::make_shared<MissionOptions>();
  auto* sub = app.add_subcommand("mission", "Order a mission's tasks to maximise the product of the legs' success");
  sub->add_option("environment", o->environment, "Environment JSON file")->required();
  sub->add_option("--start", o->start, "Robot's start node")->required();
  sub->add_option("--tasks", o->tasks, "Unordered task nodes (default: the environment's mission)")->delimiter(',');
  sub->add_option("--end", o->end,
                  "Final node (default: the mission's end; with --tasks and no --end the order ends at its last task)");
  sub->add_option("--mission", o->mission, "Name of the environment's mission to use");
  add_profile_option(*sub, o->profile, "paper (default) or york2022");
  sub->add_flag("--json", o->json, "Machine-readable output");
  return {sub, [o] { return run_mission(*o); }};
}

}  // namespace carepath::cli
