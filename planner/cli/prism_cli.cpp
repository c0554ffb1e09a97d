// PRISM's command line (PrismCL) over carepath: MODEL [PROPS] and PRISM's switches; the log PRISM prints,
// in short, and its "Result:" lines. Switches that select PRISM's engines and numerical methods are
// accepted and mapped onto carepath's (or ignored where carepath has no counterpart); others are refused.
#include "prism_cli.hpp"

#include "prism_runner.hpp"

#include <carepath/core/environment_io.hpp>
#include <carepath/mdp/explicit_io.hpp>
#include <carepath/version.hpp>

#include <fmt/core.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

namespace carepath::cli {
namespace {

// A double as Java prints it (Double.toString), which is what PRISM's "Result:" lines show: the shortest
// digits that read back, "1.0" for integers, scientific (1.0E-5) below 1e-3 and from 1e7.
std::string java_double(double x) {
  if (std::isnan(x)) return "NaN";
  if (std::isinf(x)) return x > 0 ? "Infinity" : "-Infinity";
  if (x == 0.0) return std::signbit(x) ? "-0.0" : "0.0";
  char buffer[64];
  const double magnitude = std::abs(x);
  if (magnitude >= 1e-3 && magnitude < 1e7) {
    const auto r = std::to_chars(buffer, buffer + sizeof buffer, x, std::chars_format::fixed);
    std::string s(buffer, r.ptr);
    if (s.find('.') == std::string::npos) s += ".0";
    return s;
  }
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, x, std::chars_format::scientific);
  std::string s(buffer, r.ptr);  // e.g. 1e-05, 1.234e+07
  const auto e = s.find('e');
  std::string mantissa = s.substr(0, e);
  if (mantissa.find('.') == std::string::npos) mantissa += ".0";
  int exponent = std::stoi(s.substr(e + 1));
  return mantissa + "E" + std::to_string(exponent);
}

struct Switches {
  std::string model, properties_file;
  std::vector<std::string> properties;  // -pctl / -csl / -pf
  std::vector<std::string> selection;   // -prop
  std::vector<std::string> constants;   // -const
  std::string export_model;             // -exportmodel F[:opts]
  std::string export_strategy;          // -exportadv / -exportstrat F
  bool sound = false, exact = false;
  mdp::Method method = mdp::Method::kAuto;
  double epsilon = 1e-6;
  bool relative = true;
  std::uint64_t max_iterations = 10000;  // PRISM's default -maxiters
  std::uint64_t max_states = mdp::prism::BuildOptions{}.max_states;
  std::vector<std::string> notes;  // switches accepted but without effect
};

const std::set<std::string, std::less<>> kIgnoredFlags{
    // engines (carepath has one, explicit)
    "explicit", "ex", "sparse", "s", "hybrid", "h", "mtbdd", "m",
    // numerical methods carepath picks itself per SCC
    "jacobi", "jor", "sor", "bgs", "pgs", "bsor", "psor", "topological", "gaussseidel", "gs", "power", "pow", "pwr",
    // output and book-keeping
    "fixdl", "nocompact", "noprobchecks", "zerorewardcheck", "nopre", "pre", "prob0", "prob1", "noprob0", "noprob1",
    "verbose", "v", "extraddinfo", "extrareachinfo", "noexportheaders", "exportlabels", "exportstates"};
const std::set<std::string, std::less<>> kIgnoredWithValue{"javamaxmem", "javastack", "cuddmaxmem", "cuddepsilon",
                                                           "timeout",    "sbmax",     "gsmax",      "sbl",
                                                           "gsl",        "mainlog",   "log",        "omega"};

Switches parse_switches(const std::vector<std::string>& args) {
  Switches s;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.size() < 2 || a[0] != '-' || (a[1] >= '0' && a[1] <= '9')) {
      if (s.model.empty())
        s.model = a;
      else if (s.properties_file.empty())
        s.properties_file = a;
      else
        throw std::invalid_argument("Invalid argument syntax: " + a +
                                    " (one model file and one properties file at most)");
      continue;
    }
    const std::string name = a.substr(a[1] == '-' ? 2 : 1);
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw std::invalid_argument("No value specified for -" + name + " switch");
      return args[++i];
    };
    if (name == "pctl" || name == "csl" || name == "pf" || name == "ltl") {
      s.properties.push_back(value());
    } else if (name == "prop" || name == "property") {
      std::string list = value();
      std::size_t start = 0;
      while (start <= list.size()) {
        const std::size_t comma = std::min(list.find(',', start), list.size());
        if (comma > start) s.selection.push_back(list.substr(start, comma - start));
        start = comma + 1;
      }
    } else if (name == "const") {
      s.constants.push_back(value());
    } else if (name == "exportmodel") {
      s.export_model = value();
    } else if (name == "exportadv" || name == "exportstrat" || name == "exportadvmdp") {
      s.export_strategy = value();
    } else if (name == "exact") {
      s.exact = true;
      s.method = mdp::Method::kExact;
    } else if (name == "ii" || name == "intervaliter") {
      s.sound = true;
      s.method = mdp::Method::kIntervalIteration;
    } else if (name == "politer" || name == "modpoliter") {
      s.method = mdp::Method::kExact;
    } else if (name == "valiter") {
      s.method = mdp::Method::kValueIteration;
    } else if (name == "epsilon" || name == "e") {
      const std::string v = value();
      char* end = nullptr;
      s.epsilon = std::strtod(v.c_str(), &end);
      if (end != v.c_str() + v.size() || !(s.epsilon > 0))
        throw std::invalid_argument("Invalid value for -" + name + " switch: " + v);
    } else if (name == "maxiters") {
      const std::string v = value();
      const auto r = std::from_chars(v.data(), v.data() + v.size(), s.max_iterations);
      if (r.ec != std::errc{} || r.ptr != v.data() + v.size() || s.max_iterations == 0)
        throw std::invalid_argument("Invalid value for -maxiters switch: " + v);
    } else if (name == "maxstates") {
      const std::string v = value();
      const auto r = std::from_chars(v.data(), v.data() + v.size(), s.max_states);
      if (r.ec != std::errc{} || r.ptr != v.data() + v.size() || s.max_states == 0)
        throw std::invalid_argument("Invalid value for -maxstates switch: " + v);
    } else if (name == "relative" || name == "rel") {
      s.relative = true;
    } else if (name == "absolute" || name == "abs") {
      s.relative = false;
    } else if (kIgnoredFlags.count(name) != 0) {
      s.notes.push_back("-" + name);
    } else if (kIgnoredWithValue.count(name) != 0) {
      s.notes.push_back("-" + name + " " + value());
    } else if (name == "help" || name == "version") {
      throw std::invalid_argument("-" + name + ": this is carepath's PRISM front end (carepath " +
                                  std::string(kVersion) + "); see carepath --help");
    } else {
      throw std::invalid_argument("Invalid switch -" + name +
                                  " (carepath's PRISM front end; docs/cli.md lists the switches it takes)");
    }
  }
  if (s.model.empty()) throw std::invalid_argument("No model file specified");
  return s;
}

