// Summarises carepath-bench's corpus runs into the table of docs/benchmarks.md (see corpus_report.hpp).
#include "corpus_report.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <map>
#include <stdexcept>
#include <tuple>

namespace carepath::bench {

namespace {

constexpr const char* kFamily = "BM_BenchmarkCorpus/";

double number_field(const nlohmann::json& row, const char* field, const std::string& where) {
  const auto it = row.find(field);
  if (it == row.end()) throw std::runtime_error(where + ": field '" + field + "' is missing");
  if (!it->is_number()) throw std::runtime_error(where + ": field '" + field + "' is not a number");
  return it->get<double>();
}

Spread spread_of(const std::vector<double>& values) {
  if (values.empty()) return {};
  const auto [low, high] = std::minmax_element(values.begin(), values.end());
  return Spread{median_of(values), *low, *high};
}

std::string seconds(double s) {
  return s < 1 ? fmt::format("{:.4f}", s) : fmt::format("{:.2f}", s);
}

std::string ratio(double r) {
  if (r <= 0) return "n/a";
  return r >= 100 ? fmt::format("{:.0f}×", r) : fmt::format("{:.1f}×", r);
}

std::string thousands(double v) {
  const std::string digits = fmt::format("{:.0f}", v);
  std::string out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0 && digits[i - 1] != '-') out += ',';
    out += digits[i];
  }
  return out;
}

std::string sweep_figure(const CorpusRow& r) {
  return r.swept ? fmt::format("{:.2f}", r.ns_per_nnz_sweep.median) : "—";
}

}  // namespace

double median_of(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const std::size_t mid = values.size() / 2;
  return values.size() % 2 == 1 ? values[mid] : (values[mid - 1] + values[mid]) / 2;
}

