// Environment storage (CSR of directed edges sorted by (from, to), O(1) lookup) and its validating builder.
#include <carepath/core/environment.hpp>
#include <carepath/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace carepath::core {
namespace {
std::uint64_t pair_key(NodeId u, NodeId v) {
  return (std::uint64_t{u} << 32) | v;
}
EnvironmentError problem(std::string text) {
  return EnvironmentError({}, {}, std::move(text));
}
}  // namespace

EdgeId Environment::find_edge(NodeId u, NodeId v) const noexcept {
  if (!has_node(u) || !has_node(v)) return kNoEdge;
  if (!dense_lookup_.empty()) return dense_lookup_[std::size_t{u} * (node_count_ + 1) + v];
  auto it = sparse_lookup_.find(pair_key(u, v));
  return it == sparse_lookup_.end() ? kNoEdge : it->second;
}

std::optional<RiskLevelId> Environment::find_risk_level(std::string_view level_name) const noexcept {
  for (std::size_t i = 0; i < risk_levels_.size(); ++i) {
    if (risk_levels_[i].name == level_name) return static_cast<RiskLevelId>(i);
  }
  return std::nullopt;
}

bool Environment::has_positions() const noexcept {
  if (node_count_ == 0) return false;
  return std::all_of(positions_.begin() + 1, positions_.end(), [](const auto& p) { return p.has_value(); });
}

bool Environment::is_safe(NodeId id) const noexcept {
  return std::binary_search(safe_nodes_.begin(), safe_nodes_.end(), id);
}

const Mission* Environment::find_mission(std::string_view mission_name) const noexcept {
  for (const auto& m : missions_) {
    if (m.name == mission_name) return &m;
  }
  return nullptr;
}

std::size_t Environment::connected_component_count() const {
  // Union-find over the undirected shadow of the edges (weak connectivity).
  std::vector<NodeId> parent(node_count_ + 1);
  for (NodeId i = 0; i <= node_count_; ++i) parent[i] = i;
  auto root = [&](NodeId x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::size_t components = node_count_;
  for (const auto& e : edges_) {
    NodeId a = root(e.from), b = root(e.to);
    if (a != b) {
      parent[a] = b;
      --components;
    }
  }
  return components;
}

bool operator==(const Environment& a, const Environment& b) {
  return a.name_ == b.name_ && a.description_ == b.description_ && a.directed_ == b.directed_ &&
         a.node_count_ == b.node_count_ && a.risk_levels_ == b.risk_levels_ && a.positions_ == b.positions_ &&
         a.positions_frame_ == b.positions_frame_ && a.labels_ == b.labels_ && a.edges_ == b.edges_ &&
         a.safe_nodes_ == b.safe_nodes_ && a.missions_ == b.missions_;
}

void Environment::index_edges() {
  std::sort(edges_.begin(), edges_.end(), [](const DirectedEdge& x, const DirectedEdge& y) {
    return pair_key(x.from, x.to) < pair_key(y.from, y.to);
  });
  first_out_.assign(node_count_ + 2, 0);
  for (const auto& e : edges_) ++first_out_[e.from + 1];
  for (std::size_t i = 1; i < first_out_.size(); ++i) first_out_[i] += first_out_[i - 1];
  dense_lookup_.clear();
  sparse_lookup_.clear();
  if (node_count_ <= kDenseLookupMaxNodes) {
    dense_lookup_.assign((node_count_ + 1) * (node_count_ + 1), kNoEdge);
    for (std::size_t i = 0; i < edges_.size(); ++i) {
      dense_lookup_[std::size_t{edges_[i].from} * (node_count_ + 1) + edges_[i].to] = static_cast<EdgeId>(i);
    }
  } else {
    sparse_lookup_.reserve(edges_.size());
    for (std::size_t i = 0; i < edges_.size(); ++i) {
      sparse_lookup_.emplace(pair_key(edges_[i].from, edges_[i].to), static_cast<EdgeId>(i));
    }
  }
}

EnvironmentBuilder& EnvironmentBuilder::set_name(std::string name) {
  env_.name_ = std::move(name);
  return *this;
}
EnvironmentBuilder& EnvironmentBuilder::set_description(std::string description) {
  env_.description_ = std::move(description);
  return *this;
}
EnvironmentBuilder& EnvironmentBuilder::set_directed(bool directed) {
  if (!env_.edges_.empty()) throw problem("set_directed must come before the first edge");
  env_.directed_ = directed;
  return *this;
}
EnvironmentBuilder& EnvironmentBuilder::set_positions_frame(std::string frame) {
  env_.positions_frame_ = std::move(frame);
  return *this;
}

RiskLevelId EnvironmentBuilder::add_risk_level(std::string name, OutcomeTriple outcome, bool explicit_triple) {
  if (name.empty()) throw problem("risk level name is empty");
  if (env_.find_risk_level(name)) throw problem("duplicate risk level '" + name + "'");
  auto check = [&](double p, const char* what) {
    if (!std::isfinite(p) || p < 0.0 || p > 1.0) {
      throw problem(std::string(what) + " probability " + std::to_string(p) + " of risk level '" + name +
                    "' is outside [0, 1]");
    }
  };
  check(outcome.success, "success");
  check(outcome.retry, "retry");
  check(outcome.fail, "fail");
  if (!is_valid_outcome(outcome)) {
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, "outcome triple of risk level '%s' sums to %.17g, not 1 (tolerance 1e-12)",
                  name.c_str(), outcome.success + outcome.retry + outcome.fail);
    throw problem(buffer);
  }
  env_.risk_levels_.push_back(RiskLevel{std::move(name), outcome, explicit_triple});
  return static_cast<RiskLevelId>(env_.risk_levels_.size() - 1);
}

