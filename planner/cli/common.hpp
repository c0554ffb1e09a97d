// Helpers shared by the CLI's subcommands: loading the environment, the --profile option, JSON numbers and
// node-option checks.
// Each subcommand prints its own output; these only keep the conventions in one place.
#pragma once

#include <carepath/core/environment.hpp>
#include <carepath/core/environment_io.hpp>
#include <carepath/mdp/explicit_io.hpp>
#include <carepath/planner/profile.hpp>

#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace carepath::cli {

/// Reads an environment file and prints its warnings to stderr; throws what core::read_environment throws.
[[nodiscard]] core::LoadedEnvironment load_environment(const std::string& file);

/// Adds --profile (paper or york2022, checked) to a subcommand.
void add_profile_option(CLI::App& sub, std::string& profile,
                        const std::string& description = "paper (default) or york2022");

/// The --profile value as a Profile; throws std::invalid_argument naming the option when it is neither.
[[nodiscard]] planner::Profile profile_option(const std::string& profile);

/// A double for JSON: infinities and NaN as the strings "Infinity", "-Infinity", "NaN" (JSON has no such numbers).
nlohmann::ordered_json json_number(double v);

/// A check for options read as numbers: the text is a finite decimal number (CLI11's own range checks let
/// "nan" through, and --epsilon nan ran every iteration to the cap).
[[nodiscard]] CLI::Validator finite_number();
/// A finite number above 0, with a short message ("'0' is not a number above 0"; CLI11's PositiveNumber prints
/// the range up to DBL_MAX in 309 digits).
[[nodiscard]] CLI::Validator positive_number();
/// A check for counts, ids and seeds: the text is digits only (CLI11 reads "-5" into an unsigned option as
/// 2^64 - 5, and --episodes -1 sized a campaign by it).
[[nodiscard]] CLI::Validator whole_number();

/// Throws std::invalid_argument "OPTION ID: no such node in FILE (nodes 1..N)" when `id` is given but not a node.
void require_node(const core::Environment& environment, const std::string& file, const char* option,
                  std::optional<core::NodeId> id);

/// Throws std::invalid_argument naming OPTION when `path` is empty, holds an unknown node or two consecutive
/// nodes without an edge ("--path: no edge 25 -> 17 in FILE ...").
void require_walk(const core::Environment& environment, const std::string& file, const char* option,
                  const std::vector<core::NodeId>& path);

/// The PRISM explicit files a command's --tra, --lab, --sta, --srew and --trew options name (check, convert).
template <class Options>
[[nodiscard]] mdp::PrismExplicitFiles explicit_files(const Options& o) {
  mdp::PrismExplicitFiles files;
  files.tra = o.tra;
  files.lab = o.lab;
  files.sta = o.sta;
  files.srew.assign(o.srew.begin(), o.srew.end());
  files.trew.assign(o.trew.begin(), o.trew.end());
  return files;
}

}  // namespace carepath::cli
