// `carepath plan ENV --from A --to B [--human H --human-to T]`: Algorithm 1 on one start/goal pair.
#include "commands.hpp"
#include "common.hpp"

#include <carepath/core/environment_io.hpp>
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

nlohmann::ordered_json candidate_json(const planner::Candidate& c) {
  return {{"found", c.path.found},
          {"nodes", c.path.nodes},
          {"length", c.path.length},
          {"success_product", c.path.success_product},
          {"success_probability", c.validation.success_probability},
          {"guarantee", std::string(mdp::guarantee_name(c.validation.guarantee))},
          {"expected_distance", json_number(c.validation.expected_distance)}};
}

std::string describe(const char* name, const planner::Candidate& c) {
  if (!c.path.found) return fmt::format("  {:<12} no path\n", name);
  return fmt::format(
      "  {:<12} {}  length {:.3f}  prod Ps {:.6f}  validated P(success) {:.10f}{}  E[distance] {:.4f}\n", name,
      fmt::join(c.path.nodes, " "), c.path.length, c.path.success_product, c.validation.success_probability,
      c.validation.guarantee == mdp::Guarantee::kDirect ? " (direct)" : "", c.validation.expected_distance);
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

  if (o.json) {
    nlohmann::ordered_json out;
    out["environment"] = o.environment;
    out["profile"] = o.profile;
    out["from"] = o.from;
    out["to"] = o.to;
    if (o.human)
      out["human"] = {
          {"node", *o.human}, {"predicted_path", human_path.nodes}, {"heated_edges", heat.heated_edges().size()}};
    out["distance_path"] = candidate_json(plan.distance);
    out["probability_path"] = candidate_json(plan.probability);
    if (plan.optimal) {
      out["optimal_path"] = candidate_json(*plan.optimal);
      out["optimal_path"]["policy_value"] = plan.optimal_value;
    }
    out["selected"] = std::string(planner::selection_name(plan.selected));
    out["selected_nodes"] = plan.chosen().path.nodes;
    fmt::print("{}\n", out.dump(2));
    return 0;
  }
  fmt::print("{} -> {} on {} (profile {}{})\n", o.from, o.to, env.name(), o.profile,
             o.human ? fmt::format("; human at {} predicted {}", *o.human, fmt::join(human_path.nodes, " ")) : "");
  fmt::print("{}", describe("distance", plan.distance));
  fmt::print("{}", describe("probability", plan.probability));
  if (plan.optimal) fmt::print("{}", describe("optimal", *plan.optimal));
  fmt::print("  selected     {} ({})\n", planner::selection_name(plan.selected),
             fmt::join(plan.chosen().path.nodes, " "));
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
