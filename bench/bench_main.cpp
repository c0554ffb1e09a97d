// carepath-bench entry point: Google Benchmark's main, plus the machine description in the context.
#include <benchmark/benchmark.h>

#include <carepath/version.hpp>

int main(int argc, char** argv) {
  benchmark::AddCustomContext("carepath_version", carepath::kVersion);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
