// york-env/1 reader and writer. Every rejection names the file, the JSON pointer and what is wrong.
#include <carepath/core/environment_io.hpp>

#include <nlohmann/json.hpp>

#include <sys/stat.h>
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <system_error>

namespace carepath::core {
namespace {

using nlohmann::json;

class Reader {
 public:
  explicit Reader(const std::string& source) : source_(source) {}

  [[noreturn]] void fail(const std::string& pointer, const std::string& what) const {
    throw EnvironmentError(source_, pointer, what);
  }

  const json& member(const json& object, const std::string& pointer, const char* key) const {
    auto it = object.find(key);
    if (it == object.end()) fail(pointer, std::string("missing required field '") + key + "'");
    return *it;
  }

  const json& object_at(const json& value, const std::string& pointer) const {
    if (!value.is_object()) fail(pointer, std::string("expected an object, found ") + value.type_name());
    return value;
  }

  const json& array_at(const json& value, const std::string& pointer) const {
    if (!value.is_array()) fail(pointer, std::string("expected an array, found ") + value.type_name());
    return value;
  }

  std::string string_at(const json& value, const std::string& pointer) const {
    if (!value.is_string()) fail(pointer, std::string("expected a string, found ") + value.type_name());
    return value.get<std::string>();
  }

  double number_at(const json& value, const std::string& pointer) const {
    if (!value.is_number()) fail(pointer, std::string("expected a number, found ") + value.type_name());
    return value.get<double>();
  }

  double probability_at(const json& value, const std::string& pointer) const {
    const double p = number_at(value, pointer);
    if (!std::isfinite(p) || p < 0.0 || p > 1.0) fail(pointer, "probability " + format(p) + " is outside [0, 1]");
    return p;
  }

  NodeId node_id_at(const json& value, const std::string& pointer) const {
    if (!value.is_number_integer()) {
      fail(pointer, std::string("expected an integer node id, found ") +
                        (value.is_number() ? "a fractional number" : value.type_name()));
    }
    const auto id = value.get<std::int64_t>();
    if (id == 0) fail(pointer, "node id 0 is reserved for the failure state; ids start at 1");
    if (id < 0 || id > std::int64_t{std::numeric_limits<NodeId>::max() - 2}) {
      fail(pointer, "node id " + std::to_string(id) + " is out of range");
    }
    return static_cast<NodeId>(id);
  }

  // Runs a builder call, attributing its problem to `pointer`.
  template <class F>
  void at(const std::string& pointer, F&& call) const {
    try {
      call();
    } catch (const EnvironmentError& e) {
      fail(pointer, e.problem());
    }
  }

  static std::string format(double x) {
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.17g", x);
    return buffer;
  }

