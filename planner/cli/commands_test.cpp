// `carepath test PATH...`: PRISM's regression suite run natively (prism-test): every RESULT checked, one line
// per property (PASS, FAIL with expected and got, SKIP with the construct outside carepath's scope), then the
// counts; --json writes the records. The exit status is 1 when anything failed.
#include "commands.hpp"
#include "common.hpp"

#include <carepath/mdp/prism_regression.hpp>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace carepath::cli {
namespace {

struct TestOptions {
  std::vector<std::string> paths;
  bool json = false;
  bool quiet = false;
  unsigned threads = 0;
  std::uint64_t max_states = mdp::prism::RegressionOptions{}.max_states;
};

std::string located(const mdp::prism::RegressionRecord& r) {
  return r.line > 0 ? r.properties + ":" + std::to_string(r.line) : r.properties;
}

int run_test(const TestOptions& o) {
  using mdp::prism::RegressionRecord;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<mdp::prism::RegressionCase> cases;
  for (const auto& p : o.paths) {
    auto found = mdp::prism::find_regression_cases(p);
    cases.insert(cases.end(), found.begin(), found.end());
  }
  mdp::prism::RegressionOptions options;
  options.max_states = o.max_states;
  // Cases run on worker threads (one Solver each); records are printed in the cases' order.
  std::vector<std::vector<RegressionRecord>> records(cases.size());
  std::atomic<std::size_t> next{0};
  const unsigned threads =
      std::max(1u, std::min<unsigned>(o.threads == 0 ? std::thread::hardware_concurrency() : o.threads,
                                      static_cast<unsigned>(std::max<std::size_t>(cases.size(), 1))));
  auto work = [&]() {
    mdp::Solver solver;
    for (std::size_t k = next++; k < cases.size(); k = next++) {
      mdp::prism::run_regression_case(cases[k], options, solver,
                                      [&](RegressionRecord r) { records[k].push_back(std::move(r)); });
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::size_t passed = 0, failed = 0, skipped = 0;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const auto& list : records) {
    for (const auto& r : list) {
      (r.status == RegressionRecord::Status::kPass   ? passed
       : r.status == RegressionRecord::Status::kFail ? failed
                                                     : skipped)++;
      if (o.json) {
        rows.push_back({{"status", std::string(mdp::prism::status_name(r.status))},
                        {"properties", r.properties},
                        {"line", r.line},
                        {"property", r.property},
                        {"switches", r.switches},
                        {"constants", r.constants},
                        {"expected", r.expected},
                        {"got", r.got},
                        {"reason", r.reason},
                        {"seconds", r.seconds}});
        continue;
      }
      if (o.quiet && r.status == RegressionRecord::Status::kPass) continue;
      std::string line = fmt::format("{} {}  {}", mdp::prism::status_name(r.status), located(r), r.property);
      if (!r.constants.empty()) line += "  (" + r.constants + ")";
      if (!r.switches.empty()) line += "  [" + r.switches + "]";
      switch (r.status) {
        case RegressionRecord::Status::kPass:
          line += "  = " + r.got;
          break;
        case RegressionRecord::Status::kFail:
          line += "\n    expected " + r.expected + ", got " + r.got;
          if (!r.reason.empty() && r.reason.rfind("expected ", 0) != 0) line += ": " + r.reason;
          break;
        case RegressionRecord::Status::kSkip:
          line += "\n    skipped: " + r.reason;
          break;
      }
      fmt::print("{}\n", line);
    }
  }
  if (o.json) {
    const nlohmann::ordered_json out = {{"passed", passed},      {"failed", failed},   {"skipped", skipped},
                                        {"cases", cases.size()}, {"seconds", seconds}, {"records", rows}};
    fmt::print("{}\n", out.dump(2));
  } else {
    fmt::print("{} passed, {} failed, {} skipped ({} runs in {:.1f} s on {} thread{})\n", passed, failed, skipped,
               cases.size(), seconds, threads, threads == 1 ? "" : "s");
  }
  return failed == 0 ? 0 : 1;
}

}  // namespace

Command register_test(CLI::App& app) {
  auto o = std::make_shared<TestOptions>();
  auto* sub = app.add_subcommand("test",
                                 "PRISM's regression tests: check every // RESULT: of model files, properties files or "
                                 "folders (as prism-test), natively");
  sub->add_option("paths", o->paths, "Model files, properties files or folders (searched recursively)")->required();
  sub->add_flag("--json", o->json, "Write the records and counts as JSON");
  sub->add_flag("--quiet", o->quiet, "Print only failures and skips (and the counts)");
  sub->add_option("--threads", o->threads, "Runs in parallel (default: all cores)")->check(whole_number());
  sub->add_option("--max-states", o->max_states, "Largest model built (more states: the run fails, naming it)")
      ->check(whole_number());
  return {sub, [o] { return run_test(*o); }};
}

}  // namespace carepath::cli
