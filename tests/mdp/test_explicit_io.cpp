// Explicit files: PRISM .tra/.lab/.srew/.trew (plain and gzip) and Storm DRN round trips, and one test
// per kind of malformed input, each naming file and line.
#include <carepath/mdp/explicit_io.hpp>
#include <carepath/mdp/property.hpp>

#include "../common/temp_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

using namespace carepath::mdp;
namespace fs = std::filesystem;

namespace {

using carepath::test::TempDir;

const std::string kTra = "# Transitions (MDP)\n3 4 5\n0 0 1 0.5 a\n0 0 2 0.5 a\n0 1 0 1 b\n1 0 1 1\n2 0 2 1\n";
const std::string kLab = "# Labels\n0=\"init\" 1=\"deadlock\" 2=\"goal\"\n0: 0\n1: 1\n2: 1 2\n";
const std::string kTrew = "# Reward structure \"cost\"\n# Transition rewards\n3 4 3\n0 0 1 2\n0 0 2 2\n0 1 0 1\n";
const std::string kSrew = "# Reward structure \"cost\"\n# State rewards\n3 1\n1 0.25\n";
const std::string kSta = "# States\n(done,x,y)\n0:(false,0,0)\n1:(false,-2,-2)\n2:(true,5,7)\n";

std::string york(const std::string& ext) {
  return std::string(CAREPATH_SOURCE_DIR) + "/tests/data/york/explicit/york_fixed_000_dist_s8_f24." + ext;
}

void expect_error(const std::function<void()>& f, const std::string& where, const std::string& what) {
  try {
    f();
    FAIL() << "expected an error at " << where << ": " << what;
  } catch (const ModelError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(where), std::string::npos) << m;
    EXPECT_NE(m.find(what), std::string::npos) << m;
  }
}

Model read_tra_lab(const fs::path& tra, const fs::path& lab = {}, const fs::path& sta = {}) {
  PrismExplicitFiles files;
  files.tra = tra;
  files.lab = lab;
  files.sta = sta;
  return read_prism_explicit(files);
}

// The states of a formula on the three-state model with kSta's valuations, as a list.
std::vector<std::size_t> states_of(const Model& m, const std::string& formula,
                                   const PropertyConstants& constants = {}) {
  std::vector<std::size_t> out;
  evaluate(m, parse_state_formula(formula, constants)).for_each([&](std::size_t s) { out.push_back(s); });
  return out;
}

}  // namespace

TEST(PrismExplicit, ReadsTransitionsLabelsAndRewards) {
  TempDir dir;
  PrismExplicitFiles files{
      dir.write("m.tra", kTra), dir.write("m.lab", kLab), {dir.write("m.srew", kSrew)}, {dir.write("m.trew", kTrew)}};
  const Model m = read_prism_explicit(files);
  EXPECT_EQ(m.state_count(), 3u);
  EXPECT_EQ(m.choice_count(), 4u);
  EXPECT_EQ(m.transition_count(), 5u);
  EXPECT_EQ(m.initial_state(), 0u);
  ASSERT_NE(m.label("goal"), nullptr);
  EXPECT_TRUE(m.label("goal")->test(2));
  EXPECT_EQ(m.action_name(1), "b");
  ASSERT_EQ(m.rewards().size(), 1u);
  const auto& r = m.reward("cost")->choice_reward;
  EXPECT_EQ(r, (std::vector<double>{2.0, 1.0, 0.25, 0.0}));  // state reward of 1 folded into its choice
}

TEST(PrismExplicit, InitialStateComesFromTheInitLabel) {
  TempDir dir;
  const Model m = read_tra_lab(dir.write("m.tra", kTra), dir.write("m.lab", "0=\"init\" 1=\"goal\"\n1: 0\n2: 1\n"));
  EXPECT_EQ(m.initial_state(), 1u);
}

TEST(PrismExplicit, ReadsGzipTransparently) {
  TempDir dir;
  const Model plain = read_tra_lab(dir.write("m.tra", kTra), dir.write("m.lab", kLab));
  const Model gz = read_tra_lab(dir.write_gz("m.tra.gz", kTra), dir.write_gz("m.lab.gz", kLab));
  EXPECT_EQ(std::vector<double>(gz.values().begin(), gz.values().end()),
            std::vector<double>(plain.values().begin(), plain.values().end()));
  EXPECT_EQ(gz.transition_count(), 5u);
}

// The header alone, as the CLI reads it to size memory before the whole file: an MDP's three counts, a
// DTMC's two (its choices are its states), gzip or not, and the reader's own error on a header it refuses.
TEST(PrismExplicit, ReadsTheTraHeaderAlone) {
  TempDir dir;
  for (const fs::path& p : {dir.write("m.tra", kTra), dir.write_gz("m.tra.gz", kTra)}) {
    const TraHeader h = read_tra_header(p);
    EXPECT_EQ(h.states, 3u) << p;
    EXPECT_EQ(h.choices, 4u) << p;
    EXPECT_EQ(h.transitions, 5u) << p;
  }
  const TraHeader dtmc = read_tra_header(dir.write("d.tra", "# Transitions (DTMC)\n2 3\n0 0 0.25\n"));
  EXPECT_EQ(dtmc.states, 2u);
  EXPECT_EQ(dtmc.choices, 2u);
  EXPECT_EQ(dtmc.transitions, 3u);
  const auto bad = dir.write("h.tra", "3 x 5\n");
  expect_error([&] { (void)read_tra_header(bad); }, "h.tra:1:", "expected a non-negative integer");
  const auto none = dir.write("z.tra", "0 0 0\n");
  expect_error([&] { (void)read_tra_header(none); }, "z.tra:1:", "the model has no states");
}