 private:
  const std::string& source_;
};

std::string line_and_column(std::string_view text, std::size_t byte) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i + 1 < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

std::vector<std::string> read_risk_levels(const Reader& r, const json& root, EnvironmentBuilder& builder) {
  std::vector<std::string> names;
  const json& levels_root = r.object_at(r.member(root, "", "risk_levels"), "/risk_levels");
  const json& in_use = r.object_at(r.member(levels_root, "/risk_levels", "in_use"), "/risk_levels/in_use");
  const json& levels = r.array_at(r.member(in_use, "/risk_levels/in_use", "levels"), "/risk_levels/in_use/levels");
  if (levels.empty()) r.fail("/risk_levels/in_use/levels", "no risk levels defined");
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const std::string p = "/risk_levels/in_use/levels/" + std::to_string(i);
    const json& level = r.object_at(levels[i], p);
    std::string name = r.string_at(r.member(level, p, "name"), p + "/name");
    names.push_back(name);
    const double success = r.probability_at(r.member(level, p, "success"), p + "/success");
    const bool has_retry = level.contains("retry"), has_fail = level.contains("fail");
    if (has_retry != has_fail) {
      r.fail(p, "give both 'retry' and 'fail' (an explicit triple) or neither (Pr = 1 - Ps, Pf = 0)");
    }
    if (has_retry) {
      const double retry = r.probability_at(level["retry"], p + "/retry");
      const double fail = r.probability_at(level["fail"], p + "/fail");
      r.at(p, [&] { builder.add_risk_level(std::move(name), OutcomeTriple{success, retry, fail}, true); });
    } else {
      r.at(p, [&] { builder.add_risk_level_from_success(std::move(name), success); });
    }
  }
  return names;
}

std::optional<NodeId> optional_node(const Reader& r, const json& object, const std::string& pointer, const char* key) {
  auto it = object.find(key);
  if (it == object.end() || it->is_null()) return std::nullopt;
  return r.node_id_at(*it, pointer + "/" + key);
}

/// A node id that must name one of the environment's `node_count` nodes (ids are contiguous from 1).
NodeId existing_node_at(const Reader& r, const json& value, const std::string& pointer, std::size_t node_count,
                        std::string_view role) {
  const NodeId id = r.node_id_at(value, pointer);
  if (id > node_count) {
    r.fail(pointer, std::string(role) + " " + std::to_string(id) + " is not a node (the environment has nodes 1.." +
                        std::to_string(node_count) + ")");
  }
  return id;
}

std::uint32_t count_at(const Reader& r, const json& value, const std::string& pointer, std::string_view what) {
  if (!value.is_number_integer()) {
    r.fail(pointer, std::string("expected an integer ") + std::string(what) + ", found " + value.type_name());
  }
  const auto v = value.get<std::int64_t>();
  if (v < 0) {
    r.fail(pointer, std::string(what) + " " + std::to_string(v) +
                        (what == "step" ? " is before step 0 (the mission's start)" : " is negative"));
  }
  if (v > std::numeric_limits<std::uint32_t>::max())
    r.fail(pointer, std::string(what) + " " + std::to_string(v) + " is out of range");
  return static_cast<std::uint32_t>(v);
}

/// carepath-mission/1: `phases` and `events` (docs/formats.md).
void read_phases_and_events(const Reader& r, const json& m, const std::string& p, std::size_t node_count,
                            Mission& mission) {
  auto hp = m.find("human_present");
  if (hp != m.end()) {
    if (!hp->is_boolean())
      r.fail(p + "/human_present", std::string("expected true or false, found ") + hp->type_name());
    mission.human_present = hp->get<bool>();
  }
  if (auto it = m.find("phases"); it != m.end()) {
    if (m.contains("unordered_tasks") || (m.contains("end") && !m["end"].is_null())) {
      r.fail(p + "/phases", "give either 'phases' or 'unordered_tasks' and 'end', not both");
    }
    const json& phases = r.array_at(*it, p + "/phases");
    if (phases.empty()) r.fail(p + "/phases", "no phases: a mission with 'phases' needs at least one");
    for (std::size_t i = 0; i < phases.size(); ++i) {
      const std::string q = p + "/phases/" + std::to_string(i);
      const json& ph = r.object_at(phases[i], q);
      MissionPhase phase;
      for (auto [key, list, role] :
           {std::tuple{"unordered", &phase.unordered, "task"}, std::tuple{"human", &phase.human, "human task"}}) {
        if (auto l = ph.find(key); l != ph.end()) {
          const json& nodes = r.array_at(*l, q + "/" + key);
          for (std::size_t j = 0; j < nodes.size(); ++j) {
            list->push_back(existing_node_at(r, nodes[j], q + "/" + key + "/" + std::to_string(j), node_count, role));
          }
        }
      }
      auto end = ph.find("end");
      if (end == ph.end() || end->is_null())
        r.fail(q + "/end", "the phase has no end (the ordered node that closes it)");
      phase.end = existing_node_at(r, *end, q + "/end", node_count, "phase end");
      if (!phase.human.empty() && !mission.human_present) {
        r.fail(q + "/human", "human tasks in a mission with \"human_present\": false (no human to do them)");
      }
      if (auto w = ph.find("wait_at"); w != ph.end()) {
        const std::string where = r.string_at(*w, q + "/wait_at");
        if (where == "start")
          phase.wait_at = WaitAt::kStart;
        else if (where == "end")
          phase.wait_at = WaitAt::kEnd;
        else
          r.fail(q + "/wait_at", "unknown wait_at '" + where + "' (expected \"start\" or \"end\")");
      }
      mission.phases.push_back(std::move(phase));
    }
  }
  if (auto it = m.find("events"); it != m.end()) {
    const json& events = r.array_at(*it, p + "/events");
    for (std::size_t i = 0; i < events.size(); ++i) {
      const std::string q = p + "/events/" + std::to_string(i);
      const json& ev = r.object_at(events[i], q);
      TaskEvent event;
      const bool at_step = ev.contains("at_step"), at_phase = ev.contains("at_phase");
      if (at_step == at_phase) r.fail(q, "give exactly one of 'at_step' (a step, 0 = before the first) and 'at_phase'");
      if (at_step) {
        event.trigger = TaskEvent::Trigger::kStep;
        event.at = count_at(r, ev["at_step"], q + "/at_step", "step");
      } else {
        event.trigger = TaskEvent::Trigger::kPhaseStart;
        event.at = count_at(r, ev["at_phase"], q + "/at_phase", "phase");
        const std::size_t phases = mission_phases(mission).size();
        if (event.at >= phases) {
          r.fail(q + "/at_phase", "phase " + std::to_string(event.at) + " does not exist (the mission has " +
                                      std::to_string(phases) + " phase" + (phases == 1 ? "" : "s") +
                                      ", numbered from 0)");
        }
      }
      int changes = 0;
      for (auto [key, change] :
           {std::pair{"add", TaskEvent::Change::kAdd}, std::pair{"cancel", TaskEvent::Change::kCancel},
            std::pair{"prioritise", TaskEvent::Change::kPrioritise}}) {
        if (auto c = ev.find(key); c != ev.end()) {
          ++changes;
          event.change = change;
          event.task = existing_node_at(r, *c, q + "/" + key, node_count, "task");
        }
      }
      if (changes != 1) r.fail(q, "give exactly one of 'add', 'cancel' and 'prioritise' (the task node)");
      if (auto ph = ev.find("phase"); ph != ev.end()) {
        if (event.change != TaskEvent::Change::kAdd) r.fail(q + "/phase", "'phase' is for 'add' events only");
        event.phase = count_at(r, *ph, q + "/phase", "phase");
        const std::size_t phases = mission_phases(mission).size();
        if (*event.phase >= phases) {
          r.fail(q + "/phase", "phase " + std::to_string(*event.phase) + " does not exist (the mission has " +
                                   std::to_string(phases) + ", numbered from 0)");
        }
      }
      mission.events.push_back(event);
    }
  }
}

Mission read_mission(const Reader& r, const json& value, const std::string& p, std::size_t node_count) {
  const json& m = r.object_at(value, p);
  Mission mission;
  mission.name = r.string_at(r.member(m, p, "name"), p + "/name");
  const bool extended = m.contains("phases") || m.contains("events") || m.contains("human_present");
  if (auto f = m.find("format"); f != m.end() || extended) {
    if (f == m.end()) {
      r.fail(p, "'phases', 'events' and 'human_present' are carepath's extension: add \"format\": \"" +
                    std::string(kMissionFormat) + "\" to the mission");
    }
    const std::string format = r.string_at(*f, p + "/format");
    if (format != kMissionFormat) {
      r.fail(p + "/format",
             "unknown mission format '" + format + "' (this reader knows '" + std::string(kMissionFormat) + "')");
    }
  }
  if (auto it = m.find("unordered_tasks"); it != m.end()) {
    const json& tasks = r.array_at(*it, p + "/unordered_tasks");
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      mission.unordered_tasks.push_back(
          existing_node_at(r, tasks[i], p + "/unordered_tasks/" + std::to_string(i), node_count, "task"));
    }
  }
  mission.end = optional_node(r, m, p, "end");
  if (auto it = m.find("start"); it != m.end() && !it->is_null()) {
    if (it->is_string()) {
      mission.start_rule = it->get<std::string>();
    } else {
      mission.start = r.node_id_at(*it, p + "/start");
    }
  }
  for (auto [key, start, goal] : {std::tuple{"agent", &mission.agent_start, &mission.agent_goal},
                                  std::tuple{"human", &mission.human_start, &mission.human_goal}}) {
    if (auto it = m.find(key); it != m.end() && !it->is_null()) {
      const std::string q = p + "/" + key;
      const json& who = r.object_at(*it, q);
      *start = optional_node(r, who, q, "start");
      *goal = optional_node(r, who, q, "goal");
    }
  }
  if (auto it = m.find("source"); it != m.end()) mission.source = r.string_at(*it, p + "/source");
  if (auto it = m.find("note"); it != m.end()) mission.note = r.string_at(*it, p + "/note");
  if (extended) read_phases_and_events(r, m, p, node_count, mission);
  return mission;
}

}  // namespace

