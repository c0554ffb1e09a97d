// JSON numbers and node checks for the CLI.
#include "common.hpp"

#include <fmt/core.h>

#include <cmath>
#include <stdexcept>

namespace carepath::cli {

nlohmann::ordered_json json_number(double v) {
  if (std::isinf(v)) return v > 0 ? "Infinity" : "-Infinity";
  if (std::isnan(v)) return "NaN";
  return v;
}

void require_node(const core::Environment& env, const std::string& file, const char* option,
                  std::optional<core::NodeId> id) {
  if (id && !env.has_node(*id)) {
    throw std::invalid_argument(fmt::format("{} {}: no such node in {} (nodes 1..{})", option, *id, file, env.node_count()));
  }
}

}  // namespace carepath::cli
