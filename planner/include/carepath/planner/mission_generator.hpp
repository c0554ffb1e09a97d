// Seeded random missions (the original's Graph.Random_Mission idea, framework-spec §6, without its crash): a
// random start and task nodes with random headers — unordered (U), the human's (H), ordered (O, closing a phase).
#pragma once

#include <carepath/core/environment.hpp>

#include <cstdint>
#include <string>

namespace carepath::planner {

struct RandomMissionOptions {
  std::uint32_t tasks = 8;          ///< nodes drawn (U, H and O tasks; the last one is always O, the mission's end)
  double unordered_rate = 0.8;      ///< probability that a task is unordered (else it is O and closes its phase)
  std::uint32_t max_unordered = 8;  ///< at most this many U tasks in one phase; the next task closes it (<= 20)
  double human_rate = 0.0;          ///< probability that a task is the human's, while its phase has fewer than ...
  std::uint32_t max_human = 1;      ///< ... this many H tasks
  /// true: no node twice in a mission (start included); false: draws with replacement, as the original.
  bool distinct = true;
};

/// Mission `index` of the stream `seed` (a Philox stream of its own, so missions do not depend on one another):
/// name "random_<seed>_<index>", format carepath-mission/1, a drawn start node, phases and no events. The headers
/// are drawn as the original's: per task, H with probability human_rate (while the phase has room), else U with
/// probability unordered_rate (while the phase has room), else O. Throws std::invalid_argument for no task, more
/// distinct tasks than nodes (start included), a rate outside [0, 1] or max_unordered outside 1..20.
[[nodiscard]] core::Mission random_mission(const core::Environment& environment, const RandomMissionOptions& options,
                                           std::uint64_t seed, std::uint64_t index);

}  // namespace carepath::planner
