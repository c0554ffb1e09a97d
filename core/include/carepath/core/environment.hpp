// The home as a graph: places (nodes 1..N, 0 reserved for the validation models' failure state) and
// moves (directed edge records with distance, risk level and outcome triple), as in the paper's Section 2.
#pragma once

#include <carepath/core/outcome.hpp>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace carepath::core {

using NodeId = std::uint32_t;       ///< 1..node_count(); 0 is never a node.
using EdgeId = std::uint32_t;       ///< Index of a directed edge record, 0..directed_edge_count()-1.
using RiskLevelId = std::uint32_t;  ///< Index into risk_levels().

inline constexpr NodeId kFailureNode = 0;
/// The largest node id an environment may have (ids are contiguous from 1, so also the most nodes): the
/// builder sizes its tables by the largest id, and refuses one above this before allocating anything.
inline constexpr NodeId kMaxNodeId = NodeId{1} << 24;
inline constexpr EdgeId kNoEdge = std::numeric_limits<EdgeId>::max();
/// The largest edge distance accepted (a million km in metres). Path lengths and expected distances are
/// sums of distances and must stay finite: edges of 1e308 each made a path's length overflow to infinity
/// and the shortest path read "no path".
inline constexpr double kMaxEdgeDistance = 1e12;
/// A distance an edge may have: positive, finite and at most kMaxEdgeDistance (NaN fails every compare).
[[nodiscard]] constexpr bool is_valid_distance(double d) noexcept {
  return d > 0.0 && d <= kMaxEdgeDistance;
}

struct Position {
  double x = 0.0;
  double y = 0.0;
  friend bool operator==(const Position&, const Position&) = default;
};

/// A named risk level and the outcome triple of every move at that level.
struct RiskLevel {
  std::string name;
  OutcomeTriple outcome;
  /// True when the file gave the whole triple; false when it gave only Ps and the original rule
  /// (Pr = 1 - Ps, Pf = 0) derived the rest. Writers keep the distinction.
  bool explicit_triple = false;
  friend bool operator==(const RiskLevel&, const RiskLevel&) = default;
};

/// One direction of a move. An undirected edge of the file is stored as two of these.
struct DirectedEdge {
  NodeId from = 0;
  NodeId to = 0;
  double distance = 0.0;
  RiskLevelId risk = 0;
  OutcomeTriple outcome;  ///< The base map's triple (the risk level's); a heat overlay may override it.
  friend bool operator==(const DirectedEdge&, const DirectedEdge&) = default;
};

/// Where the robot waits while the human does a phase's human (H) tasks.
enum class WaitAt : std::uint8_t {
  kStart,  ///< at the phase's start, before its own tasks (the original's rule: the agent waits for the human)
  kEnd,    ///< at the phase's end, after its own tasks; the next phase starts when both are done
};

/// One phase of a multi-phase mission (framework-spec §6, completed): the robot's unordered (U) tasks in any
/// order, the human's (H) tasks in the listed order, and the ordered (O) node that closes the phase. The next
/// phase starts where this one ends.
struct MissionPhase {
  std::vector<NodeId> unordered;
  std::vector<NodeId> human;
  NodeId end = 0;
  WaitAt wait_at = WaitAt::kStart;
  friend bool operator==(const MissionPhase&, const MissionPhase&) = default;
};

/// A change of the tasks during a mission: at the start of a step (k >= 0; 0 is before the first step) or
/// when a phase starts, a robot task is added (to the current phase, or to `phase`), cancelled (wherever it
/// is still to do), or prioritised (visited next, before the re-ordered rest).
struct TaskEvent {
  enum class Trigger : std::uint8_t { kStep, kPhaseStart };
  enum class Change : std::uint8_t { kAdd, kCancel, kPrioritise };
  Trigger trigger = Trigger::kStep;
  std::uint32_t at = 0;  ///< the step (kStep) or the phase index, 0-based (kPhaseStart)
  Change change = Change::kAdd;
  NodeId task = 0;
  std::optional<std::uint32_t> phase;  ///< kAdd only: the phase (0-based) that gets the task; default the current
  friend bool operator==(const TaskEvent&, const TaskEvent&) = default;
};

/// A named mission: unordered tasks, an optional end, and the optional agent/human examples of the file —
/// or, as carepath's extension (format carepath-mission/1), phases and timed task events.
struct Mission {
  std::string name;
  std::vector<NodeId> unordered_tasks;
  std::optional<NodeId> end;
  std::vector<MissionPhase> phases;  ///< carepath-mission/1; when given, unordered_tasks and end are empty
  std::vector<TaskEvent> events;     ///< carepath-mission/1
  bool human_present = true;         ///< carepath-mission/1: false when no human shares the home (no H tasks)
  std::optional<NodeId> start;       ///< A fixed start node, when the file names one.
  std::string start_rule;            ///< Free-text start rule ("random node ..."), when start is not a node.
  std::optional<NodeId> agent_start, agent_goal, human_start, human_goal;
  std::string source;
  std::string note;
  friend bool operator==(const Mission&, const Mission&) = default;
};

/// The mission's phases: its own (carepath-mission/1), else one phase of its unordered tasks closed by its end;
/// empty when it has neither phases nor an end.
[[nodiscard]] std::vector<MissionPhase> mission_phases(const Mission& mission);

