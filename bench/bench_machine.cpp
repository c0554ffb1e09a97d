// A probe of the machine's speed at the moment: a chain of dependent one-cycle additions, whose rate is the
// core's clock as this process gets it. On a shared VM it moves with the host's load; quote it beside figures.
#include <benchmark/benchmark.h>

#include <cstdint>

namespace {

void BM_MachineClock(benchmark::State& state) {
  constexpr std::int64_t kAdds = 100'000'000;
  std::uint64_t x = 0;
  for (auto _ : state) {
    for (std::int64_t i = 0; i < kAdds; ++i) {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
      asm volatile("add $1, %0" : "+r"(x));  // one add, a cycle, each waiting for the one before
#else
      x += 1;
      benchmark::DoNotOptimize(x);
#endif
    }
  }
  benchmark::DoNotOptimize(x);
  // Additions per second of wall time: the clock (G/s ~ GHz), the loop's increment and branch running
  // alongside; below the core's clock where the process loses time to others.
  state.counters["adds_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()) * kAdds,
                                                    benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MachineClock)->Unit(benchmark::kMillisecond)->Iterations(5)->UseRealTime();

}  // namespace
