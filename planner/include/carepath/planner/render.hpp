// SVG pictures of a home, in the manner of the paper's Figures 1 and 3: edges coloured by risk level (a colour-
// blind-safe scale, the legend listing the levels in use), the robot's start, goal and paths, the human and its
// predicted path, conflict nodes, safe nodes, heated and blocked moves; one panel or several side by side.
#pragma once

#include <carepath/core/environment.hpp>
#include <carepath/core/heat_overlay.hpp>

#include <optional>
#include <string>
#include <vector>

namespace carepath::planner {

struct RenderedPath {
  std::vector<core::NodeId> nodes;
  std::string label;   ///< shown in the legend
  std::string colour;  ///< any SVG colour
};

struct RenderOptions {
  std::vector<RenderedPath> paths;
  const core::HeatOverlay* heat = nullptr;  ///< heated moves dashed orange, blocked ones dashed black
  std::optional<core::NodeId> human;
  std::vector<core::NodeId> human_path;     ///< predicted; drawn above the heat overlay and the robot's paths
  std::optional<core::NodeId> start, goal;  ///< the robot's; filled and named in the legend
  /// Mark (a yellow halo, listed in the legend) the nodes on a robot path and on the human's predicted path.
  bool mark_conflicts = true;
  std::string title;
  double width = 960.0;  ///< of the drawing area, in px (the legend is beside it)
};

/// The colour of each risk level (index = level), from a colour-blind-safe sequential scale (viridis):
/// the levels in use ranked by success probability, safest light yellow-green, riskiest dark purple, each a
/// distinct step; levels no edge uses get "" (they are left out of the legend).
[[nodiscard]] std::vector<std::string> risk_level_colours(const core::Environment& environment);

/// Nodes on one of the robot's paths and on the human's predicted path, ascending.
[[nodiscard]] std::vector<core::NodeId> conflict_nodes(const RenderOptions& options);

/// Node positions for drawing: the file's when every node has one, else a stress-majorisation layout of the
/// shortest-path distances (SMACOF; deterministic). Index 0 unused; y grows downward.
[[nodiscard]] std::vector<core::Position> layout(const core::Environment& environment);

[[nodiscard]] std::string render_svg(const core::Environment& environment, const RenderOptions& options);

/// Panels side by side in one SVG, each as render_svg draws it (e.g. the paper's Figure 3: the conflicted
/// paths on the base map, then the updated path on the heated map).
[[nodiscard]] std::string render_panels_svg(const core::Environment& environment,
                                            const std::vector<RenderOptions>& panels);

}  // namespace carepath::planner
