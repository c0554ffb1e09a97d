// carepath.core: the home graph (york-env/1 files, dicts), its nodes, edges, risk levels, missions and safe
// nodes, and heat overlays — core::Environment and core::HeatOverlay as Python objects.
#include "bindings.hpp"

#include <carepath/core/content_hash.hpp>
#include <carepath/core/environment_io.hpp>
#include <carepath/core/error.hpp>
#include <carepath/core/home_generator.hpp>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>

namespace carepath::python {

using namespace pybind11::literals;

namespace {

EnvironmentPtr make_environment(core::LoadedEnvironment loaded, std::string source) {
  for (const auto& w : loaded.warnings) {
    if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 2) != 0) throw py::error_already_set();
  }
  return std::make_shared<Environment>(
      Environment{std::move(loaded.environment), std::move(source), std::move(loaded.warnings)});
}

EnvironmentPtr load(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) {
    // The CLI's message, as the OSError Python code expects for a missing file.
    const std::string message = fmt::format("{}: cannot open the file for reading", path.string());
    PyErr_SetObject(PyExc_FileNotFoundError,
                    py::make_tuple(2, message, path.string()).ptr());  // errno ENOENT, strerror, filename
    throw py::error_already_set();
  }
  return make_environment(core::read_environment(path), path.string());
}

EnvironmentPtr from_json(const std::string& text, const std::string& source) {
  return make_environment(core::parse_environment(text, source), source);
}

EnvironmentPtr from_dict(const py::dict& d, const std::string& source) {
  std::string text;
  try {
    text = py::module_::import("json").attr("dumps")(d, "allow_nan"_a = false).cast<std::string>();
  } catch (const py::error_already_set& e) {
    throw py::value_error(fmt::format("{}: the dict is not JSON ({})", source, e.what()));
  }
  return from_json(text, source);
}

py::object node_or_none(const std::optional<core::NodeId>& id) {
  return id ? py::object(py::int_(*id)) : py::none();
}

std::string triple_repr(const core::OutcomeTriple& t) {
  return fmt::format("OutcomeTriple(success={}, retry={}, fail={})", t.success, t.retry, t.fail);
}

/// The edge id of `edge`: an int id, or a (u, v) pair of nodes joined by an edge.
core::EdgeId edge_arg(const core::Environment& env, const py::handle& edge) {
  if (py::isinstance<py::tuple>(edge) || py::isinstance<py::list>(edge)) {
    const auto pair = py::reinterpret_borrow<py::sequence>(edge);
    if (py::len(pair) != 2) throw py::value_error("edge: an edge id or a (u, v) pair expected");
    const core::NodeId u = node_arg(env, pair[0], "edge[0]");
    const core::NodeId v = node_arg(env, pair[1], "edge[1]");
    const core::EdgeId id = env.find_edge(u, v);
    if (id == core::kNoEdge) throw py::value_error(fmt::format("edge: no edge {} -> {} in '{}'", u, v, env.name()));
    return id;
  }
  long long id = -1;
  try {
    id = edge.cast<long long>();
  } catch (const py::cast_error&) {
    throw py::type_error("edge: an edge id (int) or a (u, v) pair expected");
  }
  if (id < 0 || static_cast<std::size_t>(id) >= env.directed_edge_count()) {
    throw py::value_error(
        fmt::format("edge {}: not an edge id of '{}' (0..{})", id, env.name(), env.directed_edge_count() - 1));
  }
  return static_cast<core::EdgeId>(id);
}

}  // namespace

