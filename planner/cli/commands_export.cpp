// `carepath export-prism ENV --path 25,10,11,14,17 -o model.prism`: the validation model as PRISM text.
#include "commands.hpp"
#include "common.hpp"

#include <carepath/core/environment_io.hpp>
#include <carepath/planner/heat_map.hpp>
#include <carepath/planner/prism_export.hpp>

#include <fmt/core.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <memory>
#include <optional>
#include <sstream>

namespace carepath::cli {
namespace {

struct ExportOptions {
  std::string environment, output;
  std::vector<core::NodeId> path;
  std::optional<core::NodeId> human, human_to;
  std::string profile = "paper";
  bool json = false;
};

int run_export(const ExportOptions& o) {
  const auto loaded = load_environment(o.environment);
  const core::Environment& env = loaded.environment;
  require_walk(env, o.environment, "--path", o.path);
  core::HeatOverlay heat(env);
  const core::HeatOverlay* map = nullptr;
  std::string comment = fmt::format("policy path: {}", fmt::join(o.path, " -> "));
  if (o.human) {
    require_node(env, o.environment, "--human", o.human);
    require_node(env, o.environment, "--human-to", o.human_to);
    planner::HumanModel human_model(env);
    const planner::Path& human = planner::heat_from_human(env, human_model, *o.human, o.human_to,
                                                          planner::heat_options(profile_option(o.profile)), heat);
    map = &heat;
    comment += fmt::format("; heat map of a human at {} predicted {}", *o.human, fmt::join(human.nodes, " "));
  }
  std::ostringstream text;
  planner::write_prism_model(text, env, map, o.path.front(), o.path.back(), planner::policy_from_path(env, o.path),
                             comment);
  const bool to_stdout = o.output.empty() || o.output == "-";
  if (!to_stdout) core::write_file_atomically(o.output, text.str());
  if (o.json) {
    nlohmann::ordered_json out{{"environment", o.environment},  {"path", o.path},
                               {"start", o.path.front()},       {"final", o.path.back()},
                               {"heated", o.human.has_value()}, {"property", "Pmax=? [ F (end & s=final) ]"}};
    if (to_stdout)
      out["model"] = text.str();
    else
      out["file"] = o.output;
    fmt::print("{}\n", out.dump(2));
  } else if (to_stdout) {
    fmt::print("{}", text.str());
  } else {
    fmt::print(stderr, "wrote {} (check with: prism {} -pctl 'Pmax=? [F (end & s=final)]')\n", o.output, o.output);
  }
  return 0;
}

}  // namespace

Command register_export(CLI::App& app) {
  auto o = std::make_shared<ExportOptions>();
  auto* sub = app.add_subcommand("export-prism",
                                 "Write a path's validation model as PRISM-language text (the original's shape)");
  sub->add_option("environment", o->environment, "Environment JSON file")->required();
  sub->add_option("--path", o->path, "The path, e.g. 25,10,11,14,17")->delimiter(',')->required();
  sub->add_option("-o,--output", o->output, "Output file (written atomically; default or '-': stdout)");
  sub->add_option("--human", o->human, "Human's node: export the heated map's triples");
  sub->add_option("--human-to", o->human_to, "Human's goal");
  add_profile_option(*sub, o->profile, "Heat-map rules: paper (default) or york2022");
  sub->add_flag("--json", o->json, "Machine-readable summary (with the model text when writing to stdout)");
  return {sub, [o] { return run_export(*o); }};
}

}  // namespace carepath::cli
