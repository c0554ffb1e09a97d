// `carepath check`: model-check a PRISM-language model (read natively) or an explicit one (PRISM's exported
// files or Storm DRN) with the native engine.
#include "allocator_setup.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "prism_runner.hpp"

#include <carepath/mdp/explicit_io.hpp>
#include <carepath/mdp/property.hpp>
#include <carepath/mdp/solver.hpp>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>

namespace carepath::cli {
namespace {

struct CheckOptions {
  std::string model, model_props;  // positional: a PRISM-language model and its properties file
  std::string tra, lab, sta, drn, export_dir, explicit_dir, props_file;
  std::vector<std::string> srew, trew;
  std::vector<std::string> constants;  // NAME=VALUE[,NAME=VALUE...] (ranges for PRISM-language models)
  std::vector<std::string> properties;
  std::string method = "auto";
  double epsilon = 1e-6;
  bool absolute = false;
  bool sound = false;
  bool exact = false;
  bool no_fma = false;
  std::uint64_t max_iterations = 1'000'000;
  std::uint64_t max_states = mdp::prism::BuildOptions{}.max_states;
  unsigned threads = 0;
  bool json = false;
  double timeout_seconds = 0.0;  // --timeout: 0 = none; counted from `started`
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
};

// Exit status of a check whose results are all there but one or more was cut short by --timeout.
constexpr int kExitTimedOut = 3;

mdp::SolverOptions solver_options(const CheckOptions& o) {
  mdp::SolverOptions options;
  static const std::map<std::string, mdp::Method> kMethods{{"auto", mdp::Method::kAuto},
                                                           {"exact", mdp::Method::kExact},
                                                           {"vi", mdp::Method::kValueIteration},
                                                           {"gs", mdp::Method::kValueIteration},
                                                           {"ii", mdp::Method::kIntervalIteration}};
  options.method = kMethods.at(o.method);
  options.epsilon = o.epsilon;
  options.relative = !o.absolute;
  options.sound = o.sound;
  options.max_iterations = o.max_iterations;
  options.fused_multiply_add = !o.no_fma;
  options.threads = o.threads;
  if (o.timeout_seconds > 0.0) {
    options.deadline = o.started + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                       std::chrono::duration<double>(o.timeout_seconds));
  }
  return options;
}

std::string worth_of(const mdp::Result& r, const CheckOptions& o) {
  if (r.guarantee == mdp::Guarantee::kDirect) return "direct, floating point";
  if (r.guarantee == mdp::Guarantee::kSoundBounds) return fmt::format("bounds [{:.17g}, {:.17g}]", r.lower, r.upper);
  if (r.status == mdp::SolveStatus::kCancelled) return "estimate, not a bound: cut short by --timeout";
  return fmt::format("estimate, not a bound (epsilon {:g} {})", o.epsilon, o.absolute ? "absolute" : "relative");
}

std::string value_text(double v) {
  return std::isinf(v) ? std::string(v > 0 ? "Infinity" : "-Infinity") : fmt::format("{:.17g}", v);
}

void add_result(nlohmann::ordered_json& j, const mdp::Result& r) {
  j["value"] = json_number(r.value);
  j["guarantee"] = std::string(mdp::guarantee_name(r.guarantee));
  if (r.guarantee == mdp::Guarantee::kSoundBounds) {  // only where bounds exist
    j["lower"] = json_number(r.lower);
    j["upper"] = json_number(r.upper);
  }
  j["status"] = std::string(mdp::status_name(r.status));
  j["iterations"] = r.iterations;
  j["method"] = mdp::method_names(r.methods);
}

nlohmann::ordered_json constants_json(const mdp::prism::ConstantValues& constants) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& [name, v] : constants) {
    if (v.type == mdp::prism::ValueType::kBool)
      j[name] = v.integer != 0;
    else if (v.type == mdp::prism::ValueType::kInt)
      j[name] = v.integer;
    else
      j[name] = json_number(v.real);
  }
  return j;
}

