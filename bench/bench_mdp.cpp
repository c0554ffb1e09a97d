// Benchmarks of the mdp engine: York-shaped validation (build + solve, and solve alone), the bungalow's
// full MDP synthesis, and the PRISM benchmark corpus (see docs/benchmarks.md for the figures).
#include "machine_probe.hpp"
#include "york_shape.hpp"

#include <benchmark/benchmark.h>

#include <carepath/core/environment_io.hpp>
#include <carepath/mdp/explicit_io.hpp>
#include <carepath/mdp/property.hpp>
#include <carepath/mdp/solver.hpp>
#include <carepath/planner/heat_map.hpp>
#include <carepath/planner/mission.hpp>
#include <carepath/planner/path_finding.hpp>
#include <carepath/planner/planner.hpp>
#include <carepath/planner/validation.hpp>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace {

using namespace carepath;

// ---- York-shaped fixed-policy validation ------------------------------------------------------
// Note: results are kept alive with DoNotOptimize(values.data()) + ClobberMemory(). Debian's libbenchmark
// 1.7.1 DoNotOptimize(double&) ("+m,r") let GCC 12 store a register over the double (a pointer's bits
// appeared as the value 4.6e-310).

// range(0): moves; range(1): 1 keeps the final node's own move (York's Create_Model shape, a 2-state SCC).
void BM_ValidateYorkModel(benchmark::State& state) {
  const auto moves = bench::york_moves(static_cast<std::size_t>(state.range(0)));
  const bool final_moves_back = state.range(1) != 0;
  mdp::ModelBuilder builder;
  builder.set_backward_graph(false);  // as planner::Validator builds its models
  mdp::Model model;
  mdp::Solver solver;
  mdp::Result result;
  mdp::BitSet target;
  const mdp::SolverOptions options;
  for (auto _ : state) {
    const mdp::StateIndex goal = bench::build_york_path(builder, model, moves, final_moves_back);
    target.assign(model.state_count(), false);
    target.set(goal);
    solver.reachability(model, nullptr, target, mdp::Objective::kMaximize, options, result);
    benchmark::DoNotOptimize(result.values.data());
    benchmark::ClobberMemory();
  }
  state.counters["states"] = static_cast<double>(model.state_count());
  state.counters["value"] = result.value;
  state.SetLabel(mdp::method_names(result.methods));
}
// 12, 31 and 61 states; with and without the final node's own move.
BENCHMARK(BM_ValidateYorkModel)->ArgsProduct({{8, 27, 57}, {0, 1}});

void BM_ValidateYorkModelSolveOnly(benchmark::State& state) {
  const auto moves = bench::york_moves(static_cast<std::size_t>(state.range(0)));
  mdp::ModelBuilder builder;
  mdp::Model model;
  const mdp::StateIndex goal = bench::build_york_path(builder, model, moves, state.range(1) != 0);
  mdp::BitSet target(model.state_count());
  target.set(goal);
  mdp::Solver solver;
  mdp::Result result;
  const mdp::SolverOptions options;
  for (auto _ : state) {
    solver.reachability(model, nullptr, target, mdp::Objective::kMaximize, options, result);
    benchmark::DoNotOptimize(result.values.data());
    benchmark::ClobberMemory();
  }
  state.counters["states"] = static_cast<double>(model.state_count());
  state.SetLabel(mdp::method_names(result.methods));
}
BENCHMARK(BM_ValidateYorkModelSolveOnly)->ArgsProduct({{8, 27, 57}, {0, 1}});

// The engine's general path on a small model: the expected number of steps to [end] (Rmin, a reward of 1
// per move) on the model with the final node's own move, which goes back up the path beside [end]: the
// topological pass cannot take it, so the reward precomputation, the SCC search and the per-SCC solves
// (closed forms, and the two-state SCC of the final node and its predecessor) run.
void BM_YorkModelGeneralPath(benchmark::State& state) {
  const auto moves = bench::york_moves(static_cast<std::size_t>(state.range(0)));
  mdp::ModelBuilder builder;
  mdp::Model model;
  (void)bench::build_york_path(builder, model, moves, true);
  const auto n = static_cast<mdp::StateIndex>(model.state_count());
  mdp::RewardStructure steps{"steps", std::vector<double>(model.choice_count(), 1.0)};
  steps.choice_reward[model.group_start()[n - 1]] = steps.choice_reward[model.group_start()[n - 2]] = 0.0;
  mdp::BitSet ends(n);
  ends.set(n - 1);  // end at final, end at failure
  ends.set(n - 2);
  mdp::Solver solver;
  mdp::Result result;
  const mdp::SolverOptions options;
  for (auto _ : state) {
    solver.total_reward(model, steps, ends, mdp::Objective::kMinimize, options, result);
    benchmark::DoNotOptimize(result.values.data());
    benchmark::ClobberMemory();
  }
  state.counters["states"] = static_cast<double>(n);
  state.counters["value"] = result.value;
  state.SetLabel(mdp::method_names(result.methods));
}
BENCHMARK(BM_YorkModelGeneralPath)->Arg(8)->Arg(27)->Arg(57);

