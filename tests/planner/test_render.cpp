// Rendering: one line per edge, one dashed polyline per heated move, a legend entry per risk level, and a
// finite, distance-respecting layout for homes without positions.
#include <carepath/core/environment_io.hpp>
#include <carepath/planner/heat_map.hpp>
#include <carepath/planner/render.hpp>

#include <gtest/gtest.h>

#include <cmath>

using namespace carepath;

namespace {
std::size_t count(const std::string& haystack, const std::string& needle) {
  std::size_t n = 0;
  for (auto at = haystack.find(needle); at != std::string::npos; at = haystack.find(needle, at + 1)) ++n;
  return n;
}
}  // namespace

TEST(Render, DrawsEveryEdgeHeatedMoveAndLevel) {
  const auto env =
      core::read_environment(std::string(CAREPATH_SOURCE_DIR) + "/examples/environments/bungalow.json").environment;
  core::HeatOverlay heat(env);
  const std::vector<core::NodeId> human{15, 11, 8, 4, 6};
  planner::apply_heat(env, human, 15, planner::heat_options(planner::Profile::kPaper), heat);
  planner::RenderOptions o;
  o.heat = &heat;
  o.human = 15;
  o.human_path = human;
  o.paths.push_back({{25, 10, 11, 14, 17}, "distance", "#1565c0"});
  const std::string svg = planner::render_svg(env, o);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_EQ(count(svg, "<line x1=") - 0, env.edge_count() + env.risk_levels().size() + 4);  // edges + legend lines
  EXPECT_EQ(count(svg, "stroke-dasharray=\"6 4\" marker-mid"), heat.heated_edges().size());
  for (const auto& level : env.risk_levels()) EXPECT_NE(svg.find(">" + level.name + " ("), std::string::npos);
  EXPECT_NE(svg.find("human (15)"), std::string::npos);
}

TEST(Render, LayoutWithoutPositionsFollowsTheDistances) {
  // A path 1-2-3-4 with distances 1, 2, 3: laid out, consecutive gaps keep their ratios.
  core::EnvironmentBuilder b;
  b.add_risk_level_from_success("L", 0.99);
  for (core::NodeId v = 1; v <= 4; ++v) b.add_node(v);
  b.add_edge(1, 2, 1.0, "L").add_edge(2, 3, 2.0, "L").add_edge(3, 4, 3.0, "L");
  const auto env = b.build();
  const auto pos = planner::layout(env);
  auto gap = [&](core::NodeId a, core::NodeId c) { return std::hypot(pos[a].x - pos[c].x, pos[a].y - pos[c].y); };
  for (core::NodeId v = 1; v <= 4; ++v) EXPECT_TRUE(std::isfinite(pos[v].x) && std::isfinite(pos[v].y));
  EXPECT_NEAR(gap(1, 2), 1.0, 0.05);
  EXPECT_NEAR(gap(2, 3), 2.0, 0.05);
  EXPECT_NEAR(gap(1, 4), 6.0, 0.1);
  EXPECT_FALSE(planner::render_svg(env, {}).empty());
}
