// carepath-bench entry point: Google Benchmark's main, plus the machine description in the context.
#include <benchmark/benchmark.h>

#include <carepath/version.hpp>

#include <cstring>

namespace carepath::bench {
void register_dynamic_benchmarks();
void register_prism_builds();
}  // namespace carepath::bench

int main(int argc, char** argv) {
  benchmark::AddCustomContext("carepath_version", carepath::kVersion);
  // The PRISM corpus takes a while to load: only when the filter can match it (read before Initialize,
  // which removes the flags it knows).
  bool want_corpus = true, want_builds = true;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--benchmark_filter=", 19) == 0) {
      const bool all = std::strcmp(argv[i] + 19, ".") == 0 || std::strcmp(argv[i] + 19, "all") == 0;
      want_corpus = all || std::strstr(argv[i], "Corpus") != nullptr;
      want_builds = all || std::strstr(argv[i], "PrismBuild") != nullptr;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (want_corpus) carepath::bench::register_dynamic_benchmarks();
  if (want_builds) carepath::bench::register_prism_builds();
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