TEST(PrismExplicit, DtmcFilesAndTransitionRewardsAsExpectations) {
  TempDir dir;
  const std::string tra = "# Transitions (DTMC)\n2 3\n0 0 0.25\n0 1 0.75\n1 1 1\n";
  const std::string trew = "# Reward structure\n# Transition rewards\n2 2\n0 0 4\n0 1 8\n";
  PrismExplicitFiles files{dir.write("d.tra", tra),
                           dir.write("d.lab", "0=\"init\" 1=\"done\"\n0: 0\n1: 1\n"),
                           {},
                           {dir.write("d.trew", trew)}};
  const Model m = read_prism_explicit(files);
  EXPECT_TRUE(m.is_dtmc());
  EXPECT_EQ(m.reward("")->name, "");
  EXPECT_DOUBLE_EQ(m.reward("")->choice_reward[0], 0.25 * 4 + 0.75 * 8);
  Solver solver;
  // Expected total reward to "done": 7 per step, 1/0.75 steps.
  const Result r = check(m, parse_property("R=? [ F \"done\" ]"), {}, solver);
  EXPECT_DOUBLE_EQ(r.value, 7.0 / 0.75);
}

TEST(PrismExplicit, WriteThenReadGivesTheSameModel) {
  PrismExplicitFiles files{york("tra"), york("lab"), {york("srew")}, {york("trew")}};
  const Model m = read_prism_explicit(files);
  TempDir dir;
  std::ostringstream tra, lab, trew, srew;
  write_prism_tra(tra, m);
  write_prism_lab(lab, m);
  write_prism_trew(trew, m, m.rewards()[0]);
  write_prism_srew(srew, m, m.rewards()[0]);
  PrismExplicitFiles again{dir.write("a.tra", tra.str()),
                           dir.write("a.lab", lab.str()),
                           {dir.write("a.srew", srew.str())},
                           {dir.write("a.trew", trew.str())}};
  const Model back = read_prism_explicit(again);
  EXPECT_EQ(std::vector<double>(back.values().begin(), back.values().end()),
            std::vector<double>(m.values().begin(), m.values().end()));
  EXPECT_EQ(std::vector<StateIndex>(back.columns().begin(), back.columns().end()),
            std::vector<StateIndex>(m.columns().begin(), m.columns().end()));
  EXPECT_EQ(back.initial_state(), m.initial_state());
  EXPECT_EQ(*back.label("goal"), *m.label("goal"));
  EXPECT_EQ(back.rewards()[0].choice_reward, m.rewards()[0].choice_reward);
  EXPECT_EQ(back.action_name(1), m.action_name(1));
}

TEST(Drn, RoundTripKeepsTheModelAndItsValues) {
  PrismExplicitFiles files{york("tra"), york("lab"), {york("srew")}, {york("trew")}};
  const Model m = read_prism_explicit(files);
  TempDir dir;
  std::ostringstream out;
  write_drn(out, m);
  const Model back = read_drn(dir.write("m.drn", out.str()));
  EXPECT_EQ(back.state_count(), m.state_count());
  EXPECT_EQ(back.choice_count(), m.choice_count());
  EXPECT_EQ(std::vector<double>(back.values().begin(), back.values().end()),
            std::vector<double>(m.values().begin(), m.values().end()));
  EXPECT_EQ(back.initial_state(), m.initial_state());
  EXPECT_EQ(back.rewards()[0].choice_reward, m.rewards()[0].choice_reward);
  Solver solver;
  const Property pmax = parse_property("Pmax=? [ F \"goal\" ]");
  EXPECT_EQ(check(back, pmax, {}, solver).value, check(m, pmax, {}, solver).value);
}

TEST(Drn, ReadsStormStyleDtmc) {
  TempDir dir;
  const std::string drn =
      "// Exported by storm\n@type: DTMC\n@parameters\n\n@reward_models\nsteps\n@nr_states\n3\n@nr_choices\n3\n@model\n"
      "state 0 [1] init\n\taction 0 [0]\n\t\t1 : 0.5\n\t\t2 : 0.5\nstate 1 [0] goal\n\taction 0 [0]\n\t\t1 : 1\n"
      "state 2 [0]\n\taction 0 [0]\n\t\t0 : 1\n";
  const Model m = read_drn(dir.write("s.drn", drn));
  Solver solver;
  EXPECT_DOUBLE_EQ(check(m, parse_property("P=? [ F \"goal\" ]"), {}, solver).value, 1.0);
  EXPECT_DOUBLE_EQ(check(m, parse_property("R{\"steps\"}=? [ F \"goal\" ]"), {}, solver).value, 2.0);
}

// ---- malformed inputs: one test per kind -------------------------------------------------------

