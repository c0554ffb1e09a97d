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
  double touch_scale = 0.90;
  bool panels = false;
  bool json = false;
};

constexpr const char* kDistanceColour = "#0072b2";     // Okabe–Ito blue
constexpr const char* kProbabilityColour = "#d55e00";  // Okabe–Ito vermillion

/// Algorithm 1's two paths from --from to --to on `heat` (or the base map) as the panel's paths.
void add_plan(const core::Environment& env, const RenderCliOptions& o, planner::Profile profile,
              const core::HeatOverlay* heat, planner::RenderOptions& r) {
  planner::Planner planner(env, {planner::profile_rules(profile)});
  const auto& plan = planner.plan(*o.from, *o.to, heat);
  auto label = [](const char* name, const planner::Candidate& c, bool selected) {
    return fmt::format("{}{}: P = {:.4f}, {:.1f} m", name, selected ? " (selected)" : "",
                       c.validation.success_probability, c.path.length);
  };
  if (plan.distance.path.found)
    r.paths.push_back({plan.distance.path.nodes,
                       label("distance", plan.distance, plan.selected == planner::Selection::kDistance),
                       kDistanceColour});
  if (plan.probability.path.found)
    r.paths.push_back({plan.probability.path.nodes,
                       label("probability", plan.probability, plan.selected == planner::Selection::kProbability),
                       kProbabilityColour});
  r.start = o.from;
  r.goal = o.to;
}

int run_render(const RenderCliOptions& o) {
  const auto loaded = load_environment(o.environment);
  const core::Environment& env = loaded.environment;
  require_node(env, o.environment, "--from", o.from);
  require_node(env, o.environment, "--to", o.to);
  require_node(env, o.environment, "--human", o.human);
  require_node(env, o.environment, "--human-to", o.human_to);
  if (!o.path.empty()) require_walk(env, o.environment, "--path", o.path);
  if (o.from.has_value() != o.to.has_value()) throw std::invalid_argument("--from and --to go together");
  if (o.human_to && !o.human) throw std::invalid_argument("--human-to needs --human");
  if (o.panels && (!o.from || !o.human))
    throw std::invalid_argument(
        "--panels draws the plan before and after the human's heat: give --from, --to and --human");
  const auto profile = profile_option(o.profile);

  planner::RenderOptions r;
  r.title = env.name();
  core::HeatOverlay heat(env);
  planner::HumanModel human_model(env);
  std::vector<core::NodeId> human_path;
  if (o.human) {
    planner::HeatOptions h = planner::heat_options(profile);
    h.touch_scale = o.touch_scale;
    human_path = planner::heat_from_human(env, human_model, *o.human, o.human_to, h, heat).nodes;
    r.heat = &heat;
    r.human = o.human;
    r.human_path = human_path;
    r.title += fmt::format(" — human at {} heading for {}", *o.human, human_path.back());
  }
  if (!o.path.empty()) {
    r.paths.push_back({o.path, fmt::format("path {}", fmt::join(o.path, " ")), kDistanceColour});
    r.start = o.path.front();
    r.goal = o.path.back();
  }
  std::vector<planner::RenderOptions> panels;
  if (o.panels) {
    // The paper's Figure 3: (a) the paths planned without the human, which its predicted path crosses
    // (conflicts marked); (b) the plan on the heated map.
    planner::RenderOptions before = r;
    before.heat = nullptr;
    before.title = fmt::format("(a) conflicted paths: {} -> {}, base map", *o.from, *o.to);
    add_plan(env, o, profile, nullptr, before);
    planner::RenderOptions after = r;
    after.title = fmt::format("(b) updated path: heated by the human at {}", *o.human);
    add_plan(env, o, profile, &heat, after);
    panels = {before, after};
  } else if (o.from) {
    add_plan(env, o, profile, r.heat, r);
    r.title += fmt::format(" — robot {} -> {} ({} profile)", *o.from, *o.to, o.profile);
  }
  const std::string svg = o.panels ? planner::render_panels_svg(env, panels) : planner::render_svg(env, r);
  const bool to_stdout = o.output.empty() || o.output == "-";
  if (!to_stdout) core::write_file_atomically(o.output, svg);
  if (o.json) {
    nlohmann::ordered_json out{{"environment", o.environment}, {"positions", env.has_positions() ? "file" : "layout"}};
    nlohmann::ordered_json panel_list = nlohmann::ordered_json::array();
    for (const planner::RenderOptions& p : o.panels ? panels : std::vector<planner::RenderOptions>{r}) {
      nlohmann::ordered_json paths = nlohmann::ordered_json::array();
      for (const auto& q : p.paths) paths.push_back({{"label", q.label}, {"nodes", q.nodes}, {"colour", q.colour}});
      panel_list.push_back({{"title", p.title},
                            {"paths", paths},
                            {"conflict_nodes", planner::conflict_nodes(p)},
                            {"heated_edges", p.heat != nullptr ? p.heat->heated_edges().size() : 0}});
    }
    out["panels"] = panel_list;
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
  sub->add_option("--touch-scale", o->touch_scale, "Heat factor of edges touching the human's path (default 0.90)")
      ->check(finite_number())
      ->check(CLI::Range(0.0, 1.0));
  sub->add_flag("--panels", o->panels,
                "Two panels as the paper's Figure 3: (a) the paths on the base map, conflicts with the human's "
                "predicted path marked; (b) the plan on the heated map (needs --from, --to, --human)");
  sub->add_flag("--json", o->json, "Machine-readable summary (with the SVG text when writing to stdout)");
  return {sub, [o] { return run_render(*o); }};
}

}  // namespace carepath::cli