std::vector<CorpusRepetition> read_corpus_repetitions(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(path + ": not JSON (byte " + std::to_string(e.byte) + ")");
  }
  const auto list = doc.find("benchmarks");
  if (list == doc.end() || !list->is_array()) throw std::runtime_error(path + ": no 'benchmarks' array");
  std::vector<CorpusRepetition> out;
  std::size_t index = 0;
  for (const auto& row : *list) {
    const std::string where = path + ": benchmarks[" + std::to_string(index++) + "]";
    if (!row.is_object()) throw std::runtime_error(where + ": not an object");
    const auto name = row.find("name");
    if (name == row.end() || !name->is_string()) throw std::runtime_error(where + ": field 'name' is missing");
    const std::string full = name->get<std::string>();
    if (full.rfind(kFamily, 0) != 0) continue;
    const auto run_type = row.find("run_type");  // "aggregate" rows (medians etc.) are recomputed here
    if (run_type != row.end()) {
      if (!run_type->is_string()) throw std::runtime_error(where + ": field 'run_type' is not a string");
      if (run_type->get<std::string>() != "iteration") continue;
    }
    // BM_BenchmarkCorpus/<model>/<mode>[/min_time:...][/repeats:...]
    const std::size_t model_start = std::string(kFamily).size();
    const std::size_t model_end = full.find('/', model_start);
    if (model_end == std::string::npos) throw std::runtime_error(where + ": name '" + full + "' has no mode");
    const std::size_t mode_end = full.find('/', model_end + 1);
    CorpusRepetition r;
    r.model = full.substr(model_start, model_end - model_start);
    r.mode = full.substr(model_end + 1, mode_end == std::string::npos ? std::string::npos : mode_end - model_end - 1);
    if (r.mode != "default" && r.mode != "sound") {
      throw std::runtime_error(where + ": name '" + full + "': mode '" + r.mode + "' is neither default nor sound");
    }
    const std::string at = where + " (" + r.model + "/" + r.mode + ")";
    r.states = number_field(row, "states", at);
    r.nonzeros = number_field(row, "nonzeros", at);
    r.sweeps = number_field(row, "sweeps", at);
    r.check_s = number_field(row, "check_s", at);
    r.cold_check_s = number_field(row, "cold_check_s", at);
    r.prism_s = number_field(row, "prism_s", at);
    r.speedup = number_field(row, "speedup", at);
    r.cold_speedup = number_field(row, "cold_speedup", at);
    r.ns_per_nnz_sweep = number_field(row, "ns_per_nnz_sweep", at);
    r.clock_before = number_field(row, "clock_before", at);
    r.clock_after = number_field(row, "clock_after", at);
    const auto label = row.find("label");
    r.prism_partial = label != row.end() && label->is_string() && !label->get<std::string>().empty();
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<CorpusRow> summarise_corpus(const std::vector<CorpusRepetition>& repetitions,
                                        const ReportOptions& options) {
  std::map<std::pair<std::string, std::string>, std::vector<const CorpusRepetition*>> groups;
  for (const auto& r : repetitions) groups[{r.model, r.mode}].push_back(&r);
  std::vector<CorpusRow> rows;
  for (const auto& [key, members] : groups) {
    CorpusRow row;
    row.model = key.first;
    row.mode = key.second;
    row.total = members.size();
    row.states = members.front()->states;
    row.nonzeros = members.front()->nonzeros;
    row.prism_s = members.front()->prism_s;
    std::vector<double> sweeps, check, cold, speedup, cold_speedup, ns;
    for (const CorpusRepetition* r : members) {
      row.prism_partial = row.prism_partial || r->prism_partial;
      if (r->clock_before < options.min_clock || r->clock_after < options.min_clock) continue;
      ++row.kept;
      sweeps.push_back(r->sweeps);
      check.push_back(r->check_s);
      cold.push_back(r->cold_check_s);
      speedup.push_back(r->speedup);
      cold_speedup.push_back(r->cold_speedup);
      if (r->ns_per_nnz_sweep > 0) ns.push_back(r->ns_per_nnz_sweep);
    }
    row.sweeps = median_of(sweeps);
    row.check_s = spread_of(check);
    row.cold_check_s = spread_of(cold);
    row.speedup = spread_of(speedup);
    row.cold_speedup = spread_of(cold_speedup);
    row.swept = !ns.empty();
    row.ns_per_nnz_sweep = spread_of(ns);
    rows.push_back(std::move(row));
  }
  std::stable_sort(rows.begin(), rows.end(), [](const CorpusRow& a, const CorpusRow& b) {
    return std::tie(a.nonzeros, a.model, a.mode) < std::tie(b.nonzeros, b.model, b.mode);  // "default" < "sound"
  });
  return rows;
}

std::string corpus_markdown(const std::vector<CorpusRow>& rows) {
  std::map<std::string, std::pair<const CorpusRow*, const CorpusRow*>> by_model;  // default, sound
  std::vector<std::string> order;
  for (const auto& r : rows) {
    auto& slot = by_model[r.model];
    if (slot.first == nullptr && slot.second == nullptr) order.push_back(r.model);
    (r.mode == "default" ? slot.first : slot.second) = &r;
  }
  std::string out =
      "| model | states | nonzeros | default: sweeps | default: check s (warm / cold) | PRISM `-explicit` s | ratio "
      "(warm / cold) "
      "| sound: sweeps | sound: check s (warm / cold) | PRISM `-explicit -ii` s | ratio (warm / cold) "
      "| ns per nonzero per sweep (default / sound) |\n"
      "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  const CorpusRow none;
  auto mode_cells = [](const CorpusRow* r) {
    if (r == nullptr || r->kept == 0) return std::string("— | — | — | —");
    return fmt::format("{:.0f} | {} / {} | {:.3f} | {} / {}", r->sweeps, seconds(r->check_s.median),
                       seconds(r->cold_check_s.median), r->prism_s, ratio(r->speedup.median),
                       ratio(r->cold_speedup.median));
  };
  for (const auto& model : order) {
    const auto [d, s] = by_model[model];
    const CorpusRow& any = d != nullptr ? *d : *s;
    const bool partial = (d != nullptr && d->prism_partial) || (s != nullptr && s->prism_partial);
    out += fmt::format("| {}{} | {} | {} | {} | {} | {} / {} |\n", model, partial ? " ¹" : "", thousands(any.states),
                       thousands(any.nonzeros), mode_cells(d), mode_cells(s), sweep_figure(d != nullptr ? *d : none),
                       sweep_figure(s != nullptr ? *s : none));
  }
  out +=
      "\n| model | mode | repetitions kept | ns per nonzero per sweep: median (range) | ratio warm: median (range) "
      "| ratio cold: median (range) |\n| --- | --- | ---: | ---: | ---: | ---: |\n";
  for (const auto& r : rows) {
    const std::string ns = r.swept ? fmt::format("{:.2f} ({:.2f}–{:.2f})", r.ns_per_nnz_sweep.median,
                                                 r.ns_per_nnz_sweep.low, r.ns_per_nnz_sweep.high)
                                   : "—";
    auto range = [&](const Spread& x) {
      return r.kept == 0 || x.median <= 0 ? std::string("—")
                                          : fmt::format("{} ({}–{})", ratio(x.median), ratio(x.low), ratio(x.high));
    };
    out += fmt::format("| {} | {} | {} of {} | {} | {} | {} |\n", r.model, r.mode, r.kept, r.total, ns,
                       range(r.speedup), range(r.cold_speedup));
  }
  return out;
}

std::string corpus_targets(const std::vector<CorpusRow>& rows, const ReportOptions& options, std::size_t* missed) {
  std::string out;
  std::size_t misses = 0, unmeasured = 0;
  for (const auto& r : rows) {
    const std::string name = r.model + "/" + r.mode;
    if (r.kept == 0) {
      ++unmeasured;
      out += fmt::format("{}: no repetition with the probe at {:.2f} or more ({} read)\n", name, options.min_clock,
                         r.total);
      continue;
    }
    if (r.speedup.median > 0) {  // PRISM answered some property
      for (const auto& [what, x] :
           {std::pair<const char*, const Spread&>{"warm", r.speedup}, {"cold", r.cold_speedup}}) {
        const bool ok = x.median >= options.ratio_target;
        misses += ok ? 0 : 1;
        out += fmt::format("{}: {} ratio {:.1f}× (lowest {:.1f}×), target {:.0f}×: {}\n", name, what, x.median, x.low,
                           options.ratio_target, ok ? "met" : "MISSED");
      }
    }
    if (r.swept) {
      const bool ok = r.ns_per_nnz_sweep.median <= options.sweep_target_ns;
      misses += ok ? 0 : 1;
      out += fmt::format("{}: {:.2f} ns per nonzero per sweep (highest {:.2f}), target {:.2f}: {}\n", name,
                         r.ns_per_nnz_sweep.median, r.ns_per_nnz_sweep.high, options.sweep_target_ns,
                         ok ? "met" : "MISSED");
    }
  }
  out +=
      fmt::format("{} missed, {} without a kept repetition (medians over the repetitions kept)\n", misses, unmeasured);
  if (missed != nullptr) *missed = misses + unmeasured;
  return out;
}

}  // namespace carepath::bench
