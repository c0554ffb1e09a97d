// Benchmarks of the PRISM-language front end (issue 17's targets, figures in docs/benchmarks.md): model
// construction from the case studies' sources beside PRISM's own construction times, a York model's text to
// its Pmax, and carepath-prism as a whole process.
#include <benchmark/benchmark.h>

#include <carepath/mdp/prism_language.hpp>
#include <carepath/mdp/prism_properties.hpp>
#include <carepath/mdp/prism_regression.hpp>
#include <carepath/mdp/property.hpp>

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace {

using namespace carepath;
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // kB on Linux
}

// ---- Construction of the case studies, beside PRISM's "Time for model construction" --------------------

struct SourceModel {
  std::string name;
  std::unique_ptr<mdp::prism::ModelSource> source;
  mdp::prism::ConstantValues constants;
  double prism_build_s = 0.0;  // quiet_times.json: build_s, PRISM's explicit engine
};

// range(0): threads (0: one per core, as carepath check builds by default).
void run_build(benchmark::State& state, const SourceModel* m) {
  mdp::prism::BuildOptions options;
  options.threads = static_cast<unsigned>(state.range(0));
  mdp::prism::BuildStatistics stats;
  double best = 1e300;
  for (auto _ : state) {
    auto built = mdp::prism::build(*m->source, m->constants, options);
    stats = built.statistics;
    best = std::min(best, stats.build_seconds);
    benchmark::DoNotOptimize(built.model.columns().data());
  }
  const double seconds = best;
  state.counters["states"] = static_cast<double>(stats.states);
  state.counters["transitions"] = static_cast<double>(stats.transitions);
  state.counters["ns_per_transition"] =
      seconds * 1e9 / static_cast<double>(std::max<std::uint64_t>(stats.transitions, 1));
  state.counters["prism_build_s"] = m->prism_build_s;
  state.counters["speedup_vs_prism"] = m->prism_build_s > 0 ? m->prism_build_s / seconds : 0.0;
  state.counters["best_build_s"] = seconds;
  state.counters["explore_s"] = stats.exploration_seconds;
  state.counters["number_s"] = stats.numbering_seconds;
  state.counters["peak_rss_MB"] = peak_rss_mb();  // of the process so far: run one model per process for its own
}

std::vector<std::unique_ptr<SourceModel>>& sources() {
  static std::vector<std::unique_ptr<SourceModel>> models;
  return models;
}

void register_builds() {
  const char* env = std::getenv("CAREPATH_BENCHMARK_CORPUS");
  const fs::path root =
      env != nullptr ? fs::path(env) : fs::path(CAREPATH_SOURCE_DIR) / "../shared/reference/benchmarks";
  if (!fs::exists(root / "results.json") || !fs::exists(root / "quiet_times.json")) {
    std::cerr << "carepath-bench: benchmark sources not found at " << root.string()
              << " (set CAREPATH_BENCHMARK_CORPUS); BM_PrismBuild is skipped\n";
    return;
  }
  const auto results = nlohmann::json::parse(slurp(root / "results.json"));
  const auto quiet = nlohmann::json::parse(slurp(root / "quiet_times.json"));
  const char* filter = std::getenv("CAREPATH_CORPUS_MODELS");  // comma-separated subset, optional
  for (const auto& b : results.at("benchmarks")) {
    const std::string name = b.at("name");
    if (filter != nullptr && std::string(",").append(filter).append(",").find("," + name + ",") == std::string::npos)
      continue;
    fs::path file;
    for (const char* ext : {".nm", ".pm", ".sm"}) {
      if (fs::exists(root / name / (name + ext))) file = root / name / (name + ext);
    }
    if (file.empty()) continue;
    auto m = std::make_unique<SourceModel>();
    m->name = name;
    m->source = std::make_unique<mdp::prism::ModelSource>(mdp::prism::ModelSource::read(file));
    m->constants =
        mdp::prism::expand_constant_settings(mdp::prism::parse_constant_settings(b.at("constants").get<std::string>()),
                                             m->source->undefined_constants(), true)
            .front();
    const auto& times = quiet.at("benchmarks");
    if (times.contains(name)) m->prism_build_s = times.at(name).at("build_s").at("explicit_default").get<double>();
    const SourceModel* p = m.get();
    sources().push_back(std::move(m));
    auto* bm =
        benchmark::RegisterBenchmark(("BM_PrismBuild/" + name).c_str(), [p](benchmark::State& s) { run_build(s, p); });
    bm->Arg(0)->Arg(1)->ArgName("threads")->Unit(benchmark::kMillisecond);
    if (p->prism_build_s > 5.0)
      bm->Iterations(2);  // seconds a build: the best of two
    else
      bm->MinTime(0.5);
  }
}

