// Benchmarks of core: reading the bungalow and O(1) edge lookups through a heat overlay.
#include <benchmark/benchmark.h>

#include <carepath/core/environment_io.hpp>
#include <carepath/core/heat_overlay.hpp>

namespace {

const carepath::core::Environment& bungalow() {
  static const auto loaded =
      carepath::core::read_environment(CAREPATH_SOURCE_DIR "/examples/environments/bungalow.json");
  return loaded.environment;
}

void BM_ReadBungalow(benchmark::State& state) {
  for (auto _ : state) {
    auto loaded = carepath::core::read_environment(CAREPATH_SOURCE_DIR "/examples/environments/bungalow.json");
    benchmark::DoNotOptimize(loaded);
  }
}
BENCHMARK(BM_ReadBungalow);

void BM_OverlayEdgeLookup(benchmark::State& state) {
  const auto& env = bungalow();
  carepath::core::HeatOverlay overlay(env);
  double sum = 0.0;
  for (auto _ : state) {
    for (carepath::core::NodeId u = 1; u <= env.node_count(); ++u) {
      for (carepath::core::NodeId v = 1; v <= env.node_count(); ++v) {
        const auto e = env.find_edge(u, v);
        if (e != carepath::core::kNoEdge) sum += overlay.outcome(e).success;
      }
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(env.node_count() * env.node_count()));
}
BENCHMARK(BM_OverlayEdgeLookup);

}  // namespace