TEST(MalformedTra, MissingFile) {
  expect_error([] { (void)read_tra_lab("/nonexistent/m.tra"); }, "/nonexistent/m.tra", "cannot open");
}
TEST(MalformedTra, EmptyFile) {
  TempDir dir;
  const auto p = dir.write("e.tra", "# Transitions (MDP)\n");
  expect_error([&] { (void)read_tra_lab(p); }, "e.tra:1:", "missing the count line");
}
TEST(MalformedTra, BadHeader) {
  TempDir dir;
  const auto p = dir.write("h.tra", "3 x 5\n");
  expect_error([&] { (void)read_tra_lab(p); }, "h.tra:1:", "expected a non-negative integer");
}
TEST(MalformedTra, NotANumber) {
  TempDir dir;
  const auto p = dir.write("n.tra", "2 2 2\n0 0 1 half\n1 0 1 1\n");
  expect_error([&] { (void)read_tra_lab(p); },
               "n.tra:2:", "expected a finite number for the probability, found 'half'");
}
TEST(MalformedTra, TargetOutOfRange) {
  TempDir dir;
  const auto p = dir.write("t.tra", "2 2 2\n0 0 5 1\n1 0 1 1\n");
  expect_error([&] { (void)read_tra_lab(p); }, "t.tra:2:", "target state 5 is out of range (2 states)");
}
TEST(MalformedTra, ProbabilityAboveOne) {
  TempDir dir;
  const auto p = dir.write("p.tra", "2 2 2\n0 0 1 1.5\n1 0 1 1\n");
  expect_error([&] { (void)read_tra_lab(p); }, "p.tra:2:", "probability 1.5");
}
TEST(MalformedTra, ZeroProbability) {
  TempDir dir;
  const auto p = dir.write("z.tra", "2 2 3\n0 0 1 1\n0 0 0 0\n1 0 1 1\n");
  expect_error([&] { (void)read_tra_lab(p); }, "z.tra:3:", "outside (0, 1]");
}
TEST(MalformedTra, DistributionNotSummingToOne) {
  TempDir dir;
  const auto p = dir.write("s.tra", "2 2 3\n0 0 1 0.5\n0 0 0 0.4\n1 0 1 1\n");
  expect_error([&] { (void)read_tra_lab(p); }, "s.tra:3:", "state 0, choice 0: probabilities sum to 0.9");
}
TEST(MalformedTra, StateWithoutTransitions) {
  TempDir dir;
  const auto p = dir.write("g.tra", "3 2 2\n0 0 1 1\n2 0 2 1\n");
  expect_error([&] { (void)read_tra_lab(p); }, "g.tra:3:", "state 1 has no transitions");
}
TEST(MalformedTra, UnsortedLines) {
  TempDir dir;
  const auto p = dir.write("u.tra", "2 2 2\n1 0 1 1\n0 0 1 1\n");
  expect_error([&] { (void)read_tra_lab(p); }, "u.tra:2:", "state 0 has no transitions");
}
TEST(MalformedTra, ChoiceSkipped) {
  TempDir dir;
  const auto p = dir.write("c.tra", "2 3 3\n0 0 1 1\n0 2 1 1\n1 0 1 1\n");
  expect_error([&] { (void)read_tra_lab(p); }, "c.tra:3:", "choice 2 of state 0 follows choice 0");
}
TEST(MalformedTra, WrongTransitionCount) {
  TempDir dir;
  const auto p = dir.write("w.tra", "2 2 5\n0 0 1 1\n1 0 1 1\n");
  expect_error([&] { (void)read_tra_lab(p); }, "w.tra:3:", "announces 5 transitions, the file has 2");
}
TEST(MalformedTra, HeaderFarLargerThanTheFile) {
  // The header's counts must not size the arrays: 4e9 states, choices and transitions would be 80 GB, and
  // the reader threw std::bad_alloc without naming the file. Now the file's own lines decide.
  TempDir dir;
  expect_error([&] { (void)read_tra_lab(dir.write("m.tra", "4000000000 4000000000 4000000000\n0 0 1 1\n")); },
               "m.tra:", "announces 4000000000 transitions, the file has 1");
}