// ---- A York model's text to its Pmax ----------------------------------------------------------------------

const fs::path kYorkModels = fs::path(CAREPATH_SOURCE_DIR) / "tests/data/york/models";
const char* const kYorkModel = "york_fixed_000_dist_s8_f24.prism";  // 9 states
const char* const kYorkLarger = "york_free_000_s22_f12.prism";      // the free-policy shape
constexpr const char* kPmax = "Pmax=? [F (end & s=final)]";

// range(0): 0 the 9-state fixed model, 1 a free-policy one. Parse + build + property + solve, from the text.
void BM_PrismYorkTextToPmax(benchmark::State& state) {
  const std::string text = slurp(kYorkModels / (state.range(0) == 0 ? kYorkModel : kYorkLarger));
  mdp::prism::BuildOptions options;
  options.threads = 1;  // a model this small is built on the caller's thread
  mdp::Solver solver;
  mdp::Result result;
  std::uint64_t states = 0;
  for (auto _ : state) {
    const auto source = mdp::prism::ModelSource::parse(text, "Model_1.prism");
    const auto built = mdp::prism::build(source, {}, options);
    const auto props = mdp::prism::PropertySource::parse(kPmax, source, "-pctl");
    mdp::check(built.model, props.instantiate(0, built, {}), {}, solver, result);
    states = built.statistics.states;
    benchmark::DoNotOptimize(result.values.data());
    benchmark::ClobberMemory();
  }
  state.counters["states"] = static_cast<double>(states);
  state.counters["value"] = result.value;
}
BENCHMARK(BM_PrismYorkTextToPmax)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The stages alone: range(1) 0 parse, 1 build (parsed once), 2 property + solve (built once).
void BM_PrismYorkStage(benchmark::State& state) {
  const std::string text = slurp(kYorkModels / (state.range(0) == 0 ? kYorkModel : kYorkLarger));
  mdp::prism::BuildOptions options;
  options.threads = 1;
  const auto source = mdp::prism::ModelSource::parse(text, "Model_1.prism");
  const auto built = mdp::prism::build(source, {}, options);
  mdp::Solver solver;
  mdp::Result result;
  for (auto _ : state) {
    switch (state.range(1)) {
      case 0: {
        auto s = mdp::prism::ModelSource::parse(text, "Model_1.prism");
        benchmark::DoNotOptimize(&s);
        break;
      }
      case 1: {
        auto b = mdp::prism::build(source, {}, options);
        benchmark::DoNotOptimize(b.model.columns().data());
        break;
      }
      default: {
        const auto props = mdp::prism::PropertySource::parse(kPmax, source, "-pctl");
        mdp::check(built.model, props.instantiate(0, built, {}), {}, solver, result);
        benchmark::DoNotOptimize(result.values.data());
        benchmark::ClobberMemory();
      }
    }
  }
  state.SetLabel(state.range(1) == 0 ? "parse" : state.range(1) == 1 ? "build" : "property+solve");
}
BENCHMARK(BM_PrismYorkStage)->ArgsProduct({{0, 1}, {0, 1, 2}})->Unit(benchmark::kMicrosecond);

// ---- carepath-prism as a whole process ---------------------------------------------------------------------