// A PRISM-language model: built once per setting of its constants, each property checked per setting of
// the properties' constants; one result row each, as text or JSON.
int run_check_prism(const CheckOptions& o) {
  if (!o.tra.empty() || !o.drn.empty() || !o.explicit_dir.empty() || !o.lab.empty() || !o.sta.empty() ||
      !o.srew.empty() || !o.trew.empty()) {
    throw std::invalid_argument(
        "give either a PRISM-language model or explicit files (--tra, --drn, --explicit), not both");
  }
  if (!o.model_props.empty() && !o.props_file.empty())
    throw std::invalid_argument("give the properties file once (positional or --props)");
  PrismRequest request;
  request.model_path = o.model;
  request.properties_path = o.model_props.empty() ? o.props_file : o.model_props;
  request.properties = o.properties;
  request.constants = const_options(o.constants);
  request.build.max_states = o.max_states;
  request.build.threads = o.threads;
  request.solver = solver_options(o);
  request.exact = o.exact;
  const PrismSources sources = read_prism_sources(request);
  for (const auto& w : sources.model.warnings()) fmt::print(stderr, "warning: {}\n", w);
  if (sources.selected.empty() && o.export_dir.empty()) {
    throw std::invalid_argument(
        "give at least one property (a properties file, --props FILE or -p TEXT) or --export DIR");
  }
  const auto settings = model_settings(sources, request);
  if (!o.export_dir.empty() && settings.size() > 1) {
    throw std::invalid_argument(
        "--export writes one model: give each of the model's constants one value (not a range)");
  }
  mdp::Solver solver;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  int failures = 0;
  bool timed_out = false;
  for (const auto& setting : settings) {
    mdp::prism::BuiltModel built = mdp::prism::build(sources.model, setting, request.build);
    const auto& st = built.statistics;
    const std::string model_constants = describe_constants(setting);
    if (!o.export_dir.empty()) {
      // The properties file's labels go into the .lab too, as PRISM's -exportmodel ...:proplabels does.
      if (sources.properties) sources.properties->define_labels(built, property_settings(sources, request).front());
      const auto files = export_model(built, o.export_dir, std::filesystem::path(o.model).stem().string());
      if (!o.json) fmt::print("exported {} files to {}\n", files.size(), o.export_dir);
    }
    if (!o.json) {
      fmt::print(
          "{}: {}{}, {} states ({} initial), {} transitions, {} choices, {} deadlocks fixed; built in {:.3f} s\n",
          o.model, mdp::model_type_name(built.type), model_constants.empty() ? "" : " (" + model_constants + ")",
          st.states, st.initial_states, st.transitions, st.choices, st.deadlocks, st.build_seconds);
    }
    const nlohmann::ordered_json model_json = {{"type", std::string(mdp::model_type_name(built.type))},
                                               {"states", st.states},
                                               {"transitions", st.transitions},
                                               {"choices", st.choices},
                                               {"initial_states", st.initial_states},
                                               {"deadlocks", st.deadlocks}};
    for (const PrismCheck& c : check_all(sources, request, built, solver)) {
      std::string shown = c.text;
      const std::string pc = describe_constants(c.property_constants);
      if (!pc.empty()) shown += "  (" + pc + ")";
      nlohmann::ordered_json j;
      j["property"] = c.text;
      j["model_constants"] = constants_json(setting);
      j["property_constants"] = constants_json(c.property_constants);
      if (!c.result) {
        ++failures;
        j["error"] = c.error;
        if (o.json)
          rows.push_back(j);
        else
          fmt::print("{}\n  error: {}\n", shown, c.error);
        continue;
      }
      const mdp::Result& r = *c.result;
      const auto& outcome = *c.outcome;
      if (r.status == mdp::SolveStatus::kCancelled) timed_out = true;
      if (o.json) {
        add_result(j, r);
        if (outcome.exact) {
          j["exact"] = *outcome.exact;
          j["guarantee"] = "exact-rational";
          j["policy_rounds"] = outcome.exact_policy_rounds;
        } else if (outcome.value.type != mdp::prism::ValueType::kDouble) {
          j["value"] = outcome.value.type == mdp::prism::ValueType::kBool
                           ? nlohmann::ordered_json(outcome.value.integer != 0)
                           : nlohmann::ordered_json(outcome.value.integer);
        }
        if (outcome.range) j["range"] = {json_number(outcome.range->first), json_number(outcome.range->second)};
        if (outcome.error_bound > 0) j["truncation_error_bound"] = outcome.error_bound;
        if (!outcome.printed.empty()) j["printed"] = outcome.printed;
        j["model"] = model_json;
        j["times"] = {{"parse", sources.parse_seconds},
                      {"build", st.build_seconds},
                      {"precompute", r.precompute_seconds},
                      {"solve", r.solve_seconds},
                      {"sweeps", r.sweep_seconds}};
        rows.push_back(j);
        continue;
      }
      if (outcome.exact) {
        fmt::print("{}\n  value {}  (exact rational, about {}; {} policy-iteration rounds)\n", shown, *outcome.exact,
                   value_text(r.value), outcome.exact_policy_rounds);
      } else if (outcome.value.type != mdp::prism::ValueType::kDouble) {
        fmt::print("{}\n  value {}\n", shown, outcome.value.to_string());
      } else {
        std::string worth = worth_of(r, o);
        if (outcome.range)
          worth = fmt::format("the range [{}, {}] over the initial states; ", value_text(outcome.range->first),
                              value_text(outcome.range->second)) +
                  worth;
        if (outcome.error_bound > 0 && (r.methods & (mdp::kUsedGaussSeidel | mdp::kUsedIntervalIteration)) == 0)
          worth = fmt::format("estimate: a Poisson sum truncated with error <= {:.3g}", outcome.error_bound);
        else if (outcome.error_bound > 0)
          worth += fmt::format("; truncation error <= {:.3g}", outcome.error_bound);
        fmt::print("{}\n  value {}  ({}; {}, {} iterations, {})\n", shown, value_text(r.value), worth,
                   mdp::status_name(r.status), r.iterations, mdp::method_names(r.methods));
        if (outcome.solve)
          fmt::print("  parse {:.3f} s, build {:.3f} s, precompute {:.6f} s, solve {:.6f} s\n", sources.parse_seconds,
                     st.build_seconds, r.precompute_seconds, r.solve_seconds);
        else
          fmt::print("  parse {:.3f} s, build {:.3f} s, check {:.6f} s\n", sources.parse_seconds, st.build_seconds,
                     c.check_seconds);
      }
      for (const auto& line : outcome.printed) fmt::print("  {}\n", line);  // filter(print, ...): state:value
    }
    if (o.json && sources.selected.empty()) {
      nlohmann::ordered_json j;
      j["model_constants"] = constants_json(setting);
      j["model"] = model_json;
      j["times"] = {{"parse", sources.parse_seconds}, {"build", st.build_seconds}};
      rows.push_back(j);
    }
  }
  if (o.json) fmt::print("{}\n", rows.size() == 1 ? rows[0].dump(2) : rows.dump(2));
  if (failures != 0) return 1;
  return timed_out ? kExitTimedOut : 0;
}