TEST(MalformedTra, ExtraField) {
  TempDir dir;
  const auto p = dir.write("x.tra", "2 2 2\n0 0 1 1 act extra\n1 0 1 1\n");
  expect_error([&] { (void)read_tra_lab(p); }, "x.tra:2:", "unexpected extra field 'extra'");
}
TEST(MalformedLab, BadDeclaration) {
  TempDir dir;
  const auto tra = dir.write("m.tra", kTra);
  const auto lab = dir.write("m.lab", "0=init\n");
  expect_error([&] { (void)read_tra_lab(tra, lab); }, "m.lab:1:", "expected label declarations");
}
TEST(MalformedLab, UnknownLabelIndex) {
  TempDir dir;
  const auto tra = dir.write("m.tra", kTra);
  const auto lab = dir.write("m.lab", "0=\"init\"\n0: 0 3\n");
  expect_error([&] { (void)read_tra_lab(tra, lab); }, "m.lab:2:", "unknown label index '3'");
}
TEST(MalformedLab, StateOutOfRange) {
  TempDir dir;
  const auto tra = dir.write("m.tra", kTra);
  const auto lab = dir.write("m.lab", "0=\"init\"\n0: 0\n9: 0\n");
  expect_error([&] { (void)read_tra_lab(tra, lab); }, "m.lab:3:", "state 9 is out of range");
}
TEST(MalformedLab, NoInitialState) {
  TempDir dir;
  const auto tra = dir.write("m.tra", kTra);
  const auto lab = dir.write("m.lab", "0=\"goal\"\n2: 0\n");
  expect_error([&] { (void)read_tra_lab(tra, lab); }, "m.lab", "no \"init\" label");
}
TEST(MalformedRewards, StateCountMismatch) {
  TempDir dir;
  PrismExplicitFiles files{dir.write("m.tra", kTra), dir.write("m.lab", kLab), {dir.write("m.srew", "4 0\n")}, {}};
  expect_error([&] { (void)read_prism_explicit(files); }, "m.srew:1:", "the header says 4 states, the model has 3");
}
TEST(MalformedRewards, NoSuchChoice) {
  TempDir dir;
  PrismExplicitFiles files{
      dir.write("m.tra", kTra), dir.write("m.lab", kLab), {}, {dir.write("m.trew", "3 4 1\n1 3 1 2\n")}};
  expect_error([&] { (void)read_prism_explicit(files); }, "m.trew:2:", "state 1 has no choice 3");
}
TEST(MalformedRewards, InconsistentChoiceReward) {
  TempDir dir;
  PrismExplicitFiles files{
      dir.write("m.tra", kTra), dir.write("m.lab", kLab), {}, {dir.write("m.trew", "3 4 2\n0 0 1 2\n0 0 2 3\n")}};
  expect_error([&] { (void)read_prism_explicit(files); }, "m.trew:3:", "two different rewards");
}
TEST(MalformedDrn, UnsupportedType) {
  TempDir dir;
  const auto p = dir.write("m.drn", "@type: CTMC\n@model\n");
  expect_error([&] { (void)read_drn(p); }, "m.drn:1:", "unsupported model type 'CTMC'");
}
TEST(MalformedDrn, TransitionBeforeAction) {
  TempDir dir;
  const auto p = dir.write("m.drn", "@type: MDP\n@nr_states\n1\n@model\nstate 0\n\t\t0 : 1\n");
  expect_error([&] { (void)read_drn(p); }, "m.drn:6:", "transition before any 'action'");
}
TEST(MalformedDrn, BadProbability) {
  TempDir dir;
  const auto p = dir.write("m.drn", "@type: DTMC\n@nr_states\n1\n@model\nstate 0\n\taction 0\n\t\t0 : 2\n");
  expect_error([&] { (void)read_drn(p); }, "m.drn:7:", "probability 2");
}
TEST(MalformedDrn, HeaderFarLargerThanTheFile) {
  // 4e9 states with a reward model: the state rewards alone were 32 GB (std::bad_alloc, no file name).
  TempDir dir;
  const std::string drn =
      "@type: DTMC\n@reward_models\nsteps\n@nr_states\n4000000000\n@model\n"
      "state 0 [1] init\n\taction 0 [0]\n\t\t0 : 1\n";
  expect_error([&] { (void)read_drn(dir.write("m.drn", drn)); },
               "m.drn:", "announces 4000000000 states, the file lists 1");
  expect_error([&] { (void)read_drn(dir.write("n.drn", "@type: DTMC\n@nr_states\n4294967295\n@model\n")); },
               "n.drn:", "too large for 32-bit indices");
}

TEST(MalformedDrn, StatesOutOfOrder) {
  TempDir dir;
  const auto p = dir.write("m.drn", "@type: DTMC\n@nr_states\n2\n@model\nstate 1\n");
  expect_error([&] { (void)read_drn(p); }, "m.drn:5:", "states must be listed in order");
}

// A .sta line as PRISM writes it is read in one pass; any other spelling (spaces, CRLF, blank lines)
// by the general path: the same values either way, and the same errors for lines that are wrong.
TEST(PrismExplicit, StateValuationsReadTheSameWhicheverWayALineIsWritten) {
  TempDir dir;
  const Model clean = read_tra_lab(dir.write("c.tra", kTra), {}, dir.write("c.sta", kSta));
  const std::string spelled = "# States\n(done,x,y)\n0:( false , 0,0 )\r\n\n1:(false,-2,-2)\n2: (true,5,7)  \n";
  const Model loose = read_tra_lab(dir.write("l.tra", kTra), {}, dir.write("l.sta", spelled));
  EXPECT_EQ(loose.state_valuations()->columns, clean.state_valuations()->columns);
  EXPECT_EQ(loose.state_valuations()->is_boolean, clean.state_valuations()->is_boolean);
  const auto bad = [&](const std::string& name, const std::string& text) {
    return
        [&dir, name, text] { (void)read_tra_lab(dir.write(name + ".tra", kTra), {}, dir.write(name + ".sta", text)); };
  };
  expect_error(bad("kind", "# States\n(done,x,y)\n0:(false,0,0)\n1:(3,-2,-2)\n2:(true,5,7)\n"),
               "kind.sta:4:", "variable 'done' is boolean in the states before, found '3'");
  expect_error(bad("count", "# States\n(done,x,y)\n0:(false,0,0)\n1:(false,-2)\n2:(true,5,7)\n"),
               "count.sta:4:", "expected 3 values, found 2");
  expect_error(bad("order", "# States\n(done,x,y)\n0:(false,0,0)\n2:(true,5,7)\n"),
               "order.sta:4:", "expected 1, found 2");
  expect_error(bad("big", "# States\n(done,x,y)\n0:(false,0,0)\n1:(false,99999999999999999999,0)\n2:(true,5,7)\n"),
               "big.sta:4:", "expected an integer, true or false for variable 'x'");
}

