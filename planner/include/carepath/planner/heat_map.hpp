// The human's "heat map" (paper Section 2.2; framework-spec §4, Graph.Update_Heat): edges on or touching
// the human's predicted path lose success probability, and edges at the human are blocked.
#pragma once

#include <carepath/core/environment.hpp>
#include <carepath/core/heat_overlay.hpp>
#include <carepath/planner/human.hpp>
#include <carepath/planner/profile.hpp>

#include <optional>
#include <span>
#include <vector>

namespace carepath::planner {

struct HeatOptions {
  double path_scale = 0.5;           ///< rule 1: both ends on the predicted path
  double touch_scale = 0.90;         ///< rule 2: one end on it (the committed code says 0.95; 0.90 reproduces Table 1)
  bool numpy_rounding = false;       ///< york2022: round S', the lost mass and its thirds to 5 decimals, half-even
  bool symmetric_next_block = true;  ///< rule 4 blocks both directions at the human's next node (paper);
                                     ///< york2022 blocks only the edges entering it
};

[[nodiscard]] HeatOptions heat_options(Profile profile);

/// Fills `overlay` (cleared first) from the base map of `environment`:
/// 1. both ends in `predicted` (anywhere in it): S' = a S, lost mass m = S - S' (york2022: round((1-a) S)),
///    2/3 of m to stay, 1/3 to fail; 2. exactly one end in it: the same with b;
/// 3. an edge with an end at `human`: blocked (S 0, R 1, F 0);
/// 4. an edge into predicted[1] (paper: into or out of it): blocked.
/// `predicted` starts at the human's node; [h] or [h, h] for a human without a task.
void apply_heat(const core::Environment& environment, std::span<const core::NodeId> predicted, core::NodeId human,
                const HeatOptions& options, core::HeatOverlay& overlay);

/// The human's predicted path (HumanModel::predict: shortest path to `task`, [h, h] without one) and the heat
/// map it makes, in one call; returns the prediction (owned by `human_model`).
const Path& heat_from_human(const core::Environment& environment, HumanModel& human_model, core::NodeId human,
                            std::optional<core::NodeId> task, const HeatOptions& options, core::HeatOverlay& overlay);

}  // namespace carepath::planner
