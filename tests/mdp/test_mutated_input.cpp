// Mutated input: valid PRISM explicit files, DRN files and properties, corrupted at random (fixed seeds),
// must load or be refused with ModelError / std::invalid_argument — never another exception, a crash
// (the ASan build runs this too) or a value that is not a probability.
#include <carepath/mdp/explicit_io.hpp>
#include <carepath/mdp/prism_language.hpp>
#include <carepath/mdp/prism_properties.hpp>
#include <carepath/mdp/property.hpp>
#include <carepath/mdp/solver.hpp>

#include "../common/temp_dir.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <span>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using namespace carepath::mdp;

const fs::path kYorkExplicit = fs::path(CAREPATH_SOURCE_DIR) / "tests/data/york/explicit";
const fs::path kBenchmarks = fs::path(CAREPATH_SOURCE_DIR) / "tests/data/benchmarks";

void spit(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// "m2.srew": a reward file's name in the round's folder (appended: GCC 12 warns falsely of overlapping
// copies in chained operator+ here).
std::string fmt_name(std::size_t k, const char* extension) {
  std::string name = "m";
  name.append(std::to_string(k));
  name.append(extension);
  return name;
}

// Fragments that explicit files and properties are made of, and ones that break them at the edges:
// numbers past 32 and 64 bits, non-finite spellings, the DRN keywords, separators.
constexpr std::array<const char*, 30> kFragments = {
    "0",     "1",      "-1",         "2",          "1e308",
    "nan",   "inf",    "-0",         "0.5",        " ",
    "\n",    "\t",     "4294967295", "4294967296", "99999999999999999999",
    "#",     "\"",     "@model",     "@type: MDP", "@nr_states",
    "state", "action", ":",          "init",       "0=",
    "a",     "\r",     "1.5",        "e",          "."};

// One to four edits: delete a run, insert a fragment, overwrite a byte, truncate, duplicate a piece
// elsewhere, change a digit.
std::string mutate(std::string s, std::mt19937_64& rng, std::span<const char* const> fragments = kFragments) {
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int k = 0; k < edits; ++k) {
    const std::size_t pos = rng() % (s.size() + 1);
    switch (rng() % 6) {
      case 0:
        if (pos < s.size()) s.erase(pos, 1 + rng() % 8);
        break;
      case 1:
        s.insert(pos, fragments[rng() % fragments.size()]);
        break;
      case 2:
        if (pos < s.size()) s[pos] = static_cast<char>(rng() % 256);
        break;
      case 3:
        s.resize(pos);
        break;
      case 4: {
        const std::size_t from = rng() % (s.size() + 1);
        if (from >= s.size()) break;
        // Built by appending (GCC 12 warns falsely of overlapping copies for an insert of s's own piece).
        std::string out(s, 0, pos);
        out.append(s, from, rng() % 40);
        out.append(s, pos);
        s = std::move(out);
        break;
      }
      default:
        if (pos < s.size() && s[pos] >= '0' && s[pos] <= '9') s[pos] = static_cast<char>('0' + rng() % 10);
        break;
    }
  }
  return s;
}

using carepath::test::TempDir;

// Whatever loads must check without surprises: probabilities in [0, 1] with lower <= upper, rewards
// >= 0 or Infinity, and only the errors check() documents.
void check_what_loaded(const Model& m, Solver& solver, const std::string& context) {
  const char* properties[] = {"Pmax=? [ F \"goal\" ]",   "Pmin=? [ F \"goal\" ]", "Pmax=? [ !\"goal\" U \"init\" ]",
                              "Rmin=? [ F \"goal\" ]",   "Rmax=? [ F \"goal\" ]", "Pmax=? [ F<=5 \"goal\" ]",
                              "Pmax=? [ F (end & s>3) ]"};
  for (const char* text : properties) {
    for (const bool sound : {false, true}) {
      SolverOptions options;
      options.sound = sound;
      options.max_iterations = 5000;
      Result r;
      try {
        check(m, parse_property(text), options, solver, r);
      } catch (const ModelError&) {
        continue;  // e.g. no "goal" label, no reward structure, a negative reward
      }
      const bool reward = text[0] == 'R';
      EXPECT_FALSE(std::isnan(r.value)) << context << " " << text;
      EXPECT_LE(r.lower, r.upper) << context << " " << text;
      if (reward) {
        EXPECT_GE(r.lower, 0.0) << context << " " << text;
      } else {
        EXPECT_GE(r.lower, 0.0) << context << " " << text;
        EXPECT_LE(r.upper, 1.0 + 1e-9) << context << " " << text;
      }
    }
  }
}

