// carepath.planner: Algorithm 1 of Hamilton et al. (FMAS 2022) — the two path searches, validation in
// process, the selection — plus optimal synthesis, mission ordering, heat maps and simulation campaigns.
#include "bindings.hpp"

#include <carepath/core/content_hash.hpp>
#include <carepath/core/environment_io.hpp>
#include <carepath/planner/campaign.hpp>
#include <carepath/planner/heat_map.hpp>
#include <carepath/planner/mission.hpp>
#include <carepath/planner/planner.hpp>
#include <carepath/planner/synthesis.hpp>
#include <carepath/planner/table1.hpp>
#include <carepath/planner/validation.hpp>

#include <fmt/format.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <optional>

namespace carepath::python {

using namespace pybind11::literals;

namespace {

std::string guarantee_text(mdp::Guarantee g) {
  return std::string(mdp::guarantee_name(g));
}

/// The profile's heat-map rules, with rule 2's factor overridden when `touch_scale` is given.
planner::HeatOptions heat_options_arg(planner::Profile profile, std::optional<double> touch_scale) {
  planner::HeatOptions options = planner::heat_options(profile);
  if (touch_scale) options.touch_scale = *touch_scale;
  return options;
}

/// An optional node argument: None, or a node of the environment.
std::optional<core::NodeId> optional_node_arg(const core::Environment& env, const py::handle& value, const char* what) {
  if (value.is_none()) return std::nullopt;
  return node_arg(env, value, what);
}

/// A plan as Python keeps it: the planner's result copied out (the C++ planner overwrites its own at the next
/// call), and the human's predicted path when the call heated the map from a human.
struct PlanRecord {
  planner::Plan plan;
  std::optional<std::vector<core::NodeId>> human_prediction;
  std::size_t heated_edges = 0;
  bool validated_on_heated_map = false;
};

struct Planner {
  Planner(EnvironmentPtr env, const planner::PlannerOptions& options, planner::Profile p)
      : environment(std::move(env)),
        profile(p),
        planner(environment->environment, options),
        heat(environment->environment),
        human(environment->environment) {}
  EnvironmentPtr environment;
  planner::Profile profile;
  planner::Planner planner;
  core::HeatOverlay heat;
  planner::HumanModel human;
  ExclusiveUse use;
};

/// What validate() and validate_many() refuse, as the ValueError's message.
[[noreturn]] void refuse(const planner::Validation& v, std::span<const core::NodeId> path, const std::string& prefix) {
  throw py::value_error(prefix + planner::describe_refusal(v, path));
}

struct Validator {
  planner::Validator validator;
  std::vector<core::NodeId> path;
  std::vector<planner::Move> moves;
  ExclusiveUse use;
};

/// validate_many's answer: one entry per path, as numpy arrays.
struct ValidationBatch {
  py::array_t<double> success_probability, expected_distance;
  py::array_t<bool> valid;
  py::array_t<std::uint8_t> status;
  py::array_t<std::uint32_t> states, invalid_at;
};

struct Synthesiser {
  explicit Synthesiser(EnvironmentPtr env) : environment(std::move(env)), synthesiser(environment->environment) {}
  EnvironmentPtr environment;
  planner::Synthesiser synthesiser;
  ExclusiveUse use;
};

struct MissionPlanner {
  MissionPlanner(EnvironmentPtr env, planner::Profile p)
      : environment(std::move(env)), planner(environment->environment, p) {}
  EnvironmentPtr environment;
  planner::MissionPlanner planner;
  std::vector<core::NodeId> tasks;
  ExclusiveUse use;
};

struct Campaign {
  planner::CampaignResult result;
};

/// carepath.planner.HeatMap: the human model and one overlay, refilled at every update() (no allocation per
/// step once the prediction's storage has grown).
struct HeatMap {
  HeatMap(EnvironmentPtr env, const planner::HeatOptions& o)
      : environment(env), options(o), human(env->environment), overlay(py::cast(std::make_unique<HeatOverlay>(env))) {}
  EnvironmentPtr environment;
  planner::HeatOptions options;
  planner::HumanModel human;
  py::object overlay;  ///< a carepath.core.HeatOverlay
  ExclusiveUse use;
};

/// Thrown through the campaign's threads when the progress callback raised (or Ctrl-C); the Python error is
/// kept beside it and raised once the campaign has stopped.
struct CampaignCancelled {};

py::dict level_record(const planner::LevelResult& l) {
  const auto interval =
      planner::wilson_interval(static_cast<double>(l.success), static_cast<double>(l.episodes), planner::kZ99);
  return py::dict(
      "uncertainty"_a = l.uncertainty, "episodes"_a = l.episodes, "success"_a = l.success, "failed"_a = l.failed(),
      "success_percent"_a = l.success_percent(), "success_low99"_a = 100.0 * interval.first,
      "success_high99"_a = 100.0 * interval.second, "catastrophic"_a = l.catastrophic, "stuck"_a = l.stuck,
      "returns"_a = l.returns, "step_limit"_a = l.step_limit, "wait_limit"_a = l.wait_limit,
      "episodes_with_redirect"_a = l.episodes_with_redirect, "redirect_percent"_a = l.redirect_percent(),
      "redirects"_a = l.redirects, "max_redirects"_a = l.max_redirects, "replans"_a = l.replans, "waits"_a = l.waits,
      "events"_a = l.events, "steps"_a = l.steps, "mean_steps"_a = l.mean_steps(), "holds"_a = l.holds,
      "validations"_a = l.validations, "distance_chosen"_a = l.distance_chosen, "seconds"_a = l.seconds);
}

std::string setting_text(const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  return py::repr(value).cast<std::string>();
}

planner::MissionSpec mission_arg(const Environment& env, const py::handle& mission, planner::Profile profile) {
  if (mission.is_none()) return planner::choose_mission(env.environment, env.source, "", profile);
  if (py::isinstance<py::str>(mission)) {
    return planner::choose_mission(env.environment, env.source, mission.cast<std::string>(), profile);
  }
  if (py::isinstance<core::Mission>(mission)) return planner::mission_spec(mission.cast<const core::Mission&>());
  if (py::isinstance<py::dict>(mission)) {
    const auto d = py::reinterpret_borrow<py::dict>(mission);
    for (const auto& [key, value] : d) {
      const auto k = py::str(key).cast<std::string>();
      if (k != "tasks" && k != "end" && k != "name") {
        throw py::value_error(fmt::format("mission: unknown key '{}' (keys: tasks, end, name)", k));
      }
    }
    if (!d.contains("tasks") || !d.contains("end")) throw py::value_error("mission: a dict needs 'tasks' and 'end'");
    std::vector<core::NodeId> tasks;
    path_arg(env.environment, d["tasks"], "mission['tasks']", tasks);
    return planner::MissionSpec{d.contains("name") ? d["name"].cast<std::string>() : std::string("python"),
                                std::move(tasks),
                                node_arg(env.environment, d["end"], "mission['end']"),
                                {},
                                {}};
  }
  throw py::type_error("mission: None, a mission name, a carepath.core.Mission or a dict {'tasks': [...], 'end': n}");
}

planner::Shard shard_arg(const py::handle& shard) {
  std::uint32_t k = 0, n = 0;
  if (py::isinstance<py::str>(shard)) {
    const auto text = shard.cast<std::string>();
    if (std::sscanf(text.c_str(), "%u/%u", &k, &n) != 2) {  // NOLINT(cert-err34-c): checked below
      throw py::value_error(fmt::format("shard '{}': expected 'K/N' with 1 <= K <= N", text));
    }
  } else {
    const auto pair = shard.cast<std::pair<std::uint32_t, std::uint32_t>>();
    k = pair.first;
    n = pair.second;
  }
  if (n < 1 || k < 1 || k > n) throw py::value_error(fmt::format("shard {}/{}: expected 1 <= K <= N", k, n));
  return planner::Shard{k - 1, n};
}

Campaign simulate(const EnvironmentPtr& env, const py::handle& mission, const std::string& profile_name,
                  std::uint64_t episodes, const std::optional<std::vector<double>>& uncertainties, std::uint64_t seed,
                  unsigned threads, std::optional<bool> validate, const std::optional<std::string>& strategy,
                  const py::handle& shard, const std::optional<py::dict>& settings, const py::object& progress,
                  std::uint32_t random_missions, std::uint64_t mission_seed, std::uint32_t mission_tasks,
                  double mission_human_rate) {
  const planner::Profile profile = profile_arg(profile_name);
  if (episodes == 0) throw py::value_error("episodes: at least 1");
  planner::CampaignOptions c;
  if (uncertainties) c.uncertainties = *uncertainties;
  c.episodes = episodes;
  c.seed = seed;
  c.threads = threads;
  if (!shard.is_none()) c.shard = shard_arg(shard);
  c.executive = planner::executive_options(profile);
  if (validate) c.executive.validate = *validate;
  if (strategy) c.executive = planner::with_option(c.executive, "strategy", *strategy);
  if (settings) {
    for (const auto& [name, value] : *settings) {
      c.executive = planner::with_option(c.executive, py::str(name).cast<std::string>(), setting_text(value));
    }
  }
  if (!progress.is_none() && PyCallable_Check(progress.ptr()) == 0)
    throw py::type_error("progress: a callable (done, total)");
  std::optional<planner::MissionSpec> spec;
  planner::RandomMissionOptions random;
  if (random_missions > 0) {
    if (!mission.is_none()) throw py::value_error("random_missions and mission: give one of them");
    random.tasks = mission_tasks;
    random.human_rate = mission_human_rate;
  } else {
    spec = mission_arg(*env, mission, profile);
  }

  std::optional<py::error_already_set> pending;
  c.progress = [&](std::uint64_t done, std::uint64_t total) {
    py::gil_scoped_acquire gil;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C
      if (!progress.is_none()) progress(done, total);
    } catch (py::error_already_set& e) {
      pending = std::move(e);
      throw CampaignCancelled{};
    }
  };
  Campaign out;
  try {
    py::gil_scoped_release release;
    out.result = spec
                     ? planner::run_campaign(env->environment, *spec, c)
                     : planner::run_random_mission_campaign(env->environment, random, mission_seed, random_missions, c);
  } catch (const CampaignCancelled&) {
    if (pending) throw *pending;
    throw std::runtime_error("the campaign was cancelled");
  }
  if (std::filesystem::is_regular_file(env->source)) {
    out.result.environment_file = env->source;
    out.result.environment_file_sha256 = core::sha256_hex(core::read_file(env->source));
  }
  return out;
}

}  // namespace