LoadedEnvironment parse_environment(std::string_view json_text, const std::string& source_name) {
  const Reader r(source_name);
  json root;
  try {
    root = json::parse(json_text.begin(), json_text.end());
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    if (auto pos = what.find("parse error"); pos != std::string::npos) what = what.substr(pos);
    r.fail("", "invalid JSON at " + line_and_column(json_text, e.byte) + ": " + what);
  } catch (const json::out_of_range& e) {
    // A number literal too large for a double (e.g. 1e999): locate it for the message.
    std::string what = e.what();
    std::string where;
    if (auto q = what.find('\''); q != std::string::npos) {
      const std::string literal = what.substr(q + 1, what.rfind('\'') - q - 1);
      if (auto at = json_text.find(literal); at != std::string_view::npos)
        where = " at " + line_and_column(json_text, at + 1);
      what = "number " + literal + " is not a finite double";
    }
    r.fail("", "invalid JSON" + where + ": " + what);
  } catch (const json::exception& e) {
    r.fail("", std::string("invalid JSON: ") + e.what());
  }
  r.object_at(root, "");

  const std::string format = r.string_at(r.member(root, "", "format"), "/format");
  if (format != kEnvironmentFormat) {
    r.fail("/format",
           "unknown format version '" + format + "' (this reader knows '" + std::string(kEnvironmentFormat) + "')");
  }

  EnvironmentBuilder builder;
  if (auto it = root.find("name"); it != root.end()) builder.set_name(r.string_at(*it, "/name"));
  if (auto it = root.find("description"); it != root.end()) builder.set_description(r.string_at(*it, "/description"));
  if (auto it = root.find("directed"); it != root.end()) {
    if (!it->is_boolean()) r.fail("/directed", std::string("expected true or false, found ") + it->type_name());
    builder.set_directed(it->get<bool>());
  }
  if (auto it = root.find("positions"); it != root.end() && !it->is_null()) {
    const json& positions = r.object_at(*it, "/positions");
    if (auto f = positions.find("frame"); f != positions.end()) {
      builder.set_positions_frame(r.string_at(*f, "/positions/frame"));
    }
  }

  const std::vector<std::string> risk_names = read_risk_levels(r, root, builder);

  const json& nodes = r.array_at(r.member(root, "", "nodes"), "/nodes");
  if (nodes.empty()) r.fail("/nodes", "no nodes defined");
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const std::string p = "/nodes/" + std::to_string(i);
    const json& node = r.object_at(nodes[i], p);
    const NodeId id = r.node_id_at(r.member(node, p, "id"), p + "/id");
    // Ids are contiguous from 1: one above the node count is an error before anything is sized by it (a
    // node 100000000 in a two-node file took 5.5 GB before this check moved here).
    if (id > nodes.size()) {
      r.fail(p + "/id", "node ids are not contiguous from 1: id " + std::to_string(id) + " exceeds the node count " +
                            std::to_string(nodes.size()));
    }
    std::optional<Position> position;
    const bool has_x = node.contains("x"), has_y = node.contains("y");
    if (has_x != has_y) r.fail(p, "a position needs both 'x' and 'y'");
    if (has_x) position = Position{r.number_at(node["x"], p + "/x"), r.number_at(node["y"], p + "/y")};
    std::string label;
    if (auto it = node.find("label"); it != node.end()) label = r.string_at(*it, p + "/label");
    r.at(p + "/id", [&] { builder.add_node(id, position, std::move(label)); });
  }
  const json& edges = r.array_at(r.member(root, "", "edges"), "/edges");
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const std::string p = "/edges/" + std::to_string(i);
    const json& edge = r.object_at(edges[i], p);
    const NodeId from = r.node_id_at(r.member(edge, p, "from"), p + "/from");
    const NodeId to = r.node_id_at(r.member(edge, p, "to"), p + "/to");
    const double distance = r.number_at(r.member(edge, p, "distance"), p + "/distance");
    if (!is_valid_distance(distance)) {
      r.fail(p + "/distance",
             "distance " + Reader::format(distance) + " is not a positive finite number of at most 1e12");
    }
    const std::string risk = r.string_at(r.member(edge, p, "risk"), p + "/risk");
    std::string field = p;
    if (from > nodes.size())
      field = p + "/from";
    else if (to > nodes.size())
      field = p + "/to";
    else if (std::find(risk_names.begin(), risk_names.end(), risk) == risk_names.end())
      field = p + "/risk";
    r.at(field, [&] { builder.add_edge(from, to, distance, risk); });
  }

  if (auto it = root.find("safe_nodes"); it != root.end() && !it->is_null()) {
    const json& safe = r.array_at(*it, "/safe_nodes");
    for (std::size_t i = 0; i < safe.size(); ++i) {
      const std::string p = "/safe_nodes/" + std::to_string(i);
      const NodeId id = r.node_id_at(safe[i], p);
      r.at(p, [&] { builder.add_safe_node(id); });
    }
  }
  if (auto it = root.find("missions"); it != root.end() && !it->is_null()) {
    const json& missions = r.array_at(*it, "/missions");
    for (std::size_t i = 0; i < missions.size(); ++i) {
      const std::string p = "/missions/" + std::to_string(i);
      Mission mission = read_mission(r, missions[i], p, nodes.size());
      r.at(p, [&] { builder.add_mission(std::move(mission)); });
    }
  }

  auto build = [&]() -> Environment {
    try {
      return builder.build();
    } catch (const EnvironmentError& e) {
      r.fail("/nodes", e.problem());
    }
  };
  LoadedEnvironment loaded{build(), {}};
  if (const auto components = loaded.environment.connected_component_count(); components > 1) {
    loaded.warnings.push_back(source_name + ": warning: the graph is not connected (" + std::to_string(components) +
                              " components); some places cannot be reached from others");
  }
  return loaded;
}

