// Helpers shared by the CLI's subcommands: JSON numbers and node-option checks.
// Each subcommand prints its own output; these only keep the conventions in one place.
#pragma once

#include <carepath/core/environment.hpp>

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace carepath::cli {

/// A double for JSON: infinities and NaN as the strings "Infinity", "-Infinity", "NaN" (JSON has no such numbers).
nlohmann::ordered_json json_number(double v);

/// Throws std::invalid_argument "OPTION ID: no such node in FILE (nodes 1..N)" when `id` is given but not a node.
void require_node(const core::Environment& environment, const std::string& file, const char* option,
                  std::optional<core::NodeId> id);

}  // namespace carepath::cli