TEST(MutatedInput, PrismExplicitFilesLoadOrAreRefusedWithModelError) {
  // Ten small York models (.tra, .lab, .srew, .trew, .sta) and two small PRISM case studies; each round
  // corrupts one of a model's files.
  std::vector<fs::path> york;
  for (const auto& e : fs::directory_iterator(kYorkExplicit)) {
    if (e.path().extension() == ".tra") york.push_back(e.path());
  }
  std::sort(york.begin(), york.end());
  ASSERT_GE(york.size(), 10u) << kYorkExplicit;
  std::vector<PrismExplicitFiles> sources;
  for (std::size_t i = 0; i < 10; ++i) {
    const fs::path& tra = york[i];
    sources.push_back({tra,
                       fs::path(tra).replace_extension(".lab"),
                       {fs::path(tra).replace_extension(".srew")},
                       {fs::path(tra).replace_extension(".trew")},
                       fs::path(tra).replace_extension(".sta")});
  }
  for (const char* name : {"leader_sync3_2", "csma2_2"}) sources.push_back(find_prism_export(kBenchmarks / name));
  TempDir dir;
  std::mt19937_64 rng(20261217);
  Solver solver;
  int loaded = 0, refused = 0;
  for (int round = 0; round < 1500; ++round) {
    const PrismExplicitFiles& source = sources[rng() % sources.size()];
    std::vector<fs::path> from = {source.tra, source.lab}, to = {dir.path() / "m.tra", dir.path() / "m.lab"};
    PrismExplicitFiles files{to[0], to[1], {}, {}};
    for (const fs::path& f : source.srew) {
      from.push_back(f);
      to.push_back(dir.path() / fmt_name(to.size(), ".srew"));
      files.srew.push_back(to.back());
    }
    for (const fs::path& f : source.trew) {
      from.push_back(f);
      to.push_back(dir.path() / fmt_name(to.size(), ".trew"));
      files.trew.push_back(to.back());
    }
    if (!source.sta.empty()) {
      from.push_back(source.sta);
      to.push_back(dir.path() / "m.sta");
      files.sta = to.back();
    }
    const std::size_t corrupt = rng() % from.size();
    for (std::size_t k = 0; k < from.size(); ++k) {
      ASSERT_TRUE(fs::exists(from[k])) << from[k];
      spit(to[k], k == corrupt ? mutate(carepath::test::read_text(from[k]), rng) : carepath::test::read_text(from[k]));
    }
    try {
      const Model m = read_prism_explicit(files);
      ++loaded;
      check_what_loaded(m, solver, source.tra.filename().string() + " round " + std::to_string(round));
    } catch (const ModelError& e) {
      ++refused;
      // Every refusal names a file of the round (and, past opening it, a line).
      EXPECT_NE(std::string(e.what()).find(dir.path().string()), std::string::npos) << e.what();
    }
  }
  // The mutations must exercise both outcomes, or the test proves nothing.
  EXPECT_GT(loaded, 100);
  EXPECT_GT(refused, 500);
}

TEST(MutatedInput, DrnFilesLoadOrAreRefusedWithModelError) {
  // DRN texts written by the engine from the small case studies (an MDP and DTMCs), then corrupted.
  std::vector<std::string> drns;
  for (const char* name : {"leader_sync3_2", "consensus_coin2_K4", "brp_N16_MAX2"}) {
    std::ostringstream out;
    write_drn(out, read_prism_explicit(find_prism_export(kBenchmarks / name)));
    drns.push_back(out.str());
  }
  TempDir dir;
  const fs::path file = dir.path() / "m.drn";
  std::mt19937_64 rng(17122026);
  Solver solver;
  int loaded = 0, refused = 0;
  for (int round = 0; round < 600; ++round) {
    spit(file, mutate(drns[rng() % drns.size()], rng));
    try {
      const Model m = read_drn(file);
      ++loaded;
      check_what_loaded(m, solver, "drn round " + std::to_string(round));
    } catch (const ModelError& e) {
      ++refused;
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    }
  }
  EXPECT_GT(loaded, 30);
  EXPECT_GT(refused, 200);
}

TEST(MutatedInput, PropertiesParseOrAreRefusedWithInvalidArgument) {
  const char* seeds[] = {"Pmax=? [F \"goal\"]",
                         "Pmin=? [ !\"a\" U \"b\" ]",
                         "P=? [F<=10 \"x\"]",
                         "R{\"time\"}min=? [F \"end\" & \"s\"]",
                         "Rmax=? [ F !(\"a\" | \"b\") ]",
                         "R=? [F true]",
                         "Pmin=? [F<=0 false]",
                         "Pmax=? [ \"a\" U<=3 (\"b\" | !\"c\") ]",
                         "Pmax=? [ F (end & s=final) ]",
                         "P=? [ F !(coin1=coin2) & x<=-3 | y!=k ]"};
  std::mt19937_64 rng(2022);
  int parsed = 0, refused = 0;
  for (int round = 0; round < 100000; ++round) {
    const std::string text = mutate(seeds[rng() % std::size(seeds)], rng);
    try {
      (void)parse_property(text, {{"final", 8}});
      ++parsed;
    } catch (const std::invalid_argument& e) {
      ++refused;
      EXPECT_NE(std::string(e.what()).find("at column"), std::string::npos) << e.what();
    }
  }
  EXPECT_GT(parsed, 1000);
  EXPECT_GT(refused, 10000);
}

}  // namespace

