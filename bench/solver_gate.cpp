// carepath-solver-gate: a fingerprint of every solver answer on the York and benchmark corpora — values,
// bounds, iterations, sweeps, methods and a hash of every state's values and policy — one line per model,
// property and configuration, so that two builds can be compared with diff before and after moving code.
#include <carepath/mdp/explicit_io.hpp>
#include <carepath/mdp/property.hpp>

#include <CLI/CLI.hpp>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace carepath::mdp;

namespace {

// A quoted CSV field splitter, enough for results.csv (fields with "" escapes and commas inside quotes).
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      out.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

std::vector<std::map<std::string, std::string>> read_rows(const fs::path& csv) {
  std::ifstream in(csv);
  if (!in) throw std::runtime_error(csv.string() + ": cannot be read");
  std::string line;
  auto next = [&] {
    if (!std::getline(in, line)) return false;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  };
  next();
  const auto header = split_csv(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (next()) {
    if (line.empty()) continue;
    const auto fields = split_csv(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < fields.size(); ++i) row[header[i]] = fields[i];
    rows.push_back(std::move(row));
  }
  return rows;
}

std::uint64_t fnv(std::uint64_t h, const void* data, std::size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}
template <class T>
std::uint64_t fnv(std::uint64_t h, const std::vector<T>& v) {
  return fnv(h, v.data(), v.size() * sizeof(T));
}

struct Configuration {
  std::string name;
  SolverOptions options;
};

std::vector<Configuration> configurations(bool all, unsigned threads) {
  std::vector<Configuration> out;
  auto add = [&](std::string name, Method method, bool sound, bool policy) {
    SolverOptions o;
    o.threads = threads;
    o.method = method;
    o.sound = sound;
    o.produce_policy = policy;
    o.measure_time = false;
    out.push_back({std::move(name), o});
  };
  add("default", Method::kAuto, false, false);
  add("sound", Method::kAuto, true, false);
  if (!all) return out;
  add("default+policy", Method::kAuto, false, true);
  add("sound+policy", Method::kAuto, true, true);
  add("exact", Method::kExact, false, false);
  add("value-iteration", Method::kValueIteration, false, false);
  add("interval", Method::kIntervalIteration, false, false);
  return out;
}

std::string hex(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

void print(std::ostream& out, const std::string& model, const std::string& property, const std::string& config,
           const Result& r) {
  std::uint64_t h = 14695981039346656037ull;
  h = fnv(h, r.values);
  h = fnv(h, r.lower_values);
  h = fnv(h, r.upper_values);
  h = fnv(h, r.policy);
  out << model << " | " << property << " | " << config << " | value " << hex(r.value) << " lower " << hex(r.lower)
      << " upper " << hex(r.upper) << " guarantee " << guarantee_name(r.guarantee) << " status "
      << status_name(r.status) << " iterations " << r.iterations << " sweeps " << r.nonzero_sweeps << " methods "
      << method_names(r.methods) << " states " << std::hex << h << std::dec << '\n';
}

void check_all(std::ostream& out, const std::string& name, const Model& model,
               const std::vector<std::string>& properties, const PropertyConstants& constants, bool all_configurations,
               unsigned threads, Solver& solver) {
  for (const std::string& text : properties) {
    const Property property = parse_property(text, constants);
    for (const Configuration& c : configurations(all_configurations, threads)) {
      Result r;
      try {
        check(model, property, c.options, solver, r);
      } catch (const std::exception& e) {
        out << name << " | " << text << " | " << c.name << " | error " << e.what() << '\n';
        continue;
      }
      print(out, name, text, c.name, r);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Fingerprints of the solver's answers on the York and benchmark corpora (compare two builds with diff)"};
  std::string york, benchmarks;
  std::size_t max_states = 200'000, all_configurations_below = 100'000;
  app.add_option("--york", york, "a York corpus folder (results.csv, explicit/)");
  app.add_option("--benchmarks", benchmarks, "a benchmark corpus folder (results.csv, one folder per model)");
  app.add_option("--max-states", max_states, "skip benchmark models larger than this")->capture_default_str();
  app.add_option("--all-configurations-below", all_configurations_below,
                 "every configuration on models below this many states, default and sound above")
      ->capture_default_str();
  unsigned threads = 1;
  app.add_option("--threads", threads, "SolverOptions::threads of every solve (the fingerprints do not depend on it)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    Solver solver;
    std::ostream& out = std::cout;
    if (!york.empty()) {
      if (!fs::exists(fs::path(york) / "results.csv"))
        throw std::runtime_error(york + ": no results.csv (not a York corpus)");
      std::map<std::string, std::string> final_of;
      for (const auto& row : read_rows(fs::path(york) / "results.csv"))
        final_of[row.at("model_file")] = row.at("final");
      for (const auto& [model_file, final_node] : final_of) {
        const std::string stem = (fs::path(york) / "explicit" / fs::path(model_file).stem()).string();
        PrismExplicitFiles files;
        files.tra = stem + ".tra";
        files.lab = stem + ".lab";
        files.sta = stem + ".sta";
        files.srew = {stem + ".srew"};
        files.trew = {stem + ".trew"};
        const Model model = read_prism_explicit(files);
        const PropertyConstants constants{{"final", std::stoll(final_node)}};
        check_all(out, model_file, model,
                  {"Pmax=? [ F (end & s=final) ]", "Pmin=? [ F (end & s=final) ]", "R{\"distance\"}min=? [ F end ]",
                   "R{\"distance\"}max=? [ F end ]", "R{\"distance\"}min=? [ F (end & s=final) ]",
                   "Pmax=? [ F<=6 (end & s=final) ]", "Pmin=? [ !end U (end & s=final) ]"},
                  constants, true, threads, solver);
      }
    }
    if (!benchmarks.empty()) {
      if (!fs::exists(fs::path(benchmarks) / "results.csv")) throw std::runtime_error(benchmarks + ": no results.csv");
      std::map<std::string, std::vector<std::string>> properties;
      std::map<std::string, std::size_t> states;
      std::vector<std::string> order;
      for (const auto& row : read_rows(fs::path(benchmarks) / "results.csv")) {
        const std::string& name = row.at("benchmark");
        if (properties.count(name) == 0) order.push_back(name);
        properties[name].push_back(row.at("property"));
        states[name] = std::stoul(row.at("states"));
      }
      for (const std::string& name : order) {
        if (states[name] > max_states || !fs::is_directory(fs::path(benchmarks) / name)) continue;
        const Model model = read_prism_explicit(find_prism_export(fs::path(benchmarks) / name));
        check_all(out, name, model, properties[name], {}, states[name] < all_configurations_below, threads, solver);
      }
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "carepath-solver-gate: " << e.what() << '\n';
    return 2;
  }
}
