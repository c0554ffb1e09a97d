// `carepath check`: model-check an explicit model (PRISM files or Storm DRN) with the native engine.
#include "commands.hpp"
#include "common.hpp"

#include <carepath/mdp/explicit_io.hpp>
#include <carepath/mdp/property.hpp>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <map>
#include <memory>

namespace carepath::cli {
namespace {

struct CheckOptions {
  std::string tra, lab, sta, drn, export_dir, props_file;
  std::vector<std::string> srew, trew;
  std::vector<std::string> constants;  // NAME=VALUE
  std::vector<std::string> properties;
  std::string method = "auto";
  double epsilon = 1e-6;
  bool absolute = false;
  bool sound = false;
  bool no_fma = false;
  std::uint64_t max_iterations = 1'000'000;
  bool json = false;
};

int run_check(const CheckOptions& o) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  mdp::Model model;
  const int sources = (o.drn.empty() ? 0 : 1) + (o.tra.empty() ? 0 : 1) + (o.export_dir.empty() ? 0 : 1);
  if (sources > 1) throw std::invalid_argument("give one model: --tra FILE, --drn FILE or --export DIR");
  if (!o.sta.empty() && o.tra.empty()) throw std::invalid_argument("--sta goes with --tra (--export reads the folder's .sta itself)");
  mdp::PropertyConstants constants;
  for (const std::string& definition : o.constants) {
    std::pair<std::string, std::int64_t> constant;
    try {
      constant = mdp::parse_constant(definition);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--const ") + e.what());
    }
    if (!constants.insert(constant).second) throw std::invalid_argument("--const: '" + constant.first + "' is given twice");
  }
  if (!o.drn.empty()) {
    model = mdp::read_drn(o.drn);
  } else if (!o.export_dir.empty()) {
    model = mdp::read_prism_explicit(mdp::find_prism_export(o.export_dir));
  } else {
    if (o.tra.empty()) throw std::invalid_argument("give the model: --tra FILE [--lab FILE], --drn FILE or --export DIR");
    mdp::PrismExplicitFiles files;
    files.tra = o.tra;
    files.lab = o.lab;
    files.sta = o.sta;
    files.srew.assign(o.srew.begin(), o.srew.end());
    files.trew.assign(o.trew.begin(), o.trew.end());
    model = mdp::read_prism_explicit(files);
  }
  const double parse_seconds = std::chrono::duration<double>(Clock::now() - t0).count();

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

  std::vector<std::string> properties = o.properties;
  if (!o.props_file.empty()) {
    const mdp::PropertiesFile file = mdp::read_properties(o.props_file);
    for (const auto& [name, value] : file.constants) {
      if (!constants.emplace(name, value).second) {
        throw std::invalid_argument("--const " + name + ": " + o.props_file + " defines it already (= " + std::to_string(value) + ")");
      }
    }
    for (const auto& name : file.undefined_constants) {
      if (constants.count(name) == 0) throw std::invalid_argument(o.props_file + ": constant '" + name + "' has no value; give --const " + name + "=VALUE");
    }
    mdp::define_labels(model, file, constants);
    properties.insert(properties.end(), file.properties.begin(), file.properties.end());
  }
  if (properties.empty()) throw std::invalid_argument("give at least one property: --prop TEXT or --props FILE");

