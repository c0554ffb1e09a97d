// Dijkstra by distance, the original code's probability search, and the paper profile's max-probability
// Dijkstra. Heaps are std::push_heap/pop_heap over reused vectors.
#include <carepath/planner/path_finding.hpp>

#include <algorithm>
#include <functional>
#include <limits>

namespace carepath::planner {

namespace {
constexpr core::NodeId kNoNode = 0;
constexpr double kBlockedAsSuccess = 0.05;  // york2022: Graph.Dijkstra's stand-in for a blocked edge
}  // namespace

PathFinder::PathFinder(const core::Environment& environment)
    : env_(&environment),
      label_(environment.node_count() + 1),
      tie_(environment.node_count() + 1),
      length_(environment.node_count() + 1),
      previous_(environment.node_count() + 1),
      done_(environment.node_count() + 1) {
  heap_.reserve(environment.directed_edge_count() + 1);
  heap2_.reserve(environment.directed_edge_count() + 1);
}

void PathFinder::reconstruct(core::NodeId from, core::NodeId to, const core::HeatOverlay* overlay, Path& out) const {
  out.nodes.clear();
  for (core::NodeId v = to; v != kNoNode; v = v == from ? kNoNode : previous_[v]) out.nodes.push_back(v);
  std::reverse(out.nodes.begin(), out.nodes.end());
  measure_path(*env_, overlay, out);
}

void measure_path(const core::Environment& env, const core::HeatOverlay* overlay, Path& path) {
  path.found = true;
  path.length = 0.0;
  path.success_product = 1.0;
  path.reach_probability = 1.0;
  for (std::size_t i = 0; i + 1 < path.nodes.size(); ++i) {
    const core::EdgeId e = env.find_edge(path.nodes[i], path.nodes[i + 1]);
    const core::OutcomeTriple& t = core::outcome_of(env, overlay, e);
    path.length += env.edge(e).distance;
    path.success_product *= t.success;
    path.reach_probability *= t.success > 0.0 ? t.success / (t.success + t.fail) : 0.0;
  }
}

void PathFinder::shortest_distance(core::NodeId from, core::NodeId to, Path& out) {
  out.reset();
  if (!env_->has_node(from) || !env_->has_node(to)) return;
  std::fill(label_.begin(), label_.end(), std::numeric_limits<double>::infinity());
  std::fill(previous_.begin(), previous_.end(), kNoNode);
  label_[from] = 0.0;
  heap_.clear();
  heap_.emplace_back(0.0, from);
  // Python's heapq on (distance, node) tuples: every pushed pair is distinct, so the pop order is that of
  // the total order on pairs, whatever the heap's internals.
  const auto greater = std::greater<std::pair<double, core::NodeId>>();
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), greater);
    const auto [d, u] = heap_.back();
    heap_.pop_back();
    // The first pop of the goal carries its final label, and its chain of predecessors is final too: a later
    // pop has a distance at least as large, and only a strictly smaller candidate replaces a predecessor.
    if (u == to) break;
    for (const auto& e : env_->out_edges(u)) {
      const double candidate = d + e.distance;
      if (candidate < label_[e.to]) {
        label_[e.to] = candidate;
        previous_[e.to] = u;
        heap_.emplace_back(candidate, e.to);
        std::push_heap(heap_.begin(), heap_.end(), greater);
      }
    }
  }
  if (label_[to] == std::numeric_limits<double>::infinity()) return;
  reconstruct(from, to, nullptr, out);
}

void PathFinder::max_probability(core::NodeId from, core::NodeId to, const core::HeatOverlay* overlay,
                                 ProbabilitySearch search, Path& out) {
  out.reset();
  if (!env_->has_node(from) || !env_->has_node(to)) return;
  auto triple = [&](core::EdgeId e) -> const core::OutcomeTriple& { return core::outcome_of(*env_, overlay, e); };
  std::fill(previous_.begin(), previous_.end(), kNoNode);
  if (search == ProbabilitySearch::kLabelCorrecting) {
    // Graph.Dijkstra(method="Probability"): labels 0 (start 1), the same min-heap as for distances keyed
    // on probability, strict `>`; a label-correcting search that ends with the maximum product.
    std::fill(label_.begin(), label_.end(), 0.0);
    label_[from] = 1.0;
    heap_.clear();
    heap_.emplace_back(1.0, from);
    const auto greater = std::greater<std::pair<double, core::NodeId>>();
    while (!heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end(), greater);
      const auto [p, u] = heap_.back();
      heap_.pop_back();
      const core::EdgeId first = env_->first_out_edge(u);
      for (core::EdgeId e = first; e < first + env_->degree(u); ++e) {
        const double success = triple(e).success;
        const double candidate = p * (success == 0.0 ? kBlockedAsSuccess : success);
        const core::NodeId v = env_->edge(e).to;
        if (candidate > label_[v]) {
          label_[v] = candidate;
          previous_[v] = u;
          heap_.emplace_back(candidate, v);
          std::push_heap(heap_.begin(), heap_.end(), greater);
        }
      }
    }
    if (to != from && previous_[to] == kNoNode) return;
    reconstruct(from, to, overlay, out);
    return;
  }
  // paper: Dijkstra on (reach, length, success) lexicographically — reach maximised, then the shorter path,
  // then the higher prod Ps. Factors are <= 1 and distances >= 0, so labels only worsen along a path and the
  // first settlement of a node is final.
  std::fill(label_.begin(), label_.end(), -1.0);
  std::fill(tie_.begin(), tie_.end(), -1.0);
  std::fill(length_.begin(), length_.end(), std::numeric_limits<double>::infinity());
  std::fill(done_.begin(), done_.end(), 0);
  label_[from] = 1.0;
  tie_[from] = 1.0;
  length_[from] = 0.0;
  heap2_.clear();
  heap2_.push_back({1.0, 0.0, 1.0, from});
  auto better = [](double reach, double length, double success, double reach_b, double length_b, double success_b) {
    if (reach != reach_b) return reach > reach_b;
    if (length != length_b) return length < length_b;
    return success > success_b;
  };
  auto lower = [&](const Entry& a, const Entry& b) {  // max-heap; smaller node id first among equals
    if (a.reach != b.reach || a.length != b.length || a.success != b.success)
      return better(b.reach, b.length, b.success, a.reach, a.length, a.success);
    return a.node > b.node;
  };
  while (!heap2_.empty()) {
    std::pop_heap(heap2_.begin(), heap2_.end(), lower);
    const Entry top = heap2_.back();
    heap2_.pop_back();
    if (done_[top.node] != 0) continue;
    done_[top.node] = 1;
    if (top.node == to) break;
    const core::EdgeId first = env_->first_out_edge(top.node);
    for (core::EdgeId e = first; e < first + env_->degree(top.node); ++e) {
      const core::OutcomeTriple& t = triple(e);
      if (t.success <= 0.0) continue;  // blocked: never part of a path in this profile
      const core::NodeId v = env_->edge(e).to;
      if (done_[v] != 0) continue;
      const double reach = top.reach * (t.success / (t.success + t.fail));
      const double length = top.length + env_->edge(e).distance;
      const double success = top.success * t.success;
      if (better(reach, length, success, label_[v], length_[v], tie_[v])) {
        label_[v] = reach;
        length_[v] = length;
        tie_[v] = success;
        previous_[v] = top.node;
        heap2_.push_back({reach, length, success, v});
        std::push_heap(heap2_.begin(), heap2_.end(), lower);
      }
    }
  }
  if (to != from && previous_[to] == kNoNode) return;
  reconstruct(from, to, overlay, out);
}

}  // namespace carepath::planner