// The seed's Prism.py call, timed from spawn to exit (output to /dev/null).
void BM_CarepathPrismProcess(benchmark::State& state) {
  const std::string exe = CAREPATH_PRISM_EXE;
  if (exe.empty()) {
    state.SkipWithError("carepath-prism was not built (CAREPATH_BUILD_CLI=OFF)");
    return;
  }
  const std::string model = (kYorkModels / kYorkModel).string();
  const fs::path out_dir = fs::temp_directory_path() / ("carepath_bench_prism_" + std::to_string(::getpid()));
  fs::create_directories(out_dir);
  const std::string tra = (out_dir / "Model_1.tra").string(), sta = (out_dir / "Model_1.sta").string();
  std::vector<std::string> args = {exe, model, "-pctl", kPmax, "-exportadv", tra, "-exportmodel", sta};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  int failures = 0;
  for (auto _ : state) {
    pid_t pid = 0;
    if (posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ) != 0) {
      state.SkipWithError(("cannot run " + exe).c_str());
      break;
    }
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) ++failures;
  }
  posix_spawn_file_actions_destroy(&actions);
  fs::remove_all(out_dir);
  if (failures > 0) state.SkipWithError("carepath-prism failed");
}
BENCHMARK(BM_CarepathPrismProcess)->Unit(benchmark::kMillisecond)->UseRealTime();

// ---- Issue 19: CTMC transient analysis and PRISM's regression suite ---------------------------------------

// PRISM's cluster CTMC (ctmc_csl.sm, N=4: 820 states, 3,616 transitions; tests/data/prism-tests), a
// time-bounded reachability by uniformisation: range(0) is the time bound (2, 200, 2000 hours).
void BM_CtmcTimeBoundedReachability(benchmark::State& state) {
  const fs::path model = fs::path(CAREPATH_SOURCE_DIR) / "tests/data/prism-tests/functionality/verify/ctmc_csl.sm";
  const auto source = mdp::prism::ModelSource::read(model);
  const auto built = mdp::prism::build(source, {});
  const auto props = mdp::prism::PropertySource::parse("P=? [ F<=" + std::to_string(state.range(0)) + " !\"minimum\" ]",
                                                       source, "-pctl");
  mdp::Solver solver;
  mdp::prism::PropertyResult r;
  for (auto _ : state) {
    r = props.check(0, built, {}, {}, solver);
    benchmark::DoNotOptimize(r.value.real);
  }
  state.counters["states"] = static_cast<double>(built.model.state_count());
  state.counters["products"] = static_cast<double>(r.iterations);  // matrix-vector products of the Poisson sum
  state.counters["error_bound"] = r.error_bound;
}
BENCHMARK(BM_CtmcTimeBoundedReachability)->Arg(2)->Arg(200)->Arg(2000)->Unit(benchmark::kMillisecond);

// The in-repo copy of PRISM's regression suite (13 models, 21 run configurations), every RESULT checked,
// one thread: what `carepath test tests/data/prism-tests --threads 1` does after its start-up.
void BM_RegressionSuiteCopy(benchmark::State& state) {
  const auto cases = mdp::prism::find_regression_cases(fs::path(CAREPATH_SOURCE_DIR) / "tests/data/prism-tests");
  mdp::Solver solver;
  std::size_t passed = 0, failed = 0;
  for (auto _ : state) {
    passed = failed = 0;
    for (const auto& c : cases) {
      mdp::prism::run_regression_case(c, {}, solver, [&](mdp::prism::RegressionRecord r) {
        passed += r.status == mdp::prism::RegressionRecord::Status::kPass;
        failed += r.status == mdp::prism::RegressionRecord::Status::kFail;
      });
    }
  }
  state.counters["passed"] = static_cast<double>(passed);
  state.counters["failed"] = static_cast<double>(failed);
}
BENCHMARK(BM_RegressionSuiteCopy)->Unit(benchmark::kMillisecond);

}  // namespace

namespace carepath::bench {
void register_prism_builds() {
  register_builds();
}
}  // namespace carepath::bench
