// render_svg: plain SVG text; layout(): positions from the file or SMACOF on graph distances.
#include <carepath/planner/render.hpp>

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace carepath::planner {

std::vector<core::Position> layout(const core::Environment& env) {
  const std::size_t n = env.node_count();
  std::vector<core::Position> pos(n + 1);
  if (env.has_positions()) {
    for (core::NodeId v = 1; v <= n; ++v) pos[v] = *env.position(v);
    return pos;
  }
  // All-pairs shortest distances (Floyd–Warshall; homes are small), then SMACOF with unit weights.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> d((n + 1) * (n + 1), inf);
  auto at = [&](std::size_t i, std::size_t j) -> double& { return d[i * (n + 1) + j]; };
  for (core::NodeId v = 1; v <= n; ++v) {
    at(v, v) = 0.0;
    for (const auto& e : env.out_edges(v)) at(v, e.to) = std::min(at(v, e.to), e.distance);
  }
  for (std::size_t k = 1; k <= n; ++k)
    for (std::size_t i = 1; i <= n; ++i)
      for (std::size_t j = 1; j <= n; ++j) at(i, j) = std::min(at(i, j), at(i, k) + at(k, j));
  double largest = 0.0;
  for (double x : d) {
    if (std::isfinite(x)) largest = std::max(largest, x);
  }
  for (double& x : d) {
    if (!std::isfinite(x)) x = largest * 1.5;  // disconnected parts: keep them apart
  }
  for (core::NodeId v = 1; v <= n; ++v) {
    const double angle = 2.0 * std::numbers::pi * static_cast<double>(v) / static_cast<double>(n);
    pos[v] = {largest * std::cos(angle), largest * std::sin(angle)};
  }
  std::vector<core::Position> next(n + 1);
  for (int iteration = 0; iteration < 500; ++iteration) {
    for (std::size_t i = 1; i <= n; ++i) {
      double x = 0.0, y = 0.0;
      for (std::size_t j = 1; j <= n; ++j) {
        if (i == j) continue;
        const double dx = pos[i].x - pos[j].x, dy = pos[i].y - pos[j].y;
        const double len = std::max(std::hypot(dx, dy), 1e-9);
        x += pos[j].x + at(i, j) * dx / len;
        y += pos[j].y + at(i, j) * dy / len;
      }
      next[i] = {x / static_cast<double>(n - 1 == 0 ? 1 : n - 1), y / static_cast<double>(n - 1 == 0 ? 1 : n - 1)};
    }
    pos.swap(next);
  }
  return pos;
}

namespace {
// Viridis at nine evenly spaced points (matplotlib's table), dark purple to yellow.
constexpr std::array<std::array<int, 3>, 9> kViridis{{{68, 1, 84},
                                                      {71, 44, 122},
                                                      {59, 82, 139},
                                                      {44, 114, 142},
                                                      {33, 145, 140},
                                                      {39, 173, 129},
                                                      {92, 200, 99},
                                                      {170, 220, 50},
                                                      {253, 231, 37}}};
// t in [0, 1] on viridis, linear between the table's points.
std::string viridis(double t) {
  t = std::clamp(t, 0.0, 1.0) * static_cast<double>(kViridis.size() - 1);
  const auto i = std::min(static_cast<std::size_t>(t), kViridis.size() - 2);
  const double f = t - static_cast<double>(i);
  std::array<int, 3> c{};
  for (std::size_t k = 0; k < 3; ++k) {
    c[k] = static_cast<int>(std::lround(kViridis[i][k] + f * (kViridis[i + 1][k] - kViridis[i][k])));
  }
  return fmt::format("#{:02x}{:02x}{:02x}", c[0], c[1], c[2]);
}
std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

// Okabe–Ito colours (distinguishable with the common colour-vision deficiencies) for what is drawn over the map.
constexpr const char* kHumanColour = "#cc79a7";     // reddish purple: the human and its predicted path
constexpr const char* kStartColour = "#56b4e9";     // sky blue
constexpr const char* kGoalColour = "#009e73";      // bluish green
constexpr const char* kConflictColour = "#f0e442";  // yellow
constexpr const char* kHeatedColour = "#e69f00";    // orange
constexpr const char* kBlockedColour = "#000000";

struct Panel {
  std::string body;  // SVG elements, drawn from (0, 0)
  double width = 0.0, height = 0.0;
};

Panel draw_panel(const core::Environment& env, const RenderOptions& o) {
  const auto pos = layout(env);
  const std::size_t n = env.node_count();
  double min_x = std::numeric_limits<double>::infinity(), max_x = -min_x, min_y = min_x, max_y = -min_x;
  for (core::NodeId v = 1; v <= n; ++v) {
    min_x = std::min(min_x, pos[v].x);
    max_x = std::max(max_x, pos[v].x);
    min_y = std::min(min_y, pos[v].y);
    max_y = std::max(max_y, pos[v].y);
  }
  const double margin = 40.0, legend_width = 330.0;
  const double span_x = std::max(max_x - min_x, 1e-9), span_y = std::max(max_y - min_y, 1e-9);
  const double scale = (o.width - 2 * margin) / span_x;
  const double height = span_y * scale + 2 * margin + 30.0;
  auto px = [&](core::NodeId v) { return margin + (pos[v].x - min_x) * scale; };
  auto py = [&](core::NodeId v) { return margin + 30.0 + (pos[v].y - min_y) * scale; };
  const std::vector<std::string> colours = risk_level_colours(env);
  // A second cue beside the colour: riskier levels are drawn wider (3 px for the safest in use, 6 for the riskiest).
  std::vector<double> widths(env.risk_levels().size(), 4.0);
  {
    double lo = 1.0, hi = 0.0;
    for (std::size_t r = 0; r < colours.size(); ++r) {
      if (colours[r].empty()) continue;
      lo = std::min(lo, env.risk_levels()[r].outcome.success);
      hi = std::max(hi, env.risk_levels()[r].outcome.success);
    }
    for (std::size_t r = 0; r < colours.size(); ++r) {
      const double t = hi > lo ? (hi - env.risk_levels()[r].outcome.success) / (hi - lo) : 0.5;
      widths[r] = 3.0 + 3.0 * std::clamp(t, 0.0, 1.0);
    }
  }

  std::string svg;
  auto arrow = [](const std::string& colour) { return fmt::format("url(#arrow{})", colour.substr(1)); };
  svg += fmt::format("<text x=\"{}\" y=\"26\" font-size=\"18\" font-weight=\"bold\">{}</text>\n", margin,
                     escape(o.title.empty() ? env.name() : o.title));
  // Edges (each undirected edge once), coloured by risk level.
  for (const auto& e : env.edges()) {
    if (!env.directed() && e.from > e.to) continue;
    svg += fmt::format(
        "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"{:.1f}\" "
        "stroke-linecap=\"round\"><title>{}-{}: {} (Ps {}), {} m</title></line>\n",
        px(e.from), py(e.from), px(e.to), py(e.to), colours[e.risk], widths[e.risk], e.from, e.to,
        env.risk_levels()[e.risk].name, e.outcome.success, e.distance);
  }
  // Heat: each heated direction drawn beside the edge (offset to its right), dashed, arrowhead mid-way.
  if (o.heat != nullptr) {
    for (core::EdgeId id : o.heat->heated_edges()) {
      const auto& e = env.edge(id);
      const bool blocked = o.heat->outcome(id).success == 0.0;
      const double x1 = px(e.from), y1 = py(e.from), x2 = px(e.to), y2 = py(e.to);
      const double len = std::max(std::hypot(x2 - x1, y2 - y1), 1e-9);
      const double nx = -(y2 - y1) / len * 4.0, ny = (x2 - x1) / len * 4.0;  // right-hand normal, 4 px
      const std::string colour = blocked ? kBlockedColour : kHeatedColour;
      svg += fmt::format(
          "<polyline points=\"{:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f}\" fill=\"none\" stroke=\"{}\" "
          "stroke-width=\"{}\" stroke-dasharray=\"6 4\" marker-mid=\"{}\"><title>{} -> {}: Ps "
          "{:.5f}</title></polyline>\n",
          x1 + nx, y1 + ny, (x1 + x2) / 2 + nx, (y1 + y2) / 2 + ny, x2 + nx, y2 + ny, colour, blocked ? 3.5 : 2.5,
          arrow(colour), e.from, e.to, o.heat->outcome(id).success);
    }
  }
  // The robot's paths, each slightly offset so overlapping paths stay visible.
  for (std::size_t k = 0; k < o.paths.size(); ++k) {
    const auto& p = o.paths[k];
    if (p.nodes.size() < 2) continue;
    const double offset = (static_cast<double>(k) - static_cast<double>(o.paths.size() - 1) / 2.0) * 6.0;
    std::string points;
    for (core::NodeId v : p.nodes) points += fmt::format("{:.1f},{:.1f} ", px(v) + offset, py(v) + offset);
    svg += fmt::format(
        "<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"5\" stroke-opacity=\"0.85\" "
        "stroke-linejoin=\"round\" marker-end=\"{}\"/>\n",
        points, p.colour, arrow(p.colour));
  }
  // The human's predicted path, above the heat and the robot's paths, on a white casing.
  if (o.human_path.size() >= 2) {
    std::string points;
    for (core::NodeId v : o.human_path) points += fmt::format("{:.1f},{:.1f} ", px(v), py(v));
    svg += fmt::format(
        "<polyline points=\"{0}\" fill=\"none\" stroke=\"white\" stroke-width=\"11\" stroke-opacity=\"0.9\" "
        "stroke-linejoin=\"round\" stroke-linecap=\"round\"/>\n<polyline points=\"{0}\" fill=\"none\" "
        "stroke=\"{1}\" stroke-width=\"6\" stroke-linejoin=\"round\" stroke-linecap=\"round\" marker-end=\"{2}\"/>\n",
        points, kHumanColour, arrow(kHumanColour));
  }
  // Nodes: filled by role (human, start, goal), a yellow halo for conflicts, a thick ring for safe nodes.
  const std::vector<core::NodeId> conflicts = o.mark_conflicts ? conflict_nodes(o) : std::vector<core::NodeId>{};
  auto role_fill = [&](core::NodeId v) -> std::string {
    if (o.human && *o.human == v) return kHumanColour;
    if (o.start && *o.start == v) return kStartColour;
    if (o.goal && *o.goal == v) return kGoalColour;
    return "#ffffff";
  };
  for (core::NodeId v = 1; v <= n; ++v) {
    const bool safe = env.is_safe(v);
    // A conflict is marked by a yellow halo, so that it shows on the start, the goal and the human's node too.
    if (std::binary_search(conflicts.begin(), conflicts.end(), v)) {
      svg += fmt::format(
          "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"20\" fill=\"{}\" stroke=\"#222222\" stroke-width=\"1\"/>\n", px(v),
          py(v), kConflictColour);
    }
    svg += fmt::format(
        "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"13\" fill=\"{}\" stroke=\"#222222\" stroke-width=\"{}\"/>\n", px(v),
        py(v), role_fill(v), safe ? 4.5 : 1.5);
    svg += fmt::format(
        "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"12\" text-anchor=\"middle\" "
        "dominant-baseline=\"central\">{}</text>\n",
        px(v), py(v), v);
  }
  // Legend: the levels in use, then what else is drawn.
  const double lx = o.width + 10;
  double ly = 60;
  svg += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"14\" font-weight=\"bold\">Risk level (Ps)</text>\n", lx, ly);
  for (std::size_t r = 0; r < env.risk_levels().size(); ++r) {
    if (colours[r].empty()) continue;
    const auto& level = env.risk_levels()[r];
    ly += 20;
    svg += fmt::format(
        "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"{:.1f}\"/>"
        "<text x=\"{}\" y=\"{}\" font-size=\"12\">{} ({})</text>\n",
        lx, ly - 4, lx + 30, ly - 4, colours[r], widths[r], lx + 38, ly, escape(level.name), level.outcome.success);
  }
  ly += 30;
  auto legend_line = [&](const std::string& colour, const std::string& dash, double width, const std::string& text) {
    ly += 20;
    svg += fmt::format(
        "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"{}\"{}/>"
        "<text x=\"{}\" y=\"{}\" font-size=\"12\">{}</text>\n",
        lx, ly - 4, lx + 30, ly - 4, colour, width, dash.empty() ? "" : " stroke-dasharray=\"" + dash + "\"", lx + 38,
        ly, escape(text));
  };
  for (const auto& p : o.paths) legend_line(p.colour, "", 5, p.label);
  if (o.human_path.size() >= 2) legend_line(kHumanColour, "", 6, "human's predicted path");
  if (o.heat != nullptr) {
    legend_line(kHeatedColour, "6 4", 3, "heated move (success lowered)");
    legend_line(kBlockedColour, "6 4", 4, "blocked move (Ps = 0)");
  }
  ly += 10;
  auto legend_node = [&](const std::string& fill, double ring, const std::string& text) {
    ly += 24;
    svg += fmt::format(
        "<circle cx=\"{}\" cy=\"{}\" r=\"9\" fill=\"{}\" stroke=\"#222222\" stroke-width=\"{}\"/>"
        "<text x=\"{}\" y=\"{}\" font-size=\"12\">{}</text>\n",
        lx + 15, ly - 4, fill, ring, lx + 38, ly, escape(text));
  };
  if (o.start) legend_node(kStartColour, 1.5, fmt::format("robot's start ({})", *o.start));
  if (o.goal) legend_node(kGoalColour, 1.5, fmt::format("robot's goal ({})", *o.goal));
  if (o.human) legend_node(kHumanColour, 1.5, fmt::format("human ({})", *o.human));
  if (!conflicts.empty()) {
    ly += 8;
    svg += fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"14\" fill=\"{}\" stroke=\"#222222\" stroke-width=\"1\"/>",
                       lx + 15, ly + 20, kConflictColour);
    legend_node("#ffffff", 1.5, fmt::format("conflict: robot meets human ({})", fmt::join(conflicts, " ")));
    ly += 8;
  }
  legend_node("#ffffff", 4.5, "safe node (thick ring)");
  return {svg, o.width + legend_width, std::max(height, ly + 30)};
}

