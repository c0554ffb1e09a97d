// generate_home (home_generator.hpp): a splitmix64 stream (core knows no simulation streams), union-find for the
// grid's spanning tree.
#include <carepath/core/home_generator.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace carepath::core {
namespace {

/// splitmix64 (Steele, Lea, Flood 2014): a small, well-mixed stream; uniform doubles from its top 53 bits.
class SplitMix {
 public:
  explicit SplitMix(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  std::size_t index(std::size_t n) {
    return std::min(n - 1, static_cast<std::size_t>(uniform() * static_cast<double>(n)));
  }

 private:
  std::uint64_t state_;
};

struct Level {
  const char* name;
  double success;
  int weight;  // the bungalow's edges at this level (of 60)
};
constexpr std::array<Level, 9> kLevels{{{"L", 0.999, 0},
                                        {"ML", 0.995, 16},
                                        {"M", 0.99, 3},
                                        {"MH", 0.985, 14},
                                        {"HL", 0.975, 11},
                                        {"HM", 0.97, 11},
                                        {"H", 0.95, 0},
                                        {"HH", 0.93, 3},
                                        {"VH", 0.92, 2}}};

const char* draw_level(SplitMix& random) {
  const int total = 60;
  int pick = static_cast<int>(random.index(total));
  for (const Level& l : kLevels) {
    if (pick < l.weight) return l.name;
    pick -= l.weight;
  }
  return kLevels[1].name;
}

struct Move {
  NodeId from, to;
  double distance;
};

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), std::size_t{0}); }
  std::size_t find(std::size_t v) {
    while (parent_[v] != v) v = parent_[v] = parent_[parent_[v]];
    return v;
  }
  bool unite(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    parent_[a] = b;
    return true;
  }

 private:
  std::vector<std::size_t> parent_;
};

}  // namespace

std::string_view home_layout_name(HomeLayout layout) noexcept {
  return layout == HomeLayout::kGrid ? "grid" : "corridor-rooms";
}

Environment generate_home(const HomeOptions& o) {
  if (o.nodes < 4 || o.nodes > kMaxNodeId) {
    throw std::invalid_argument("a generated home has 4.." + std::to_string(kMaxNodeId) + " nodes, not " +
                                std::to_string(o.nodes));
  }
  SplitMix random(o.seed * 0x100000001b3ULL + static_cast<std::uint64_t>(o.layout) + 1);
  const NodeId n = o.nodes;
  std::vector<Position> position(n + 1);
  std::vector<Move> moves;
  std::vector<NodeId> safe;
  auto jitter = [&](double base) { return std::round((base * (0.5 + random.uniform())) * 100.0) / 100.0; };
  if (o.layout == HomeLayout::kGrid) {
    const auto width = static_cast<NodeId>(std::ceil(std::sqrt(static_cast<double>(n))));
    auto id = [&](NodeId row, NodeId col) { return row * width + col + 1; };
    std::vector<Move> candidates;
    for (NodeId v = 1; v <= n; ++v) {
      const NodeId row = (v - 1) / width, col = (v - 1) % width;
      position[v] = Position{static_cast<double>(col), static_cast<double>(row)};
      if (col + 1 < width && id(row, col + 1) <= n) candidates.push_back(Move{v, id(row, col + 1), jitter(1.0)});
      if (id(row + 1, col) <= n) candidates.push_back(Move{v, id(row + 1, col), jitter(1.0)});
    }
    // A random spanning tree (Kruskal over shuffled moves) keeps the home connected; the rest stay with p 0.85.
    for (std::size_t i = candidates.size(); i > 1; --i) std::swap(candidates[i - 1], candidates[random.index(i)]);
    UnionFind components(n + 1);
    for (const Move& m : candidates) {
      if (components.unite(m.from, m.to) || random.uniform() < 0.85) moves.push_back(m);
    }
    const NodeId last_row_start = ((n - 1) / width) * width + 1;
    for (NodeId v : {NodeId{1}, std::min(width, n), last_row_start, n}) {
      if (std::find(safe.begin(), safe.end(), v) == safe.end()) safe.push_back(v);
    }
    for (NodeId v = 50; v <= n; v += 50) {
      if (std::find(safe.begin(), safe.end(), v) == safe.end()) safe.push_back(v);
    }
  } else {
    // Corridor nodes first (ids 1..C), then each corridor node's room of up to 9 cells.
    const NodeId corridor = std::max<NodeId>(1, (n + 9) / 10);
    for (NodeId c = 1; c <= corridor; ++c) {
      position[c] = Position{3.0 * static_cast<double>(c - 1), 0.0};
      if (c > 1) moves.push_back(Move{c - 1, c, jitter(3.0)});
    }
    NodeId next = corridor + 1;
    for (NodeId c = 1; c <= corridor && next <= n; ++c) {
      const double side = c % 2 == 1 ? 1.0 : -1.0;  // above, then below
      const NodeId first = next;
      std::array<NodeId, 9> cell{};
      for (NodeId k = 0; k < 9 && next <= n; ++k, ++next) {
        cell[k] = next;
        const double x = position[c].x - 1.0 + static_cast<double>(k % 3);
        const double y = side * (1.5 + static_cast<double>(k / 3));
        position[next] = Position{x, y};
        if (k % 3 != 0) moves.push_back(Move{cell[k - 1], next, jitter(1.0)});
        if (k >= 3) moves.push_back(Move{cell[k - 3], next, jitter(1.0)});
      }
      const NodeId door = cell[1] != 0 ? cell[1] : first;  // the middle cell nearest the corridor
      moves.push_back(Move{c, door, jitter(1.5)});
      safe.push_back(next - 1);  // the room's last (far) cell
    }
  }
  EnvironmentBuilder b;
  b.set_name(std::string("generated_") + std::string(home_layout_name(o.layout)) + "_" + std::to_string(n) + "_s" +
             std::to_string(o.seed));
  b.set_description("Generated by carepath generate-home (layout " + std::string(home_layout_name(o.layout)) + ", " +
                    std::to_string(n) + " nodes, seed " + std::to_string(o.seed) + ")");
  b.set_positions_frame("metres, origin at node 1, y grows with the row (grid) or away from the corridor");
  for (const Level& l : kLevels) b.add_risk_level_from_success(l.name, l.success);
  for (NodeId v = 1; v <= n; ++v) b.add_node(v, position[v]);
  for (const Move& m : moves) b.add_edge(m.from, m.to, m.distance, draw_level(random));
  std::sort(safe.begin(), safe.end());
  for (NodeId v : safe) b.add_safe_node(v);
  Mission mission;
  mission.name = "generated";
  mission.source = "generate_home: 7 distinct random tasks and a random end";
  mission.start_rule = "random node, uniform over the home's nodes";
  std::vector<NodeId> picked;
  while (picked.size() < std::min<std::size_t>(8, n)) {
    const auto v = static_cast<NodeId>(1 + random.index(n));
    if (std::find(picked.begin(), picked.end(), v) == picked.end()) picked.push_back(v);
  }
  mission.end = picked.back();
  picked.pop_back();
  mission.unordered_tasks = picked;
  b.add_mission(std::move(mission));
  return b.build();
}

}  // namespace carepath::core