// -exportmodel F[:opts]: F is BASE.ext or BASE.ext1,ext2 (PRISM's form); .all is every explicit file,
// .rew both reward files. The options are read for :proplabels only.
void export_model_files(const Switches& s, const PrismSources& sources, mdp::prism::BuiltModel& built,
                        const mdp::prism::ConstantValues& props, std::FILE* out) {
  std::string spec = s.export_model;
  std::string options;
  if (const auto colon = spec.rfind(':'); colon != std::string::npos && colon > 1) {  // not a Windows drive letter
    options = spec.substr(colon + 1);
    spec = spec.substr(0, colon);
  }
  const auto dot = spec.find_last_of('.');
  const auto slash = spec.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) {
    throw std::invalid_argument("-exportmodel " + s.export_model +
                                ": give a file with an extension (.tra, .sta, .lab, .srew, .trew, .rew, .all)");
  }
  std::string base = spec.substr(0, dot);
  if (base.empty() || base.back() == '/') base += std::filesystem::path(s.model).stem().string();
  std::set<std::string> extensions;
  std::string list = spec.substr(dot + 1);
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    std::string e = list.substr(start, comma - start);
    start = comma + 1;
    if (e == "all")
      extensions.insert({"tra", "sta", "lab", "srew", "trew"});
    else if (e == "rew")
      extensions.insert({"srew", "trew"});
    else if (e == "tra" || e == "sta" || e == "lab" || e == "srew" || e == "trew")
      extensions.insert(e);
    else
      throw std::invalid_argument("-exportmodel: unknown or unsupported extension ." + e +
                                  " (carepath writes .tra .sta .lab .srew .trew)");
  }
  if (options.find("proplabels") != std::string::npos && sources.properties)
    sources.properties->define_labels(built, props);
  mdp::prism::export_explicit(built, base, [&](const std::string& file, const std::string& contents) {
    const std::string ext = file.substr(file.find_last_of('.') + 1);
    if (extensions.count(ext) == 0) return;
    core::write_file_atomically(file, contents);
    fmt::print(out, "Exported {} to \"{}\".\n",
               ext == "tra"   ? "transitions"
               : ext == "sta" ? "states"
               : ext == "lab" ? "labels"
                              : "rewards",
               file);
  });
}