/// Throws, saying how to give it, when a file given where an explicit one is expected (--tra, --drn) is
/// PRISM-language text: its first word (comments skipped) is a model type or a declaration keyword of PRISM's
/// language. Called only after the explicit reader refused the file.
void refuse_prism_language(const std::string& file, const char* option, const char* expected) {
  if (file.size() > 3 && file.compare(file.size() - 3, 3, ".gz") == 0) return;
  std::ifstream in(file, std::ios::binary);
  if (!in) return;  // the reader names the file
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  std::size_t i = 0;
  while (i < head.size()) {
    if (std::isspace(static_cast<unsigned char>(head[i])) != 0) {
      ++i;
    } else if (head.compare(i, 2, "//") == 0) {
      i = std::min(head.find('\n', i), head.size());
    } else {
      break;
    }
  }
  std::size_t end = i;
  while (end < head.size() && (std::isalpha(static_cast<unsigned char>(head[end])) != 0 || head[end] == '_')) ++end;
  const std::string word = head.substr(i, end - i);
  static const std::array<const char*, 15> kKeywords{
      "dtmc",   "mdp",     "ctmc",  "probabilistic", "nondeterministic", "stochastic", "pta",   "const",
      "module", "formula", "label", "global",        "rewards",          "init",       "system"};
  for (const char* keyword : kKeywords) {
    if (word == keyword) {
      throw std::invalid_argument(fmt::format(
          "{}: this is PRISM-language text (it begins with '{}'), not {} as {} expects: check it as `carepath check "
          "{} [PROPS]`, without {}",
          file, word, expected, option, file, option));
    }
  }
}

