// Scaling study (issue 21): generated homes of 100, 1,000 and 10,000 nodes (grid and corridor-and-rooms,
// core::generate_home, seed 1) — synthesis (Pmax and the optimal policy over the whole home), validation of a
// 100-move path, mission ordering, and one simulated step of the paper's evaluation. docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <carepath/core/home_generator.hpp>
#include <carepath/planner/executive.hpp>
#include <carepath/planner/mission.hpp>
#include <carepath/planner/synthesis.hpp>
#include <carepath/planner/validation.hpp>

#include <map>
#include <memory>
#include <string>

namespace carepath::bench {
namespace {

const core::Environment& home(std::int64_t layout, std::int64_t nodes) {
  static std::map<std::pair<std::int64_t, std::int64_t>, std::unique_ptr<core::Environment>> homes;
  auto& slot = homes[{layout, nodes}];
  if (!slot) {
    core::HomeOptions o;
    o.layout = layout == 0 ? core::HomeLayout::kGrid : core::HomeLayout::kCorridorRooms;
    o.nodes = static_cast<std::uint32_t>(nodes);
    o.seed = 1;
    slot = std::make_unique<core::Environment>(core::generate_home(o));
  }
  return *slot;
}

std::string label(std::int64_t layout, const core::Environment& env) {
  return std::string(layout == 0 ? "grid" : "corridor-rooms") + ", " + std::to_string(env.node_count()) + " nodes, " +
         std::to_string(env.edge_count()) + " edges";
}

/// Every move with a failure risk: a third of 1 - Ps becomes Pf (the generated triples have Pf = 0, which graph
/// analysis alone answers), so the solver iterates.
void split_failure(const core::Environment& env, core::HeatOverlay& overlay) {
  for (core::EdgeId e = 0; e < env.directed_edge_count(); ++e) {
    const double ps = env.edge(e).outcome.success, pf = (1.0 - ps) / 3.0;
    overlay.set(e, core::OutcomeTriple{ps, 1.0 - ps - pf, pf});
  }
}

// Pmax=? [F s=goal] over the whole home (every directed move a choice) and the optimal policy, from node 1 to the
// last node (the far corner / the last room). range(0): nodes; range(1): layout; range(2): 1 = Pf > 0.
void BM_SynthesiseHome(benchmark::State& state) {
  const auto& env = home(state.range(1), state.range(0));
  core::HeatOverlay overlay(env);
  if (state.range(2) != 0) split_failure(env, overlay);
  planner::Synthesiser synthesiser(env);
  const auto goal = static_cast<core::NodeId>(env.node_count());
  planner::Synthesis s;
  for (auto _ : state) {
    s = synthesiser.synthesise(1, goal, state.range(2) != 0 ? &overlay : nullptr);
    benchmark::DoNotOptimize(s.policy.data());
    benchmark::ClobberMemory();
  }
  state.counters["value"] = s.success_probability;
  state.counters["path_moves"] = static_cast<double>(s.path.nodes.empty() ? 0 : s.path.nodes.size() - 1);
  state.SetLabel(label(state.range(1), env) + (state.range(2) != 0 ? ", Pf = (1-Ps)/3" : ", Pf = 0"));
}
BENCHMARK(BM_SynthesiseHome)
    ->ArgsProduct({{100, 1000, 10000}, {0, 1}, {0, 1}})
    ->ArgNames({"nodes", "layout", "pf"})
    ->Unit(benchmark::kMicrosecond);

// The planner's validation (Pmax and expected distance of the path's fixed policy) of a 100-move walk: the first
// 100 moves of the max-probability path from node 1 to the last node, every move with a failure risk.
void BM_ValidatePath100Moves(benchmark::State& state) {
  const auto& env = home(state.range(1), state.range(0));
  core::HeatOverlay overlay(env);
  split_failure(env, overlay);
  planner::PathFinder finder(env);
  planner::Path path;
  finder.max_probability(1, static_cast<core::NodeId>(env.node_count()), &overlay, planner::Profile::kPaper, path);
  if (path.nodes.size() < 101) {
    state.SkipWithError("the home's longest route is shorter than 100 moves");
    return;
  }
  path.nodes.resize(101);
  planner::Validator validator;
  planner::Validation v;
  for (auto _ : state) {
    v = validator.validate(env, &overlay, path.nodes);
    benchmark::DoNotOptimize(&v);
    benchmark::ClobberMemory();
  }
  state.counters["moves"] = static_cast<double>(path.nodes.size() - 1);
  state.counters["success"] = v.success_probability;
  state.SetLabel(label(state.range(1), env));
}
BENCHMARK(BM_ValidatePath100Moves)->ArgsProduct({{1000, 10000}, {0, 1}})->ArgNames({"nodes", "layout"});

// The home's mission ("generated": 7 tasks and an end) ordered from node 1, paper profile (Held–Karp over the
// legs' max-probability paths: 8 searches over the whole home).
void BM_MissionOrderHome(benchmark::State& state) {
  const auto& env = home(state.range(1), state.range(0));
  const core::Mission* m = env.find_mission("generated");
  planner::MissionPlanner planner(env, planner::Profile::kPaper);
  for (auto _ : state) {
    auto plan = planner.plan(1, m->unordered_tasks, m->end);
    benchmark::DoNotOptimize(plan.order.data());
    benchmark::ClobberMemory();
  }
  state.SetLabel(label(state.range(1), env));
}
BENCHMARK(BM_MissionOrderHome)
    ->ArgsProduct({{100, 1000, 10000}, {0, 1}})
    ->ArgNames({"nodes", "layout"})
    ->Unit(benchmark::kMicrosecond);

// One simulated step of the paper's evaluation with validation on (human prediction, heat map, Algorithm 1, the
// moves): episodes of the home's mission at uncertainty 0.5, timed as a whole and divided by their steps (the
// per-start mission plans are computed before timing).
void BM_SimulatedStepHome(benchmark::State& state) {
  const auto& env = home(state.range(1), state.range(0));
  const core::Mission* m = env.find_mission("generated");
  planner::ExecutiveOptions o = planner::executive_options(planner::Profile::kPaper);
  planner::Executive executive(env, m->unordered_tasks, *m->end, o);
  std::uint64_t episode = 0, steps = 0;
  // Warm: the mission plans of the starts the first episodes draw.
  for (std::uint64_t e = 0; e < 64; ++e) {
    planner::PhiloxStream stream(7, 0.5, e);
    (void)executive.run(0.5, stream);
  }
  for (auto _ : state) {
    planner::PhiloxStream stream(7, 0.5, episode++ % 64);
    const auto r = executive.run(0.5, stream);
    steps += r.steps;
    benchmark::DoNotOptimize(&r);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(steps));
  state.counters["steps/episode"] =
      static_cast<double>(steps) / static_cast<double>(std::max<std::uint64_t>(1, episode));
  state.counters["seconds_per_step"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(label(state.range(1), env));
}
BENCHMARK(BM_SimulatedStepHome)
    ->ArgsProduct({{100, 1000, 10000}, {0, 1}})
    ->ArgNames({"nodes", "layout"})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace carepath::bench