// -exportadv / -exportstrat F: the model the policy induces, as a DTMC .tra ("S T", then "s t p action"),
// every state with its policy's choice.
void export_strategy(const std::string& file, const mdp::Model& model, const mdp::Result& result, std::FILE* out) {
  const auto gs = model.group_start();
  const auto rs = model.row_start();
  std::ostringstream body;
  std::size_t transitions = 0;
  for (std::size_t s = 0; s < model.state_count(); ++s) {
    const std::uint32_t local = result.policy.empty() ? 0 : result.policy[s];
    const std::uint32_t c = gs[s] + (gs[s] + local < gs[s + 1] ? local : 0);
    for (std::uint32_t j = rs[c]; j < rs[c + 1]; ++j) {
      body << s << ' ' << model.columns()[j] << ' '
           << fmt::format("{}", model.values()[j]);  // shortest digits, as PRISM
      const std::string_view action =
          model.transition_action_ids().empty() ? model.action_name(c) : model.transition_action_name(j);
      if (!action.empty()) body << ' ' << action;
      body << '\n';
      ++transitions;
    }
  }
  core::write_file_atomically(
      file, std::to_string(model.state_count()) + " " + std::to_string(transitions) + "\n" + body.str());
  fmt::print(out, "\nAdversary written to file \"{}\".\n", file);
}

std::string result_line(const mdp::Result& r, const Switches& s) {
  const std::string v = java_double(r.value);
  if (r.guarantee == mdp::Guarantee::kDirect) return "Result: " + v + " (floating point, direct: no iteration)";
  if (r.guarantee == mdp::Guarantee::kSoundBounds) {
    const double error = (r.upper - r.lower) / 2;
    return "Result: " + v + " (+/- " + java_double(error) + "; sound bounds [" + java_double(r.lower) + ", " +
           java_double(r.upper) + "])";
  }
  return "Result: " + v + " (estimate: " + std::string(mdp::status_name(r.status)) + " after " +
         std::to_string(r.iterations) + " iterations, epsilon " + java_double(s.epsilon) +
         (s.relative ? " relative" : " absolute") + ")";
}

}  // namespace

