// Hostile input to the mdp readers and parsers (issue 23): deep nesting, long lines, control bytes,
// non-finite numbers, huge headers, solves past a deadline, and DRN / PRISM explicit round trips.
#include "../common/temp_dir.hpp"

#include <gtest/gtest.h>

#include <carepath/mdp/explicit_io.hpp>
#include <carepath/mdp/property.hpp>
#include <carepath/mdp/solver.hpp>

#include "../../mdp/src/line_reader.hpp"
#include "../fuzz/fuzzed_mdp.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <random>
#include <sstream>
#include <string>

namespace carepath::mdp {
namespace {

using test::TempDir;

// The error a call throws (ModelError or std::invalid_argument), or "" when it throws none.
template <class Call>
std::string error_of(Call&& call) {
  try {
    call();
  } catch (const ModelError& e) {
    return e.what();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

Model two_state_model() {
  ModelBuilder b;
  b.add_state();
  b.add_choice();
  b.add_transition(1, 1.0);
  b.add_state();
  b.add_choice();
  b.add_transition(1, 1.0);
  Model m;
  b.finish_into(m);
  BitSet a(2);
  a.set(1);
  m.set_label("a", a);
  return m;
}

// ---- the property parser: nesting bounded, chains flat ----------------------------------------------

TEST(HostileProperty, TenThousandParenthesesAreAnErrorNotAStackOverflow) {
  const std::string text = "P=? [F " + std::string(10000, '(') + "\"a\"" + std::string(10000, ')') + "]";
  const std::string e = error_of([&] { (void)parse_property(text); });
  EXPECT_NE(e.find("nested more than 1000 levels"), std::string::npos) << e;
  EXPECT_LT(e.size(), 400u) << "the message quotes the property shortened";
}

TEST(HostileProperty, AMillionNotsAreAnError) {
  const std::string text = "P=? [F " + std::string(1000000, '!') + "\"a\"]";
  const std::string e = error_of([&] { (void)parse_property(text); });
  EXPECT_NE(e.find("nested more than 1000 levels"), std::string::npos) << e.substr(0, 300);
}

TEST(HostileProperty, NestingUpToTheLimitParsesAndEvaluates) {
  // 999 ! and a pair of parentheses: 1000 levels, the most accepted; an odd count of ! negates.
  const std::string text = "P=? [F " + std::string(999, '!') + "(\"a\")]";
  const Property p = parse_property(text);
  const Model m = two_state_model();
  const BitSet s = evaluate(m, p.target);
  EXPECT_TRUE(s.test(0));
  EXPECT_FALSE(s.test(1));
}

TEST(HostileProperty, ALongConjunctionIsOneLevelAndEvaluatesAsItsLabel) {
  std::string chain = "\"a\"";
  for (int i = 1; i < 20000; ++i) chain += " & \"a\"";
  const Property p = parse_property("P=? [F " + chain + " | false | \"a\"]");
  EXPECT_EQ(p.target.kind, StateFormula::Kind::kOr);
  ASSERT_EQ(p.target.operands.size(), 3u);
  EXPECT_EQ(p.target.operands[0].operands.size(), 20000u);
  const Model m = two_state_model();
  Solver solver;
  const Result r = check(m, p, SolverOptions{}, solver);
  EXPECT_EQ(r.value, 1.0);  // state 0 reaches state 1, where "a" holds
  const BitSet s = evaluate(m, p.target);
  EXPECT_FALSE(s.test(0));
  EXPECT_TRUE(s.test(1));
}

// ---- the line reader ---------------------------------------------------------------------------------

TEST(HostileLines, ANulByteIsAnErrorNamingTheLineAndColumn) {
  TempDir dir;
  const auto p = dir.write("nul.tra", std::string("2 2\n0 1 1\n1 1 1\0 junk\n", 22));
  const std::string e = error_of([&] {
    PrismExplicitFiles f;
    f.tra = p;
    (void)read_prism_explicit(f);
  });
  EXPECT_NE(e.find("nul.tra:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("column 6"), std::string::npos) << e;
  EXPECT_NE(e.find("\\x00"), std::string::npos) << e;
  EXPECT_EQ(e.find('\0'), std::string::npos);
}

TEST(HostileLines, ControlBytesAndALoneCrAreErrorsCrlfAndTabsAreNot) {
  TempDir dir;
  PrismExplicitFiles f;
  f.tra = dir.write("ok.tra", "2 2\r\n0\t1 1\r\n1 1 1\r");  // CRLF, a tab, a CR ending the file
  const Model m = read_prism_explicit(f);
  EXPECT_EQ(m.transition_count(), 2u);
  f.tra = dir.write("bell.tra", "2 2\n0 1 1\x07\n1 1 1\n");
  EXPECT_NE(error_of([&] { (void)read_prism_explicit(f); }).find("bell.tra:2: column 6 holds the control byte \\x07"),
            std::string::npos);
  f.tra = dir.write("cr.tra", "2 2\n0 1\r1\n1 1 1\n");
  EXPECT_NE(error_of([&] { (void)read_prism_explicit(f); }).find("cr.tra:2: column 4 holds the control byte \\x0d"),
            std::string::npos);
}

TEST(HostileLines, ALineLongerThanTheLimitInAGzipFileIsAnError) {
  TempDir dir;
  // 20 MiB of digits on one line compress to about 20 KB.
  const auto p = dir.write_gz("long.tra.gz", "2 2\n0 1 " + std::string(20u << 20, '1') + "\n1 1 1\n");
  PrismExplicitFiles f;
  f.tra = p;
  const std::string e = error_of([&] { (void)read_prism_explicit(f); });
  EXPECT_NE(e.find("long.tra.gz:2: line longer than 16777216 bytes"), std::string::npos) << e.substr(0, 200);
}

// Lines of every length from 1 to 700 bytes, CRLF on every other, up to 3 MiB of text over many of the
// readers' 256 KiB blocks: the lines into `lines`, the text returned; `fill(i, line)` writes line i's bytes.
template <class Fill>
std::string lines_of_every_length(std::vector<std::string>& lines, Fill fill) {
  std::string text;
  for (int i = 0; text.size() < (3u << 20); ++i) {
    std::string line(static_cast<std::size_t>(1 + i % 700), ' ');
    fill(i, line);
    lines.push_back(line);
    text += line + (i % 2 == 0 ? "\r\n" : "\n");
  }
  return text;
}

// Reads `in` to its end, line by line against `lines`.
void expect_lines(detail::LineReader& in, const std::vector<std::string>& lines) {
  std::string_view line;
  std::size_t n = 0;
  while (in.next(line)) {
    ASSERT_LT(n, lines.size());
    ASSERT_EQ(line, lines[n]) << "line " << n + 1;
    ++n;
  }
  EXPECT_EQ(n, lines.size());
  EXPECT_FALSE(in.next(line));  // the end stays the end
}

TEST(HostileLines, LinesAcrossBlockBoundariesReadAsWritten) {
  TempDir dir;
  std::vector<std::string> lines;
  const std::string text = lines_of_every_length(
      lines, [](int i, std::string& line) { std::fill(line.begin(), line.end(), static_cast<char>('a' + i % 26)); });
  detail::LineReader in(dir.write("blocks.txt", text));
  ASSERT_NO_FATAL_FAILURE(expect_lines(in, lines));
}

TEST(HostileLines, ASecondThreadInflatesLargeGzipFilesOnlyAndReadsTheirLinesAsWritten) {
  // Random letters, so that the gzip file stays above 1 MiB.
  TempDir dir;
  std::vector<std::string> lines;
  std::uint64_t x = 88172645463325252ull;
  const std::string text = lines_of_every_length(lines, [&x](int, std::string& line) {
    for (char& c : line) {
      x ^= x << 13;
      x ^= x >> 7;
      x ^= x << 17;
      c = static_cast<char>('a' + x % 26);
    }
  });
  const auto gz = dir.write_gz("blocks.txt.gz", text);
  ASSERT_GE(std::filesystem::file_size(gz), std::uintmax_t{1} << 20);
  detail::LineReader ahead(gz, true);
  EXPECT_TRUE(ahead.inflating_ahead());
  ASSERT_NO_FATAL_FAILURE(expect_lines(ahead, lines));
  // Not asked, plain text, or a small gzip file: one thread.
  EXPECT_FALSE(detail::LineReader(gz, false).inflating_ahead());
  EXPECT_FALSE(detail::LineReader(dir.write("blocks.txt", text), true).inflating_ahead());
  EXPECT_FALSE(detail::LineReader(dir.write_gz("small.txt.gz", lines[0] + "\n"), true).inflating_ahead());
}

TEST(HostileLines, AFolderIsNamedAsOne) {
  TempDir dir;
  PrismExplicitFiles f;
  f.tra = dir.path();
  EXPECT_NE(error_of([&] { (void)read_prism_explicit(f); }).find("is a folder, not a file"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)read_properties(dir.path().string()); }).find("is a folder, not a file"),
            std::string::npos);
}

// ---- numbers -----------------------------------------------------------------------------------------

TEST(HostileNumbers, NonFiniteProbabilitiesAndRewardsAreRefused) {
  TempDir dir;
  for (const char* bad : {"nan", "inf", "-inf", "infinity", "1e999"}) {
    PrismExplicitFiles f;
    f.tra = dir.write("n.tra", std::string("2 2\n0 1 ") + bad + "\n1 1 1\n");
    EXPECT_NE(error_of([&] { (void)read_prism_explicit(f); }).find("expected a finite number for the probability"),
              std::string::npos)
        << bad;
    const auto drn =
        dir.write("r.drn", std::string("@type: DTMC\n@reward_models\nr\n@nr_states\n1\n@model\nstate 0 [") + bad +
                               "] init\n\taction 0\n\t\t0 : 1\n");
    EXPECT_NE(error_of([&] { (void)read_drn(drn); }).find("r.drn:7: expected a finite reward value"), std::string::npos)
        << bad;
  }
}

TEST(HostileNumbers, TheFastDecimalPathAgreesWithFromCharsBitForBit) {
  std::mt19937_64 random(7);
  auto check = [](const std::string& text) {
    double fast = 0.0, slow = 0.0;
    std::string_view field;
    detail::Fields f(text);
    ASSERT_TRUE(f.number(fast, field)) << text;
    (void)std::from_chars(text.data(), text.data() + text.size(), slow);
    ASSERT_EQ(std::memcmp(&fast, &slow, sizeof fast), 0) << text;
  };
  for (int i = 0; i < 200000; ++i) {
    const double x = std::ldexp(static_cast<double>(random() >> 11), -static_cast<int>(random() % 60));
    char buffer[64];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, x, std::chars_format::fixed).ptr;
    check(std::string(buffer, end));
    const int digits = static_cast<int>(random() % 20);  // a decimal of up to 19 digits after "0."
    std::string d = "0.";
    for (int k = 0; k < digits; ++k) d.push_back(static_cast<char>('0' + random() % 10));
    if (digits > 0) check(d);
  }
  for (const char* text : {"1", "0.98", "0.3333333333333333", "9007199254740993", "0.1", "123456789.123456789"})
    check(text);
}

// ---- headers that would size memory ------------------------------------------------------------------

TEST(HostileHeaders, LabelsTimesStatesPastTheCapAreRefusedBeforeSizing) {
  TempDir dir;
  std::string tra = "300000 300000\n";
  for (int s = 0; s < 300000; ++s) tra += std::to_string(s) + " " + std::to_string(s) + " 1\n";
  std::string lab;
  for (int i = 0; i < 30000; ++i) {
    if (i > 0) lab.push_back(' ');
    lab.append(std::to_string(i)).append("=\"l").append(std::to_string(i)).push_back('"');
  }
  lab += "\n0: 0\n";
  PrismExplicitFiles f;
  f.tra = dir.write("big.tra", tra);
  f.lab = dir.write("big.lab", lab);
  EXPECT_NE(error_of([&] { (void)read_prism_explicit(f); }).find("big.lab:1: 30000 labels over 300000 states"),
            std::string::npos);
}

TEST(HostileHeaders, LabelsThatHoldNowhereAreKeptAsEmptySets) {
  TempDir dir;
  PrismExplicitFiles f;
  f.tra = dir.write("m.tra", "2 2\n0 1 1\n1 1 1\n");
  f.lab = dir.write("m.lab", "0=\"init\" 1=\"never\" 2=\"a\"\n0: 0\n1: 2\n");
  const Model m = read_prism_explicit(f);
  ASSERT_NE(m.label("never"), nullptr);
  EXPECT_EQ(m.label("never")->size(), 2u);
  EXPECT_EQ(m.label("never")->count(), 0u);
  EXPECT_TRUE(m.label("a")->test(1));
}

// ---- a solve's deadline ------------------------------------------------------------------------------

// Two states trading places with probability 1 - 1e-9: interval iteration needs ~10^10 sweeps.
Model slow_chain() {
  ModelBuilder b;
  for (int s = 0; s < 2; ++s) {
    b.add_state();
    b.add_choice();
    b.add_transition(static_cast<StateIndex>(1 - s), 1.0 - 1e-9);
    b.add_transition(static_cast<StateIndex>(2 + s), 1e-9);
  }
  for (int s = 2; s < 4; ++s) {
    b.add_state();
    b.add_choice();
    b.add_transition(static_cast<StateIndex>(s), 1.0);
  }
  Model m;
  b.finish_into(m);
  BitSet goal(4);
  goal.set(2);
  m.set_label("goal", goal);
  return m;
}

TEST(Deadline, APassedDeadlineCancelsWithBoundsThatStillHold) {
  const Model m = slow_chain();
  SolverOptions o;
  o.method = Method::kIntervalIteration;
  o.max_iterations = std::uint64_t{1} << 62;
  o.deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(50);
  Solver solver;
  const Result r = check(m, parse_property("P=? [F \"goal\"]"), o, solver);
  EXPECT_EQ(r.status, SolveStatus::kCancelled);
  EXPECT_EQ(r.guarantee, Guarantee::kSoundBounds);
  // The exact value: from state 0, goal first with 1 / (2 - 1e-9) (closed form of the two-state cycle).
  const double exact = 1.0 / (2.0 - 1e-9);
  EXPECT_LE(r.lower, exact);
  EXPECT_GE(r.upper, exact);
  EXPECT_GT(r.iterations, 0u);
}

TEST(Deadline, StepBoundedStopsAtTheDeadline) {
  const Model m = slow_chain();
  SolverOptions o;
  o.deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(20);
  Solver solver;
  const Result r = check(m, parse_property("P=? [F<=100000000000000 \"goal\"]"), o, solver);
  EXPECT_EQ(r.status, SolveStatus::kCancelled);
  EXPECT_EQ(r.guarantee, Guarantee::kEstimate);
  EXPECT_LT(r.iterations, 100000000000000u);
}

TEST(Deadline, AnUnsetDeadlineChangesNothing) {
  const Model m = slow_chain();
  Solver solver;
  const Result r = check(m, parse_property("P=? [F \"goal\"]"), SolverOptions{}, solver);
  EXPECT_EQ(r.status, SolveStatus::kConverged);
  EXPECT_NEAR(r.value, 1.0 / (2.0 - 1e-9), 1e-9);
}

// ---- round trips -------------------------------------------------------------------------------------

// A random model with awkward names: labels holding nowhere, with spaces, "[7]", "@type x"; rewards
// unnamed, named with spaces and "@type"; MDPs with action names.
Model awkward_model(std::mt19937_64& random, bool mdp) {
  ModelBuilder b;
  const auto n = static_cast<std::uint32_t>(2 + random() % 30);
  for (std::uint32_t s = 0; s < n; ++s) {
    b.add_state();
    const std::uint64_t choices = mdp ? 1 + random() % 3 : 1;
    for (std::uint64_t c = 0; c < choices; ++c) {
      b.add_choice(mdp ? "act" + std::to_string(c) : "");
      // One to three distinct successors (a transition per target, as PRISM's models have).
      std::vector<StateIndex> targets;
      for (const std::uint64_t k = std::min<std::uint64_t>(1 + random() % 3, n); targets.size() < k;) {
        const auto t = static_cast<StateIndex>(random() % n);
        if (std::find(targets.begin(), targets.end(), t) == targets.end()) targets.push_back(t);
      }
      double left = 1.0;
      for (std::size_t t = 0; t < targets.size(); ++t) {
        const double p = t + 1 == targets.size() ? left : left * 0.37;
        left -= p;
        b.add_transition(targets[t], p);
      }
    }
  }
  Model m;
  b.finish_into(m);
  const char* names[] = {"goal", "never", "with space", "[7]", "@type: x", "a.b-c"};
  for (const char* name : names) {
    BitSet set(n);
    if (std::string(name) != "never")
      for (std::uint32_t s = 0; s < n; ++s)
        if (random() % 3 == 0) set.set(s);
    m.set_label(name, set);
  }
  const char* reward_names[] = {"", "time spent", "@type"};
  for (const char* name : reward_names) {
    std::vector<double> r(m.choice_count());
    for (auto& v : r) v = static_cast<double>(random() % 1000) / 7.0;
    m.add_reward(RewardStructure{name, r});
  }
  return m;
}

void expect_same_model(const Model& a, const Model& b) {
  ASSERT_EQ(a.state_count(), b.state_count());
  ASSERT_EQ(a.choice_count(), b.choice_count());
  ASSERT_EQ(a.transition_count(), b.transition_count());
  EXPECT_EQ(a.initial_state(), b.initial_state());
  for (std::size_t j = 0; j < a.transition_count(); ++j) {
    ASSERT_EQ(a.columns()[j], b.columns()[j]);
    ASSERT_EQ(a.values()[j], b.values()[j]);
  }
  for (std::size_t s = 0; s <= a.state_count(); ++s) ASSERT_EQ(a.group_start()[s], b.group_start()[s]);
  for (const auto& name : a.label_names()) {
    if (name == "init") continue;
    const BitSet* other = b.label(name);
    ASSERT_NE(other, nullptr) << "label '" << name << "' lost";
    EXPECT_TRUE(*other == *a.label(name)) << name;
  }
  ASSERT_EQ(a.rewards().size(), b.rewards().size());
  for (std::size_t i = 0; i < a.rewards().size(); ++i) {
    EXPECT_EQ(a.rewards()[i].name, b.rewards()[i].name);
    EXPECT_EQ(a.rewards()[i].choice_reward, b.rewards()[i].choice_reward) << a.rewards()[i].name;
  }
}

TEST(RoundTrip, DrnWriteThenReadGivesTheSameModel) {
  std::mt19937_64 random(2026);
  TempDir dir;
  for (int i = 0; i < 60; ++i) {
    const Model m = awkward_model(random, i % 2 == 1);
    std::ostringstream out;
    write_drn(out, m);
    const auto p = dir.write("m.drn", out.str());
    const Model back = read_drn(p);
    SCOPED_TRACE("model " + std::to_string(i));
    expect_same_model(m, back);
    if (i % 2 == 1) {
      for (ChoiceIndex c = 0; c < m.choice_count(); ++c) ASSERT_EQ(m.action_name(c), back.action_name(c));
    }
  }
}

TEST(RoundTrip, DrnRefusesANameWithAQuotationMark) {
  Model m = two_state_model();
  m.set_label("say \"hi\"", BitSet(2));
  std::ostringstream out;
  EXPECT_NE(error_of([&] { write_drn(out, m); }).find("label 'say \"hi\"' cannot be written to DRN"),
            std::string::npos);
}

TEST(RoundTrip, PrismExplicitWriteThenReadGivesTheSameModel) {
  std::mt19937_64 random(18);
  TempDir dir;
  for (int i = 0; i < 40; ++i) {
    Model m = awkward_model(random, i % 2 == 1);
    // .lab names are PRISM identifiers: keep those; one reward structure per .srew/.trew pair.
    Model plain;
    {
      ModelBuilder b;
      for (std::size_t s = 0; s < m.state_count(); ++s) {
        b.add_state();
        for (std::uint32_t c = m.group_start()[s]; c < m.group_start()[s + 1]; ++c) {
          b.add_choice(m.action_name(c));
          for (std::uint32_t j = m.row_start()[c]; j < m.row_start()[c + 1]; ++j)
            b.add_transition(m.columns()[j], m.values()[j]);
        }
      }
      b.finish_into(plain);
      plain.set_label("goal", *m.label("goal"));
      plain.set_label("never", *m.label("never"));
      plain.add_reward(RewardStructure{"time", m.rewards()[1].choice_reward});
    }
    std::ostringstream tra, lab, srew, trew;
    write_prism_tra(tra, plain);
    write_prism_lab(lab, plain);
    write_prism_srew(srew, plain, plain.rewards()[0]);
    write_prism_trew(trew, plain, plain.rewards()[0]);
    PrismExplicitFiles f;
    f.tra = dir.write("m.tra", tra.str());
    f.lab = dir.write("m.lab", lab.str());
    f.srew = {dir.write("m.srew", srew.str())};
    f.trew = {dir.write("m.trew", trew.str())};
    const Model back = read_prism_explicit(f);
    SCOPED_TRACE("model " + std::to_string(i));
    ASSERT_EQ(back.rewards().size(), 1u);
    ASSERT_EQ(back.rewards()[0].choice_reward.size(), plain.choice_count());
    for (std::size_t c = 0; c < plain.choice_count(); ++c) {
      // A DTMC's per-choice reward is written on each transition and read back as the expectation over
      // them: equal up to rounding of that sum.
      EXPECT_NEAR(back.rewards()[0].choice_reward[c], plain.rewards()[0].choice_reward[c],
                  1e-12 * std::max(1.0, plain.rewards()[0].choice_reward[c]));
    }
    ASSERT_EQ(back.transition_count(), plain.transition_count());
    for (std::size_t j = 0; j < plain.transition_count(); ++j) ASSERT_EQ(back.values()[j], plain.values()[j]);
    EXPECT_TRUE(*back.label("goal") == *plain.label("goal"));
    ASSERT_NE(back.label("never"), nullptr);
    EXPECT_EQ(back.label("never")->count(), 0u);
  }
}

}  // namespace
}  // namespace carepath::mdp

namespace carepath::mdp {
namespace {

// Every input of fuzz_solver's seed corpus — its findings among them (finding-lu-above-one: LU's rounding
// gave a probability of 1.0000000000000002) — holds the target's invariants.
TEST(FuzzFindings, SolverSeedsHoldTheInvariants) {
  namespace fs = std::filesystem;
  std::size_t checked = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(CAREPATH_SOURCE_DIR) / "tests/data/fuzz/solver")) {
    const std::string bytes = test::read_text(entry.path());
    fuzz::FuzzedMdp f;
    if (!fuzz::fuzzed_mdp(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), f)) continue;
    EXPECT_EQ(fuzz::solver_invariant_violation(f), "") << entry.path();
    ++checked;
  }
  EXPECT_GE(checked, 5u);
}

}  // namespace
}  // namespace carepath::mdp

