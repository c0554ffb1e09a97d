// A probe of the machine's speed at the moment: a chain of dependent one-cycle additions, whose rate is the
// core's clock as this process gets it. On a shared VM it moves with the host's load; quote it beside figures.
#include "machine_probe.hpp"

#include <benchmark/benchmark.h>

#include <cstdint>

namespace {

void BM_MachineClock(benchmark::State& state) {
  constexpr std::int64_t kAdds = 100'000'000;
  double rate = 0;
  for (auto _ : state) rate = carepath::bench::dependent_adds_per_ns(kAdds);
  // Additions per nanosecond of wall time in the last iteration: the clock (G/s ~ GHz), the loop's
  // increment and branch running alongside; below the core's clock where the process loses time to others.
  state.counters["adds_per_ns"] = rate;
}
BENCHMARK(BM_MachineClock)->Unit(benchmark::kMillisecond)->Iterations(5)->UseRealTime();

}  // namespace