int run_prism_command(const std::vector<std::string>& args, std::FILE* out) {
  fmt::print(out, "PRISM-compatible front end of carepath {} (carepath's own engine, not PRISM)\n", kVersion);
  fmt::print(out, "===================================================================\n\n");
  std::string command_line = "prism";
  for (const auto& a : args) command_line += " " + (a.find_first_of(" \t'\"") == std::string::npos ? a : "'" + a + "'");
  fmt::print(out, "Command line: {}\n", command_line);
  try {
    const Switches s = parse_switches(args);
    for (const auto& note : s.notes)
      fmt::print(
          out,
          "\nNote: switch {} accepted and ignored (carepath has one explicit engine and picks its methods per SCC).\n",
          note);
    PrismRequest request;
    request.model_path = s.model;
    request.properties_path = s.properties_file;
    request.properties = s.properties;
    request.inline_source_name = "-pctl";
    request.selection = s.selection;
    for (const auto& text : s.constants) {
      for (auto& c : mdp::prism::parse_constant_settings(text)) request.constants.push_back(std::move(c));
    }
    request.build.max_states = s.max_states;
    request.solver.method = s.method;
    request.solver.sound = s.sound;
    request.solver.epsilon = s.epsilon;
    request.solver.relative = s.relative;
    request.solver.max_iterations = s.max_iterations;
    request.solver.produce_policy = !s.export_strategy.empty();
    request.exact = s.exact;

    fmt::print(out, "\nParsing model file \"{}\"...\n", s.model);
    if (!s.properties_file.empty()) fmt::print(out, "\nParsing properties file \"{}\"...\n", s.properties_file);
    const PrismSources sources = read_prism_sources(request);
    fmt::print(out, "\nType:        {}\n", [&] {
      switch (sources.model.type()) {
        case mdp::ModelType::kDtmc:
          return "DTMC";
        case mdp::ModelType::kCtmc:
          return "CTMC";
        case mdp::ModelType::kLts:
          return "LTS";
        default:
          return "MDP";
      }
    }());
    for (const auto& w : sources.model.warnings()) fmt::print(out, "\nWarning: {}\n", w);
    if (sources.properties) {
      fmt::print(out, "\n{} propert{}:\n", sources.selected.size(), sources.selected.size() == 1 ? "y" : "ies");
      for (std::size_t k = 0; k < sources.selected.size(); ++k)
        fmt::print(out, "({}) {}\n", k + 1, sources.properties->text(sources.selected[k]));
    }
    mdp::Solver solver;
    bool failed = false;
    for (const auto& setting : model_settings(sources, request)) {
      fmt::print(out, "\n---------------------------------------------------------------------\n");
      const std::string constants = describe_constants(setting);
      if (!constants.empty()) fmt::print(out, "\nModel constants: {}\n", constants);
      fmt::print(out, "\nBuilding model...\n");
      mdp::prism::BuiltModel built = mdp::prism::build(sources.model, setting, request.build);
      const auto& st = built.statistics;
      fmt::print(out, "\nTime for model construction: {:.3f} seconds.\n", st.build_seconds);
      if (st.deadlocks > 0) fmt::print(out, "\nWarning: Deadlocks detected and fixed in {} states\n", st.deadlocks);
      fmt::print(out, "\nStates:      {} ({} initial)\nTransitions: {}\n", st.states, st.initial_states,
                 st.transitions);
      if (!built.model.is_dtmc() || built.type == mdp::ModelType::kMdp)
        fmt::print(out, "Choices:     {}\n", st.choices);
      if (!s.export_model.empty())
        export_model_files(s, sources, built, property_settings(sources, request).front(), out);
      for (const PrismCheck& c : check_all(sources, request, built, solver)) {
        fmt::print(out,
                   "\n---------------------------------------------------------------------\n\nModel checking: {}\n",
                   c.text);
        const std::string pc = describe_constants(c.property_constants);
        if (!pc.empty()) fmt::print(out, "Property constants: {}\n", pc);
        if (!c.result) {
          fmt::print(out, "\nError: {}.\n", c.error);
          failed = true;
          continue;
        }
        const mdp::Result& r = *c.result;
        if (!s.export_strategy.empty()) export_strategy(s.export_strategy, built.model, r, out);
        fmt::print(out, "\nValue in the {}initial state: {}\n", st.initial_states > 1 ? "first " : "",
                   java_double(r.value));
        fmt::print(out, "\nTime for model checking: {:.3f} seconds.\n", c.check_seconds);
        if (c.outcome && c.outcome->exact)
          fmt::print(out, "\nResult: {} (exact rational; about {})\n", *c.outcome->exact, java_double(r.value));
        else if (c.outcome && c.outcome->value.type != mdp::prism::ValueType::kDouble)
          fmt::print(out, "\nResult: {}\n", c.outcome->value.to_string());
        else
          fmt::print(out, "\n{}\n", result_line(r, s));
      }
    }
    fmt::print(out, "\n---------------------------------------------------------------------\n");
    return failed ? 1 : 0;
  } catch (const std::exception& e) {
    fmt::print(out, "\nError: {}.\n", e.what());
    return 1;
  }
}

}  // namespace carepath::cli