#include <carepath/mdp/prism_language.hpp>
#include <carepath/mdp/prism_properties.hpp>

namespace carepath::mdp {
namespace {

// fuzz_properties' finding: a lower step bound without an upper one (U>=3) cast 0 - 3 to a step count
// (undefined behaviour). PRISM's values: the initial state is not "goal", so "goal" U>=3 "goal" is 0; goal
// is absorbing and reached with probability 1 under every policy, so true U>=2 "goal" is 1.
TEST(FuzzFindings, UntilWithOnlyALowerBound) {
  const auto source = prism::ModelSource::parse(
      "mdp\nconst int N = 3;\nmodule m\n  s : [0..N] init 0;\n  [a] s<N -> 0.5 : (s'=s+1) + 0.5 : true;\n"
      "  [b] true -> (s'=N);\nendmodule\nlabel \"goal\" = s=N;\n",
      "fuzz.nm");
  const prism::BuiltModel built = prism::build(source, {}, {});
  const auto props = prism::PropertySource::parse(
      "Pmin=? [ \"goal\" U>=3 \"goal\"];\nPmax=? [ true U>=2 \"goal\" ];\nPmin=? [ true U>=2 \"goal\" ];", source);
  Solver solver;
  const double expected[] = {0.0, 1.0, 1.0};
  for (std::size_t i = 0; i < 3; ++i) {
    const prism::PropertyResult r = props.check(i, built, {}, SolverOptions{}, solver);
    EXPECT_NEAR(r.value.to_double(), expected[i], 1e-12) << props.text(i);
  }
}

}  // namespace
}  // namespace carepath::mdp
