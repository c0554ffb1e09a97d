// A summary of an environment for `carepath info`: counts, risk-level histogram, degrees, connectivity.
// Pure data, computed from core::Environment; the CLI prints it as text or JSON.
#pragma once

#include <carepath/core/environment.hpp>

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace carepath::planner {

struct EnvironmentSummary {
  std::string name;
  std::size_t nodes = 0;
  std::size_t edges = 0;           ///< as listed in the file (unordered pairs when undirected)
  std::size_t directed_edges = 0;  ///< directed records (moves)
  bool directed = false;
  std::vector<std::pair<std::string, std::size_t>> risk_histogram;  ///< level name -> edges, in level order
  std::size_t min_degree = 0;
  std::size_t max_degree = 0;
  std::size_t components = 0;
  bool connected = false;
  bool has_positions = false;
  std::vector<core::NodeId> safe_nodes;
  std::vector<std::string> missions;
};

[[nodiscard]] EnvironmentSummary summarize(const core::Environment& environment);

}  // namespace carepath::planner