// An explicit model: PRISM's exported files, a folder of them, or Storm DRN.
/// What the properties (--prop, or the --props file's, with its labels) read of an explicit model beside its
/// transitions and labels: its variables (the .sta) and its rewards (.srew, .trew). Both when one does not
/// parse, so that the check itself reports it as before, with the model read in full.
struct PropertiesNeed {
  bool variables = false;
  bool rewards = false;
};
PropertiesNeed properties_need(const CheckOptions& o, const mdp::PropertyConstants& given) {
  PropertiesNeed need;
  try {
    mdp::PropertyConstants constants = given;
    std::vector<std::string> texts = o.properties;
    if (!o.props_file.empty()) {
      const mdp::PropertiesFile file = mdp::read_properties(o.props_file);
      constants.insert(file.constants.begin(), file.constants.end());
      for (const auto& label : file.labels) {
        need.variables = need.variables || mdp::uses_variables(mdp::parse_state_formula(label.second, constants));
      }
      texts.insert(texts.end(), file.properties.begin(), file.properties.end());
    }
    for (const auto& text : texts) {
      const mdp::Property property = mdp::parse_property(text, constants);
      need.variables = need.variables || mdp::uses_variables(property);
      need.rewards = need.rewards || property.kind == mdp::Property::Kind::kReward;
    }
    return need;
  } catch (const std::exception&) {
    return {true, true};
  }
}

// The memory the checks will work in, faulted in on a second thread while the model is read, sized by the
// .tra's header (HeapWarmer, mdp::Solver::workspace_bytes_hint): a large model's first check otherwise pays
// for it (zeroconf_N1000_K6's Pmin: docs/benchmarks.md). From a hint of 2 MiB, and then at least HeapWarmer's
// one block of 8 MiB, which the reading's later arrays and policy iteration's systems also take from
// (consensus_coin4_K2, hint 3.3 MiB before the predecessor lists were counted, 4.1 after: Pmin check 0.016 -> 0.010 s);
// below it a thread and a block cost more than they save (a York model's whole call 7.3 -> 8.3 ms). Not without a
// second thread (the reader's rule for one:
// --threads 1, or one core), and only from a regular file: a pipe (`--tra <(zcat m.tra.gz)`) read for its header
// would lose it for the reading. A header the reader will refuse warms nothing, and the reading then says what
// is wrong.
constexpr std::size_t kWarmFrom = std::size_t{2} << 20;
void warm_heap_for(const std::filesystem::path& tra, const CheckOptions& o, std::optional<HeapWarmer>& warmer) {
  const bool second_thread = mdp::ExplicitReadOptions::for_threads(o.threads).inflate_ahead;
  std::error_code error;
  if (!second_thread || !std::filesystem::is_regular_file(tra, error)) return;
  try {
    const mdp::TraHeader h = mdp::read_tra_header(tra);
    const std::size_t hint = mdp::Solver::workspace_bytes_hint(h.states, h.choices, h.transitions, o.sound);
    if (hint >= kWarmFrom) warmer.emplace(hint);
  } catch (const std::exception&) {  // read_prism_explicit reports it
  }
}

