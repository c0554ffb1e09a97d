// `carepath info ENV.json [--json]`: what is in an environment file.
#include "commands.hpp"
#include "common.hpp"

#include <carepath/core/environment_io.hpp>
#include <carepath/planner/summary.hpp>

#include <fmt/core.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <memory>
#include <string>

namespace carepath::cli {
namespace {

struct InfoOptions {
  std::string environment;
  bool json = false;
};

int run_info(const InfoOptions& options) {
  const auto loaded = load_environment(options.environment);
  const auto s = planner::summarize(loaded.environment);
  if (options.json) {
    nlohmann::ordered_json histogram = nlohmann::ordered_json::object();
    for (const auto& [level, count] : s.risk_histogram) histogram[level] = count;
    nlohmann::ordered_json out{{"file", options.environment},
                               {"name", s.name},
                               {"nodes", s.nodes},
                               {"edges", s.edges},
                               {"directed_edges", s.directed_edges},
                               {"directed", s.directed},
                               {"risk_histogram", histogram},
                               {"degree", {{"min", s.min_degree}, {"max", s.max_degree}}},
                               {"components", s.components},
                               {"connected", s.connected},
                               {"positions", s.has_positions},
                               {"safe_nodes", s.safe_nodes},
                               {"missions", s.missions},
                               {"warnings", loaded.warnings}};
    fmt::print("{}\n", out.dump(2));
    return 0;
  }
  fmt::print("{}: {} nodes, {} edges ({} moves), {}\n", s.name.empty() ? options.environment : s.name, s.nodes, s.edges,
             s.directed_edges, s.directed ? "directed" : "undirected");
  std::string histogram;
  for (const auto& [level, count] : s.risk_histogram) {
    histogram += fmt::format("{}{}={}", histogram.empty() ? "" : " ", level, count);
  }
  fmt::print("  risk levels:  {}\n", histogram);
  fmt::print("  degree:       {}..{}\n", s.min_degree, s.max_degree);
  fmt::print("  connected:    {} ({} component{})\n", s.connected ? "yes" : "no", s.components,
             s.components == 1 ? "" : "s");
  fmt::print("  positions:    {}\n", s.has_positions ? "yes" : "no");
  fmt::print("  safe nodes:   {}\n", s.safe_nodes.empty() ? "none" : fmt::format("{}", fmt::join(s.safe_nodes, " ")));
  fmt::print("  missions:     {}\n", s.missions.empty() ? "none" : fmt::format("{}", fmt::join(s.missions, ", ")));
  return 0;
}

}  // namespace

Command register_info(CLI::App& app) {
  auto options = std::make_shared<InfoOptions>();
  auto* sub = app.add_subcommand("info", "Summarise an environment file: nodes, edges, risk levels, connectivity");
  sub->add_option("environment", options->environment, "Environment JSON file (york-env/1)")->required();
  sub->add_flag("--json", options->json, "Machine-readable output");
  return {sub, [options] { return run_info(*options); }};
}

}  // namespace carepath::cli