// PRISM-language text: the York models and the in-repo case-study sources, mutated with the language's own
// tokens as well as bytes. Each mutant builds (then its properties check or are refused with a reason) or
// fails with "file:line:column: problem"; a state limit, a constant left without a value and a model whose
// states cannot be numbered in 32 bits fail with the file's name. Never a crash, a hang or another exception.
constexpr std::array<const char*, 40> kPrismFragments = {
    "0",         "1",       "-1",       "2147483647", "2147483648", "1e308",   "0.5",    " ",  "\n",     "(",
    ")",         "[",       "]",        "..",         ";",          ":",       "'",      "->", "+",      "&",
    "|",         "!",       "=",        "<=",         "?",          "/",       "*",      "x",  "module", "endmodule",
    "const int", "formula", "label \"", "rewards",    "init",       "endinit", "system", "||", "max(",   "pow("};

TEST(MutatedInput, PrismLanguageBuildsOrFailsWithFileLineAndColumn) {
  std::vector<std::pair<fs::path, std::string>> sources;  // model, its constants
  for (const auto& e : fs::directory_iterator(fs::path(CAREPATH_SOURCE_DIR) / "tests/data/york/models"))
    sources.emplace_back(e.path(), "");
  std::sort(sources.begin(), sources.end());
  sources.resize(12);
  sources.emplace_back(kBenchmarks / "leader_sync3_2/leader_sync3_2.pm", "");
  sources.emplace_back(kBenchmarks / "csma2_2/csma2_2.nm", "");
  sources.emplace_back(kBenchmarks / "brp_N16_MAX2/brp_N16_MAX2.pm", "N=16,MAX=2");
  sources.emplace_back(kBenchmarks / "consensus_coin2_K4/consensus_coin2_K4.nm", "K=4");
  // "m.prism:LINE:COLUMN: problem" (no std::regex: GCC 12 warns falsely inside it in the sanitizer build).
  auto placed = [](const std::string& what) {
    std::size_t i = std::string("m.prism:").size();
    if (what.rfind("m.prism:", 0) != 0) return false;
    for (int field = 0; field < 2; ++field) {
      const std::size_t digits = i;
      while (i < what.size() && what[i] >= '0' && what[i] <= '9') ++i;
      if (i == digits || i >= what.size() || what[i] != ':') return false;
      ++i;
    }
    return what.size() > i + 1 && what[i] == ' ';
  };
  // The file named: "m.prism: ..." or "constant N (int) of m.prism has no value ...".
  auto named = [](const std::string& what) {
    return what.rfind("m.prism", 0) == 0 || what.find(" of m.prism ") != std::string::npos;
  };
  std::mt19937_64 rng(std::getenv("CAREPATH_MUTATION_SEED") ? std::stoull(std::getenv("CAREPATH_MUTATION_SEED"))
                                                            : 20261218);
  std::size_t built = 0, refused = 0;
  Solver solver;
  for (int round = 0; round < 4000; ++round) {
    const auto& [path, constants] = sources[static_cast<std::size_t>(round) % sources.size()];
    const std::string text = mutate(carepath::test::read_text(path), rng, kPrismFragments);
    const std::string context = path.filename().string() + " round " + std::to_string(round);
    try {
      const auto source = prism::ModelSource::parse(text, "m.prism");
      auto settings = prism::expand_constant_settings(prism::parse_constant_settings(constants),
                                                      source.undefined_constants(), true);
      prism::BuildOptions options;
      options.threads = 1;
      options.max_states = 200'000;
      const auto model = prism::build(source, settings.front(), options);
      ++built;
      EXPECT_EQ(model.model.state_count(), model.statistics.states) << context;
      const bool chain = source.type() != ModelType::kMdp;
      const auto props =
          prism::PropertySource::parse(chain ? "P=? [ F \"deadlock\" ]; P=? [ !\"deadlock\" U<=4 \"init\" ];"
                                             : "Pmax=? [ F \"deadlock\" ]; Pmin=? [ !\"deadlock\" U<=4 \"init\" ];",
                                       source, "m.props");
      for (std::size_t i = 0; i < props.size(); ++i) {
        SolverOptions o;
        o.max_iterations = 5000;
        const Result r = check(model.model, props.instantiate(i, model, settings.front()), o, solver);
        EXPECT_GE(r.lower, 0.0) << context;
        EXPECT_LE(r.upper, 1.0 + 1e-9) << context;
      }
    } catch (const prism::LanguageError& e) {
      ++refused;
      EXPECT_TRUE(placed(e.what())) << context << ": " << e.what();
      EXPECT_GT(e.line(), 0u) << context << ": " << e.what();
    } catch (const ModelError& e) {  // the state limit, 32-bit numbering
      ++refused;
      EXPECT_TRUE(named(e.what())) << context << ": " << e.what();
    } catch (const std::invalid_argument& e) {  // a constant left without a value (or never declared)
      ++refused;
      EXPECT_TRUE(named(e.what()) || std::string(e.what()).find("constant") != std::string::npos)
          << context << ": " << e.what();
    }
  }
  EXPECT_GT(built, 50u);
  EXPECT_GT(refused, 300u);
}

