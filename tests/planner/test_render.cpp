// Rendering: one line per edge, one dashed polyline per heated move, a legend entry per risk level, and a
// finite, distance-respecting layout for homes without positions.
#include <carepath/core/environment_io.hpp>
#include <carepath/planner/heat_map.hpp>
#include <carepath/planner/render.hpp>

#include <gtest/gtest.h>

#include <algorithm>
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
  // The bungalow's edges use 7 of its 9 levels (L and H appear on none): the legend lists those 7.
  std::size_t used = 0;
  for (std::size_t r = 0; r < env.risk_levels().size(); ++r) {
    bool in_use = false;
    for (const auto& e : env.edges()) in_use = in_use || e.risk == r;
    const std::string entry = ">" + env.risk_levels()[r].name + " (";
    EXPECT_EQ(svg.find(entry) != std::string::npos, in_use) << entry;
    used += in_use ? 1 : 0;
  }
  EXPECT_EQ(used, 7u);
  EXPECT_EQ(count(svg, "<line x1="), env.edge_count() + used + 4);  // edges + legend lines
  EXPECT_EQ(count(svg, "stroke-dasharray=\"6 4\" marker-mid"), heat.heated_edges().size());
  EXPECT_NE(svg.find("human (15)"), std::string::npos);
  // The predicted human path is drawn after (above) every heated move.
  EXPECT_GT(svg.find("stroke=\"#cc79a7\" stroke-width=\"6\""), svg.rfind("marker-mid"));
  // 11 is on the robot's path and on the human's: a conflict, marked and listed.
  EXPECT_EQ(planner::conflict_nodes(o), (std::vector<core::NodeId>{11}));
  EXPECT_NE(svg.find("conflict: robot meets human (11)"), std::string::npos);
}

TEST(Render, EachLevelInUseHasItsOwnColour) {
  for (const char* file : {"bungalow.json", "csi_cobot.json", "living_area.json"}) {
    const auto env =
        core::read_environment(std::string(CAREPATH_SOURCE_DIR) + "/examples/environments/" + file).environment;
    const auto colours = planner::risk_level_colours(env);
    std::vector<std::string> in_use;
    for (std::size_t r = 0; r < colours.size(); ++r) {
      bool used = false;
      for (const auto& e : env.edges()) used = used || e.risk == r;
      EXPECT_EQ(colours[r].empty(), !used) << file << " level " << env.risk_levels()[r].name;
      if (used) in_use.push_back(colours[r]);
    }
    std::sort(in_use.begin(), in_use.end());
    EXPECT_EQ(std::unique(in_use.begin(), in_use.end()), in_use.end()) << file << ": two levels share a colour";
  }
}

TEST(Render, PanelsSideBySide) {
  const auto env =
      core::read_environment(std::string(CAREPATH_SOURCE_DIR) + "/examples/environments/bungalow.json").environment;
  planner::RenderOptions a, b;
  a.title = "(a) first";
  b.title = "(b) second";
  a.start = b.start = 25;
  a.goal = b.goal = 17;
  const std::string one = planner::render_svg(env, a);
  const std::string two = planner::render_panels_svg(env, {a, b});
  EXPECT_EQ(count(two, "<g transform=\"translate("), 2u);
  EXPECT_NE(two.find("(a) first"), std::string::npos);
  EXPECT_NE(two.find("(b) second"), std::string::npos);
  EXPECT_EQ(count(two, "robot's start (25)"), 2u);
  EXPECT_EQ(count(one, "robot's goal (17)"), 1u);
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
