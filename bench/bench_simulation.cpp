// Simulation benchmarks (issue 5): one episode of the paper's evaluation per iteration, by profile, and the
// whole Table 1 campaign (11 levels x 25 000 episodes) with Algorithm 1's validation at every step.
#include <benchmark/benchmark.h>

#include <carepath/core/environment_io.hpp>
#include <carepath/planner/campaign.hpp>

#include <string>

namespace carepath::bench {
namespace {

const core::Environment& bungalow() {
  static const core::Environment env =
      core::read_environment(CAREPATH_SOURCE_DIR "/examples/environments/bungalow.json").environment;
  return env;
}

planner::MissionSpec mission_one() {
  const auto* m = bungalow().find_mission("code_mission_one");
  return planner::mission_spec(*m);
}

planner::ExecutiveOptions options_for(std::int64_t variant) {
  // 0: paper, validation on; 1: york2022 as its evaluation (validation off); 2: york2022 with validation on.
  auto o = planner::executive_options(variant == 0 ? planner::Profile::kPaper : planner::Profile::kYork2022);
  if (variant == 2) o.validate = true;
  return o;
}

const char* variant_name(std::int64_t variant) {
  return variant == 0 ? "paper, validation on" : variant == 1 ? "york2022, validation off" : "york2022, validation on";
}

// One episode (random starts, uncertainty 0.5) per iteration; counters: steps and validations per second.
void BM_EpisodeBungalow(benchmark::State& state) {
  const auto mission = mission_one();
  auto o = options_for(state.range(0));
  o.redirect_targets = o.redirect_targets == planner::RedirectTargets::kTable1AsRun
                           ? planner::RedirectTargets::kSafeListExhausted  // its steady state, episode-independent
                           : o.redirect_targets;
  planner::Executive executive(bungalow(), mission.tasks, mission.end, o);
  for (core::NodeId s = 1; s <= bungalow().node_count(); ++s) (void)executive.mission_plan(s);  // warm the cache
  std::uint64_t episode = 0, steps = 0, validations = 0;
  for (auto _ : state) {
    planner::PhiloxStream stream(1, 0.5, episode++);
    const auto r = executive.run(0.5, stream);
    steps += r.steps;
    validations += r.validations;
    benchmark::DoNotOptimize(&r);
  }
  state.counters["steps/s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["validations/s"] = benchmark::Counter(static_cast<double>(validations), benchmark::Counter::kIsRate);
  state.counters["steps/episode"] =
      benchmark::Counter(static_cast<double>(steps) / static_cast<double>(std::max<std::uint64_t>(episode, 1)));
  state.SetLabel(variant_name(state.range(0)));
}
BENCHMARK(BM_EpisodeBungalow)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// The full campaign: 11 levels x 25 000 episodes (range 1 = episodes per level / 1000), threads = range 2.
void BM_Table1Campaign(benchmark::State& state) {
  planner::CampaignOptions o;
  o.episodes = static_cast<std::uint64_t>(state.range(1)) * 1000;
  o.threads = static_cast<unsigned>(state.range(2));
  o.executive = options_for(state.range(0));
  const auto* m = bungalow().find_mission(state.range(0) == 0 ? "paper_evaluation" : "code_mission_one");
  const planner::MissionSpec mission = planner::mission_spec(*m);
  planner::CampaignResult r;
  for (auto _ : state) {
    r = planner::run_campaign(bungalow(), mission, o);
    benchmark::DoNotOptimize(&r);
  }
  const double runs = static_cast<double>(state.iterations());
  state.counters["episodes/s"] =
      benchmark::Counter(runs * static_cast<double>(r.total_episodes()), benchmark::Counter::kIsRate);
  state.counters["steps/s"] =
      benchmark::Counter(runs * static_cast<double>(r.total_steps()), benchmark::Counter::kIsRate);
  state.counters["validations/s"] =
      benchmark::Counter(runs * static_cast<double>(r.total_validations()), benchmark::Counter::kIsRate);
  state.SetLabel(std::string(variant_name(state.range(0))) + ", mission " + mission.name);
}
BENCHMARK(BM_Table1Campaign)
    ->Args({0, 25, 2})
    ->Args({2, 25, 2})
    ->Args({1, 25, 2})
    ->ArgNames({"variant", "kepisodes", "threads"})
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace carepath::bench