std::string read_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw EnvironmentError(path.string(), "", "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw EnvironmentError(path.string(), "", "cannot open the file for reading");
  // One copy of the file in memory (a stringstream held two: 4.2 GB for a 2 GB file).
  std::string text;
  if (const auto size = std::filesystem::file_size(path, ec); !ec) text.reserve(static_cast<std::size_t>(size));
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) text.append(chunk, static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw EnvironmentError(path.string(), "", "read error");
  return text;
}

LoadedEnvironment read_environment(const std::filesystem::path& path) {
  return parse_environment(read_file(path), path.string());
}

namespace {
json node_ref(const std::optional<NodeId>& id) {
  return id ? json(*id) : json(nullptr);
}
}  // namespace

namespace {

json phases_json(const std::vector<MissionPhase>& phases) {
  json out = json::array();
  for (const auto& ph : phases) {
    json phase{{"unordered", ph.unordered}, {"human", ph.human}, {"end", ph.end}};
    phase["wait_at"] = ph.wait_at == WaitAt::kStart ? "start" : "end";
    out.push_back(std::move(phase));
  }
  return out;
}

json events_json(const std::vector<TaskEvent>& events) {
  json out = json::array();
  for (const auto& ev : events) {
    json event;
    event[ev.trigger == TaskEvent::Trigger::kStep ? "at_step" : "at_phase"] = ev.at;
    event[ev.change == TaskEvent::Change::kAdd      ? "add"
          : ev.change == TaskEvent::Change::kCancel ? "cancel"
                                                    : "prioritise"] = ev.task;
    if (ev.phase) event["phase"] = *ev.phase;
    out.push_back(std::move(event));
  }
  return out;
}

}  // namespace