int run_check(const CheckOptions& o) {
  if (!o.model.empty()) return run_check_prism(o);
  if (!o.model_props.empty()) throw std::invalid_argument("a properties file given without a PRISM-language model");
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  mdp::Model model;
  std::optional<HeapWarmer> warmer;
  // --export DIR without a PRISM-language model is the folder of an export to read (its older name).
  if (!o.explicit_dir.empty() && !o.export_dir.empty())
    throw std::invalid_argument("give the folder to read once (--explicit DIR)");
  const std::string explicit_dir = !o.explicit_dir.empty() ? o.explicit_dir : o.export_dir;
  const int sources = (o.drn.empty() ? 0 : 1) + (o.tra.empty() ? 0 : 1) + (explicit_dir.empty() ? 0 : 1);
  if (sources > 1) throw std::invalid_argument("give one model: MODEL.prism, --tra FILE, --drn FILE or --explicit DIR");
  if (!o.sta.empty() && o.tra.empty())
    throw std::invalid_argument("--sta goes with --tra (--explicit reads the folder's .sta itself)");
  mdp::PropertyConstants constants;
  for (const std::string& list : o.constants) {
    // NAME=VALUE, several separated by commas; integers only for explicit models.
    try {
      mdp::add_constants(list, constants);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--const ") + e.what());
    }
  }
  try {
    if (!o.drn.empty()) {
      model = mdp::read_drn(o.drn, mdp::ExplicitReadOptions::for_threads(o.threads));
    } else if (!explicit_dir.empty()) {
      mdp::PrismExplicitFiles files = mdp::find_prism_export(explicit_dir);
      // The folder's .sta (every state's variables) is read only when a property or label reads a variable:
      // for label-only properties it was a fifth of the whole call and half its memory (leader_async6). Its
      // reward files likewise only for a reward property (wlan5_TTM10_k2's P properties: two .trew.gz).
      const PropertiesNeed need = properties_need(o, constants);
      if (!need.variables) files.sta.clear();
      if (!need.rewards) {
        files.srew.clear();
        files.trew.clear();
      }
      warm_heap_for(files.tra, o, warmer);
      model = mdp::read_prism_explicit(files, mdp::ExplicitReadOptions::for_threads(o.threads));
    } else {
      if (o.tra.empty())
        throw std::invalid_argument(
            "give the model: MODEL.prism [PROPS], --tra FILE [--lab FILE], --drn FILE or --explicit DIR");
      const mdp::PrismExplicitFiles files = explicit_files(o);
      warm_heap_for(files.tra, o, warmer);
      model = mdp::read_prism_explicit(files, mdp::ExplicitReadOptions::for_threads(o.threads));
    }
  } catch (const std::exception&) {
    // A reader's error on a PRISM-language file says little ("expected the number of states, found '//'"): say
    // what the file is and how to give it; any other error stands.
    if (!o.tra.empty()) refuse_prism_language(o.tra, "--tra", "PRISM's explicit transitions (.tra)");
    if (!o.drn.empty()) refuse_prism_language(o.drn, "--drn", "Storm's DRN");
    throw;
  }
  const double parse_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  const mdp::SolverOptions options = solver_options(o);

  std::vector<std::string> properties = o.properties;
  std::vector<std::string> origins(properties.size());  // "FILE:LINE: " for a properties file's, for messages
  if (!o.props_file.empty()) {
    const mdp::PropertiesFile file = mdp::read_properties(o.props_file);
    for (const auto& [name, value] : file.constants) {
      if (!constants.emplace(name, value).second) {
        throw std::invalid_argument("--const " + name + ": " + o.props_file +
                                    " defines it already (= " + std::to_string(value) + ")");
      }
    }
    for (const auto& name : file.undefined_constants) {
      if (constants.count(name) == 0)
        throw std::invalid_argument(o.props_file + ": constant '" + name + "' has no value; give --const " + name +
                                    "=VALUE");
    }
    mdp::define_labels(model, file, constants);
    properties.insert(properties.end(), file.properties.begin(), file.properties.end());
    for (const std::size_t line : file.property_lines)
      origins.push_back(o.props_file + ":" + std::to_string(line) + ": ");
  }
  if (properties.empty()) throw std::invalid_argument("give at least one property: --prop TEXT or --props FILE");

  mdp::Solver solver;
  mdp::ModelAnalysis analysis(model);  // what every property's check reuses on this model
  bool timed_out = false;
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < properties.size(); ++i) {
    const std::string& text = properties[i];
    mdp::Property property;
    try {
      property = mdp::parse_property(text, constants);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(origins[i] + e.what());
    }
    const mdp::Result r = mdp::check(analysis, property, options, solver);
    if (r.status == mdp::SolveStatus::kCancelled) timed_out = true;
    if (o.json) {
      nlohmann::ordered_json j;
      j["property"] = text;
      add_result(j, r);
      j["states"] = model.state_count();
      j["choices"] = model.choice_count();
      j["transitions"] = model.transition_count();
      j["times"] = {{"parse", parse_seconds},
                    {"precompute", r.precompute_seconds},
                    {"solve", r.solve_seconds},
                    {"sweeps", r.sweep_seconds}};
      results.push_back(j);
    } else {
      fmt::print(
          "{}\n  value {}  ({}; {}, {} iterations, {})\n  model: {} states, {} choices, {} transitions; "
          "parse {:.3f} s, precompute {:.6f} s, solve {:.6f} s\n",
          text, value_text(r.value), worth_of(r, o), mdp::status_name(r.status), r.iterations,
          mdp::method_names(r.methods), model.state_count(), model.choice_count(), model.transition_count(),
          parse_seconds, r.precompute_seconds, r.solve_seconds);
    }
  }
  if (o.json) fmt::print("{}\n", results.size() == 1 ? results[0].dump(2) : results.dump(2));
  return timed_out ? kExitTimedOut : 0;
}

}  // namespace