// PRISM's regression suite's properties files (the in-repo copy), mutated: each parses and checks, or fails
// with file:line:column (or names its constant); never a crash, never a value outside [0, 1] for P=?.
constexpr std::array<const char*, 36> kPropertyFragments = {
    "P",  "R",    "S",        "filter(", "min", "max", "=?", ">=", "<",     "[",     "]",   "(",
    ")",  "{",    "}",        "F",       "G",   "X",   "U",  "W",  "<=",    "[0,1]", "C",   "I=",
    "\"", "init", "deadlock", ";",       ",",   "&",   "|",  "!",  "1e308", "-1",    "0.5", "\n"};

TEST(MutatedInput, PrismPropertiesCheckOrFailWithFileLineAndColumn) {
  const fs::path root = fs::path(CAREPATH_SOURCE_DIR) / "tests/data/prism-tests";
  std::vector<std::pair<fs::path, fs::path>> cases;  // model, properties
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file() || name.size() < 7 || name.substr(name.size() - 6) != ".props") continue;
    for (const auto& m : fs::directory_iterator(e.path().parent_path())) {
      const std::string model = m.path().filename().string();
      if (m.is_regular_file() && name.rfind(model, 0) == 0 && model.find(".props") == std::string::npos &&
          model.find(".args") == std::string::npos && model != name)
        cases.emplace_back(m.path(), e.path());
    }
  }
  std::sort(cases.begin(), cases.end());
  ASSERT_GE(cases.size(), 10u);
  auto placed = [](const std::string& what) {
    if (what.rfind("m.props:", 0) != 0) return false;
    std::size_t i = std::string("m.props:").size();
    for (int field = 0; field < 2; ++field) {
      const std::size_t digits = i;
      while (i < what.size() && what[i] >= '0' && what[i] <= '9') ++i;
      if (i == digits || i >= what.size() || what[i] != ':') return false;
      ++i;
    }
    return true;
  };
  std::mt19937_64 rng(20261218);
  std::size_t checked = 0, refused = 0;
  Solver solver;
  for (int round = 0; round < 600; ++round) {
    const auto& [model_path, props_path] = cases[static_cast<std::size_t>(round) % cases.size()];
    const std::string context = props_path.filename().string() + " round " + std::to_string(round);
    try {
      const auto source = prism::ModelSource::read(model_path);
      // Models with open constants are left out of the mutation (their .args give them).
      if (!source.undefined_constants().empty()) continue;
      const auto built = prism::build(source, {});
      const auto props = prism::PropertySource::parse(
          mutate(carepath::test::read_text(props_path), rng, kPropertyFragments), source, "m.props");
      for (std::size_t i = 0; i < props.size(); ++i) {
        try {
          SolverOptions o;
          o.max_iterations = 5000;
          const auto r = props.check(i, built, {}, o, solver);
          ++checked;
          if (r.value.type == prism::ValueType::kDouble && props.text(i).rfind("P=?", 0) == 0 && !r.range) {
            EXPECT_GE(r.value.real, -1e-12) << context << ": " << props.text(i);
            EXPECT_LE(r.value.real, 1.0 + 1e-9) << context << ": " << props.text(i);
          }
        } catch (const prism::LanguageError& e) {
          ++refused;
          EXPECT_TRUE(placed(e.what())) << context << ": " << e.what();
        } catch (const std::invalid_argument& e) {  // a constant without a value, an empty time interval
          ++refused;
          EXPECT_FALSE(std::string(e.what()).empty()) << context;
        } catch (const ModelError& e) {
          ++refused;
          EXPECT_FALSE(std::string(e.what()).empty()) << context;
        }
      }
    } catch (const prism::LanguageError& e) {
      ++refused;
      EXPECT_TRUE(placed(e.what())) << context << ": " << e.what();
    }
  }
  EXPECT_GT(checked, 300u);
  EXPECT_GT(refused, 50u);
}
