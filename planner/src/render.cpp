// render_svg: plain SVG text; layout(): positions from the file or SMACOF on graph distances.
#include <carepath/planner/render.hpp>

#include <fmt/core.h>

#include <algorithm>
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
// Green (safe) to red (risky) by success probability over the levels in use.
std::string risk_colour(double success, double lo, double hi) {
  const double t = hi > lo ? (hi - success) / (hi - lo) : 0.0;  // 0 safest, 1 riskiest
  const int r = static_cast<int>(std::lround(40 + 200 * t)), g = static_cast<int>(std::lround(170 - 120 * t)),
            b = static_cast<int>(std::lround(60 - 30 * t));
  return fmt::format("#{:02x}{:02x}{:02x}", r, g, b);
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
}  // namespace

std::string render_svg(const core::Environment& env, const RenderOptions& o) {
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

  double lo = 1.0, hi = 0.0;
  for (const auto& level : env.risk_levels()) {
    lo = std::min(lo, level.outcome.success);
    hi = std::max(hi, level.outcome.success);
  }
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" viewBox=\"0 0 {:.0f} {:.0f}\" "
      "font-family=\"DejaVu Sans, Arial, sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      o.width + legend_width, std::max(height, 420.0), o.width + legend_width, std::max(height, 420.0));
  // Arrowheads of a fixed size (userSpaceOnUse), one per colour (context-stroke is not universally supported).
  svg += "<defs>";
  for (const char* colour : {"#ff8c00", "#7a0000", "#1565c0", "#6a1b9a", "#c2185b", "#2e7d32"}) {
    svg += fmt::format(
        "<marker id=\"arrow{}\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" markerUnits=\"userSpaceOnUse\" "
        "markerWidth=\"11\" markerHeight=\"11\" orient=\"auto\"><path d=\"M 0 0 L 10 5 L 0 10 z\" "
        "fill=\"{}\"/></marker>",
        colour + 1, colour);
  }
  svg += "</defs>\n";
  auto arrow = [](const std::string& colour) { return "url(#arrow" + colour.substr(1) + ")"; };
  svg += fmt::format("<text x=\"{}\" y=\"26\" font-size=\"18\" font-weight=\"bold\">{}</text>\n", margin,
                     escape(o.title.empty() ? env.name() : o.title));
  // Edges (each undirected edge once), coloured by risk level.
  for (const auto& e : env.edges()) {
    if (!env.directed() && e.from > e.to) continue;
    svg += fmt::format(
        "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"4\" "
        "stroke-linecap=\"round\"><title>{}-{}: {} (Ps {}), {} m</title></line>\n",
        px(e.from), py(e.from), px(e.to), py(e.to), risk_colour(e.outcome.success, lo, hi), e.from, e.to,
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
      const std::string colour = blocked ? "#7a0000" : "#ff8c00";
      svg += fmt::format(
          "<polyline points=\"{:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f}\" fill=\"none\" stroke=\"{}\" "
          "stroke-width=\"{}\" stroke-dasharray=\"6 4\" marker-mid=\"{}\"><title>{} -> {}: Ps "
          "{:.5f}</title></polyline>\n",
          x1 + nx, y1 + ny, (x1 + x2) / 2 + nx, (y1 + y2) / 2 + ny, x2 + nx, y2 + ny, colour, blocked ? 3.5 : 2.5,
          arrow(colour), e.from, e.to, o.heat->outcome(id).success);
    }
  }
  // Paths, each slightly offset so overlapping paths stay visible.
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
  if (o.human_path.size() >= 2) {
    std::string points;
    for (core::NodeId v : o.human_path) points += fmt::format("{:.1f},{:.1f} ", px(v), py(v));
    svg += fmt::format(
        "<polyline points=\"{}\" fill=\"none\" stroke=\"#c2185b\" stroke-width=\"3\" "
        "stroke-dasharray=\"2 5\" stroke-linecap=\"round\" marker-end=\"{}\"/>\n",
        points, arrow("#c2185b"));
  }
  // Nodes.
  for (core::NodeId v = 1; v <= n; ++v) {
    const bool safe = env.is_safe(v);
    const bool human = o.human && *o.human == v;
    svg += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"13\" fill=\"{}\" stroke=\"{}\" stroke-width=\"{}\"/>\n",
                       px(v), py(v), human ? "#f8bbd0" : "#ffffff", safe ? "#2e7d32" : "#333333", safe ? 4 : 1.5);
    svg += fmt::format(
        "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"12\" text-anchor=\"middle\" "
        "dominant-baseline=\"central\">{}</text>\n",
        px(v), py(v), v);
  }
  // Legend.
  const double lx = o.width + 10;
  double ly = 60;
  svg += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"14\" font-weight=\"bold\">Risk level (Ps)</text>\n", lx, ly);
  for (const auto& level : env.risk_levels()) {
    ly += 20;
    svg += fmt::format(
        "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"4\"/>"
        "<text x=\"{}\" y=\"{}\" font-size=\"12\">{} ({})</text>\n",
        lx, ly - 4, lx + 30, ly - 4, risk_colour(level.outcome.success, lo, hi), lx + 38, ly, level.name,
        level.outcome.success);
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
  if (o.human) legend_line("#c2185b", "2 5", 3, "human's predicted path");
  if (o.heat != nullptr) {
    legend_line("#ff8c00", "6 4", 3, "heated move (success lowered)");
    legend_line("#7a0000", "6 4", 5, "blocked move");
  }
  ly += 24;
  svg += fmt::format(
      "<circle cx=\"{}\" cy=\"{}\" r=\"9\" fill=\"white\" stroke=\"#2e7d32\" stroke-width=\"4\"/>"
      "<text x=\"{}\" y=\"{}\" font-size=\"12\">safe node</text>\n",
      lx + 15, ly - 4, lx + 38, ly);
  if (o.human) {
    ly += 24;
    svg += fmt::format(
        "<circle cx=\"{}\" cy=\"{}\" r=\"9\" fill=\"#f8bbd0\" stroke=\"#333\"/>"
        "<text x=\"{}\" y=\"{}\" font-size=\"12\">human ({})</text>\n",
        lx + 15, ly - 4, lx + 38, ly, *o.human);
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace carepath::planner
