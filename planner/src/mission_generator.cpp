// random_mission: the original's Random_Mission header rule over a Philox stream (mission_generator.hpp).
#include <carepath/planner/mission.hpp>
#include <carepath/planner/mission_generator.hpp>
#include <carepath/planner/random.hpp>

#include <fmt/core.h>

#include <stdexcept>
#include <vector>

namespace carepath::planner {

core::Mission random_mission(const core::Environment& env, const RandomMissionOptions& o, std::uint64_t seed,
                             std::uint64_t index) {
  const std::size_t n = env.node_count();
  if (o.tasks == 0) throw std::invalid_argument("a random mission needs at least one task");
  if (o.distinct && o.tasks + 1 > n) {
    throw std::invalid_argument(
        fmt::format("{} distinct tasks and a start need {} nodes; the environment has {}", o.tasks, o.tasks + 1, n));
  }
  for (auto [name, rate] : {std::pair{"unordered_rate", o.unordered_rate}, std::pair{"human_rate", o.human_rate}}) {
    if (!(rate >= 0.0 && rate <= 1.0)) throw std::invalid_argument(fmt::format("{} {} is outside [0, 1]", name, rate));
  }
  if (o.max_unordered == 0 || o.max_unordered > MissionPlanner::kMaxTasks) {
    throw std::invalid_argument(
        fmt::format("max_unordered {} is outside 1..{}", o.max_unordered, MissionPlanner::kMaxTasks));
  }
  // Level key 0 and the mission's index as the episode: one stream per (seed, index).
  PhiloxStream random(seed, 0.0, index);
  std::vector<std::uint8_t> used(n + 1, 0);
  auto draw_node = [&]() -> core::NodeId {
    if (!o.distinct) return static_cast<core::NodeId>(1 + uniform_index(random.next(), n));
    std::vector<core::NodeId> free;
    for (core::NodeId v = 1; v <= n; ++v) {
      if (used[v] == 0) free.push_back(v);
    }
    const core::NodeId v = free[uniform_index(random.next(), free.size())];
    used[v] = 1;
    return v;
  };
  core::Mission m;
  m.name = fmt::format("random_{}_{}", seed, index);
  m.source = fmt::format(
      "carepath random_mission(seed {}, index {}; tasks {}, unordered_rate {}, max_unordered {}, human_rate {}, "
      "max_human {}, {})",
      seed, index, o.tasks, o.unordered_rate, o.max_unordered, o.human_rate, o.max_human,
      o.distinct ? "distinct" : "with replacement");
  m.start = draw_node();
  core::MissionPhase phase;
  for (std::uint32_t i = 0; i < o.tasks; ++i) {
    const core::NodeId v = draw_node();
    const bool last = i + 1 == o.tasks;
    const double h = random.next(), u = random.next();
    if (!last && phase.human.size() < o.max_human && h < o.human_rate) {
      phase.human.push_back(v);
    } else if (!last && phase.unordered.size() < o.max_unordered && u < o.unordered_rate) {
      phase.unordered.push_back(v);
    } else {
      phase.end = v;
      m.phases.push_back(std::move(phase));
      phase = core::MissionPhase{};
    }
  }
  return m;
}

}  // namespace carepath::planner