/// An immutable, validated home graph. Build one with EnvironmentBuilder or read_environment().
class Environment {
 public:
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] const std::string& description() const noexcept { return description_; }
  [[nodiscard]] bool directed() const noexcept { return directed_; }

  [[nodiscard]] std::size_t node_count() const noexcept { return node_count_; }
  [[nodiscard]] bool has_node(NodeId id) const noexcept { return id >= 1 && id <= node_count_; }
  [[nodiscard]] std::size_t directed_edge_count() const noexcept { return edges_.size(); }
  /// Edges as the file lists them: each unordered pair once when undirected.
  [[nodiscard]] std::size_t edge_count() const noexcept { return directed_ ? edges_.size() : edges_.size() / 2; }

  /// All directed edge records, sorted by (from, to).
  [[nodiscard]] std::span<const DirectedEdge> edges() const noexcept { return edges_; }
  [[nodiscard]] const DirectedEdge& edge(EdgeId id) const noexcept { return edges_[id]; }
  /// The out-edges of u in ascending order of their head (the original code's neighbour order).
  [[nodiscard]] std::span<const DirectedEdge> out_edges(NodeId u) const noexcept {
    return std::span<const DirectedEdge>(edges_).subspan(first_out_[u], first_out_[u + 1] - first_out_[u]);
  }
  /// Id of the first out-edge of u; the out-edges of u are first_out_edge(u) .. first_out_edge(u+1)-1.
  [[nodiscard]] EdgeId first_out_edge(NodeId u) const noexcept { return first_out_[u]; }
  [[nodiscard]] std::size_t degree(NodeId u) const noexcept { return first_out_[u + 1] - first_out_[u]; }
  /// The directed edge u -> v, or kNoEdge. O(1).
  [[nodiscard]] EdgeId find_edge(NodeId u, NodeId v) const noexcept;
  /// The edge v -> u for the edge u -> v, or kNoEdge in a directed graph without it.
  [[nodiscard]] EdgeId reverse_edge(EdgeId id) const noexcept { return find_edge(edges_[id].to, edges_[id].from); }

  [[nodiscard]] std::span<const RiskLevel> risk_levels() const noexcept { return risk_levels_; }
  [[nodiscard]] std::optional<RiskLevelId> find_risk_level(std::string_view name) const noexcept;

  [[nodiscard]] const std::optional<Position>& position(NodeId id) const noexcept { return positions_[id]; }
  /// True when every node has a position.
  [[nodiscard]] bool has_positions() const noexcept;
  [[nodiscard]] const std::string& positions_frame() const noexcept { return positions_frame_; }
  [[nodiscard]] const std::string& label(NodeId id) const noexcept { return labels_[id]; }

  [[nodiscard]] std::span<const NodeId> safe_nodes() const noexcept { return safe_nodes_; }
  [[nodiscard]] bool is_safe(NodeId id) const noexcept;
  [[nodiscard]] std::span<const Mission> missions() const noexcept { return missions_; }
  [[nodiscard]] const Mission* find_mission(std::string_view name) const noexcept;

  /// Number of (weakly) connected components; 1 for a connected home.
  [[nodiscard]] std::size_t connected_component_count() const;

  friend bool operator==(const Environment& a, const Environment& b);

 private:
  friend class EnvironmentBuilder;
  Environment() = default;
  void index_edges();

  std::string name_;
  std::string description_;
  bool directed_ = false;
  std::size_t node_count_ = 0;
  std::vector<RiskLevel> risk_levels_;
  std::vector<std::optional<Position>> positions_;  // indexed by node id; [0] unused
  std::string positions_frame_;
  std::vector<std::string> labels_;  // indexed by node id; [0] unused
  std::vector<DirectedEdge> edges_;  // sorted by (from, to)
  std::vector<EdgeId> first_out_;    // size node_count + 2
  std::vector<NodeId> safe_nodes_;   // ascending
  std::vector<Mission> missions_;
  // O(1) edge lookup: a dense (N+1)x(N+1) table for homes of up to kDenseLookupMaxNodes, else a hash map.
  static constexpr std::size_t kDenseLookupMaxNodes = 2048;
  std::vector<EdgeId> dense_lookup_;
  std::unordered_map<std::uint64_t, EdgeId> sparse_lookup_;
};

/// Assembles and validates an Environment. Add risk levels, then nodes, then edges; build() last.
/// Each method throws EnvironmentError (problem only; readers add file and field) on invalid input.
class EnvironmentBuilder {
 public:
  EnvironmentBuilder() = default;
  /// Starts from a copy of `base`, to add nodes, edges, safe nodes or missions to it.
  explicit EnvironmentBuilder(const Environment& base);
  EnvironmentBuilder& set_name(std::string name);
  EnvironmentBuilder& set_description(std::string description);
  EnvironmentBuilder& set_directed(bool directed);
  EnvironmentBuilder& set_positions_frame(std::string frame);

  /// A level with a whole triple (explicit = true) or one derived from Ps by the original rule.
  RiskLevelId add_risk_level(std::string name, OutcomeTriple outcome, bool explicit_triple = true);
  RiskLevelId add_risk_level_from_success(std::string name, double success);

  EnvironmentBuilder& add_node(NodeId id, std::optional<Position> position = std::nullopt, std::string label = {});
  /// Adds the move from -> to (and to -> from when undirected) at the named risk level.
  EnvironmentBuilder& add_edge(NodeId from, NodeId to, double distance, std::string_view risk);
  EnvironmentBuilder& add_safe_node(NodeId id);
  EnvironmentBuilder& add_mission(Mission mission);

  /// Checks that node ids are exactly 1..N and returns the environment. The builder is left empty.
  [[nodiscard]] Environment build();

 private:
  void require_node(NodeId id, std::string_view role) const;
  Environment env_;
  std::vector<bool> node_seen_;  // indexed by id
  std::unordered_map<std::uint64_t, bool> pairs_seen_;
};

}  // namespace carepath::core