std::string svg_open(double width, double height) {
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" viewBox=\"0 0 {:.0f} {:.0f}\" "
      "font-family=\"DejaVu Sans, Arial, sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      width, height, width, height);
  // Arrowheads of a fixed size (userSpaceOnUse), one per colour (context-stroke is not universally supported).
  svg += "<defs>";
  for (const char* colour :
       {kHeatedColour, kBlockedColour, kHumanColour, "#0072b2", "#d55e00", "#009e73", "#1565c0", "#6a1b9a"}) {
    svg += fmt::format(
        "<marker id=\"arrow{}\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" markerUnits=\"userSpaceOnUse\" "
        "markerWidth=\"11\" markerHeight=\"11\" orient=\"auto\"><path d=\"M 0 0 L 10 5 L 0 10 z\" "
        "fill=\"{}\"/></marker>",
        colour + 1, colour);
  }
  svg += "</defs>\n";
  return svg;
}

}  // namespace

std::vector<std::string> risk_level_colours(const core::Environment& env) {
  std::vector<std::size_t> used(env.risk_levels().size(), 0);
  for (const auto& e : env.edges()) ++used[e.risk];
  std::vector<std::size_t> order;
  for (std::size_t r = 0; r < used.size(); ++r) {
    if (used[r] > 0) order.push_back(r);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return env.risk_levels()[a].outcome.success > env.risk_levels()[b].outcome.success;
  });
  std::vector<std::string> colours(used.size());
  // Safest at 0.88 of the scale (yellow-green, still visible on white), riskiest at 0 (dark purple).
  for (std::size_t rank = 0; rank < order.size(); ++rank) {
    const double t =
        order.size() == 1 ? 0.4 : 0.88 * (1.0 - static_cast<double>(rank) / static_cast<double>(order.size() - 1));
    colours[order[rank]] = viridis(t);
  }
  return colours;
}

std::vector<core::NodeId> conflict_nodes(const RenderOptions& o) {
  std::vector<core::NodeId> human = o.human_path;
  std::sort(human.begin(), human.end());
  std::vector<core::NodeId> out;
  for (const auto& p : o.paths) {
    for (core::NodeId v : p.nodes) {
      if (std::binary_search(human.begin(), human.end(), v)) out.push_back(v);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::string render_svg(const core::Environment& env, const RenderOptions& o) {
  const Panel panel = draw_panel(env, o);
  return svg_open(panel.width, panel.height) + panel.body + "</svg>\n";
}

std::string render_panels_svg(const core::Environment& env, const std::vector<RenderOptions>& panels) {
  std::vector<Panel> drawn;
  double width = 0.0, height = 0.0;
  for (const auto& o : panels) {
    drawn.push_back(draw_panel(env, o));
    width += drawn.back().width;
    height = std::max(height, drawn.back().height);
  }
  std::string svg = svg_open(width, height);
  double x = 0.0;
  for (const Panel& p : drawn) {
    svg += fmt::format("<g transform=\"translate({:.1f},0)\">\n{}</g>\n", x, p.body);
    x += p.width;
  }
  return svg + "</svg>\n";
}

}  // namespace carepath::planner
