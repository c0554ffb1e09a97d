// `carepath render ENV -o map.svg [--path ...] [--from A --to B] [--human H --human-to T]`: a picture.
#include "commands.hpp"
#include "common.hpp"

#include <carepath/core/environment_io.hpp>
#include <carepath/planner/heat_map.hpp>
#include <carepath/planner/planner.hpp>
#include <carepath/planner/render.hpp>

#include <fmt/core.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <memory>
#include <optional>

namespace carepath::cli {
namespace {

struct RenderCliOptions {
  std::string environment, output;
  std::vector<core::NodeId> path;
  std::optional<core::NodeId> from, to, human, human_to;
  std::string profile = "paper";
  bool json = false;
};

int run_render(const RenderCliOptions& o) {
  const auto loaded = load_environment(o.environment);
  const core::Environment& env = loaded.environment;
  require_node(env, o.environment, "--from", o.from);
  require_node(env, o.environment, "--to", o.to);
  require_node(env, o.environment, "--human", o.human);
  require_node(env, o.environment, "--human-to", o.human_to);
  if (!o.path.empty()) require_walk(env, o.environment, "--path", o.path);
  if (o.from.has_value() != o.to.has_value()) throw std::invalid_argument("--from and --to go together");
  const auto profile = profile_option(o.profile);

  planner::RenderOptions r;
  r.title = env.name();
  core::HeatOverlay heat(env);
  planner::HumanModel human_model(env);
  if (o.human) {
    const planner::Path& human =
        planner::heat_from_human(env, human_model, *o.human, o.human_to, planner::heat_options(profile), heat);
    r.heat = &heat;
    r.human = o.human;
    r.human_path = human.nodes;
    r.title += fmt::format(" — human at {} heading for {}", *o.human, human.nodes.back());
  }
  if (!o.path.empty()) r.paths.push_back({o.path, fmt::format("path {}", fmt::join(o.path, " ")), "#1565c0"});
  if (o.from) {
    planner::Planner planner(env, {planner::profile_rules(profile)});
    const auto& plan = planner.plan(*o.from, *o.to, r.heat);
    auto label = [](const char* name, const planner::Candidate& c, bool selected) {
      return fmt::format("{}{}: P = {:.4f}", name, selected ? " (selected)" : "", c.validation.success_probability);
    };
    if (plan.distance.path.found)
      r.paths.push_back({plan.distance.path.nodes,
                         label("distance", plan.distance, plan.selected == planner::Selection::kDistance), "#1565c0"});
    if (plan.probability.path.found)
      r.paths.push_back({plan.probability.path.nodes,
                         label("probability", plan.probability, plan.selected == planner::Selection::kProbability),
                         "#6a1b9a"});
    r.title += fmt::format(" — robot {} -> {} ({} profile)", *o.from, *o.to, o.profile);
  }
  const std::string svg = planner::render_svg(env, r);
  const bool to_stdout = o.output.empty() || o.output == "-";
  if (!to_stdout) core::write_file_atomically(o.output, svg);
  if (o.json) {
    nlohmann::ordered_json out{
        {"environment", o.environment}, {"title", r.title}, {"positions", env.has_positions() ? "file" : "layout"}};
    nlohmann::ordered_json paths = nlohmann::ordered_json::array();
    for (const auto& p : r.paths) paths.push_back({{"label", p.label}, {"nodes", p.nodes}, {"colour", p.colour}});
    out["paths"] = paths;
    out["heated_edges"] = r.heat != nullptr ? r.heat->heated_edges().size() : 0;
    if (to_stdout)
      out["svg"] = svg;
    else
      out["file"] = o.output;
    fmt::print("{}\n", out.dump(2));
  } else if (to_stdout) {
    fmt::print("{}", svg);
  } else {
    fmt::print(stderr, "wrote {}\n", o.output);
  }
  return 0;
}

}  // namespace

Command register_render(CLI::App& app) {
  auto o = std::make_shared<RenderCliOptions>();
  auto* sub =
      app.add_subcommand("render", "Draw the home as SVG: risk levels, paths, the human, heated and blocked moves");
  sub->add_option("environment", o->environment, "Environment JSON file")->required();
  sub->add_option("-o,--output", o->output, "SVG file (written atomically; default or '-': stdout)");
  sub->add_option("--path", o->path, "A path to draw, e.g. 25,10,11,14,17")->delimiter(',');
  sub->add_option("--from", o->from, "Plan from this node (draws both of Algorithm 1's paths)");
  sub->add_option("--to", o->to, "... to this node");
  sub->add_option("--human", o->human, "Human's node (draws the heat map)");
  sub->add_option("--human-to", o->human_to, "Human's goal");
  add_profile_option(*sub, o->profile, "paper (default) or york2022");
  sub->add_flag("--json", o->json, "Machine-readable summary (with the SVG text when writing to stdout)");
  return {sub, [o] { return run_render(*o); }};
}

}  // namespace carepath::cli
