// Generated homes (issue 21's scaling study): exactly N nodes, connected, deterministic in the seed, the
// paper's nine levels only, safe nodes and a valid mission; a file round trip keeps them.
#include <carepath/core/environment_io.hpp>
#include <carepath/core/home_generator.hpp>

#include <gtest/gtest.h>

#include <set>

using namespace carepath::core;

TEST(HomeGenerator, EveryLayoutAndSizeIsAConnectedHomeOfExactlyNNodes) {
  const std::set<std::string> paper_levels{"L", "ML", "M", "MH", "HL", "HM", "H", "HH", "VH"};
  for (HomeLayout layout : {HomeLayout::kGrid, HomeLayout::kCorridorRooms}) {
    for (std::uint32_t n : {4u, 5u, 17u, 100u, 1000u, 10000u}) {
      SCOPED_TRACE(std::string(home_layout_name(layout)) + " " + std::to_string(n));
      const Environment env = generate_home(HomeOptions{layout, n, 3});
      EXPECT_EQ(env.node_count(), n);
      EXPECT_EQ(env.connected_component_count(), 1u);
      EXPECT_TRUE(env.has_positions());
      EXPECT_FALSE(env.safe_nodes().empty());
      for (const auto& e : env.edges()) {
        EXPECT_TRUE(paper_levels.count(env.risk_levels()[e.risk].name)) << env.risk_levels()[e.risk].name;
        EXPECT_GE(e.distance, 0.5);
        EXPECT_DOUBLE_EQ(e.outcome.fail, 0.0);  // Pf = 0, Pr = 1 - Ps: the original's rule
      }
      const Mission* m = env.find_mission("generated");
      ASSERT_NE(m, nullptr);
      EXPECT_EQ(m->unordered_tasks.size() + 1, std::min<std::size_t>(8, n));
      ASSERT_TRUE(m->end.has_value());
    }
  }
}

TEST(HomeGenerator, TheSeedDecidesEverything) {
  const Environment a = generate_home(HomeOptions{HomeLayout::kGrid, 400, 11});
  const Environment b = generate_home(HomeOptions{HomeLayout::kGrid, 400, 11});
  const Environment c = generate_home(HomeOptions{HomeLayout::kGrid, 400, 12});
  EXPECT_EQ(a, b);
  EXPECT_FALSE(a == c);
  // A written and read home is the same home.
  EXPECT_EQ(parse_environment(environment_to_json(a), "a.json").environment, a);
}

TEST(HomeGenerator, TheGridIsAGridAndTheRoomsHangOffTheCorridor) {
  // 10 x 10 grid: 180 possible moves, a spanning tree of 99 always kept.
  const Environment grid = generate_home(HomeOptions{HomeLayout::kGrid, 100, 1});
  EXPECT_GE(grid.edge_count(), 99u);
  EXPECT_LE(grid.edge_count(), 180u);
  for (const auto& e : grid.edges()) {
    const NodeId lo = std::min(e.from, e.to), hi = std::max(e.from, e.to);
    EXPECT_TRUE(hi - lo == 1 || hi - lo == 10) << lo << "-" << hi;
  }
  // 100 nodes: a corridor of 10 and 10 rooms of 9 cells, each with 12 inner moves and a door: 9 + 10 * 13.
  const Environment rooms = generate_home(HomeOptions{HomeLayout::kCorridorRooms, 100, 1});
  EXPECT_EQ(rooms.edge_count(), 9u + 10u * 13u);
  EXPECT_EQ(rooms.safe_nodes().size(), 10u);
}

TEST(HomeGenerator, RefusesTooFewNodes) {
  EXPECT_THROW((void)generate_home(HomeOptions{HomeLayout::kGrid, 3, 1}), std::invalid_argument);
}