std::string mission_phases_to_json(const std::vector<MissionPhase>& phases, const std::vector<TaskEvent>& events) {
  return json{{"phases", phases_json(phases)}, {"events", events_json(events)}}.dump();
}

void mission_phases_from_json(std::string_view text, const std::string& source, std::vector<MissionPhase>& phases,
                              std::vector<TaskEvent>& events) {
  const Reader r(source);
  json value;
  try {
    value = json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {
    r.fail("", std::string("invalid JSON: ") + e.what());
  }
  r.object_at(value, "");
  Mission mission;
  read_phases_and_events(r, value, "", kMaxNodeId, mission);
  if (mission.phases.empty()) r.fail("/phases", "missing: a mission of phases needs at least one");
  phases = std::move(mission.phases);
  events = std::move(mission.events);
}

std::string environment_to_json(const Environment& env) {
  json root = json::object();
  root["format"] = kEnvironmentFormat;
  root["name"] = env.name();
  root["description"] = env.description();
  root["directed"] = env.directed();
  root["node_ids"] = "contiguous from 1; 0 is reserved for the failure state";
  if (env.has_positions() || !env.positions_frame().empty()) {
    root["positions"] = json{{"frame", env.positions_frame()}};
  } else {
    root["positions"] = nullptr;
  }
  json nodes = json::array();
  for (NodeId id = 1; id <= env.node_count(); ++id) {
    json node{{"id", id}};
    if (const auto& pos = env.position(id)) {
      node["x"] = pos->x;
      node["y"] = pos->y;
    }
    if (!env.label(id).empty()) node["label"] = env.label(id);
    nodes.push_back(std::move(node));
  }
  root["nodes"] = std::move(nodes);
  json edges = json::array();
  for (const auto& e : env.edges()) {
    if (!env.directed() && e.from > e.to) continue;  // each unordered pair once
    edges.push_back(
        json{{"from", e.from}, {"to", e.to}, {"distance", e.distance}, {"risk", env.risk_levels()[e.risk].name}});
  }
  root["edges"] = std::move(edges);
  json levels = json::array();
  for (const auto& level : env.risk_levels()) {
    json l{{"name", level.name}, {"success", level.outcome.success}};
    if (level.explicit_triple) {
      l["retry"] = level.outcome.retry;
      l["fail"] = level.outcome.fail;
    }
    levels.push_back(std::move(l));
  }
  root["risk_levels"] = json{{"in_use", json{{"source", "written by carepath"}, {"levels", std::move(levels)}}}};
  root["safe_nodes"] = std::vector<NodeId>(env.safe_nodes().begin(), env.safe_nodes().end());
  json missions = json::array();
  for (const auto& m : env.missions()) {
    json mission{{"name", m.name}, {"unordered_tasks", m.unordered_tasks}, {"end", node_ref(m.end)}};
    if (m.start)
      mission["start"] = *m.start;
    else if (!m.start_rule.empty())
      mission["start"] = m.start_rule;
    if (m.agent_start || m.agent_goal)
      mission["agent"] = json{{"start", node_ref(m.agent_start)}, {"goal", node_ref(m.agent_goal)}};
    if (m.human_start || m.human_goal)
      mission["human"] = json{{"start", node_ref(m.human_start)}, {"goal", node_ref(m.human_goal)}};
    if (!m.source.empty()) mission["source"] = m.source;
    if (!m.note.empty()) mission["note"] = m.note;
    if (!m.phases.empty() || !m.events.empty() || !m.human_present) {
      mission["format"] = kMissionFormat;
      if (!m.human_present) mission["human_present"] = false;
      if (!m.phases.empty()) {
        mission.erase("unordered_tasks");
        mission.erase("end");
        mission["phases"] = phases_json(m.phases);
      }
      if (!m.events.empty()) mission["events"] = events_json(m.events);
    }
    missions.push_back(std::move(mission));
  }
  root["missions"] = std::move(missions);
  return root.dump(2) + "\n";
}

void write_environment(std::ostream& out, const Environment& environment) {
  out << environment_to_json(environment);
}

void save_environment(const std::filesystem::path& path, const Environment& environment) {
  try {
    write_file_atomically(path, environment_to_json(environment));
  } catch (const std::runtime_error& e) {
    throw EnvironmentError(path.string(), "", e.what());
  }
}

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  namespace fs = std::filesystem;
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::string temp_name(1, '.');
  temp_name += path.filename().string();
  temp_name += ".XXXXXX";
  std::string temp = (dir / temp_name).string();
  const int fd = ::mkstemp(temp.data());
  if (fd < 0) throw std::runtime_error(path.string() + ": cannot create a temporary file in " + dir.string());
  std::size_t written = 0;
  while (written < content.size()) {
    const auto n = ::write(fd, content.data() + written, content.size() - written);
    if (n <= 0) {
      ::close(fd);
      ::unlink(temp.c_str());
      throw std::runtime_error(path.string() + ": write failed");
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    ::unlink(temp.c_str());
    throw std::runtime_error(path.string() + ": write failed");
  }
  ::chmod(temp.c_str(), 0644);
  std::error_code ec;
  fs::rename(temp, path, ec);
  if (ec) {
    ::unlink(temp.c_str());
    throw std::runtime_error(path.string() + ": cannot replace the file: " + ec.message());
  }
}

}  // namespace carepath::core