Command register_check(CLI::App& app) {
  auto o = std::make_shared<CheckOptions>();
  auto* sub =
      app.add_subcommand("check",
                         "Model-check a PRISM-language model (MODEL.prism|.pm|.nm|.sm [PROPS]) or an explicit one "
                         "(PRISM .tra/.lab/.sta/.srew/.trew, or Storm DRN)");
  sub->add_option("model", o->model, "PRISM-language model file (dtmc, mdp, ctmc), read natively");
  sub->add_option("properties", o->model_props, "PRISM properties file for the model");
  sub->add_option("--tra", o->tra, "PRISM transitions file (.tra, or .tra.gz)");
  sub->add_option("--lab", o->lab, "PRISM labels file (.lab); its \"init\" label gives the initial state");
  sub->add_option("--sta", o->sta,
                  "PRISM states file (.sta): the variables' values, for properties such as F (end & s=3)");
  sub->add_option(
      "--const", o->constants,
      "Constants, NAME=VALUE[,NAME=VALUE...]; for PRISM-language models also ranges NAME=LOW:HIGH or LOW:STEP:HIGH "
      "(one result per combination) (repeatable)");
  sub->add_option("--srew", o->srew, "PRISM state rewards (repeatable; the file's header names the structure)");
  sub->add_option("--trew", o->trew, "PRISM transition rewards (repeatable)");
  sub->add_option("--drn", o->drn, "Storm DRN file instead of the PRISM files");
  sub->add_option(
      "--prop,-p", o->properties,
      "Property, e.g. 'Pmax=? [F \"goal\"]', 'Pmin=? [!\"a\" U \"b\"]', 'R{\"time\"}min=? [F \"done\"]' (repeatable)");
  sub->add_option("--props", o->props_file, "PRISM properties file: its properties, labels and constants");
  sub->add_option("--explicit", o->explicit_dir,
                  "Folder written by prism -exportmodel DIR/NAME.all (.tra/.lab/.sta/.srew/.trew, .gz too)");
  sub->add_option(
      "--export", o->export_dir,
      "With a PRISM-language model: write its explicit files (as prism -exportmodel DIR/MODEL.all) into this folder. "
      "Without one: the same as --explicit (an export to read)");
  sub->add_option("--max-states", o->max_states,
                  "PRISM-language models: the most reachable states to explore before stopping with an error")
      ->check(whole_number())
      ->check(positive_number());
  sub->add_option("--threads", o->threads,
                  "Threads building a PRISM-language model, or reading an explicit model (a large .gz file "
                  "inflated on a second thread, the checks' memory faulted in on another), and building the "
                  "equations of an SCC of 65,536 states or more (half on a second thread; the same values "
                  "for any count); 0: one per core, 1: no second thread")
      ->check(whole_number());
  sub->add_option("--method", o->method, "auto | exact (LU, policy iteration) | vi (Gauss-Seidel) | ii (interval)")
      ->check(CLI::IsMember({"auto", "exact", "vi", "gs", "ii"}));
  sub->add_option("--epsilon", o->epsilon, "Stopping threshold of iterative methods")->check(positive_number());
  sub->add_flag("--absolute", o->absolute, "Epsilon is absolute (default: relative)");
  sub->add_flag("--sound", o->sound, "Guaranteed bounds [lower, upper] (interval iteration where not direct)");
  sub->add_flag("--exact", o->exact,
                "Exact rational arithmetic (PRISM's -exact): P and R of F and U on DTMCs and MDPs, as fractions "
                "(PRISM-language models)");
  sub->add_option("--max-iterations", o->max_iterations, "Iteration cap per SCC")->check(whole_number());
  sub->add_option("--timeout", o->timeout_seconds,
                  "Stop iterating after SECONDS from the start (status 'cancelled', with the bounds reached in "
                  "--sound mode; exit 3)")
      ->check(positive_number());
  sub->add_flag(
      "--no-fma", o->no_fma,
      "Sweeps without fused multiply-adds: the same iterates on every machine (default: FMA where the CPU has it)");
  sub->add_flag("--json", o->json, "Machine-readable output");
  return {sub, [o] { return run_check(*o); }};
}

}  // namespace carepath::cli
