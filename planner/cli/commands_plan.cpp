// `carepath plan ENV --from A --to B [--human H --human-to T]`: Algorithm 1 on one start/goal pair.
#include "commands.hpp"
#include "common.hpp"

#include <carepath/core/environment_io.hpp>
#include <carepath/planner/executive.hpp>
#include <carepath/planner/heat_map.hpp>
#include <carepath/planner/planner.hpp>

#include <fmt/core.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <memory>
#include <optional>

namespace carepath::cli {
namespace {

struct PlanOptions {
  std::string environment;
  core::NodeId from = 0, to = 0;
  std::optional<core::NodeId> human, human_to;
  std::string profile = "paper";
  bool optimal = false;
  std::string select = "algorithm1";
  double touch_scale = 0.90;
  bool json = false;
};

/// prod Ps of a candidate on the map it was validated on (the search may have found it on another one).
double validated_product(const core::Environment& env, const core::HeatOverlay* validation_map,
                         const planner::Candidate& c) {
  if (!c.path.found) return 0.0;
  planner::Path p = c.path;
  planner::measure_path(env, validation_map, p);
  return p.success_product;
}

nlohmann::ordered_json candidate_json(const core::Environment& env, const core::HeatOverlay* validation_map,
                                      const planner::Candidate& c) {
  return {{"found", c.path.found},
          {"nodes", c.path.nodes},
          {"length", c.path.length},
          {"success_product", validated_product(env, validation_map, c)},
          {"status", std::string(planner::validation_status_name(c.validation.status))},
          {"success_probability", c.validation.success_probability},
          {"guarantee", std::string(mdp::guarantee_name(c.validation.guarantee))},
          {"expected_distance", json_number(c.validation.expected_distance)}};
}

std::string describe(const core::Environment& env, const core::HeatOverlay* validation_map, const char* name,
                     const planner::Candidate& c) {
  if (!c.path.found) return fmt::format("  {:<12} no path\n", name);
  return fmt::format("  {:<12} {}  length {:.3f}  prod Ps {:.6f}  validated P(success) {:.10f}{}  E[distance] {:.4f}\n",
                     name, fmt::join(c.path.nodes, " "), c.path.length, validated_product(env, validation_map, c),
                     c.validation.success_probability,
                     c.validation.guarantee == mdp::Guarantee::kDirect ? " (direct)" : "",
                     c.validation.expected_distance);
}

/// What the executive would do with the plan: move along the chosen path's first edge, or hold (its rule:
/// hold when the move's success probability on the robot's map is below the move threshold).
struct Action {
  bool hold = false;
  std::string text;
  std::optional<core::NodeId> next;
};

Action action_of(const core::Environment& env, const core::HeatOverlay* map, const planner::Plan& plan,
                 core::NodeId from, core::NodeId to, double threshold) {
  if (from == to) return {false, "already at the goal", std::nullopt};
  const planner::Candidate& c = plan.chosen();
  if (!c.path.found) return {true, "no safe path: hold (no path avoids the blocked moves)", std::nullopt};
  const core::NodeId next = c.path.nodes[1];
  // The executive's rule looks at the first move only: a path validated to 0 (a later move blocked) is still
  // started when its first move clears the threshold, and re-planned at the next step.
  const std::string doomed = c.validation.success_probability <= 0.0
                                 ? "; the selected path's validated P(success) is 0 (a later move is blocked; the "
                                   "executive re-plans at every step)"
                                 : "";
  const double success = core::outcome_of(env, map, env.find_edge(from, next)).success;
  if (success < threshold) {
    return {true,
            fmt::format("hold: the first move {} -> {} has Ps {:.6g}, below the executive's threshold {}", from, next,
                        success, threshold),
            next};
  }
  return {false, fmt::format("move {} -> {} (Ps {:.6g}){}", from, next, success, doomed), next};
}

int run_plan(const PlanOptions& o) {
  const auto loaded = load_environment(o.environment);
  const core::Environment& env = loaded.environment;
  require_node(env, o.environment, "--from", o.from);
  require_node(env, o.environment, "--to", o.to);
  require_node(env, o.environment, "--human", o.human);
  require_node(env, o.environment, "--human-to", o.human_to);
  if (o.human_to && !o.human) throw std::invalid_argument("--human-to needs --human");
  const planner::Profile profile = profile_option(o.profile);
  planner::PlannerOptions options;
  options.rules = planner::profile_rules(profile);
  options.synthesise = o.optimal || o.select == "optimal";
  options.select_optimal = o.select == "optimal";

  core::HeatOverlay heat(env);
  planner::HumanModel human_model(env);
  planner::Path human_path;
  const core::HeatOverlay* map = nullptr;
  if (o.human) {
    planner::HeatOptions h = planner::heat_options(profile);
    h.touch_scale = o.touch_scale;
    human_path = planner::heat_from_human(env, human_model, *o.human, o.human_to, h, heat);
    map = &heat;
  }
  planner::Planner planner(env, options);
  const planner::Plan& plan = planner.plan(o.from, o.to, map);
  const core::HeatOverlay* validation_map = options.rules.validate_on_base_map ? nullptr : map;
  const Action action = action_of(env, map, plan, o.from, o.to, planner::executive_options(profile).move_threshold);

  if (o.json) {
    nlohmann::ordered_json out;
    out["environment"] = o.environment;
    out["profile"] = o.profile;
    out["from"] = o.from;
    out["to"] = o.to;
    if (o.human)
      out["human"] = {
          {"node", *o.human}, {"predicted_path", human_path.nodes}, {"heated_edges", heat.heated_edges().size()}};
    out["validated_on"] = validation_map != nullptr ? "heated map" : "base map";
    out["distance_path"] = candidate_json(env, validation_map, plan.distance);
    out["probability_path"] = candidate_json(env, validation_map, plan.probability);
    if (plan.optimal) {
      out["optimal_path"] = candidate_json(env, validation_map, *plan.optimal);
      out["optimal_path"]["policy_value"] = plan.optimal_value;
    }
    out["selected"] = std::string(planner::selection_name(plan.selected));
    out["selected_nodes"] = plan.chosen().path.nodes;
    out["action"] = {{"hold", action.hold}, {"text", action.text}};
    if (action.next) out["action"]["next"] = *action.next;
    fmt::print("{}\n", out.dump(2));
    return 0;
  }
  fmt::print("{} -> {} on {} (profile {}{})\n", o.from, o.to, env.name(), o.profile,
             o.human ? fmt::format("; human at {} predicted {}", *o.human, fmt::join(human_path.nodes, " ")) : "");
  if (o.human)
    fmt::print("  (prod Ps and P(success) on the {} map, where the profile validates)\n",
               validation_map != nullptr ? "heated" : "base");
  fmt::print("{}", describe(env, validation_map, "distance", plan.distance));
  fmt::print("{}", describe(env, validation_map, "probability", plan.probability));
  if (plan.optimal) fmt::print("{}", describe(env, validation_map, "optimal", *plan.optimal));
  fmt::print("  selected     {} ({})\n", planner::selection_name(plan.selected),
             fmt::join(plan.chosen().path.nodes, " "));
  fmt::print("  action       {}\n", action.text);
  return 0;
}

}  // namespace

Command register_plan(CLI::App& app) {
  auto o = std::make_shared<PlanOptions>();
  auto* sub = app.add_subcommand("plan", "Algorithm 1: both paths, validated in process, and the selection");
  sub->add_option("environment", o->environment, "Environment JSON file")->required();
  sub->add_option("--from", o->from, "Robot's start node")->required();
  sub->add_option("--to", o->to, "Robot's goal node")->required();
  sub->add_option("--human", o->human, "Human's node (heats the map)");
  sub->add_option("--human-to", o->human_to, "Human's goal: the predicted path is the shortest path to it");
  add_profile_option(*sub, o->profile, "paper (default) or york2022");
  sub->add_flag("--optimal", o->optimal, "Also synthesise the optimal policy's path (Pmax over the full MDP)");
  sub->add_option("--select", o->select, "algorithm1 (default) or optimal")
      ->check(CLI::IsMember({"algorithm1", "optimal"}));
  sub->add_option("--touch-scale", o->touch_scale, "Heat factor of edges touching the human's path (default 0.90)")
      ->check(finite_number())
      ->check(CLI::Range(0.0, 1.0));
  sub->add_flag("--json", o->json, "Machine-readable output");
  return {sub, [o] { return run_plan(*o); }};
}

}  // namespace carepath::cli
