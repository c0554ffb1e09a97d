// The CLI's shared helpers: the environment, --profile, JSON numbers and node checks.
#include "common.hpp"

#include <fmt/core.h>

#include <cmath>
#include <stdexcept>

namespace carepath::cli {

core::LoadedEnvironment load_environment(const std::string& file) {
  core::LoadedEnvironment loaded = core::read_environment(file);
  for (const auto& w : loaded.warnings) fmt::print(stderr, "{}\n", w);
  return loaded;
}

void add_profile_option(CLI::App& sub, std::string& profile, const std::string& description) {
  sub.add_option("--profile", profile, description)->check(CLI::IsMember({"paper", "york2022"}));
}

planner::Profile profile_option(const std::string& profile) {
  const auto parsed = planner::parse_profile(profile);
  if (!parsed) throw std::invalid_argument(fmt::format("--profile {}: not paper or york2022", profile));
  return *parsed;
}

nlohmann::ordered_json json_number(double v) {
  if (std::isinf(v)) return v > 0 ? "Infinity" : "-Infinity";
  if (std::isnan(v)) return "NaN";
  return v;
}

void require_node(const core::Environment& env, const std::string& file, const char* option,
                  std::optional<core::NodeId> id) {
  if (id && !env.has_node(*id)) {
    throw std::invalid_argument(
        fmt::format("{} {}: no such node in {} (nodes 1..{})", option, *id, file, env.node_count()));
  }
}

}  // namespace carepath::cli
