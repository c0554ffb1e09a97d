// A probe of the core's speed at the moment: a chain of dependent one-cycle additions, whose rate is the
// clock this process gets (G/s ~ GHz). On this shared VM it moves per vCPU with the host's load.
#pragma once

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdint>

namespace carepath::bench {

// Runs `adds` dependent additions; returns how many ran per nanosecond of wall time.
inline double dependent_adds_per_ns(std::int64_t adds) {
  std::uint64_t x = 0;
  const auto start = std::chrono::steady_clock::now();
  for (std::int64_t i = 0; i < adds; ++i) {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    asm volatile("add $1, %0" : "+r"(x));  // one add, a cycle, each waiting for the one before
#else
    x += 1;
    benchmark::DoNotOptimize(x);
#endif
  }
  const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count();
  benchmark::DoNotOptimize(x);
  return ns > 0 ? static_cast<double>(adds) / ns : 0.0;
}

}  // namespace carepath::bench
