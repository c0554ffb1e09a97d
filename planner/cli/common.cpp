// The CLI's shared helpers: the environment, --profile, JSON numbers and node checks.
#include "common.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <charconv>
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

namespace {
/// The whole text as a finite double, or nothing.
std::optional<double> finite_value(const std::string& text) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc{} || ptr != end || !std::isfinite(v)) return std::nullopt;
  return v;
}
}  // namespace

CLI::Validator positive_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const std::optional<double> v = finite_value(text);
        if (!v) return "'" + text + "' is not a finite number";
        if (!(*v > 0.0)) return "'" + text + "' is not a number above 0";
        return {};
      },
      "NUMBER > 0");
}

CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        return finite_value(text) ? std::string() : "'" + text + "' is not a finite number";
      },
      "NUMBER");
}

CLI::Validator whole_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text.empty() || text.size() > 20 ||
            !std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; }))
          return "'" + text + "' is not a whole number (digits only, no sign)";
        return {};
      },
      "COUNT");
}

void require_node(const core::Environment& env, const std::string& file, const char* option,
                  std::optional<core::NodeId> id) {
  if (id && !env.has_node(*id)) {
    throw std::invalid_argument(
        fmt::format("{} {}: no such node in {} (nodes 1..{})", option, *id, file, env.node_count()));
  }
}

void require_walk(const core::Environment& env, const std::string& file, const char* option,
                  const std::vector<core::NodeId>& path) {
  if (path.empty()) throw std::invalid_argument(fmt::format("{}: give at least one node", option));
  for (core::NodeId v : path) require_node(env, file, option, v);
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    if (env.find_edge(path[i], path[i + 1]) == core::kNoEdge) {
      throw std::invalid_argument(fmt::format("{}: no edge {} -> {} in {} (a path must follow the graph's edges)",
                                              option, path[i], path[i + 1], file));
    }
  }
}

}  // namespace carepath::cli
