// Tests of carepath-bench-report's summary (bench/corpus_report.hpp) on hand-written Google Benchmark
// JSON (tests/data/bench): medians and ranges worked out by hand, the probe filter, targets, bad input.
#include "corpus_report.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace cb = carepath::bench;

namespace {

const std::string kData = CAREPATH_SOURCE_DIR "/tests/data/bench/";

const cb::CorpusRow& row_of(const std::vector<cb::CorpusRow>& rows, const std::string& model, const std::string& mode) {
  for (const auto& r : rows) {
    if (r.model == model && r.mode == mode) return r;
  }
  throw std::runtime_error("no row " + model + "/" + mode);
}

std::string error_of(const std::string& file) {
  try {
    cb::read_corpus_repetitions(kData + file);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(CorpusReport, MedianOfOddAndEvenCounts) {
  EXPECT_DOUBLE_EQ(cb::median_of({3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(cb::median_of({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_DOUBLE_EQ(cb::median_of({}), 0.0);
}

TEST(CorpusReport, ReadsOnlyTheCorpusIterationRows) {
  const auto reps = cb::read_corpus_repetitions(kData + "corpus_runs.json");
  // 7 corpus iteration rows; BM_MachineClock and the median aggregate are skipped.
  ASSERT_EQ(reps.size(), 7u);
  EXPECT_EQ(reps[0].model, "big");
  EXPECT_EQ(reps[0].mode, "default");
  EXPECT_DOUBLE_EQ(reps[1].clock_before, 2.0);
  EXPECT_TRUE(reps[5].prism_partial);
  EXPECT_FALSE(reps[6].prism_partial);
}

TEST(CorpusReport, MediansOverEveryRepetition) {
  const auto rows = cb::summarise_corpus(cb::read_corpus_repetitions(kData + "corpus_runs.json"), {});
  ASSERT_EQ(rows.size(), 4u);
  // Fewer nonzeros first, default before sound.
  EXPECT_EQ(rows[0].model + "/" + rows[0].mode, "small/default");
  EXPECT_EQ(rows[3].model + "/" + rows[3].mode, "big/sound");
  const auto& big = row_of(rows, "big", "default");
  EXPECT_EQ(big.kept, 3u);
  EXPECT_EQ(big.total, 3u);
  EXPECT_DOUBLE_EQ(big.ns_per_nnz_sweep.median, 1.3);  // of 1.2, 1.6, 1.3
  EXPECT_DOUBLE_EQ(big.ns_per_nnz_sweep.low, 1.2);
  EXPECT_DOUBLE_EQ(big.ns_per_nnz_sweep.high, 1.6);
  EXPECT_DOUBLE_EQ(big.check_s.median, 0.12);  // not the aggregate row's 99
  EXPECT_DOUBLE_EQ(big.speedup.median, 33.3);
  EXPECT_DOUBLE_EQ(big.speedup.low, 25.0);
  const auto& small = row_of(rows, "small", "default");
  EXPECT_FALSE(small.swept);  // ns_per_nnz_sweep 0: nothing swept
  EXPECT_TRUE(small.prism_partial);
}

TEST(CorpusReport, TheProbeFilterDropsSlowRepetitions) {
  cb::ReportOptions options;
  options.min_clock = 3.2;
  const auto rows = cb::summarise_corpus(cb::read_corpus_repetitions(kData + "corpus_runs.json"), options);
  const auto& big = row_of(rows, "big", "default");
  EXPECT_EQ(big.kept, 2u);                              // repetition 1 had the probe at 2.0 before
  EXPECT_DOUBLE_EQ(big.ns_per_nnz_sweep.median, 1.25);  // (1.2 + 1.3) / 2
  EXPECT_DOUBLE_EQ(big.ns_per_nnz_sweep.high, 1.3);
  EXPECT_NEAR(big.speedup.median, (40.0 + 33.3) / 2, 1e-12);
  EXPECT_EQ(row_of(rows, "small", "sound").kept, 0u);  // its probe read 2.9 after
}

TEST(CorpusReport, TargetsMetAndMissed) {
  const auto reps = cb::read_corpus_repetitions(kData + "corpus_runs.json");
  cb::ReportOptions options;
  std::size_t missed = 99;
  std::string text = cb::corpus_targets(cb::summarise_corpus(reps, options), options, &missed);
  EXPECT_EQ(missed, 0u) << text;
  EXPECT_NE(text.find("big/default: 1.30 ns per nonzero per sweep (highest 1.60), target 1.50: met"), std::string::npos)
      << text;

  options.sweep_target_ns = 1.25;
  text = cb::corpus_targets(cb::summarise_corpus(reps, options), options, &missed);
  EXPECT_EQ(missed, 1u) << text;
  EXPECT_NE(text.find("big/default: 1.30 ns per nonzero per sweep (highest 1.60), target 1.25: MISSED"),
            std::string::npos)
      << text;

  options.sweep_target_ns = 1.5;
  options.ratio_target = 30.0;  // big/default cold: median of 32, 20, 26.64 is 26.64
  text = cb::corpus_targets(cb::summarise_corpus(reps, options), options, &missed);
  EXPECT_EQ(missed, 1u) << text;
  EXPECT_NE(text.find("big/default: cold ratio 26.6× (lowest 20.0×), target 30×: MISSED"), std::string::npos) << text;

  options = {};
  options.min_clock = 3.2;  // small/sound keeps nothing: counted, not taken as met
  text = cb::corpus_targets(cb::summarise_corpus(reps, options), options, &missed);
  EXPECT_EQ(missed, 1u) << text;
  EXPECT_NE(text.find("small/sound: no repetition with the probe at 3.20 or more (1 read)"), std::string::npos) << text;
}

TEST(CorpusReport, MarkdownTableAsTheDocsShowIt) {
  const auto rows = cb::summarise_corpus(cb::read_corpus_repetitions(kData + "corpus_runs.json"), {});
  const std::string md = cb::corpus_markdown(rows);
  EXPECT_NE(md.find("| small ¹ | 600 | 1,000 | 12 | 0.0010 / 0.0013 | 4.000 | 4000× / 3200× |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| big | 2,000 | 5,000 | 12 | 0.1200 / 0.1500 | 4.000 | 33.3× / 26.6× |"), std::string::npos) << md;
  EXPECT_NE(md.find("| — / — |\n"), std::string::npos) << md;        // small: nothing swept
  EXPECT_NE(md.find("| 1.30 / 1.05 |\n"), std::string::npos) << md;  // big: medians of both modes
  EXPECT_NE(md.find("| big | default | 3 of 3 | 1.30 (1.20–1.60) | 33.3× (25.0×–40.0×) |"), std::string::npos) << md;
}

TEST(CorpusReport, BadInputNamesTheFileAndTheField) {
  EXPECT_EQ(error_of("corpus_missing_field.json"),
            kData + "corpus_missing_field.json: benchmarks[0] (big/default): field 'ns_per_nnz_sweep' is missing");
  EXPECT_EQ(error_of("corpus_not_a_number.json"),
            kData + "corpus_not_a_number.json: benchmarks[0] (big/default): field 'speedup' is not a number");
  EXPECT_EQ(error_of("corpus_bad_mode.json"),
            kData +
                "corpus_bad_mode.json: benchmarks[0]: name 'BM_BenchmarkCorpus/big/quick': "
                "mode 'quick' is neither default nor sound");
  EXPECT_EQ(error_of("corpus_bad_run_type.json"),
            kData + "corpus_bad_run_type.json: benchmarks[0]: field 'run_type' is not a string");
  EXPECT_NE(error_of("corpus_truncated.json").find("corpus_truncated.json: not JSON (byte"), std::string::npos);
  EXPECT_EQ(error_of("no_such_file.json"), kData + "no_such_file.json: cannot be read");
}