TEST(PrismExplicit, ReadsStateValuationsAndWritesThemBack) {
  TempDir dir;
  const Model m = read_tra_lab(dir.write("m.tra", kTra), dir.write("m.lab", kLab), dir.write("m.sta", kSta));
  const StateValuations* v = m.state_valuations();
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->variables, (std::vector<std::string>{"done", "x", "y"}));
  EXPECT_EQ(v->is_boolean, (std::vector<std::uint8_t>{1, 0, 0}));
  const std::vector<std::int64_t> expected{0, 0, 0, 0, -2, -2, 1, 5, 7};  // state by state, as the file lists them
  for (std::size_t s = 0; s < 3; ++s) {
    for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(v->value(s, i), expected[s * 3 + i]) << s << ", " << i;
  }
  std::ostringstream sta;
  write_prism_sta(sta, m);
  EXPECT_EQ(sta.str(), kSta);
  EXPECT_EQ(read_tra_lab(dir.write("a.tra", kTra), dir.write("a.lab", kLab), dir.write("a.sta", sta.str()))
                .state_valuations()
                ->columns,
            v->columns);
  // Without a .sta file there are none, and writing them is an error; an export folder's .sta is found.
  EXPECT_EQ(read_tra_lab(dir.write("b.tra", kTra)).state_valuations(), nullptr);
  EXPECT_THROW(write_prism_sta(sta, read_tra_lab(dir.write("b.tra", kTra))), ModelError);
  const PrismExplicitFiles found = find_prism_export(fs::path(CAREPATH_SOURCE_DIR) / "tests/data/benchmarks/csma2_2");
  EXPECT_EQ(found.sta.filename(), "csma2_2.sta");
}

TEST(MalformedSta, EachKindOfErrorNamesTheLine) {
  TempDir dir;
  const fs::path tra = dir.write("m.tra", kTra);
  const fs::path lab = dir.write("m.lab", kLab);
  auto sta_error = [&](const std::string& sta, const std::string& where, const std::string& what) {
    expect_error([&] { (void)read_tra_lab(tra, lab, dir.write("m.sta", sta)); }, where, what);
  };
  sta_error("done,x\n0:(false,0)\n", "m.sta:1:", "expected the variable names in parentheses");
  sta_error("(done,2x)\n", "m.sta:1:", "'2x' is not a variable name");
  sta_error("(x,x)\n", "m.sta:1:", "variable 'x' is named twice");
  sta_error("(x)\n0:(0)\n2:(1)\n", "m.sta:3:", "expected 1, found 2");
  sta_error("(x,y)\n0:(0)\n", "m.sta:2:", "expected 2 values, found 1");
  sta_error("(x)\n0:(0.5)\n", "m.sta:2:", "expected an integer, true or false for variable 'x', found '0.5'");
  sta_error("(x)\n0:(0)\n1:(true)\n", "m.sta:3:", "variable 'x' is an integer in the states before, found 'true'");
  sta_error("(x)\n0:(0)\n1:(1)\n", "m.sta", "lists 2 states, the model has 3");
  sta_error("(x)\n0:(0)\n1:(1)\n2:(2)\n3:(3)\n", "m.sta:5:", "state 3");
  sta_error("(x)\n0 (0)\n", "m.sta:2:", "expected 's:(values)'");
}

TEST(Property, ComparesVariablesConstantsAndIntegers) {
  TempDir dir;
  const Model m = read_tra_lab(dir.write("m.tra", kTra), dir.write("m.lab", kLab), dir.write("m.sta", kSta));
  using States = std::vector<std::size_t>;
  EXPECT_EQ(states_of(m, "x=5"), States({2}));
  EXPECT_EQ(states_of(m, "x<0"), States({1}));
  EXPECT_EQ(states_of(m, "x>=-2"), States({0, 1, 2}));
  EXPECT_EQ(states_of(m, "x != 0"), States({1, 2}));
  EXPECT_EQ(states_of(m, "x<=0 & x>-2"), States({0}));
  EXPECT_EQ(states_of(m, "done"), States({2}));
  EXPECT_EQ(states_of(m, "!done & x<=0"), States({0, 1}));
  EXPECT_EQ(states_of(m, "done=true"), States({2}));
  EXPECT_EQ(states_of(m, "done!=false | \"deadlock\""), States({1, 2}));
  EXPECT_EQ(states_of(m, "x=y"), States({0, 1}));            // two variables
  EXPECT_EQ(states_of(m, "x=k", {{"k", -2}}), States({1}));  // a constant
  EXPECT_EQ(states_of(m, "5=x"), States({2}));
  // In a property, checked: Pmax reaches x=5 by choice a with 0.5; Pmin loops on b for ever.
  Solver solver;
  EXPECT_DOUBLE_EQ(check(m, parse_property("Pmax=? [ F x=final ]", {{"final", 5}}), {}, solver).value, 0.5);
  EXPECT_DOUBLE_EQ(check(m, parse_property("Pmin=? [ F (done & y=7) ]"), {}, solver).value, 0.0);
  // What does not fit: named in the message.
  expect_error([&] { (void)states_of(m, "done<1"); }, "cannot compare done (boolean)", "with 1 (integer)");
  expect_error([&] { (void)states_of(m, "done<true"); }, "booleans compare with = and != only", "done");
  expect_error([&] { (void)states_of(m, "x"); }, "variable 'x' is an integer", "x=1");
  expect_error([&] { (void)states_of(m, "z=1"); }, "unknown variable or constant 'z'", "done, x, y");
  const Model without = read_tra_lab(dir.write("n.tra", kTra), dir.write("n.lab", kLab));
  expect_error([&] { (void)states_of(without, "x=1"); }, "'x' is not a constant", "give its .sta file");
  EXPECT_THROW((void)parse_state_formula("3"), std::invalid_argument);
  EXPECT_THROW((void)parse_state_formula("x=99999999999999999999"), std::invalid_argument);
  EXPECT_THROW((void)parse_state_formula("x=-"), std::invalid_argument);
  EXPECT_THROW((void)parse_state_formula("x=1 y"), std::invalid_argument);
}

