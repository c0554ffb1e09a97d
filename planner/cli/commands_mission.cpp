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

/// A carepath-mission/1 mission: each phase ordered from where the previous one ended (the robot's plan before
/// any task event; events are listed, and applied only when the mission runs).
int run_phased_mission(const MissionOptions& o, const core::Environment& env, const core::Mission& m) {
  if (o.end) throw std::invalid_argument(fmt::format("--end: mission '{}' has phases, each with its end", m.name));
  planner::MissionPlanner planner(env, profile_option(o.profile));
  core::NodeId from = o.start;
  nlohmann::ordered_json phases = nlohmann::ordered_json::array();
  if (!o.json)
    fmt::print("mission '{}' from {} ({} phases, profile {})\n", m.name, o.start, m.phases.size(), o.profile);
  double product = 1.0, distance = 0.0;
  for (std::size_t i = 0; i < m.phases.size(); ++i) {
    const core::MissionPhase& phase = m.phases[i];
    const auto plan = planner.plan(from, phase.unordered, phase.end);
    product *= plan.success_product;
    distance += plan.distance;
    const char* wait = phase.wait_at == core::WaitAt::kStart ? "start" : "end";
    if (o.json) {
      phases.push_back(nlohmann::ordered_json{{"phase", i},
                                              {"plan", plan.order},
                                              {"success_product", plan.success_product},
                                              {"distance", plan.distance},
                                              {"human_tasks", phase.human},
                                              {"wait_at", wait}});
    } else {
      fmt::print("  phase {}: {}  product {:.16g}  distance {:.2f}{}\n", i, fmt::join(plan.order, " "),
                 plan.success_product, plan.distance,
                 phase.human.empty() ? std::string()
                                     : fmt::format("; the human does {} while the robot waits at the {}",
                                                   fmt::join(phase.human, " then "), wait));
    }
    from = phase.end;
  }
  if (o.json) {
    nlohmann::ordered_json out{{"environment", o.environment},
                               {"profile", o.profile},
                               {"mission", m.name},
                               {"start", o.start},
                               {"phases", phases},
                               {"success_product", product},
                               {"distance", distance},
                               {"events", m.events.size()}};
    fmt::print("{}\n", out.dump(2));
    return 0;
  }
  fmt::print("  whole mission: product {:.16g}  distance {:.2f}\n", product, distance);
  if (!m.events.empty()) {
    fmt::print("  ({} task event{} change this plan while the mission runs: carepath simulate --mission {})\n",
               m.events.size(), m.events.size() == 1 ? "" : "s", m.name);
  }
  return 0;
}

int run_mission(const MissionOptions& o) {
  const auto loaded = load_environment(o.environment);
  const core::Environment& env = loaded.environment;
  require_node(env, o.environment, "--start", o.start);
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
        if (!candidate.unordered_tasks.empty() || !candidate.phases.empty()) {
          m = &candidate;
          break;
        }
      }
      if (m == nullptr)
        throw std::invalid_argument(fmt::format("{}: no mission with tasks; give --tasks", o.environment));
    }
    if (!m->phases.empty()) return run_phased_mission(o, env, *m);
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
