// carepath.mdp: the generic engine — models from PRISM explicit files, DRN, PRISM-language files and numpy
// arrays (row-grouped CSR), and check() of PRISM properties with PRISM's semantics (docs/semantics.md).
#include "bindings.hpp"

#include <carepath/mdp/explicit_io.hpp>
#include <carepath/mdp/prism_properties.hpp>
#include <carepath/mdp/property.hpp>
#include <carepath/mdp/solver.hpp>

#include <fmt/format.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <optional>

namespace carepath::python {

using namespace pybind11::literals;

namespace {

/// check()'s answer: the value, what it is worth, and (for one P or R operator) the solver's per-state values and
/// policy, viewed as numpy arrays over this object's own vectors (no copy).
struct CheckResult {
  mdp::Result result;
  bool has_solve = false;  ///< `result` holds the solver's vectors (false: a PRISM expression without one)
  py::object value;        ///< float, or int / bool for PRISM expressions of those types
  std::optional<std::pair<double, double>> range;
  std::string property;
};

struct Solver {
  mdp::Solver solver;
  ExclusiveUse use;
};

/// The options of check()'s keywords.
mdp::SolverOptions solver_options(bool sound, const std::string& method, double epsilon, bool relative,
                                  std::uint64_t max_iterations, bool policy) {
  mdp::SolverOptions o;
  if (method == "auto") {
    o.method = mdp::Method::kAuto;
  } else if (method == "exact") {
    o.method = mdp::Method::kExact;
  } else if (method == "value-iteration" || method == "gauss-seidel") {
    o.method = mdp::Method::kValueIteration;
  } else if (method == "interval-iteration") {
    o.method = mdp::Method::kIntervalIteration;
  } else {
    throw py::value_error(
        fmt::format("method '{}': expected auto, exact, value-iteration or interval-iteration", method));
  }
  if (!(epsilon > 0.0 && epsilon < 1.0))
    throw py::value_error(fmt::format("epsilon {}: expected 0 < epsilon < 1", epsilon));
  if (max_iterations == 0) throw py::value_error("max_iterations: at least 1");
  o.sound = sound;
  o.epsilon = epsilon;
  o.relative = relative;
  o.max_iterations = max_iterations;
  o.produce_policy = policy;
  return o;
}

/// "N=3,K=2" or {"N": 3, "K": 2} as PRISM constant settings text.
std::string constants_text(const py::handle& constants) {
  if (constants.is_none()) return {};
  if (py::isinstance<py::str>(constants)) return constants.cast<std::string>();
  if (!py::isinstance<py::dict>(constants)) throw py::type_error("constants: a dict {name: value} or 'N=3,K=2'");
  std::string text;
  for (const auto& [name, value] : py::reinterpret_borrow<py::dict>(constants)) {
    if (!text.empty()) text += ',';
    std::string v;
    if (py::isinstance<py::bool_>(value)) {
      v = value.cast<bool>() ? "true" : "false";
    } else {
      v = py::str(value).cast<std::string>();
    }
    text += py::str(name).cast<std::string>() + "=" + v;
  }
  return text;
}

/// One setting of `needed` from `constants` (a single value each; ranges are refused).
mdp::prism::ConstantValues one_setting(const py::handle& constants,
                                       const std::vector<mdp::prism::UndefinedConstant>& needed, bool allow_extra) {
  const auto settings = mdp::prism::parse_constant_settings(constants_text(constants));
  const auto all = mdp::prism::expand_constant_settings(settings, needed, allow_extra);
  if (all.size() != 1) throw py::value_error("constants: give each constant one value (not a range)");
  return all.front();
}

/// The integer constants of a property over a generic model.
mdp::PropertyConstants integer_constants(const py::handle& constants) {
  mdp::PropertyConstants out;
  const std::string text = constants_text(constants);
  if (!text.empty()) mdp::add_constants(text, out);
  return out;
}

py::object prism_value(const mdp::prism::Value& v) {
  switch (v.type) {
    case mdp::prism::ValueType::kBool:
      return py::bool_(v.integer != 0);
    case mdp::prism::ValueType::kInt:
      return py::int_(v.integer);
    default:
      return py::float_(v.real);
  }
}

/// Model checking, the GIL released while the solver runs.
CheckResult run_check(const Model& m, const std::string& text, const mdp::SolverOptions& options,
                      const py::handle& constants, mdp::Solver& solver) {
  CheckResult out;
  out.property = text;
  // The model's kept analysis, unless another thread is using it.
  std::unique_lock<std::mutex> kept(m.kept->in_use, std::try_to_lock);
  mdp::ModelAnalysis* analysis = nullptr;
  if (kept.owns_lock()) {
    const mdp::Model& checked = m.built ? m.built->model : *m.model;
    if (!m.kept->analysis) m.kept->analysis = std::make_unique<mdp::ModelAnalysis>(checked);
    analysis = m.kept->analysis.get();
  }
  if (m.built) {
    // PRISM-language model: the whole property language, with the model's constants and any given here.
    auto properties = mdp::prism::PropertySource::parse(text, *m.source, "<property>");
    mdp::prism::ConstantValues values = m.constants;
    for (auto& [name, value] : one_setting(constants, properties.undefined_constants(), true)) values[name] = value;
    mdp::prism::PropertyResult r;
    {
      py::gil_scoped_release release;
      r = properties.check(0, *m.built, values, options, solver, analysis);
    }
    out.value = prism_value(r.value);
    out.range = r.range;
    if (r.solve) {
      out.result = std::move(*r.solve);
      out.has_solve = true;
    } else {
      out.result.value = r.value.to_double();
      out.result.lower = out.result.upper = out.result.value;
    }
    out.result.guarantee = r.guarantee;
    out.result.status = r.status;
    out.result.iterations = r.iterations;
    out.result.methods = r.methods;
    return out;
  }
  const mdp::Property property = mdp::parse_property(text, integer_constants(constants));
  {
    py::gil_scoped_release release;
    if (analysis != nullptr)
      mdp::check(*analysis, property, options, solver, out.result);
    else
      mdp::check(*m.model, property, options, solver, out.result);
  }
  out.has_solve = true;
  out.value = py::float_(out.result.value);
  return out;
}

Model wrap(mdp::Model model) {
  return Model{
      std::make_shared<const mdp::Model>(std::move(model)), nullptr, nullptr, {}, std::make_shared<KeptAnalysis>()};
}

Model from_arrays(const py::handle& group_start, const py::handle& row_start, const py::handle& columns,
                  const py::handle& values, const py::handle& matrix, const py::handle& labels,
                  const py::handle& rewards, std::uint32_t initial_state, const std::optional<std::string>& type) {
  std::vector<std::uint32_t> groups, rows, cols;
  py::array_t<double, py::array::c_style> probabilities;
  std::size_t states = 0;
  if (!matrix.is_none()) {
    if (!row_start.is_none() || !columns.is_none() || !values.is_none()) {
      throw py::value_error("give matrix, or row_start, columns and values, not both");
    }
    if (!py::hasattr(matrix, "tocsr")) throw py::type_error("matrix: a scipy.sparse matrix expected");
    py::object csr = matrix.attr("tocsr")();
    const auto shape = csr.attr("shape").cast<std::pair<std::size_t, std::size_t>>();
    states = shape.second;
    index_array_arg(csr.attr("indptr"), "matrix.indptr", rows);
    index_array_arg(csr.attr("indices"), "matrix.indices", cols);
    probabilities = double_array_arg(csr.attr("data"), "matrix.data");
    if (group_start.is_none()) {
      // One choice per row: a DTMC, whose matrix is square.
      if (shape.first != shape.second) {
        throw py::value_error(fmt::format("matrix: {} rows for {} states: give group_start (the rows of each state)",
                                          shape.first, shape.second));
      }
      groups.resize(states + 1);
      for (std::size_t s = 0; s <= states; ++s) groups[s] = static_cast<std::uint32_t>(s);
    } else {
      index_array_arg(group_start, "group_start", groups);
    }
  } else {
    if (group_start.is_none() || row_start.is_none() || columns.is_none() || values.is_none()) {
      throw py::value_error("from_arrays needs group_start, row_start, columns and values (or matrix=)");
    }
    index_array_arg(group_start, "group_start", groups);
    index_array_arg(row_start, "row_start", rows);
    index_array_arg(columns, "columns", cols);
    probabilities = double_array_arg(values, "values");
  }
  if (groups.size() < 2) throw py::value_error("group_start: at least 2 entries (states + 1, the last = choices)");
  if (matrix.is_none()) states = groups.size() - 1;
  if (groups.size() - 1 != states) {
    throw py::value_error(
        fmt::format("group_start: {} entries for a matrix of {} states (expected states + 1)", groups.size(), states));
  }
  const std::size_t choices = rows.empty() ? 0 : rows.size() - 1;
  if (rows.size() < 2) throw py::value_error("row_start: at least 2 entries (choices + 1, the last = transitions)");
  if (groups.front() != 0 || groups.back() != choices) {
    throw py::value_error(
        fmt::format("group_start: starts at {} and ends at {}; expected 0 and the number of choices, {}",
                    groups.front(), groups.back(), choices));
  }
  const std::size_t transitions = cols.size();
  if (static_cast<std::size_t>(probabilities.size()) != transitions) {
    throw py::value_error(
        fmt::format("columns and values: lengths {} and {} differ", transitions, probabilities.size()));
  }
  if (rows.front() != 0 || rows.back() != transitions) {
    throw py::value_error(
        fmt::format("row_start: starts at {} and ends at {}; expected 0 and the number of transitions, {}",
                    rows.front(), rows.back(), transitions));
  }
  if (initial_state >= states) {
    throw py::value_error(fmt::format("initial_state {}: not a state (0..{})", initial_state, states - 1));
  }
  mdp::ModelBuilder builder;
  const auto arrays = builder.fill(states, choices, transitions);
  std::copy(groups.begin(), groups.end() - 1, arrays.group_start.begin());
  std::copy(rows.begin(), rows.end() - 1, arrays.row_start.begin());
  std::copy(cols.begin(), cols.end(), arrays.columns.begin());
  std::copy(probabilities.data(), probabilities.data() + transitions, arrays.values.begin());
  builder.set_initial_state(initial_state);
  mdp::Model model = builder.finish();  // ModelError names the state and choice of a fault
  if (type) {
    if (*type == "dtmc") {
      if (!model.is_dtmc()) throw py::value_error("type 'dtmc': a state has more than one choice");
      model.set_type(mdp::ModelType::kDtmc);
    } else if (*type == "mdp") {
      model.set_type(mdp::ModelType::kMdp);
    } else {
      throw py::value_error(fmt::format("type '{}': expected 'dtmc' or 'mdp'", *type));
    }
  }
  if (!labels.is_none()) {
    std::vector<std::uint32_t> selected;
    for (const auto& [name, value] : py::cast<py::dict>(labels)) {
      const auto label = py::str(name).cast<std::string>();
      selection_arg(value, fmt::format("labels['{}']", label), states, selected);
      mdp::BitSet set(states);
      for (const std::uint32_t s : selected) set.set(s);
      model.set_label(label, std::move(set));
    }
  }
  if (!rewards.is_none()) {
    for (const auto& [name, value] : py::cast<py::dict>(rewards)) {
      const auto reward = py::str(name).cast<std::string>();
      const std::string what = fmt::format("rewards['{}']", reward);
      const auto r = double_array_arg(value, what.c_str());
      const auto n = static_cast<std::size_t>(r.size());
      mdp::RewardStructure structure{reward, std::vector<double>(choices)};
      if (n == choices) {
        std::copy(r.data(), r.data() + n, structure.choice_reward.begin());
      } else if (n == states) {
        // State rewards: each choice of state s earns r[s] (PRISM's state rewards in expected total reward).
        for (std::size_t s = 0; s < states; ++s) {
          for (std::uint32_t c = groups[s]; c < groups[s + 1]; ++c) structure.choice_reward[c] = r.data()[s];
        }
      } else {
        throw py::value_error(
            fmt::format("{}: {} entries; expected one per choice ({}) or per state ({})", what, n, choices, states));
      }
      for (std::size_t c = 0; c < choices; ++c) {
        if (!std::isfinite(structure.choice_reward[c]) || structure.choice_reward[c] < 0.0) {
          throw py::value_error(fmt::format("{}: reward {} of choice {} is not a finite non-negative number", what,
                                            structure.choice_reward[c], c));
        }
      }
      model.add_reward(std::move(structure));
    }
  }
  return wrap(std::move(model));
}

std::vector<std::filesystem::path> paths_arg(const py::handle& value) {
  if (value.is_none()) return {};
  if (py::isinstance<py::str>(value) || py::isinstance(value, py::module_::import("os").attr("PathLike"))) {
    return {value.cast<std::filesystem::path>()};
  }
  return value.cast<std::vector<std::filesystem::path>>();
}

/// A property getter viewing one of a CheckResult's vectors (None when empty: not computed) without a copy.
template <class T>
auto result_vector(std::vector<T> mdp::Result::*member) {
  return [member](const py::object& self) -> py::object {
    const std::vector<T>& v = self.cast<const CheckResult&>().result.*member;
    if (v.empty()) return py::none();
    return view(std::span<const T>(v), self);
  };
}

/// A property getter viewing one of a Model's arrays without a copy.
template <class T>
auto model_array(std::span<const T> (mdp::Model::*member)() const noexcept) {
  return [member](const py::object& self) { return view((*self.cast<const Model&>().model.*member)(), self); };
}

Solver& thread_solver() {
  thread_local Solver solver;
  return solver;
}

}  // namespace

void bind_mdp(py::module_& m) {
  m.doc() = "The generic MDP engine: models from files or numpy arrays, and check() with PRISM's semantics.";
  auto model_error = py::register_exception<mdp::ModelError>(m, "ModelError", PyExc_ValueError);
  auto language_error = py::register_exception<mdp::prism::LanguageError>(m, "LanguageError", model_error.ptr());
  auto unsupported = py::register_exception<mdp::prism::Unsupported>(m, "Unsupported", language_error.ptr());
  model_error.attr("__doc__") =
      "An invalid model (a ValueError): the message names the state and choice, and for files file:line.";
  language_error.attr("__doc__") = "An error in PRISM-language text: 'file:line:column: problem' (a ModelError).";
  unsupported.attr("__doc__") =
      "A PRISM construct carepath does not build or check (a LanguageError); PRISM may accept it.";

  py::class_<Model>(m, "Model",
                    "An immutable DTMC or MDP in row-grouped CSR (Storm's layout): a row group per state, a row per\n"
                    "choice. Array properties are read-only numpy views of the model's own memory.")
      .def_static("from_arrays", &from_arrays, "group_start"_a = py::none(), "row_start"_a = py::none(),
                  "columns"_a = py::none(), "values"_a = py::none(), py::kw_only(), "matrix"_a = py::none(),
                  "labels"_a = py::none(), "rewards"_a = py::none(), "initial_state"_a = 0, "type"_a = py::none(),
                  "A model from arrays: group_start (states + 1 entries, the last = choices), row_start (choices + 1,\n"
                  "the last = transitions), columns and values (one per transition; integer indices, float64\n"
                  "probabilities, 1-D and contiguous); or matrix= a scipy.sparse matrix (a row per choice, a column\n"
                  "per state) with group_start (default: one row per state, a DTMC). labels: {name: bool mask or\n"
                  "state indices}; rewards: {name: per-choice or per-state float64 array}. Each choice must sum to 1\n"
                  "(within 1e-12): ModelError names the state and choice otherwise.")
      .def_property_readonly(
          "state_count", [](const Model& x) { return x.model->state_count(); }, "states (row groups)")
      .def_property_readonly(
          "choice_count", [](const Model& x) { return x.model->choice_count(); }, "choices (rows) over all states")
      .def_property_readonly(
          "transition_count", [](const Model& x) { return x.model->transition_count(); }, "non-zero transitions")
      .def_property_readonly(
          "type", [](const Model& x) { return mdp::model_type_name(x.model->type()); },
          "'dtmc', 'ctmc', 'mdp' or 'lts'")
      .def_property_readonly(
          "initial_state", [](const Model& x) { return x.model->initial_state(); }, "the initial state's index")
      .def_property_readonly(
          "group_start", model_array<std::uint32_t>(&mdp::Model::group_start),
          "uint32, states + 1 entries: the choices of state s are group_start[s] .. group_start[s+1]-1")
      .def_property_readonly(
          "row_start", model_array<std::uint32_t>(&mdp::Model::row_start),
          "uint32, choices + 1 entries: the transitions of choice c are row_start[c] .. row_start[c+1]-1")
      .def_property_readonly("columns", model_array<mdp::StateIndex>(&mdp::Model::columns),
                             "uint32 per transition: its target state")
      .def_property_readonly("values", model_array<double>(&mdp::Model::values),
                             "float64 per transition: its probability")
      .def_property_readonly(
          "labels",
          [](const Model& x) {
            return std::vector<std::string>(x.model->label_names().begin(), x.model->label_names().end());
          },
          "the label names")
      .def(
          "label",
          [](const Model& x, const std::string& name) {
            const mdp::BitSet* set = x.model->label(name);
            if (set == nullptr) throw py::key_error(fmt::format("no label '{}'", name));
            py::array_t<bool> out(static_cast<py::ssize_t>(set->size()));
            bool* data = out.mutable_data();
            for (std::size_t s = 0; s < set->size(); ++s) data[s] = set->test(s);
            return out;
          },
          "name"_a, "The states carrying the label, as a boolean mask.")
      .def_property_readonly(
          "rewards",
          [](const Model& x) {
            std::vector<std::string> names;
            for (const auto& r : x.model->rewards()) names.push_back(r.name);
            return names;
          },
          "the reward structures' names")
      .def(
          "reward",
          [](const py::object& self, const std::string& name) {
            const mdp::RewardStructure* r = self.cast<const Model&>().model->reward(name);
            if (r == nullptr) throw py::key_error(fmt::format("no reward structure '{}'", name));
            return view(std::span<const double>(r->choice_reward), self);
          },
          "name"_a = "", "A reward structure's per-choice rewards (the first structure for '').")
      .def_property_readonly(
          "is_prism_language", [](const Model& x) { return x.built != nullptr; },
          "True for a model read by read_prism (check() reads full PRISM properties over it)")
      .def_property_readonly(
          "constants",
          [](const Model& x) {
            py::dict out;
            for (const auto& [name, value] : x.constants) out[py::str(name)] = prism_value(value);
            return out;
          },
          "the constants a PRISM-language model was built with")
      .def("__repr__", [](const Model& x) {
        return fmt::format("Model({}, {} states, {} choices, {} transitions)", mdp::model_type_name(x.model->type()),
                           x.model->state_count(), x.model->choice_count(), x.model->transition_count());
      });

  m.def(
      "read_prism_explicit",
      [](const std::filesystem::path& tra, const py::handle& lab, const py::handle& srew, const py::handle& trew,
         const py::handle& sta, unsigned threads) {
        mdp::PrismExplicitFiles files;
        files.tra = tra;
        if (!lab.is_none()) files.lab = lab.cast<std::filesystem::path>();
        files.srew = paths_arg(srew);
        files.trew = paths_arg(trew);
        if (!sta.is_none()) files.sta = sta.cast<std::filesystem::path>();
        const mdp::ExplicitReadOptions options = mdp::ExplicitReadOptions::for_threads(threads);
        py::gil_scoped_release release;
        return wrap(mdp::read_prism_explicit(files, options));
      },
      "tra"_a, "lab"_a = py::none(), "srew"_a = py::none(), "trew"_a = py::none(), "sta"_a = py::none(),
      "threads"_a = 0,
      "Reads PRISM's -exportmodel files (.tra, .lab, .srew, .trew, .sta; each may be .gz). ModelError is\n"
      "'file:line: what is wrong'. threads: 1 reads on the calling thread alone; otherwise (0: one per core,\n"
      "on a machine of more than one) a .gz file of 1 MiB or more is inflated on a second thread. The model\n"
      "is the same either way.");
  m.def(
      "read_drn",
      [](const std::filesystem::path& path, unsigned threads) {
        const mdp::ExplicitReadOptions options = mdp::ExplicitReadOptions::for_threads(threads);
        py::gil_scoped_release release;
        return wrap(mdp::read_drn(path, options));
      },
      "path"_a, "threads"_a = 0, "Reads Storm's DRN text format (plain or .gz; threads as for read_prism_explicit).");
  m.def(
      "read_prism",
      [](const std::filesystem::path& path, const py::handle& constants, unsigned threads) {
        auto source = std::make_shared<const mdp::prism::ModelSource>(mdp::prism::ModelSource::read(path));
        for (const auto& w : source->warnings()) {
          if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 2) != 0) throw py::error_already_set();
        }
        mdp::prism::ConstantValues values = one_setting(constants, source->undefined_constants(), false);
        mdp::prism::BuildOptions options;
        options.threads = threads;
        options.state_valuations = true;
        std::shared_ptr<const mdp::prism::BuiltModel> built;
        {
          py::gil_scoped_release release;
          built = std::make_shared<const mdp::prism::BuiltModel>(mdp::prism::build(*source, values, options));
        }
        std::shared_ptr<const mdp::Model> model(built, &built->model);  // aliases the built model
        return Model{model, source, built, built->constants, std::make_shared<KeptAnalysis>()};
      },
      "path"_a, "constants"_a = py::none(), "threads"_a = 0,
      "Reads and builds a PRISM-language model (.prism, .pm, .nm, .sm); `constants` gives its undefined\n"
      "constants ({'N': 3} or 'N=3'). check() then reads full PRISM properties over it.");

  py::class_<CheckResult>(m, "CheckResult",
                          "A property's value and what it is worth: guarantee 'direct' (exact but for rounding),\n"
                          "'sound-bounds' (lower <= true value <= upper) or 'estimate'; with the solver's status and\n"
                          "iterations. values / policy are numpy views of this result's own memory.")
      .def_readonly("value", &CheckResult::value,
                    "the value at the initial state: a float (an int or bool for such PRISM expressions)")
      .def_property_readonly(
          "lower", [](const CheckResult& r) { return r.result.lower; },
          "with sound=True a lower bound (guarantee 'sound-bounds'); otherwise equal to value")
      .def_property_readonly(
          "upper", [](const CheckResult& r) { return r.result.upper; },
          "with sound=True an upper bound (may be inf); otherwise equal to value")
      .def_property_readonly(
          "guarantee", [](const CheckResult& r) { return mdp::guarantee_name(r.result.guarantee); },
          "'direct' (exact but for rounding), 'sound-bounds' or 'estimate'")
      .def_property_readonly(
          "status", [](const CheckResult& r) { return mdp::status_name(r.result.status); },
          "'converged', 'iteration-cap' or 'cancelled'")
      .def_property_readonly(
          "iterations", [](const CheckResult& r) { return r.result.iterations; },
          "sweeps of iterative methods plus policy-iteration rounds")
      .def_property_readonly(
          "methods", [](const CheckResult& r) { return mdp::method_names(r.result.methods); },
          "the algorithms used, e.g. 'graph+closed-form+lu'")
      .def_readonly("range", &CheckResult::range, "(min, max) over several initial states, else None")
      .def_readonly("property", &CheckResult::property, "the property as given")
      .def_property_readonly(
          "values", result_vector<double>(&mdp::Result::values),
          "every state's value (the midpoint of the bounds when sound); None for a PRISM expression without one")
      .def_property_readonly("lower_values", result_vector<double>(&mdp::Result::lower_values),
                             "with sound=True: every state's lower bound, else None")
      .def_property_readonly("upper_values", result_vector<double>(&mdp::Result::upper_values),
                             "with sound=True: every state's upper bound, else None")
      .def_property_readonly("policy", result_vector<std::uint32_t>(&mdp::Result::policy),
                             "with policy=True: an optimal choice per state (its index within the state), else None")
      .def_property_readonly(
          "precompute_seconds", [](const CheckResult& r) { return r.result.precompute_seconds; },
          "time of the graph precomputation")
      .def_property_readonly(
          "solve_seconds", [](const CheckResult& r) { return r.result.solve_seconds; },
          "time of the numerical solution")
      .def("__float__", [](const CheckResult& r) { return r.result.value; })
      .def("__repr__", [](const CheckResult& r) {
        return fmt::format("CheckResult({}, guarantee='{}', status='{}', iterations={})",
                           py::repr(r.value).cast<std::string>(), mdp::guarantee_name(r.result.guarantee),
                           mdp::status_name(r.result.status), r.result.iterations);
      });

  const char* check_doc =
      "Checks a PRISM property on the model: P{max,min}=? [F phi], [phi U psi], step bounds, R{\"r\"}{max,min}=?\n"
      "[F phi] over labels and state formulas; on PRISM-language models the whole PRISM property language.\n"
      "sound=True gives bounds [lower, upper] that hold; method: auto, exact, value-iteration,\n"
      "interval-iteration. The GIL is released while it solves.";
  auto check_with = [](Solver& solver, const Model& model, const std::string& property, bool sound,
                       const std::string& method, double epsilon, bool relative, std::uint64_t max_iterations,
                       bool policy, const py::handle& constants) {
    const mdp::SolverOptions options = solver_options(sound, method, epsilon, relative, max_iterations, policy);
    ExclusiveUse::Scope scope(solver.use, "Solver");
    return run_check(model, property, options, constants, solver.solver);
  };
  m.def(
      "check",
      [check_with](const Model& model, const std::string& property, bool sound, const std::string& method,
                   double epsilon, bool relative, std::uint64_t max_iterations, bool policy,
                   const py::handle& constants) {
        return check_with(thread_solver(), model, property, sound, method, epsilon, relative, max_iterations, policy,
                          constants);
      },
      "model"_a, "property"_a, py::kw_only(), "sound"_a = false, "method"_a = "auto", "epsilon"_a = 1e-6,
      "relative"_a = true, "max_iterations"_a = 1'000'000, "policy"_a = false, "constants"_a = py::none(),
      (std::string(check_doc) + "\nUses this thread's own solver workspace.").c_str());

  py::class_<Solver>(m, "Solver", "A reusable solver workspace; one per thread (check() keeps one per thread).")
      .def(py::init<>())
      .def("check", check_with, "model"_a, "property"_a, py::kw_only(), "sound"_a = false, "method"_a = "auto",
           "epsilon"_a = 1e-6, "relative"_a = true, "max_iterations"_a = 1'000'000, "policy"_a = false,
           "constants"_a = py::none(), check_doc);
}

}  // namespace carepath::python
