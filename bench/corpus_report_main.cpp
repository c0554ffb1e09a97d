// carepath-bench-report: the corpus table of docs/benchmarks.md from one or more JSON files that
// `carepath-bench --benchmark_filter=Corpus --benchmark_out_format=json --benchmark_out=F` wrote.
#include "corpus_report.hpp"

#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  CLI::App app{"Summarise carepath-bench corpus runs: the per-model table, medians over repetitions, and the targets"};
  std::vector<std::string> files;
  carepath::bench::ReportOptions options;
  bool check = false;
  app.add_option("files", files, "Google Benchmark JSON files (their repetitions are pooled)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option(
         "--min-clock", options.min_clock,
         "keep only repetitions whose machine probe (clock_before and clock_after, adds per ns) read at least this")
      ->capture_default_str();
  app.add_option("--ratio-target", options.ratio_target, "times below PRISM's check time")->capture_default_str();
  app.add_option("--sweep-target", options.sweep_target_ns, "ns per nonzero per sweep")->capture_default_str();
  app.add_flag("--check", check, "exit with status 1 when a target is missed or a row has no repetition kept");
  CLI11_PARSE(app, argc, argv);
  try {
    std::vector<carepath::bench::CorpusRepetition> all;
    for (const auto& f : files) {
      auto some = carepath::bench::read_corpus_repetitions(f);
      if (some.empty()) std::cerr << "carepath-bench-report: " << f << ": no BM_BenchmarkCorpus rows\n";
      all.insert(all.end(), some.begin(), some.end());
    }
    const auto rows = carepath::bench::summarise_corpus(all, options);
    std::size_t missed = 0;
    std::cout << carepath::bench::corpus_markdown(rows) << '\n'
              << carepath::bench::corpus_targets(rows, options, &missed);
    return check && missed > 0 ? 1 : 0;
  } catch (const std::exception& e) {
    std::cerr << "carepath-bench-report: " << e.what() << '\n';
    return 2;
  }
}
