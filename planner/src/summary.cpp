// summarize(): one pass over the environment's edges and nodes.
#include <carepath/planner/summary.hpp>

#include <algorithm>

namespace carepath::planner {

EnvironmentSummary summarize(const core::Environment& env) {
  EnvironmentSummary s;
  s.name = env.name();
  s.nodes = env.node_count();
  s.edges = env.edge_count();
  s.directed_edges = env.directed_edge_count();
  s.directed = env.directed();
  std::vector<std::size_t> per_level(env.risk_levels().size(), 0);
  for (const auto& e : env.edges()) {
    if (env.directed() || e.from < e.to) ++per_level[e.risk];
  }
  for (std::size_t i = 0; i < per_level.size(); ++i)
    s.risk_histogram.emplace_back(env.risk_levels()[i].name, per_level[i]);
  s.min_degree = env.node_count() == 0 ? 0 : env.degree(1);
  for (core::NodeId u = 1; u <= env.node_count(); ++u) {
    s.min_degree = std::min(s.min_degree, env.degree(u));
    s.max_degree = std::max(s.max_degree, env.degree(u));
  }
  s.components = env.connected_component_count();
  s.connected = s.components == 1;
  s.has_positions = env.has_positions();
  s.safe_nodes.assign(env.safe_nodes().begin(), env.safe_nodes().end());
  for (const auto& m : env.missions()) s.missions.push_back(m.name);
  return s;
}

}  // namespace carepath::planner