TEST(PropertiesFile, ReadsPropertiesLabelsAndConstants) {
  TempDir dir;
  const PropertiesFile file = read_properties(dir.write("a.props",
                                                        "// York, as PRISM would take it\n"
                                                        "const int final = 24;\n"
                                                        "const int start;\n"
                                                        "label \"arrived\" = end & s=final;\n"
                                                        "\n"
                                                        "Pmax=? [ F \"arrived\" ];\n"
                                                        "R{\"distance\"}min=? [ F end ];\n")
                                                  .string());
  EXPECT_EQ(file.properties, (std::vector<std::string>{"Pmax=? [ F \"arrived\" ]", "R{\"distance\"}min=? [ F end ]"}));
  ASSERT_EQ(file.labels.size(), 1u);
  EXPECT_EQ(file.labels[0].first, "arrived");
  EXPECT_EQ(file.labels[0].second, "end & s=final");
  EXPECT_EQ(file.constants, (PropertyConstants{{"final", 24}}));
  EXPECT_EQ(file.undefined_constants, (std::vector<std::string>{"start"}));
  // The label, defined on the York model's .sta, is PRISM's own "goal" (end & s=final), and checks to
  // PRISM -exact's 98023046875/99837566668.
  Model m = read_tra_lab(york("tra"), york("lab"), york("sta"));
  define_labels(m, file, file.constants);
  ASSERT_NE(m.label("arrived"), nullptr);
  EXPECT_TRUE(*m.label("arrived") == *m.label("goal"));
  Solver solver;
  EXPECT_NEAR(check(m, parse_property(file.properties[0]), {}, solver).value, 98023046875.0 / 99837566668.0, 1e-12);
}

TEST(PropertiesFile, EachKindOfErrorNamesTheLine) {
  TempDir dir;
  auto props_error = [&](const std::string& text, const std::string& where, const std::string& what) {
    expect_error([&] { (void)read_properties(dir.write("b.props", text).string()); }, where, what);
  };
  props_error("Pmax=? [ F \"a\" ];\nconst double p = 0.5;\n", "b.props:2:", "only integer constants are supported");
  props_error("const int 2x = 1;\n", "b.props:1:", "expected a constant's name");
  props_error("const int k = 1;\nconst int k;\n", "b.props:2:", "constant 'k' is declared twice");
  props_error("const int k = one;\n", "b.props:1:", "must be an integer, found 'one'");
  props_error("label goal = x=1;\n", "b.props:1:", "expected label \"name\" = formula");
  props_error("label \"goal\" x=1;\n", "b.props:1:", "expected label \"name\" = formula");
  expect_error([&] { (void)read_properties((dir.path() / "none.props").string()); }, "none.props", "cannot open");
  // Labels that cannot be defined say which.
  Model m = read_tra_lab(york("tra"), york("lab"), york("sta"));
  PropertiesFile init;
  init.labels = {{"init", "s=8"}};
  expect_error([&] { define_labels(m, init, {}); }, "label \"init\"", "built in");
  PropertiesFile unknown;
  unknown.labels = {{"far", "s=final"}};
  expect_error([&] { define_labels(m, unknown, {}); }, "label \"far\"", "unknown variable or constant 'final'");
}

TEST(Property, ParsesTheSupportedForms) {
  const Property a = parse_property("Pmax=? [ F \"goal\" ]");
  EXPECT_EQ(a.kind, Property::Kind::kProbability);
  EXPECT_EQ(a.objective, Objective::kMaximize);
  EXPECT_FALSE(a.left.has_value());
  const Property b = parse_property("Pmin=? [ !\"collision\" U (\"done\" & !\"deadlock\") ];");
  EXPECT_EQ(b.objective, Objective::kMinimize);
  ASSERT_TRUE(b.left.has_value());
  EXPECT_EQ(b.left->kind, StateFormula::Kind::kNot);
  EXPECT_EQ(b.target.kind, StateFormula::Kind::kAnd);
  const Property c = parse_property("R{\"time\"}min=? [ F \"all_delivered\" ]");
  EXPECT_EQ(c.kind, Property::Kind::kReward);
  EXPECT_EQ(c.reward_name, "time");
  EXPECT_FALSE(parse_property("P=? [ F true ]").objective.has_value());
  EXPECT_EQ(parse_property("Pmax=? [ F<=12 \"goal\" ]").step_bound, std::optional<std::uint64_t>(12));
  EXPECT_EQ(parse_property("Pmin=? [ \"a\" U<=3 \"b\" ]").step_bound, std::optional<std::uint64_t>(3));
}