// The planner's validation of one bungalow path: both queries (Pmax and expected distance), heated map.
void BM_ValidatePathBungalow(benchmark::State& state) {
  const auto env = core::read_environment(CAREPATH_SOURCE_DIR "/examples/environments/bungalow.json").environment;
  core::HeatOverlay overlay(env);
  for (core::EdgeId e = 0; e < env.directed_edge_count(); e += 2) {  // give every other move a failure risk
    const auto& t = env.edge(e).outcome;
    overlay.set(e,
                core::OutcomeTriple{t.success * 0.95, t.retry + t.success * 0.05 * 2.0 / 3.0, t.success * 0.05 / 3.0});
  }
  planner::PathFinder finder(env);
  planner::Path path;
  finder.max_probability(25, 17, &overlay, planner::Profile::kPaper, path);
  planner::Validator validator;
  planner::Validation v;
  for (auto _ : state) {
    v = validator.validate(env, &overlay, path.nodes);
    benchmark::DoNotOptimize(&v);
    benchmark::ClobberMemory();
  }
  state.counters["moves"] = static_cast<double>(path.nodes.size() - 1);
  state.counters["success"] = v.success_probability;
  state.counters["expected_distance"] = v.expected_distance;
}
BENCHMARK(BM_ValidatePathBungalow);

// Algorithm 1 for one start/goal pair: both Dijkstras and both validations (Figure 3's scenario: robot
// 25 -> 17, human 15 -> 6, heated map). range(0): 0 paper, 1 york2022.
void BM_PlanAndValidateBungalow(benchmark::State& state) {
  const auto env = core::read_environment(CAREPATH_SOURCE_DIR "/examples/environments/bungalow.json").environment;
  const auto profile = state.range(0) == 0 ? planner::Profile::kPaper : planner::Profile::kYork2022;
  planner::PathFinder finder(env);
  planner::Path human;
  finder.shortest_distance(15, 6, human);
  core::HeatOverlay heat(env);
  planner::apply_heat(env, human.nodes, 15, planner::heat_options(profile), heat);
  planner::Planner p(env, {planner::profile_rules(profile)});
  for (auto _ : state) {
    const auto& plan = p.plan(25, 17, &heat);
    benchmark::DoNotOptimize(&plan);
    benchmark::ClobberMemory();
  }
  state.SetLabel(std::string(planner::profile_name(profile)) + ", selected " +
                 std::string(planner::selection_name(p.plan(25, 17, &heat).selected)));
}
BENCHMARK(BM_PlanAndValidateBungalow)->Arg(0)->Arg(1);