  mdp::Solver solver;
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  for (const auto& text : properties) {
    const mdp::Property property = mdp::parse_property(text, constants);
    const mdp::Result r = mdp::check(model, property, options, solver);
    if (o.json) {
      nlohmann::ordered_json j;
      j["property"] = text;
      j["value"] = json_number(r.value);
      j["lower"] = json_number(r.bounded ? r.lower : r.value);
      j["upper"] = json_number(r.bounded ? r.upper : r.value);
      j["exact"] = r.exact;
      j["bounded"] = r.bounded;
      j["status"] = std::string(mdp::status_name(r.status));
      j["iterations"] = r.iterations;
      j["method"] = mdp::method_names(r.methods);
      j["states"] = model.state_count();
      j["choices"] = model.choice_count();
      j["transitions"] = model.transition_count();
      j["times"] = {{"parse", parse_seconds}, {"precompute", r.precompute_seconds}, {"solve", r.solve_seconds}, {"sweeps", r.sweep_seconds}};
      results.push_back(j);
    } else {
      std::string worth;
      if (r.exact) worth = "exact";
      else if (r.bounded) worth = fmt::format("bounds [{:.17g}, {:.17g}]", r.lower, r.upper);
      else worth = fmt::format("estimate (epsilon {:g} {})", o.epsilon, o.absolute ? "absolute" : "relative");
      fmt::print("{}\n  value {}  ({}; {}, {} iterations, {})\n  model: {} states, {} choices, {} transitions; "
                 "parse {:.3f} s, precompute {:.6f} s, solve {:.6f} s\n",
                 text, std::isinf(r.value) ? std::string(r.value > 0 ? "Infinity" : "-Infinity") : fmt::format("{:.17g}", r.value), worth, mdp::status_name(r.status), r.iterations, mdp::method_names(r.methods),
                 model.state_count(), model.choice_count(), model.transition_count(), parse_seconds,
                 r.precompute_seconds, r.solve_seconds);
    }
  }
  if (o.json) fmt::print("{}\n", results.size() == 1 ? results[0].dump(2) : results.dump(2));
  return 0;
}

}  // namespace

Command register_check(CLI::App& app) {
  auto o = std::make_shared<CheckOptions>();
  auto* sub = app.add_subcommand("check", "Model-check an explicit DTMC/MDP (PRISM .tra/.lab/.srew/.trew or Storm DRN)");
  sub->add_option("--tra", o->tra, "PRISM transitions file (.tra, or .tra.gz)");
  sub->add_option("--lab", o->lab, "PRISM labels file (.lab); its \"init\" label gives the initial state");
  sub->add_option("--sta", o->sta, "PRISM states file (.sta): the variables' values, for properties such as F (end & s=3)");
  sub->add_option("--const", o->constants, "An integer constant of the properties, NAME=VALUE, e.g. final=8 (repeatable)");
  sub->add_option("--srew", o->srew, "PRISM state rewards (repeatable; the file's header names the structure)");
  sub->add_option("--trew", o->trew, "PRISM transition rewards (repeatable)");
  sub->add_option("--drn", o->drn, "Storm DRN file instead of the PRISM files");
  sub->add_option("--prop,-p", o->properties,
                  "Property, e.g. 'Pmax=? [F \"goal\"]', 'Pmin=? [!\"a\" U \"b\"]', 'R{\"time\"}min=? [F \"done\"]' (repeatable)")
  ;
  sub->add_option("--props", o->props_file, "PRISM properties file: its properties, labels and integer constants");
  sub->add_option("--export", o->export_dir, "Folder written by prism -exportmodel DIR/NAME.all (.tra/.lab/.sta/.srew/.trew, .gz too)");
  sub->add_option("--method", o->method, "auto | exact (LU, policy iteration) | vi (Gauss-Seidel) | ii (interval)")
      ->check(CLI::IsMember({"auto", "exact", "vi", "gs", "ii"}));
  sub->add_option("--epsilon", o->epsilon, "Stopping threshold of iterative methods")->check(CLI::PositiveNumber);
  sub->add_flag("--absolute", o->absolute, "Epsilon is absolute (default: relative)");
  sub->add_flag("--sound", o->sound, "Guaranteed bounds [lower, upper] (interval iteration where not exact)");
  sub->add_option("--max-iterations", o->max_iterations, "Iteration cap per SCC");
  sub->add_flag("--no-fma", o->no_fma,
                "Sweeps without fused multiply-adds: the same iterates on every machine (default: FMA where the CPU has it)");
  sub->add_flag("--json", o->json, "Machine-readable output");
  return {sub, [o] { return run_check(*o); }};
}

}  // namespace carepath::cli