TEST(Property, RejectsWhatItCannotCheck) {
  EXPECT_THROW((void)parse_property("Pmax=? [ G \"safe\" ]"), std::invalid_argument);
  EXPECT_THROW((void)parse_property("Pmax=? [ F \"goal\" ] extra"), std::invalid_argument);
  EXPECT_THROW((void)parse_property("R{\"r\"}max=? [ \"a\" U \"b\" ]"), std::invalid_argument);
  EXPECT_THROW((void)parse_property("Pmax=? [ F<= \"goal\" ]"), std::invalid_argument);
  // A step count past 2^64 - 1 is a parse error naming it (it used to escape as std::out_of_range).
  try {
    (void)parse_property("Pmax=? [ F<=18446744073709551616 \"goal\" ]");
    ADD_FAILURE() << "a step count of 2^64 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("column 13: the step count after '<=' is too large"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(parse_property("Pmax=? [ F<=18446744073709551615 \"goal\" ]").step_bound, 18446744073709551615u);
  // Control bytes in the text are spelled out in the message, which a NUL used to cut short.
  try {
    constexpr char kText[] = "Pmax=? [ F \"goal\"\n\0 ]";
    (void)parse_property(std::string(kText, sizeof kText - 1));
    ADD_FAILURE() << "text after the property was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'Pmax=? [ F \"goal\"\\n\\x00 ]', at column 19"), std::string::npos)
        << e.what();
  }
  TempDir dir;
  const Model m = read_tra_lab(dir.write("m.tra", kTra), dir.write("m.lab", kLab));
  Solver solver;
  expect_error([&] { (void)check(m, parse_property("P=? [ F \"goal\" ]"), {}, solver); }, "P=?", "needs a DTMC");
  expect_error([&] { (void)check(m, parse_property("Pmax=? [ F \"nope\" ]"), {}, solver); }, "unknown label \"nope\"",
               "\"goal\"");
  // An unquoted name is a variable (or a constant); a label's name unquoted says how to write it.
  expect_error([&] { (void)check(m, parse_property("Pmax=? [ F goal ]"), {}, solver); },
               "'goal' is a label of the model", "write it quoted, \"goal\"");
  expect_error([&] { (void)check(m, parse_property("R{\"x\"}min=? [ F \"goal\" ]"), {}, solver); },
               "no reward structure", "x");
}

TEST(Property, RefusesNegativeRewards) {
  // s0 may loop on itself with reward -1 (choice 0) or move to the goal (choice 1). Looping k times and
  // leaving reaches the goal with probability 1 and reward -k, so Rmin is -infinity: no finite answer is
  // right. The engine used to answer 0, "exact".
  TempDir dir;
  const fs::path tra = dir.write("n.tra", "2 3 3\n0 0 0 1\n0 1 1 1\n1 0 1 1\n");
  const fs::path lab = dir.write("n.lab", "0=\"init\" 1=\"goal\"\n0: 0\n1: 1\n");
  PrismExplicitFiles files;
  files.tra = tra;
  files.lab = lab;
  files.trew.push_back(dir.write("n.trew", "# Reward structure \"cost\"\n2 3 1\n0 0 0 -1\n"));
  const Model m = read_prism_explicit(files);
  Solver solver;
  for (const char* p : {"R{\"cost\"}min=? [ F \"goal\" ]", "R{\"cost\"}max=? [ F \"goal\" ]"}) {
    expect_error([&] { (void)check(m, parse_property(p), {}, solver); }, "reward structure \"cost\"",
                 "negative reward, -1 on choice 0 of state 0");
  }
}

TEST(Property, UsesVariablesOnlyWithAVariableOrAComparison) {
  EXPECT_FALSE(uses_variables(parse_property("Pmax=? [ F \"goal\" ]")));
  EXPECT_FALSE(uses_variables(parse_property("Pmin=? [ !\"a\" U (\"b\" | true) ]")));
  EXPECT_FALSE(uses_variables(parse_property("R{\"r\"}min=? [ F !(\"a\" & false) ]")));
  EXPECT_TRUE(uses_variables(parse_property("Pmax=? [ F (end & s=final) ]", {{"final", 24}})));
  EXPECT_TRUE(uses_variables(parse_property("Pmax=? [ end U \"goal\" ]")));  // a boolean variable on the left
  EXPECT_TRUE(uses_variables(parse_property("P=? [ F<=3 !(\"a\" | x>=2) ]")));
  EXPECT_TRUE(uses_variables(parse_state_formula("\"a\" & (y=1)")));
}

TEST(Property, AddConstantsReadsAListAndRefusesANameTwice) {
  PropertyConstants c{{"start", 8}};
  add_constants("final=24,k=-3", c);
  EXPECT_EQ(c, (PropertyConstants{{"final", 24}, {"k", -3}, {"start", 8}}));
  EXPECT_THROW(add_constants("start=9", c), std::invalid_argument);
  EXPECT_THROW(add_constants("a=1,a=2", c), std::invalid_argument);
  EXPECT_THROW(add_constants("x=1,", c), std::invalid_argument);  // an empty entry
}