RiskLevelId EnvironmentBuilder::add_risk_level_from_success(std::string name, double success) {
  if (!std::isfinite(success) || success < 0.0 || success > 1.0) {
    throw problem("success probability " + std::to_string(success) + " of risk level '" + name + "' is outside [0, 1]");
  }
  return add_risk_level(std::move(name), outcome_from_success(success), false);
}

EnvironmentBuilder& EnvironmentBuilder::add_node(NodeId id, std::optional<Position> position, std::string label) {
  if (id == kFailureNode) throw problem("node id 0 is reserved for the failure state; ids start at 1");
  if (id > kMaxNodeId) {
    throw problem("node id " + std::to_string(id) + " is larger than the most nodes an environment may have (" +
                  std::to_string(kMaxNodeId) + ")");
  }
  if (!env_.edges_.empty()) throw problem("add all nodes before the first edge");
  if (position && (!std::isfinite(position->x) || !std::isfinite(position->y))) {
    throw problem("position of node " + std::to_string(id) + " is not finite");
  }
  if (id >= node_seen_.size()) {
    node_seen_.resize(std::size_t{id} + 1, false);
    env_.positions_.resize(std::size_t{id} + 1);
    env_.labels_.resize(std::size_t{id} + 1);
  }
  if (node_seen_[id]) throw problem("duplicate node id " + std::to_string(id));
  node_seen_[id] = true;
  env_.positions_[id] = position;
  env_.labels_[id] = std::move(label);
  ++env_.node_count_;
  return *this;
}

void EnvironmentBuilder::require_node(NodeId id, std::string_view role) const {
  if (id >= node_seen_.size() || !node_seen_[id]) {
    throw problem(std::string(role) + " " + std::to_string(id) + " is not a node");
  }
}

