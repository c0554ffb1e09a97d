// SVG pictures of a home, in the manner of the paper's Figures 1 and 3: edges coloured by risk level (with a
// legend), node ids, safe nodes, the robot's paths, the human and its predicted path, heated and blocked edges.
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
  const core::HeatOverlay* heat = nullptr;  ///< heated edges dashed orange, blocked ones dark red
  std::optional<core::NodeId> human;
  std::vector<core::NodeId> human_path;
  std::string title;
  double width = 960.0;  ///< of the drawing area, in px
};

/// Node positions for drawing: the file's when every node has one, else a stress-majorisation layout of the
/// shortest-path distances (SMACOF; deterministic). Index 0 unused; y grows downward.
[[nodiscard]] std::vector<core::Position> layout(const core::Environment& environment);

[[nodiscard]] std::string render_svg(const core::Environment& environment, const RenderOptions& options);

}  // namespace carepath::planner