// Mission ordering with N unordered tasks (Held–Karp), bungalow, start 1, end 22, york2022 legs.
void BM_MissionOrder(benchmark::State& state) {
  const auto env = core::read_environment(CAREPATH_SOURCE_DIR "/examples/environments/bungalow.json").environment;
  static constexpr core::NodeId kTasks[] = {3, 6, 9, 12, 16, 24, 28, 29, 2, 5, 8, 11, 14, 17, 20, 23, 26, 30, 4, 7};
  const std::vector<core::NodeId> tasks(kTasks, kTasks + state.range(0));
  planner::MissionPlanner planner(env, planner::Profile::kYork2022);
  for (auto _ : state) {
    auto plan = planner.plan(1, tasks, core::NodeId{22});
    benchmark::DoNotOptimize(plan.order.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_MissionOrder)->Arg(8)->Arg(15)->Unit(benchmark::kMicrosecond);

// ---- The bungalow's full MDP: every directed move a choice -------------------------------------

// State 0 is the failure state, node v is state v. The goal is made absorbing. With `split_failure`,
// a third of each level's 1 - Ps becomes Pf (the york-env/1 files have Pf = 0, which graph analysis alone
// answers with probability 1).
mdp::Model bungalow_mdp(const core::Environment& env, core::NodeId goal, bool split_failure) {
  mdp::ModelBuilder b;
  b.add_state();
  b.add_choice();
  b.add_transition(0, 1.0);
  for (core::NodeId u = 1; u <= env.node_count(); ++u) {
    b.add_state();
    if (u == goal) {
      b.add_choice();
      b.add_transition(u, 1.0);
      continue;
    }
    for (const auto& e : env.out_edges(u)) {
      double ps = e.outcome.success, pf = e.outcome.fail;
      if (split_failure) pf = (1.0 - ps) / 3.0;
      const double pr = 1.0 - ps - pf;
      b.add_choice();
      if (pf > 0) b.add_transition(0, pf);
      b.add_transition(e.to, ps);
      if (pr > 0) b.add_transition(u, pr);
    }
  }
  b.set_initial_state(25);
  return b.finish();
}

void BM_SynthesiseBungalow(benchmark::State& state) {
  const auto env = core::read_environment(CAREPATH_SOURCE_DIR "/examples/environments/bungalow.json").environment;
  const bool split = state.range(0) != 0;
  const mdp::Model model = bungalow_mdp(env, 17, split);
  mdp::BitSet target(model.state_count());
  target.set(17);
  mdp::Solver solver;
  mdp::Result result;
  mdp::SolverOptions options;
  options.produce_policy = true;
  for (auto _ : state) {
    solver.reachability(model, nullptr, target, mdp::Objective::kMaximize, options, result);
    benchmark::DoNotOptimize(result.policy.data());
  }
  state.counters["value"] = result.value;
  state.counters["solver_iterations"] = static_cast<double>(result.iterations);
  state.SetLabel(split ? "Pf = (1-Ps)/3: policy iteration" : "york-env/1 triples (Pf = 0): graph analysis");
}
BENCHMARK(BM_SynthesiseBungalow)->Arg(0)->Arg(1);

// ---- The PRISM benchmark corpus ------------------------------------------------------------------

struct CorpusModel {
  std::string name;
  mdp::Model model;
  std::vector<mdp::Property> properties;
  std::vector<double> prism_default_s, prism_ii_s;  // per property; negative where PRISM gave no value
};

// One pass over the model's properties: check time (precompute + solve) per property, and the sweeps.
struct CorpusPass {
  std::uint64_t iterations = 0, nonzero_sweeps = 0;
  double check_seconds = 0, comparable_seconds = 0, prism = 0, sweep_seconds = 0;
  std::size_t missing = 0;
  std::vector<double> property_seconds;
};

void corpus_pass(const CorpusModel& c, const mdp::SolverOptions& options, mdp::Solver& solver,
                 std::vector<mdp::Result>& results, const std::vector<double>& prism_times, CorpusPass& pass) {
  pass = CorpusPass{};
  pass.property_seconds.resize(c.properties.size());
  for (std::size_t i = 0; i < c.properties.size(); ++i) {
    mdp::Result& r = results[i];
    mdp::check(c.model, c.properties[i], options, solver, r);
    pass.iterations += r.iterations;
    pass.nonzero_sweeps += r.nonzero_sweeps;
    pass.sweep_seconds += r.sweep_seconds;
    const double seconds = r.precompute_seconds + r.solve_seconds;
    pass.property_seconds[i] = seconds;
    pass.check_seconds += seconds;
    // The ratio is taken over the properties PRISM answered in this mode only.
    if (i < prism_times.size() && prism_times[i] >= 0) {
      pass.comparable_seconds += seconds;
      pass.prism += prism_times[i];
    } else {
      ++pass.missing;
    }
    benchmark::DoNotOptimize(r.values.data());
  }
}

// check_s / speedup: a warm pass (the solver's workspace and the results already sized by an untimed first
// pass, as for a solver kept by its user); cold_check_s / cold_speedup: that first pass, in a fresh solver
// (what one `carepath check` run pays, page faults of its first use of memory included).
void run_corpus(benchmark::State& state, const CorpusModel* c, bool sound) {
  mdp::Solver solver;
  mdp::SolverOptions options;
  options.sound = sound;
  const auto& prism_times = sound ? c->prism_ii_s : c->prism_default_s;
  std::vector<mdp::Result> results(c->properties.size());
  CorpusPass cold, warm;
  corpus_pass(*c, options, solver, results, prism_times, cold);
  // The core's speed just before and after the timed passes (about 10 ms each): this VM's vCPUs each
  // lose up to half their speed to the host's load for minutes at a time, and every figure moves with it.
  constexpr std::int64_t kProbeAdds = 30'000'000;
  const double clock_before = bench::dependent_adds_per_ns(kProbeAdds);
  for (auto _ : state) corpus_pass(*c, options, solver, results, prism_times, warm);
  state.counters["clock_before"] = clock_before;
  state.counters["clock_after"] = bench::dependent_adds_per_ns(kProbeAdds);
  state.counters["states"] = static_cast<double>(c->model.state_count());
  state.counters["nonzeros"] = static_cast<double>(c->model.transition_count());
  state.counters["sweeps"] = static_cast<double>(warm.iterations);
  state.counters["check_s"] = warm.check_seconds;
  state.counters["cold_check_s"] = cold.check_seconds;
  state.counters["prism_s"] = warm.prism;
  state.counters["speedup"] = warm.comparable_seconds > 0 ? warm.prism / warm.comparable_seconds : 0;
  state.counters["cold_speedup"] = cold.comparable_seconds > 0 ? cold.prism / cold.comparable_seconds : 0;
  for (std::size_t i = 0; i < warm.property_seconds.size(); ++i) {
    std::string name = "p";
    name += std::to_string(i);
    name += "_s";
    state.counters[name] = warm.property_seconds[i];  // the last iteration's time per property
  }
  state.counters["sweep_s"] = warm.sweep_seconds;
  // Measured: the time inside the sweep loops over the transitions they visited.
  state.counters["ns_per_nnz_sweep"] =
      warm.nonzero_sweeps > 0 ? warm.sweep_seconds * 1e9 / static_cast<double>(warm.nonzero_sweeps) : 0;
  if (warm.missing > 0) {
    state.SetLabel(std::to_string(warm.missing) + " of " + std::to_string(c->properties.size()) +
                   " properties without a PRISM value (left out of the ratio)");
  }
}

std::vector<std::unique_ptr<CorpusModel>>& corpus() {
  static std::vector<std::unique_ptr<CorpusModel>> models;
  return models;
}

void register_corpus() {
  namespace fs = std::filesystem;
  const char* env = std::getenv("CAREPATH_BENCHMARK_CORPUS");
  const fs::path root =
      env != nullptr ? fs::path(env) : fs::path(CAREPATH_SOURCE_DIR) / "../shared/reference/benchmarks";
  if (!fs::exists(root / "quiet_times.json")) {
    std::cerr << "carepath-bench: benchmark corpus not found at " << root.string()
              << " (set CAREPATH_BENCHMARK_CORPUS); BM_BenchmarkCorpus is skipped\n";
    return;
  }
  std::ifstream in(root / "quiet_times.json");
  const auto quiet = nlohmann::json::parse(in);
  const char* filter = std::getenv("CAREPATH_CORPUS_MODELS");  // comma-separated subset, optional
  for (const auto& [name, info] : quiet.at("benchmarks").items()) {
    if (filter != nullptr && std::string(",").append(filter).append(",").find("," + name + ",") == std::string::npos)
      continue;
    auto c = std::make_unique<CorpusModel>();
    c->name = name;
    mdp::PrismExplicitFiles files = mdp::find_prism_export(root / name);
    files.sta.clear();  // the properties use labels only; csma3_4's valuations alone would be 128 MB
    c->model = mdp::read_prism_explicit(files);
    for (const auto& text : mdp::read_properties_file((root / name / (name + ".props")).string())) {
      c->properties.push_back(mdp::parse_property(text));
    }
    // quiet_times.json lists the properties in the .props order.
    for (const auto& p : info.at("properties")) {
      const auto& d = p.at("explicit_default_check_s");
      const auto& ii = p.at("explicit_ii_check_s");
      c->prism_default_s.push_back(d.is_number() ? d.get<double>() : -1.0);
      c->prism_ii_s.push_back(ii.is_number() ? ii.get<double>() : -1.0);
    }
    const CorpusModel* model = c.get();
    corpus().push_back(std::move(c));
    // Reading the export alone (its .tra and .lab, plain or .gz): MB/s of the files as stored.
    std::uintmax_t bytes = fs::file_size(files.tra) + (files.lab.empty() ? 0 : fs::file_size(files.lab));
    benchmark::RegisterBenchmark(("BM_ReadCorpus/" + name).c_str(), [files, bytes](benchmark::State& s) {
      mdp::PrismExplicitFiles tra_lab;
      tra_lab.tra = files.tra;
      tra_lab.lab = files.lab;
      for (auto _ : s) benchmark::DoNotOptimize(mdp::read_prism_explicit(tra_lab));
      s.SetBytesProcessed(static_cast<std::int64_t>(bytes) * static_cast<std::int64_t>(s.iterations()));
      s.SetLabel(files.tra.extension() == ".gz" ? "gzip" : "plain");
    })->Unit(benchmark::kMillisecond);
    for (bool sound : {false, true}) {
      benchmark::RegisterBenchmark(("BM_BenchmarkCorpus/" + name + (sound ? "/sound" : "/default")).c_str(),
                                   [model, sound](benchmark::State& s) { run_corpus(s, model, sound); })
          ->Unit(benchmark::kMillisecond)
          ->MinTime(0.3);
    }
  }
}

}  // namespace

namespace carepath::bench {
void register_dynamic_benchmarks() {
  register_corpus();
}
}  // namespace carepath::bench