EnvironmentBuilder& EnvironmentBuilder::add_edge(NodeId from, NodeId to, double distance, std::string_view risk) {
  require_node(from, "edge start");
  require_node(to, "edge end");
  if (from == to) throw problem("self-loop at node " + std::to_string(from));
  if (!is_valid_distance(distance)) {
    throw problem("distance " + std::to_string(distance) + " of edge " + std::to_string(from) + "-" +
                  std::to_string(to) + " is not a positive finite number of at most 1e12");
  }
  auto level = env_.find_risk_level(risk);
  if (!level) throw problem("unknown risk level '" + std::string(risk) + "'");
  const NodeId lo = env_.directed_ ? from : std::min(from, to);
  const NodeId hi = env_.directed_ ? to : std::max(from, to);
  if (!pairs_seen_.emplace(pair_key(lo, hi), true).second) {
    throw problem("duplicate edge " + std::to_string(from) + "-" + std::to_string(to));
  }
  const OutcomeTriple outcome = env_.risk_levels_[*level].outcome;
  env_.edges_.push_back(DirectedEdge{from, to, distance, *level, outcome});
  if (!env_.directed_) env_.edges_.push_back(DirectedEdge{to, from, distance, *level, outcome});
  return *this;
}

EnvironmentBuilder::EnvironmentBuilder(const Environment& base) : env_(base), node_seen_(base.node_count() + 1, true) {
  node_seen_[0] = false;
  for (const DirectedEdge& e : base.edges()) {
    const NodeId lo = base.directed() ? e.from : std::min(e.from, e.to);
    const NodeId hi = base.directed() ? e.to : std::max(e.from, e.to);
    pairs_seen_.emplace(pair_key(lo, hi), true);
  }
  // build() indexes the edges again, from the edge list alone.
  env_.dense_lookup_.clear();
  env_.sparse_lookup_.clear();
}

EnvironmentBuilder& EnvironmentBuilder::add_safe_node(NodeId id) {
  require_node(id, "safe node");
  if (std::find(env_.safe_nodes_.begin(), env_.safe_nodes_.end(), id) != env_.safe_nodes_.end()) {
    throw problem("safe node " + std::to_string(id) + " listed twice");
  }
  env_.safe_nodes_.push_back(id);
  return *this;
}

std::vector<MissionPhase> mission_phases(const Mission& mission) {
  if (!mission.phases.empty()) return mission.phases;
  if (!mission.end) return {};
  return {MissionPhase{mission.unordered_tasks, {}, *mission.end, WaitAt::kStart}};
}

EnvironmentBuilder& EnvironmentBuilder::add_mission(Mission mission) {
  if (mission.name.empty()) throw problem("mission has no name");
  if (env_.find_mission(mission.name)) throw problem("duplicate mission '" + mission.name + "'");
  for (NodeId t : mission.unordered_tasks) require_node(t, "task");
  for (const MissionPhase& phase : mission.phases) {
    for (NodeId t : phase.unordered) require_node(t, "task");
    for (NodeId t : phase.human) require_node(t, "human task");
    require_node(phase.end, "phase end");
    if (!phase.human.empty() && !mission.human_present) throw problem("a human task in a mission without a human");
  }
  for (const TaskEvent& event : mission.events) {
    require_node(event.task, "event task");
    if (event.trigger == TaskEvent::Trigger::kPhaseStart && event.at >= mission.phases.size())
      throw problem("an event at phase " + std::to_string(event.at) + " of a mission with " +
                    std::to_string(mission.phases.size()) + " phases");
  }
  for (const auto* opt : {&mission.end, &mission.start, &mission.agent_start, &mission.agent_goal, &mission.human_start,
                          &mission.human_goal}) {
    if (*opt) require_node(**opt, "mission node");
  }
  env_.missions_.push_back(std::move(mission));
  return *this;
}

Environment EnvironmentBuilder::build() {
  if (env_.node_count_ == 0) throw problem("the environment has no nodes");
  // Ids must be exactly 1..N: the largest id seen equals the count.
  if (node_seen_.size() != env_.node_count_ + 1) {
    NodeId missing = 1;
    while (missing < node_seen_.size() && node_seen_[missing]) ++missing;
    throw problem("node ids are not contiguous from 1: id " + std::to_string(missing) + " is missing but id " +
                  std::to_string(node_seen_.size() - 1) + " exists");
  }
  std::sort(env_.safe_nodes_.begin(), env_.safe_nodes_.end());
  env_.index_edges();
  Environment result = std::move(env_);
  env_ = Environment{};
  node_seen_.clear();
  pairs_seen_.clear();
  return result;
}

}  // namespace carepath::core