void bind_planner(py::module_& m) {
  m.doc() = "Algorithm 1 (plan and validate), synthesis, mission ordering, heat maps and simulation campaigns.";

  py::class_<planner::Path>(m, "Path", "A path and what it is worth on the map it was found on.")
      .def_readonly("nodes", &planner::Path::nodes, "start to goal; [start] when start == goal")
      .def_readonly("found", &planner::Path::found, "False when no path joins the two nodes (on this map)")
      .def_readonly("length", &planner::Path::length, "sum of the distances")
      .def_readonly("success_product", &planner::Path::success_product, "prod Ps over the edges")
      .def_readonly("reach_probability", &planner::Path::reach_probability,
                    "prod Ps/(Ps+Pf): the chance of arriving when stays are retried")
      .def("__repr__", [](const planner::Path& p) {
        return fmt::format("Path([{}], found={}, length={:.6g}, success_product={:.6g})", fmt::join(p.nodes, ", "),
                           p.found ? "True" : "False", p.length, p.success_product);
      });

  py::class_<planner::Validation>(m, "Validation",
                                  "What validation says of a path: Pmax=? [F (end & s=final)] and the expected\n"
                                  "distance R{\"distance\"}min=? [F end] of its fixed-policy MDP.")
      .def_readonly("success_probability", &planner::Validation::success_probability,
                    "Pmax=? [F (end & s=final)]: the chance of reaching the goal")
      .def_readonly("expected_distance", &planner::Validation::expected_distance,
                    "R{\"distance\"}min=? [F end]: the distance walked, retries included")
      .def_property_readonly(
          "status", [](const planner::Validation& v) { return planner::validation_status_name(v.status); },
          "converged, iteration-cap, cancelled; or why it was refused (no-path, ...)")
      .def_property_readonly(
          "guarantee", [](const planner::Validation& v) { return guarantee_text(v.guarantee); },
          "direct (exact but for rounding), sound-bounds or estimate")
      .def_property_readonly("valid", &planner::Validation::valid, "validated (solved), not refused")
      .def_readonly("states", &planner::Validation::states, "states of the validation model")
      .def("__repr__", [](const planner::Validation& v) {
        return fmt::format("Validation(success_probability={:.17g}, expected_distance={:.17g}, status='{}')",
                           v.success_probability, v.expected_distance, planner::validation_status_name(v.status));
      });

  py::class_<planner::Candidate>(m, "Candidate", "One of Algorithm 1's paths and its validation.")
      .def_readonly("path", &planner::Candidate::path, "the Path")
      .def_readonly("validation", &planner::Candidate::validation,
                    "its Validation (on the map the profile validates on)");

  py::class_<PlanRecord>(m, "Plan", "Algorithm 1's result: the candidates, their validations and the selection.")
      .def_property_readonly(
          "status", [](const PlanRecord& p) { return planner::plan_status_name(p.plan.status); },
          "'planned' (the two searches ran; a candidate may still be unreachable)")
      .def_property_readonly(
          "distance", [](const PlanRecord& p) { return p.plan.distance; },
          "the shortest-distance path (Dijkstra) and its validation")
      .def_property_readonly(
          "probability", [](const PlanRecord& p) { return p.plan.probability; },
          "the highest-probability path and its validation")
      .def_property_readonly(
          "optimal", [](const PlanRecord& p) { return p.plan.optimal; },
          "the optimal policy's path (when the planner synthesises), else None")
      .def_property_readonly(
          "optimal_value", [](const PlanRecord& p) { return p.plan.optimal_value; },
          "Pmax over all policies, when the planner synthesises")
      .def_property_readonly(
          "selected", [](const PlanRecord& p) { return planner::selection_name(p.plan.selected); },
          "'distance', 'probability' or 'optimal'")
      .def_property_readonly(
          "chosen", [](const PlanRecord& p) { return p.plan.chosen(); }, "the selected candidate")
      .def_property_readonly(
          "has_path", [](const PlanRecord& p) { return p.plan.has_path(); },
          "True when the chosen candidate was found and validated: a path to follow")
      .def_readonly("human_prediction", &PlanRecord::human_prediction,
                    "the human's predicted path, when plan() heated the map from a human")
      .def_readonly("heated_edges", &PlanRecord::heated_edges, "edges the map heated (0 on the base map)")
      .def_readonly("validated_on_heated_map", &PlanRecord::validated_on_heated_map,
                    "True when the candidates were validated on a heated map (paper), False on the base map (york2022, "
                    "or no heat)")
      .def("__repr__", [](const PlanRecord& p) {
        return fmt::format("Plan(selected='{}', chosen=[{}], P={:.6g})", planner::selection_name(p.plan.selected),
                           fmt::join(p.plan.chosen().path.nodes, ", "), p.plan.chosen().validation.success_probability);
      });

  py::class_<Planner>(m, "Planner",
                      "Algorithm 1 over one environment. One per thread (it keeps a workspace); the environment\n"
                      "may be shared by all.")
      .def(py::init([](const EnvironmentPtr& env, const std::string& profile, bool synthesise, bool select_optimal) {
             const planner::Profile p = profile_arg(profile);
             planner::PlannerOptions o;
             o.rules = planner::profile_rules(p);
             o.synthesise = synthesise || select_optimal;
             o.select_optimal = select_optimal;
             return std::make_unique<Planner>(env, o, p);
           }),
           "environment"_a, "profile"_a = "paper", "synthesise"_a = false, "select_optimal"_a = false)
      .def_property_readonly(
          "profile", [](const Planner& p) { return planner::profile_name(p.profile); }, "'paper' or 'york2022'")
      .def(
          "plan",
          [](Planner& self, const py::handle& from, const py::handle& to, const py::handle& human,
             const py::handle& human_task, const py::handle& heat, std::optional<double> touch_scale) {
            const core::Environment& env = self.environment->environment;
            const core::NodeId source = node_arg(env, from, "from");
            const core::NodeId goal = node_arg(env, to, "to");
            PlanRecord record;
            const core::HeatOverlay* map = heat_arg(*self.environment, heat);
            ExclusiveUse::Scope scope(self.use, "Planner");
            if (!human.is_none()) {
              if (map != nullptr) throw py::value_error("give either human (to heat the map from) or heat, not both");
              const core::NodeId at = node_arg(env, human, "human");
              record.human_prediction =
                  planner::heat_from_human(env, self.human, at, optional_node_arg(env, human_task, "human_task"),
                                           heat_options_arg(self.profile, touch_scale), self.heat)
                      .nodes;
              map = &self.heat;
            } else if (!human_task.is_none()) {
              throw py::value_error("human_task needs human");
            }
            record.heated_edges = map != nullptr ? map->heated_edges().size() : 0;
            record.validated_on_heated_map = map != nullptr && !self.planner.options().rules.validate_on_base_map;
            record.plan = self.planner.plan(source, goal, map);
            return record;
          },
          "from_node"_a, "to_node"_a, "human"_a = py::none(), "human_task"_a = py::none(), "heat"_a = py::none(),
          "touch_scale"_a = py::none(),
          "Algorithm 1 from one node to another: the distance path and the probability path, each validated,\n"
          "and the better kept. `human` (a node; `human_task` its goal) heats the map from the human's predicted\n"
          "path as the profile does (`touch_scale` overrides rule 2's factor); or pass a HeatOverlay as `heat`.");

  py::class_<ValidationBatch> batch(m, "ValidationBatch",
                                    "validate_many's answer, one entry per path, as numpy arrays. status codes index\n"
                                    "ValidationBatch.status_names.");
  batch
      .def_readonly("success_probability", &ValidationBatch::success_probability,
                    "float64 per path: Pmax=? [F (end & s=final)] (0 for a refused path)")
      .def_readonly("expected_distance", &ValidationBatch::expected_distance,
                    "float64 per path: R{\"distance\"}min=? [F end] (inf for a refused path)")
      .def_readonly("valid", &ValidationBatch::valid, "bool per path: validated (True) or refused (False)")
      .def_readonly("status", &ValidationBatch::status, "uint8 per path: an index into status_names")
      .def_readonly("states", &ValidationBatch::states,
                    "uint32 per path: states of its validation model (0 when refused)")
      .def_readonly("invalid_at", &ValidationBatch::invalid_at, "refused paths: the offending node's index")
      .def("__len__", [](const ValidationBatch& b) { return b.valid.size(); });
  {
    // The names of the status codes (converged, iteration-cap, cancelled, empty-path, unknown-node, not-a-walk,
    // no-path): a tuple on the class.
    py::tuple names(7);
    for (std::size_t s = 0; s < 7; ++s) {
      names[s] = py::str(std::string(planner::validation_status_name(static_cast<planner::ValidationStatus>(s))));
    }
    batch.attr("status_names") = names;
  }

  py::class_<Validator>(m, "Validator",
                        "Validates paths in process: each path becomes a fixed-policy MDP solved for\n"
                        "Pmax=? [F (end & s=final)] and R{\"distance\"}min=? [F end]. One per thread.")
      .def(py::init<>())
      .def(
          "validate",
          [](Validator& self, const EnvironmentPtr& env, const py::handle& path, const py::handle& heat) {
            const core::HeatOverlay* map = heat_arg(*env, heat);
            ExclusiveUse::Scope scope(self.use, "Validator");
            path_arg(env->environment, path, "path", self.path);
            const planner::Validation v = self.validator.validate(env->environment, map, self.path);
            if (!v.valid()) refuse(v, self.path, "path: ");
            return v;
          },
          "environment"_a, "path"_a, "heat"_a = py::none(),
          "Validates a node path (a sequence or a 1-D integer array), through the overlay's triples when given.\n"
          "An empty path, an unknown node or two nodes without an edge raise ValueError saying which.")
      .def(
          "validate_many",
          [](Validator& self, const EnvironmentPtr& env, const py::handle& paths, const py::handle& heat,
             const py::handle& nodes, const py::handle& offsets, bool strict) {
            const core::Environment& e = env->environment;
            const core::HeatOverlay* map = heat_arg(*env, heat);
            ExclusiveUse::Scope scope(self.use, "Validator");
            // Every form becomes one flat node list and offsets (CSR), read while holding the GIL.
            std::vector<core::NodeId> flat;
            std::vector<std::uint32_t> starts;
            if (!paths.is_none()) {
              if (!nodes.is_none() || !offsets.is_none()) throw py::value_error("give paths, or nodes and offsets");
              if (py::isinstance<py::array>(paths) && py::reinterpret_borrow<py::array>(paths).ndim() == 2) {
                const auto a = py::reinterpret_borrow<py::array>(paths);
                const auto rows = static_cast<std::size_t>(a.shape(0)), cols = static_cast<std::size_t>(a.shape(1));
                index_array_arg(a.attr("reshape")(-1), "paths.reshape(-1)", flat);
                for (std::size_t i = 0; i < flat.size(); ++i) {
                  if (flat[i] < 1 || flat[i] > e.node_count()) {
                    throw py::value_error(
                        fmt::format("paths[{}][{}]: node {} is not in the environment '{}' (nodes 1..{})", i / cols,
                                    i % cols, flat[i], e.name(), e.node_count()));
                  }
                }
                starts.resize(rows + 1);
                for (std::size_t r = 0; r <= rows; ++r) starts[r] = static_cast<std::uint32_t>(r * cols);
              } else {
                starts.push_back(0);
                std::size_t i = 0;
                for (const py::handle p : paths) {
                  path_arg(e, p, ArgName("paths", i++), self.path);
                  flat.insert(flat.end(), self.path.begin(), self.path.end());
                  starts.push_back(static_cast<std::uint32_t>(flat.size()));
                }
              }
            } else {
              if (nodes.is_none() || offsets.is_none()) throw py::value_error("give paths, or nodes and offsets");
              path_arg(e, nodes, "nodes", flat);
              index_array_arg(offsets, "offsets", starts);
              if (starts.empty() || starts.front() != 0 || starts.back() != flat.size()) {
                throw py::value_error(
                    fmt::format("offsets: {} paths need offsets[0] == 0 and offsets[-1] == len(nodes) ({})",
                                starts.empty() ? 0 : starts.size() - 1, flat.size()));
              }
              for (std::size_t i = 1; i < starts.size(); ++i) {
                if (starts[i] < starts[i - 1])
                  throw py::value_error(fmt::format("offsets[{}]: below offsets[{}]", i, i - 1));
              }
            }
            const auto count = static_cast<py::ssize_t>(starts.size() - 1);
            ValidationBatch b{py::array_t<double>(count),        py::array_t<double>(count),
                              py::array_t<bool>(count),          py::array_t<std::uint8_t>(count),
                              py::array_t<std::uint32_t>(count), py::array_t<std::uint32_t>(count)};
            double* success = b.success_probability.mutable_data();
            double* distance = b.expected_distance.mutable_data();
            bool* valid = b.valid.mutable_data();
            std::uint8_t* status = b.status.mutable_data();
            std::uint32_t* states = b.states.mutable_data();
            std::uint32_t* invalid_at = b.invalid_at.mutable_data();
            py::ssize_t first_refused = -1;
            {
              py::gil_scoped_release release;
              for (py::ssize_t i = 0; i < count; ++i) {
                const std::span<const core::NodeId> path(
                    flat.data() + starts[static_cast<std::size_t>(i)],
                    starts[static_cast<std::size_t>(i) + 1] - starts[static_cast<std::size_t>(i)]);
                const planner::Validation v = self.validator.validate(e, map, path);
                success[i] = v.success_probability;
                distance[i] = v.expected_distance;
                valid[i] = v.valid();
                status[i] = static_cast<std::uint8_t>(v.status);
                states[i] = v.states;
                invalid_at[i] = v.invalid_at;
                if (!v.valid() && first_refused < 0) first_refused = i;
              }
            }
            if (strict && first_refused >= 0) {
              const auto i = static_cast<std::size_t>(first_refused);
              planner::Validation v = planner::Validation::refused(
                  static_cast<planner::ValidationStatus>(status[first_refused]), invalid_at[first_refused]);
              refuse(v, std::span<const core::NodeId>(flat.data() + starts[i], starts[i + 1] - starts[i]),
                     fmt::format("paths[{}]: ", i));
            }
            return b;
          },
          "environment"_a, "paths"_a = py::none(), "heat"_a = py::none(), py::kw_only(), "nodes"_a = py::none(),
          "offsets"_a = py::none(), "strict"_a = true,
          "Validates many paths in one call (the GIL released while they are solved): `paths` a list of\n"
          "sequences or a 2-D integer array (a path per row), or `nodes` and `offsets` (path i is\n"
          "nodes[offsets[i]:offsets[i+1]]). strict=True raises ValueError at the first refused path; False\n"
          "reports it in the batch's valid and status arrays.")
      .def(
          "validate_moves",
          [](Validator& self, const py::handle& distances, const py::handle& success, const py::handle& retry,
             const py::handle& fail) {
            const auto d = double_array_arg(distances, "distances");
            const auto s = double_array_arg(success, "success");
            const auto r = double_array_arg(retry, "retry");
            const auto f = double_array_arg(fail, "fail");
            const auto n = static_cast<std::size_t>(d.size());
            if (static_cast<std::size_t>(s.size()) != n || static_cast<std::size_t>(r.size()) != n ||
                static_cast<std::size_t>(f.size()) != n) {
              throw py::value_error(fmt::format("distances, success, retry, fail: lengths {}, {}, {}, {} differ", n,
                                                s.size(), r.size(), f.size()));
            }
            ExclusiveUse::Scope scope(self.use, "Validator");
            self.moves.resize(n);
            for (std::size_t i = 0; i < n; ++i) {
              const core::OutcomeTriple t{s.at(i), r.at(i), f.at(i)};
              if (!core::is_valid_outcome(t)) {
                throw py::value_error(
                    fmt::format("move {}: ({}, {}, {}) is not a distribution (each in [0, 1], summing "
                                "to 1 within 1e-12)",
                                i, t.success, t.retry, t.fail));
              }
              if (!core::is_valid_distance(d.at(i))) {
                throw py::value_error(
                    fmt::format("distances[{}]: {} is not a distance (positive, finite)", i, d.at(i)));
              }
              self.moves[i] = planner::Move{d.at(i), t};
            }
            return self.validator.validate(self.moves);
          },
          "distances"_a, "success"_a, "retry"_a, "fail"_a,
          "Validates a path given by its moves (arrays of equal length: distance and outcome triple per move).")
      .def_property_readonly(
          "model",
          [](const Validator& self) {
            return Model{std::make_shared<const mdp::Model>(self.validator.model()),
                         nullptr,
                         nullptr,
                         {},
                         std::make_shared<KeptAnalysis>()};
          },
          "a copy of the last validation model (a carepath.mdp.Model), for inspection and export");

  py::class_<planner::Synthesis>(m, "Synthesis", "Pmax of reaching the goal over all policies, and the policy.")
      .def_readonly("success_probability", &planner::Synthesis::success_probability,
                    "Pmax=? [F s=goal] from the start, over all policies")
      .def_readonly("path", &planner::Synthesis::path, "the path the optimal policy follows")
      .def_property_readonly(
          "policy", [](const planner::Synthesis& s) { return copy_array(std::span<const core::NodeId>(s.policy)); },
          "per node (index = node id, [0] unused): the neighbour it moves to; 0 at the goal")
      .def_property_readonly(
          "guarantee", [](const planner::Synthesis& s) { return guarantee_text(s.guarantee); },
          "what success_probability is worth: 'direct', 'sound-bounds' or 'estimate'")
      .def_property_readonly(
          "status", [](const planner::Synthesis& s) { return mdp::status_name(s.status); },
          "the solver's status: 'converged', 'iteration-cap' or 'cancelled'");

  py::class_<Synthesiser>(m, "Synthesiser", "Optimal path synthesis over the home's full MDP. One per thread.")
      .def(py::init([](const EnvironmentPtr& env) { return std::make_unique<Synthesiser>(env); }), "environment"_a)
      .def(
          "synthesise",
          [](Synthesiser& self, const py::handle& from, const py::handle& to, const py::handle& heat) {
            const core::Environment& env = self.environment->environment;
            const core::NodeId source = node_arg(env, from, "from");
            const core::NodeId goal = node_arg(env, to, "to");
            const core::HeatOverlay* map = heat_arg(*self.environment, heat);
            ExclusiveUse::Scope scope(self.use, "Synthesiser");
            py::gil_scoped_release release;
            return self.synthesiser.synthesise(source, goal, map);
          },
          "from_node"_a, "to_node"_a, "heat"_a = py::none(),
          "Pmax of reaching `to_node` from `from_node` over all policies (through the overlay when given), its optimal "
          "policy and the path it follows.");

  py::class_<planner::MissionPlan>(m, "MissionPlan", "A mission's order and its worth.")
      .def_readonly("order", &planner::MissionPlan::order, "start, the tasks in visiting order, end (when given)")
      .def_readonly("success_product", &planner::MissionPlan::success_product,
                    "product of the legs' success values (york2022: rounded prod Ps; paper: reach probabilities)")
      .def_readonly("distance", &planner::MissionPlan::distance, "sum of the legs' lengths")
      .def_readonly("shortest_order", &planner::MissionPlan::shortest_order,
                    "the minimum-distance order (same form as order)")
      .def_readonly("shortest_distance", &planner::MissionPlan::shortest_distance, "its distance")
      .def("__repr__", [](const planner::MissionPlan& p) {
        return fmt::format("MissionPlan([{}], success_product={:.17g})", fmt::join(p.order, ", "), p.success_product);
      });

  py::class_<MissionPlanner>(m, "MissionPlanner",
                             "Orders unordered tasks from a start to an end, maximising the product of the legs'\n"
                             "success values (Held–Karp; york2022: the original's first maximum). One per thread.")
      .def(py::init([](const EnvironmentPtr& env, const std::string& profile) {
             return std::make_unique<MissionPlanner>(env, profile_arg(profile));
           }),
           "environment"_a, "profile"_a = "paper")
      .def(
          "order",
          [](MissionPlanner& self, const py::handle& start, const py::handle& tasks, const py::handle& end,
             const py::handle& heat) {
            const core::Environment& env = self.environment->environment;
            const core::NodeId from = node_arg(env, start, "start");
            const std::optional<core::NodeId> last = optional_node_arg(env, end, "end");
            const core::HeatOverlay* map = heat_arg(*self.environment, heat);
            ExclusiveUse::Scope scope(self.use, "MissionPlanner");
            path_arg(env, tasks, "tasks", self.tasks);
            py::gil_scoped_release release;
            return self.planner.plan(from, self.tasks, last, map);
          },
          "start"_a, "tasks"_a, "end"_a = py::none(), "heat"_a = py::none(),
          "The best order of `tasks` (at most 20) from `start`, finishing at `end` when given.");

  m.def(
      "heat_from_human",
      [](const EnvironmentPtr& env, const py::handle& human, const py::handle& task, const std::string& profile,
         std::optional<double> touch_scale) {
        const core::NodeId at = node_arg(env->environment, human, "human");
        const std::optional<core::NodeId> goal = optional_node_arg(env->environment, task, "task");
        const planner::HeatOptions options = heat_options_arg(profile_arg(profile), touch_scale);
        auto overlay = std::make_unique<HeatOverlay>(env);
        planner::HumanModel model(env->environment);
        std::vector<core::NodeId> predicted =
            planner::heat_from_human(env->environment, model, at, goal, options, overlay->overlay).nodes;
        return py::make_tuple(py::cast(std::move(overlay)), predicted);
      },
      "environment"_a, "human"_a, "task"_a = py::none(), "profile"_a = "paper", "touch_scale"_a = py::none(),
      "The heat map of a human at `human` going to `task` (the paper's Section 2.2 rules, as the profile\n"
      "applies them): (HeatOverlay, the human's predicted path).");

  py::class_<HeatMap>(m, "HeatMap",
                      "The human's heat map, reused step after step: update(human, task) predicts the human's path\n"
                      "and refills `overlay` by the profile's rules (paper Section 2.2). One per thread.")
      .def(py::init([](const EnvironmentPtr& env, const std::string& profile, std::optional<double> touch_scale) {
             return std::make_unique<HeatMap>(env, heat_options_arg(profile_arg(profile), touch_scale));
           }),
           "environment"_a, "profile"_a = "paper", "touch_scale"_a = py::none())
      .def(
          "update",
          [](HeatMap& self, const py::handle& human, const py::handle& task) {
            const core::Environment& env = self.environment->environment;
            const core::NodeId at = node_arg(env, human, "human");
            const std::optional<core::NodeId> goal = optional_node_arg(env, task, "task");
            ExclusiveUse::Scope scope(self.use, "HeatMap");
            return planner::heat_from_human(env, self.human, at, goal, self.options,
                                            self.overlay.cast<HeatOverlay&>().overlay)
                .nodes;
          },
          "human"_a, "task"_a = py::none(),
          "Predicts the human's path from `human` to `task` (shortest distance; [human, human] without a task),\n"
          "refills `overlay` from it and returns the prediction.")
      .def_readonly("overlay", &HeatMap::overlay, "the carepath.core.HeatOverlay that update() refills");

  py::class_<Campaign>(m, "CampaignResult",
                       "A campaign's per-level counts (integers, the same for any thread count) and times.")
      .def_static(
          "load",
          [](const std::filesystem::path& path) {
            return Campaign{planner::campaign_from_json(core::read_file(path), path.string())};
          },
          "path"_a, "Reads a results.json written by carepath simulate --out or CampaignResult.save.")
      .def_property_readonly(
          "environment", [](const Campaign& c) { return c.result.environment; }, "the environment's name")
      .def_property_readonly(
          "environment_hash", [](const Campaign& c) { return c.result.environment_hash; },
          "SHA-256 of the environment's canonical text")
      .def_property_readonly(
          "mission", [](const Campaign& c) { return c.result.mission.name; }, "the mission's name")
      .def_property_readonly(
          "profile", [](const Campaign& c) { return planner::profile_name(c.result.executive.profile); },
          "'paper' or 'york2022'")
      .def_property_readonly(
          "validate", [](const Campaign& c) { return c.result.executive.validate; },
          "whether Algorithm 1's validation ran at every step")
      .def_property_readonly(
          "strategy", [](const Campaign& c) { return planner::hold_strategy_name(c.result.executive.strategy); },
          "what a hold near the human does: 'redirect', 'replan' or 'replan-then-redirect'")
      .def_property_readonly(
          "seed", [](const Campaign& c) { return c.result.seed; }, "the seed of the episodes' streams")
      .def_property_readonly(
          "episodes", [](const Campaign& c) { return c.result.episodes; }, "per level")
      .def_property_readonly(
          "threads", [](const Campaign& c) { return c.result.threads; }, "worker threads used")
      .def_property_readonly(
          "wall_seconds", [](const Campaign& c) { return c.result.wall_seconds; }, "the campaign's wall-clock time")
      .def_property_readonly(
          "version", [](const Campaign& c) { return c.result.version; }, "the carepath version that ran it")
      .def_property_readonly(
          "commit", [](const Campaign& c) { return c.result.commit; }, "the source commit that ran it")
      .def_property_readonly(
          "reproduces_table1", [](const Campaign& c) { return planner::reproduces_table1(c.result); },
          "True when the campaign is what the paper's Table 1 was (york2022, validation off, the bungalow, its "
          "mission)")
      .def(
          "records",
          [](const Campaign& c) {
            py::list out;
            for (const auto& l : c.result.levels) out.append(level_record(l));
            return out;
          },
          "One dict per level: counts, success % with its 99% Wilson interval, causes of failure, time.")
      .def(
          "to_dataframe",
          [](const py::object& self) {
            py::module_ pandas;
            try {
              pandas = py::module_::import("pandas");
            } catch (const py::error_already_set&) {
              throw py::import_error(
                  "to_dataframe needs pandas (Debian: apt install python3-pandas); records() "
                  "gives the same rows as dicts");
            }
            return pandas.attr("DataFrame")(self.attr("records")());
          },
          "The records as a pandas DataFrame (when pandas is importable).")
      .def(
          "to_json", [](const Campaign& c) { return planner::campaign_to_json(c.result); },
          "The result as carepath-campaign/2 JSON (what carepath simulate --out writes as results.json).")
      .def(
          "to_csv", [](const Campaign& c) { return planner::campaign_to_csv(c.result); },
          "One row per level: Table 1's columns, causes of failure, 99% Wilson intervals.")
      .def(
          "to_svg", [](const Campaign& c) { return planner::campaign_to_svg(c.result); },
          "Success, failure and redirect % against uncertainty with 99% bands (with Table 1 beside them when it "
          "reproduces it).")
      .def(
          "save",
          [](const Campaign& c, const std::filesystem::path& dir) {
            std::filesystem::create_directories(dir);
            core::write_file_atomically(dir / "results.json", planner::campaign_to_json(c.result));
            core::write_file_atomically(dir / "results.csv", planner::campaign_to_csv(c.result));
            core::write_file_atomically(dir / "success.svg", planner::campaign_to_svg(c.result));
          },
          "directory"_a, "Writes results.json, results.csv and success.svg (atomically), as carepath simulate --out.")
      .def("__repr__", [](const Campaign& c) {
        return fmt::format("CampaignResult('{}', mission '{}', profile {}, {} levels x {} episodes)",
                           c.result.environment, c.result.mission.name,
                           planner::profile_name(c.result.executive.profile), c.result.levels.size(),
                           c.result.episodes);
      });

  m.def("simulate", &simulate, "environment"_a, "mission"_a = py::none(), py::kw_only(), "profile"_a = "paper",
        "episodes"_a = 25000, "uncertainties"_a = py::none(), "seed"_a = 2022, "threads"_a = 0,
        "validate"_a = py::none(), "strategy"_a = py::none(), "shard"_a = py::none(), "settings"_a = py::none(),
        "progress"_a = py::none(), "random_missions"_a = 0, "mission_seed"_a = 1, "mission_tasks"_a = 8,
        "mission_human_rate"_a = 0.0,
        "A campaign, as carepath simulate runs it: `episodes` per uncertainty level (default 0, 0.1, ..., 1),\n"
        "each episode's stream from (seed, level, episode) alone, on `threads` threads (0: all cores), the\n"
        "GIL released. `mission`: None (the profile's), a name, a Mission or {'tasks': [...], 'end': n}.\n"
        "`settings`: the CLI's --set NAME=VALUE as a dict. `progress(done, total)` is called about five times a\n"
        "second on this thread; an exception it raises (or Ctrl-C) stops the campaign and propagates.");
}

}  // namespace carepath::python