namespace {

// A DTMC .tra of `states` states, two transitions each with ten random digits, which compresses to more than
// the 1 MiB from which a second thread inflates a .gz file (ExplicitReadOptions::inflate_ahead).
std::string large_tra(std::uint32_t states) {
  std::string text = "# Transitions (DTMC)\n" + std::to_string(states) + " " + std::to_string(2 * states) + "\n";
  std::uint64_t lcg = 12345;
  for (std::uint32_t s = 0; s < states; ++s) {
    lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
    const std::uint64_t digits = 1 + (lcg >> 20) % 9999999998ull;  // p in (0, 1), ten decimals, and 1 - p too
    char p[16], q[16];
    std::snprintf(p, sizeof p, "0.%010llu", static_cast<unsigned long long>(digits));
    std::snprintf(q, sizeof q, "0.%010llu", static_cast<unsigned long long>(10000000000ull - digits));
    const std::uint32_t t = static_cast<std::uint32_t>((lcg >> 33) % states);
    text += std::to_string(s) + " " + std::to_string(t) + " " + p + "\n";
    text += std::to_string(s) + " " + std::to_string((s + 1) % states) + " " + q + "\n";
  }
  return text;
}

Model read_tra_only(const fs::path& tra, bool inflate_ahead) {
  PrismExplicitFiles files;
  files.tra = tra;
  return read_prism_explicit(files, ExplicitReadOptions{inflate_ahead});
}

std::string read_error(const fs::path& tra, bool inflate_ahead) {
  try {
    (void)read_tra_only(tra, inflate_ahead);
  } catch (const ModelError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(PrismExplicit, InflatingAheadReadsTheSameModelAsOneThread) {
  TempDir dir;
  const fs::path tra = dir.write_gz("large.tra.gz", large_tra(60000));
  ASSERT_GE(fs::file_size(tra), std::uintmax_t{1} << 20) << "too small to be inflated on a second thread";
  const Model ahead = read_tra_only(tra, true);
  const Model alone = read_tra_only(tra, false);
  ASSERT_EQ(ahead.state_count(), 60000u);
  ASSERT_EQ(ahead.transition_count(), 120000u);
  EXPECT_TRUE(
      std::equal(ahead.columns().begin(), ahead.columns().end(), alone.columns().begin(), alone.columns().end()));
  EXPECT_TRUE(std::equal(ahead.values().begin(), ahead.values().end(), alone.values().begin(), alone.values().end()));
  EXPECT_TRUE(std::equal(ahead.row_start().begin(), ahead.row_start().end(), alone.row_start().begin(),
                         alone.row_start().end()));
  EXPECT_EQ(ahead.values()[0] + ahead.values()[1], 1.0);  // p and 1 - p, as written
}

TEST(PrismExplicit, InflatingAheadReportsWhatOneThreadReports) {
  TempDir dir;
  const std::string text = large_tra(60000);
  // An error on the third line: the reader stops while the second thread is still inflating.
  std::string early = text;
  early.insert(early.find('\n', early.find('\n') + 1) + 1, "0 x 1\n");
  const fs::path bad_line = dir.write_gz("early.tra.gz", early);
  EXPECT_EQ(read_error(bad_line, true), read_error(bad_line, false));
  EXPECT_NE(read_error(bad_line, true).find("early.tra.gz:3: "), std::string::npos) << read_error(bad_line, true);
  // Cut off half-way: zlib's "unexpected end of file" ends the text at the same byte on either path.
  const fs::path whole = dir.write_gz("whole.tra.gz", text);
  std::string bytes = carepath::test::read_text(whole);  // (read back to check the test's own file)
  ASSERT_EQ(bytes, text);
  std::ifstream in(whole, std::ios::binary);
  std::string compressed((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const fs::path cut = dir.write("cut.tra.gz", compressed.substr(0, compressed.size() / 2));
  EXPECT_EQ(read_error(cut, true), read_error(cut, false));
  EXPECT_NE(read_error(cut, true).find("cut.tra.gz:"), std::string::npos) << read_error(cut, true);
  // Corrupted in the middle: an error naming the file on either path (a parse error where the garbled text
  // fails first, else zlib's; the line it is reported at is where the last whole block of inflated text
  // ended, which the two paths need not share).
  std::string corrupt = compressed;
  for (std::size_t i = corrupt.size() / 2; i < corrupt.size() / 2 + 64; ++i)
    corrupt[i] = static_cast<char>(corrupt[i] ^ 0x5a);
  const fs::path broken = dir.write("broken.tra.gz", corrupt);
  for (const bool ahead : {true, false}) EXPECT_NE(read_error(broken, ahead).find("broken.tra.gz:"), std::string::npos);
  // A wrong checksum in the gzip trailer: zlib's error at the end, on either path (at a line near the end:
  // zlib drops the text of the read that finds the error, whose size differs).
  std::string wrong_sum = compressed;
  wrong_sum[wrong_sum.size() - 8] = static_cast<char>(wrong_sum[wrong_sum.size() - 8] ^ 1);
  const fs::path checked = dir.write("checked.tra.gz", wrong_sum);
  for (const bool ahead : {true, false}) {
    const std::string e = read_error(checked, ahead);
    EXPECT_NE(e.find("checked.tra.gz:"), std::string::npos) << e;
    EXPECT_NE(e.find("read error: "), std::string::npos) << e;
    EXPECT_NE(e.find("incorrect data check"), std::string::npos) << e;
  }
}

TEST(PrismExplicit, InflatingAheadReadsDrnAsOneThreadDoes) {
  TempDir dir;
  const Model model = read_tra_only(dir.write_gz("large.tra.gz", large_tra(60000)), false);
  std::ostringstream drn;
  write_drn(drn, model);
  const fs::path path = dir.write_gz("large.drn.gz", drn.str());
  ASSERT_GE(fs::file_size(path), std::uintmax_t{1} << 20) << "too small to be inflated on a second thread";
  const Model ahead = read_drn(path, ExplicitReadOptions{true});
  const Model alone = read_drn(path, ExplicitReadOptions{false});
  ASSERT_EQ(ahead.transition_count(), model.transition_count());
  EXPECT_TRUE(
      std::equal(ahead.columns().begin(), ahead.columns().end(), alone.columns().begin(), alone.columns().end()));
  EXPECT_TRUE(std::equal(ahead.values().begin(), ahead.values().end(), alone.values().begin(), alone.values().end()));
  EXPECT_TRUE(std::equal(ahead.values().begin(), ahead.values().end(), model.values().begin(), model.values().end()));
}

TEST(PrismExplicit, ReadOptionsForAThreadCount) {
  EXPECT_FALSE(ExplicitReadOptions::for_threads(1).inflate_ahead);
  EXPECT_TRUE(ExplicitReadOptions::for_threads(2).inflate_ahead);
  EXPECT_EQ(ExplicitReadOptions::for_threads(0).inflate_ahead, std::thread::hardware_concurrency() > 1);
  EXPECT_TRUE(ExplicitReadOptions{}.inflate_ahead);  // the library's default
}