void bind_core(py::module_& m) {
  m.doc() = "The home graph: environments (york-env/1), nodes, edges, risk levels, missions, heat overlays.";
  auto invalid = py::register_exception<core::EnvironmentError>(m, "InvalidEnvironment", PyExc_ValueError);
  invalid.attr("__doc__") =
      "An environment that cannot be read or built (a ValueError): the message names the file, the JSON pointer\n"
      "and what is wrong, as the CLI prints it after 'carepath: error: '.";

  py::class_<core::OutcomeTriple>(m, "OutcomeTriple",
                                  "A move's outcome probabilities: success (Ps), stay and retry (Pr), failure (Pf).")
      .def(py::init([](double success, double retry, double fail) {
             const core::OutcomeTriple t{success, retry, fail};
             if (!core::is_valid_outcome(t)) {
               throw py::value_error(
                   fmt::format("{} is not a distribution (each in [0, 1], summing to 1 within 1e-12)", triple_repr(t)));
             }
             return t;
           }),
           "success"_a, "retry"_a, "fail"_a = 0.0)
      .def_readonly("success", &core::OutcomeTriple::success, "Ps: the robot arrives at the edge's head")
      .def_readonly("retry", &core::OutcomeTriple::retry, "Pr: the robot stays where it is and may try again")
      .def_readonly("fail", &core::OutcomeTriple::fail,
                    "Pf: catastrophic failure (the validation models' failure state)")
      .def("__iter__",
           [](const core::OutcomeTriple& t) { return py::iter(py::make_tuple(t.success, t.retry, t.fail)); })
      .def("__eq__", [](const core::OutcomeTriple& a, const core::OutcomeTriple& b) { return a == b; })
      .def("__repr__", &triple_repr);

  py::class_<core::RiskLevel>(m, "RiskLevel", "A named risk level and the outcome triple of every move at it.")
      .def_readonly("name", &core::RiskLevel::name, "the level's name as the file gives it (L, ML, ..., VH)")
      .def_readonly("outcome", &core::RiskLevel::outcome, "the OutcomeTriple of every move at this level")
      .def_readonly("explicit_triple", &core::RiskLevel::explicit_triple,
                    "True when the file gave the whole triple; False when Pr = 1 - Ps, Pf = 0 was derived")
      .def("__repr__",
           [](const core::RiskLevel& r) { return fmt::format("RiskLevel('{}', {})", r.name, triple_repr(r.outcome)); });

  py::class_<core::MissionPhase>(m, "MissionPhase", "One phase of a carepath-mission/1 mission.")
      .def_readonly("unordered", &core::MissionPhase::unordered, "the robot's tasks, in any order")
      .def_readonly("human", &core::MissionPhase::human, "the human's tasks, in the listed order")
      .def_readonly("end", &core::MissionPhase::end, "the node that closes the phase")
      .def_property_readonly(
          "wait_at", [](const core::MissionPhase& p) { return p.wait_at == core::WaitAt::kStart ? "start" : "end"; },
          "where the robot waits for the human's tasks: 'start' or 'end' of the phase");

  py::class_<core::TaskEvent>(m, "TaskEvent", "A change of the tasks during a mission (carepath-mission/1).")
      .def_property_readonly(
          "trigger",
          [](const core::TaskEvent& e) {
            return e.trigger == core::TaskEvent::Trigger::kStep ? "at_step" : "at_phase";
          },
          "'at_step' (the start of step `at`) or 'at_phase' (when phase `at` starts)")
      .def_readonly("at", &core::TaskEvent::at, "the step (0 is before the first) or the phase index (0-based)")
      .def_property_readonly(
          "change",
          [](const core::TaskEvent& e) {
            return e.change == core::TaskEvent::Change::kAdd      ? "add"
                   : e.change == core::TaskEvent::Change::kCancel ? "cancel"
                                                                  : "prioritise";
          },
          "'add', 'cancel' or 'prioritise'")
      .def_readonly("task", &core::TaskEvent::task, "the robot task the event changes")
      .def_readonly("phase", &core::TaskEvent::phase,
                    "add only: the phase (0-based) that gets the task; None for the current one");

  py::class_<core::Mission>(m, "Mission", "A named mission of an environment file.")
      .def_readonly("name", &core::Mission::name, "the mission's name in the file")
      .def_readonly("unordered_tasks", &core::Mission::unordered_tasks,
                    "the robot's tasks, in any order (the one-phase form)")
      .def_property_readonly(
          "end", [](const core::Mission& x) { return node_or_none(x.end); },
          "the node that ends the mission (the one-phase form), or None")
      .def_readonly("phases", &core::Mission::phases, "carepath-mission/1 phases (empty for the one-phase form)")
      .def_readonly("events", &core::Mission::events, "timed task changes (carepath-mission/1)")
      .def_readonly("human_present", &core::Mission::human_present, "False when no human shares the home")
      .def_property_readonly(
          "start", [](const core::Mission& x) { return node_or_none(x.start); },
          "a fixed start node when the file names one, else None")
      .def_property_readonly("all_phases", &core::mission_phases,
                             "its phases, or the one phase of its unordered tasks closed by its end")
      .def("__repr__", [](const core::Mission& x) {
        return fmt::format("Mission('{}', tasks=[{}], end={})", x.name, fmt::join(x.unordered_tasks, ", "),
                           x.end ? std::to_string(*x.end) : "None");
      });

  py::class_<Environment, std::shared_ptr<Environment>>(
      m, "Environment",
      "An immutable home graph: nodes 1..N (0 is the validation models' failure state), directed move records\n"
      "with distance, risk level and outcome triple. Read one with Environment.load(path) or from_dict(d).")
      .def_static("load", &load, "path"_a,
                  "Reads a york-env/1 file. InvalidEnvironment (a ValueError) names the file, the JSON pointer and\n"
                  "what is wrong, as the CLI does; a missing file is a FileNotFoundError. Warnings (a disconnected\n"
                  "graph, ...) are issued as UserWarning and kept in .warnings.")
      .def_static("from_dict", &from_dict, "data"_a, "source"_a = "<dict>",
                  "Builds an environment from a dict in the york-env/1 form (what json.load of a file gives).")
      .def_static("from_json", &from_json, "text"_a, "source"_a = "<json>", "Parses york-env/1 JSON text.")
      .def_static(
          "generate",
          [](const std::string& layout, std::uint32_t nodes, std::uint64_t seed) {
            core::HomeOptions o;
            if (layout == "grid") {
              o.layout = core::HomeLayout::kGrid;
            } else if (layout == "corridor-rooms") {
              o.layout = core::HomeLayout::kCorridorRooms;
            } else {
              throw py::value_error(fmt::format("layout '{}': expected 'grid' or 'corridor-rooms'", layout));
            }
            o.nodes = nodes;
            o.seed = seed;
            core::Environment env = core::generate_home(o);
            const std::string name = env.name();
            return std::make_shared<Environment>(Environment{std::move(env), name, {}});
          },
          "layout"_a = "grid", "nodes"_a = 100, "seed"_a = 1,
          "A generated home (carepath generate-home): 'grid' or 'corridor-rooms', exactly `nodes` nodes.")
      .def(
          "to_dict",
          [](const Environment& e) {
            return py::module_::import("json").attr("loads")(core::environment_to_json(e.environment));
          },
          "The environment as a york-env/1 dict (what json.load of the file written by save gives).")
      .def(
          "to_json", [](const Environment& e) { return core::environment_to_json(e.environment); },
          "The environment as york-env/1 JSON text.")
      .def(
          "save",
          [](const Environment& e, const std::filesystem::path& path) { core::save_environment(path, e.environment); },
          "path"_a, "Writes the environment as york-env/1 JSON, atomically.")
      .def_readonly("source", &Environment::source, "the file it was read from, or the source name given")
      .def_readonly("warnings", &Environment::warnings,
                    "the reader's warnings, one line each (also issued as UserWarning)")
      .def_property_readonly(
          "name", [](const Environment& e) { return e.environment.name(); }, "the environment's name")
      .def_property_readonly(
          "description", [](const Environment& e) { return e.environment.description(); }, "the file's description")
      .def_property_readonly(
          "directed", [](const Environment& e) { return e.environment.directed(); },
          "True when edges are one-way; undirected edges are stored both ways")
      .def_property_readonly(
          "node_count", [](const Environment& e) { return e.environment.node_count(); }, "N: the nodes are 1..N")
      .def_property_readonly(
          "edge_count", [](const Environment& e) { return e.environment.edge_count(); },
          "edges as the file lists them (each undirected pair once)")
      .def_property_readonly(
          "directed_edge_count", [](const Environment& e) { return e.environment.directed_edge_count(); },
          "directed edge records (edge ids are 0..this-1)")
      .def_property_readonly(
          "nodes",
          [](const Environment& e) {
            py::list out;
            for (core::NodeId v = 1; v <= e.environment.node_count(); ++v) out.append(v);
            return out;
          },
          "the node ids, 1..N")
      .def(
          "has_node",
          [](const Environment& e, long long id) {
            return id >= 1 && static_cast<std::size_t>(id) <= e.environment.node_count();
          },
          "node"_a, "True when `node` is a node id (1..N).")
      .def_property_readonly(
          "edges",
          [](const Environment& e) {
            py::list out;
            for (core::EdgeId id = 0; id < e.environment.directed_edge_count(); ++id) {
              const auto& d = e.environment.edge(id);
              out.append(py::make_tuple(d.from, d.to));
            }
            return out;
          },
          "every directed edge as a (u, v) pair, in edge-id order (sorted by u, then v)")
      .def(
          "edge",
          [](const Environment& e, const py::handle& edge) {
            const core::EdgeId id = edge_arg(e.environment, edge);
            const auto& d = e.environment.edge(id);
            return py::dict("id"_a = id, "source"_a = d.from, "target"_a = d.to, "distance"_a = d.distance,
                            "risk"_a = e.environment.risk_levels()[d.risk].name, "outcome"_a = d.outcome);
          },
          "edge"_a,
          "One directed edge (an id or a (u, v) pair) as a dict: id, source, target, distance, risk, outcome.")
      .def(
          "find_edge",
          [](const Environment& e, const py::handle& u, const py::handle& v) -> py::object {
            const core::EdgeId id =
                e.environment.find_edge(node_arg(e.environment, u, "u"), node_arg(e.environment, v, "v"));
            return id == core::kNoEdge ? py::none() : py::object(py::int_(id));
          },
          "u"_a, "v"_a, "The id of the directed edge u -> v, or None.")
      .def(
          "neighbours",
          [](const Environment& e, const py::handle& u) {
            std::vector<core::NodeId> out;
            for (const auto& d : e.environment.out_edges(node_arg(e.environment, u, "u"))) out.push_back(d.to);
            return out;
          },
          "u"_a, "The heads of u's out-edges, ascending (the original code's neighbour order).")
      .def(
          "edge_arrays",
          [](const Environment& e) {
            const auto edges = e.environment.edges();
            const auto n = static_cast<py::ssize_t>(edges.size());
            py::array_t<std::uint32_t> from(n), to(n), risk(n);
            py::array_t<double> distance(n), success(n), retry(n), fail(n);
            for (py::ssize_t i = 0; i < n; ++i) {
              const auto& d = edges[static_cast<std::size_t>(i)];
              from.mutable_at(i) = d.from;
              to.mutable_at(i) = d.to;
              risk.mutable_at(i) = d.risk;
              distance.mutable_at(i) = d.distance;
              success.mutable_at(i) = d.outcome.success;
              retry.mutable_at(i) = d.outcome.retry;
              fail.mutable_at(i) = d.outcome.fail;
            }
            return py::dict("source"_a = from, "target"_a = to, "distance"_a = distance, "risk"_a = risk,
                            "success"_a = success, "retry"_a = retry, "fail"_a = fail);
          },
          "Every directed edge as numpy columns (index = edge id): source, target, distance, risk (a risk-level\n"
          "index), success, retry, fail.")
      .def_property_readonly(
          "risk_levels",
          [](const Environment& e) {
            return std::vector<core::RiskLevel>(e.environment.risk_levels().begin(), e.environment.risk_levels().end());
          },
          "the RiskLevels, in file order (an edge's 'risk' names one)")
      .def(
          "position",
          [](const Environment& e, const py::handle& v) -> py::object {
            const auto& p = e.environment.position(node_arg(e.environment, v, "node"));
            return p ? py::object(py::make_tuple(p->x, p->y)) : py::none();
          },
          "node"_a, "The node's (x, y) position, or None.")
      .def(
          "label",
          [](const Environment& e, const py::handle& v) {
            return e.environment.label(node_arg(e.environment, v, "node"));
          },
          "node"_a, "The node's label in the file ('' when it has none).")
      .def_property_readonly(
          "safe_nodes",
          [](const Environment& e) {
            return std::vector<core::NodeId>(e.environment.safe_nodes().begin(), e.environment.safe_nodes().end());
          },
          "where the human may be asked to go (a redirect), ascending")
      .def_property_readonly(
          "missions",
          [](const Environment& e) {
            return std::vector<core::Mission>(e.environment.missions().begin(), e.environment.missions().end());
          },
          "the file's Missions")
      .def(
          "mission",
          [](const Environment& e, const std::string& name) {
            const core::Mission* x = e.environment.find_mission(name);
            if (x == nullptr) {
              std::vector<std::string> names;
              for (const auto& y : e.environment.missions()) names.push_back(y.name);
              throw py::key_error(
                  fmt::format("{}: no mission '{}' (missions: {})", e.source, name, fmt::join(names, ", ")));
            }
            return *x;
          },
          "name"_a, "The mission named `name`; KeyError (naming the missions there are) otherwise.")
      .def_property_readonly(
          "connected_components", [](const Environment& e) { return e.environment.connected_component_count(); },
          "weakly connected components (1 for a connected home)")
      .def_property_readonly(
          "content_hash", [](const Environment& e) { return core::environment_content_hash(e.environment); },
          "SHA-256 of the canonical text (what campaign results record)")
      .def("__eq__", [](const Environment& a, const Environment& b) { return a.environment == b.environment; })
      .def("__repr__", [](const Environment& e) {
        return fmt::format("Environment('{}', {} nodes, {} edges, source='{}')", e.environment.name(),
                           e.environment.node_count(), e.environment.edge_count(), e.source);
      });

  py::class_<HeatOverlay>(m, "HeatOverlay",
                          "Outcome triples as the robot sees them: the base map's, except where set (a heat map).\n"
                          "The environment is never changed; clear() restores the base triples.")
      .def(py::init([](const EnvironmentPtr& env) { return std::make_unique<HeatOverlay>(env); }), "environment"_a)
      .def(
          "set",
          [](HeatOverlay& h, const py::handle& edge, double success, double retry, double fail) {
            const core::EdgeId id = edge_arg(h.environment->environment, edge);
            const core::OutcomeTriple t{success, retry, fail};
            if (!h.overlay.set(id, t)) {
              throw py::value_error(
                  fmt::format("edge {}: {} is not a distribution (each in [0, 1], summing to 1)", id, triple_repr(t)));
            }
          },
          "edge"_a, "success"_a, "retry"_a, "fail"_a = 0.0, "Overrides one directed edge's triple (id or (u, v)).")
      .def(
          "clear", [](HeatOverlay& h) { h.overlay.clear(); }, "Restores the base triple of every heated edge.")
      .def(
          "outcome",
          [](const HeatOverlay& h, const py::handle& edge) {
            return h.overlay.outcome(edge_arg(h.environment->environment, edge));
          },
          "edge"_a, "The triple of one directed edge (an id or a (u, v) pair) as the robot sees it.")
      .def(
          "is_heated",
          [](const HeatOverlay& h, const py::handle& edge) {
            return h.overlay.is_heated(edge_arg(h.environment->environment, edge));
          },
          "edge"_a, "True when the overlay overrides the edge's triple.")
      .def_property_readonly(
          "heated_edges",
          [](const HeatOverlay& h) {
            return std::vector<core::EdgeId>(h.overlay.heated_edges().begin(), h.overlay.heated_edges().end());
          },
          "the ids of the edges whose triples are overridden, in the order set")
      .def_property_readonly(
          "environment", [](const HeatOverlay& h) { return h.environment; }, "the Environment the overlay is over");
}

}  // namespace carepath::python
