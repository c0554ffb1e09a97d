// Generated homes of any size for scaling studies (issue 21): grid-like floors and corridor-and-rooms layouts,
// seeded, with the paper's nine risk levels drawn with the bungalow's frequencies of use.
#pragma once

#include <carepath/core/environment.hpp>

#include <cstdint>
#include <string_view>

namespace carepath::core {

enum class HomeLayout : std::uint8_t {
  /// A near-square grid of rooms' floor cells (row by row, N nodes exactly), moves to the 4 neighbours; a seeded
  /// random spanning tree is always kept and each other move with probability 0.85, so some walls block.
  kGrid,
  /// A corridor with a 3 x 3 room on every corridor node, alternately above and below it, one door each (a room's
  /// middle bottom or top cell to its corridor node); the last room may be partial so there are N nodes exactly.
  kCorridorRooms,
};
[[nodiscard]] std::string_view home_layout_name(HomeLayout layout) noexcept;

struct HomeOptions {
  HomeLayout layout = HomeLayout::kGrid;
  std::uint32_t nodes = 100;  ///< 4 ..= kMaxNodeId
  std::uint64_t seed = 1;
};

/// A connected home of exactly options.nodes nodes with positions (metres), distances drawn per move within ±50%
/// of the spacing (1 m between cells, 3 m between corridor nodes, 1.5 m through a door), the paper's nine risk levels
/// (L 0.999 .. VH 0.92, Pr = 1 - Ps, Pf = 0) drawn per move with the bungalow's frequencies (ML 16, MH 14, HL 11, HM
/// 11, M 3, HH 3, VH 2 of 60), safe nodes (grid: the four corners and every 50th node; corridor: each room's far
/// corner) and one mission "generated" of 7 distinct random tasks and a random end. Deterministic in (layout, nodes,
/// seed). Throws std::invalid_argument for fewer than 4 nodes or more than kMaxNodeId.
[[nodiscard]] Environment generate_home(const HomeOptions& options);

}  // namespace carepath::core
