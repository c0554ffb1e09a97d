// Summarises carepath-bench's corpus runs (Google Benchmark JSON from --benchmark_filter=Corpus) into the
// table of docs/benchmarks.md: per model and mode, medians over the repetitions, and the targets.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace carepath::bench {

// One timed repetition of BM_BenchmarkCorpus/<model>/<mode> (a row with "run_type": "iteration").
struct CorpusRepetition {
  std::string model;
  std::string mode;  // "default" or "sound"
  double states = 0;
  double nonzeros = 0;
  double sweeps = 0;
  double check_s = 0;       // warm: precompute + solve of every property, parsing excluded
  double cold_check_s = 0;  // the first pass, in a fresh solver
  double prism_s = 0;       // PRISM's "Time for model checking" over the properties it answered
  double speedup = 0;       // prism_s over our time on those properties; 0 where PRISM answered none
  double cold_speedup = 0;
  double ns_per_nnz_sweep = 0;  // 0 where nothing was swept
  double clock_before = 0;      // the machine probe (dependent adds per ns) just before the timed passes
  double clock_after = 0;       // and just after
  bool prism_partial = false;   // some properties have no PRISM value (the benchmark's label says so)
};

// The median and range of one figure over the repetitions kept.
struct Spread {
  double median = 0;
  double low = 0;
  double high = 0;
};

struct CorpusRow {
  std::string model;
  std::string mode;
  double states = 0;
  double nonzeros = 0;
  double sweeps = 0;  // the median; the same in every repetition unless the code changed between files
  double prism_s = 0;
  bool prism_partial = false;
  bool swept = false;  // some kept repetition has a sweep figure
  Spread check_s, cold_check_s, speedup, cold_speedup, ns_per_nnz_sweep;
  std::size_t kept = 0;   // repetitions whose probe read at least ReportOptions::min_clock before and after
  std::size_t total = 0;  // repetitions read
};

struct ReportOptions {
  double min_clock = 0.0;        // keep a repetition only if clock_before and clock_after are at least this
  double ratio_target = 25.0;    // check time at least this many times below PRISM's
  double sweep_target_ns = 1.5;  // ns per nonzero per sweep at most this
};

// Reads every corpus repetition of one Google Benchmark JSON file (other benchmarks are skipped).
// Throws std::runtime_error "path: what is wrong" (unreadable, not JSON, a field missing or not a number).
std::vector<CorpusRepetition> read_corpus_repetitions(const std::string& path);

// Groups the repetitions by model and mode (models ordered by nonzeros, default before sound) and takes the
// median of each figure over those kept by options.min_clock. A row with no repetition kept has kept == 0.
std::vector<CorpusRow> summarise_corpus(const std::vector<CorpusRepetition>& repetitions, const ReportOptions& options);

// The median of values (the mean of the middle two for an even count); 0 for none.
double median_of(std::vector<double> values);

// The per-model table (both modes side by side), in Markdown, as docs/benchmarks.md shows it.
std::string corpus_markdown(const std::vector<CorpusRow>& rows);

// One line per figure the issue sets a target for, marked "met" or "MISSED", and a last line with the count
// missed. Rows with no repetition kept are listed as such, not counted as met.
std::string corpus_targets(const std::vector<CorpusRow>& rows, const ReportOptions& options,
                           std::size_t* missed = nullptr);

}  // namespace carepath::bench
