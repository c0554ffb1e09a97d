// The PRISM-language front end over the corpora: the York models (values from real PRISM -exact), the case
// studies' sources (counts, exported files and values against PRISM's own explicit export of the same model)
// and PRISM's regression suite (every model builds or is refused with a reason; PRISM's sizes where it built).
#include <carepath/mdp/explicit_io.hpp>
#include <carepath/mdp/prism_language.hpp>
#include <carepath/mdp/prism_properties.hpp>
#include <carepath/mdp/property.hpp>

#include "../common/csv.hpp"
#include "../common/temp_dir.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

using namespace carepath::mdp;
namespace fs = std::filesystem;

namespace {

const fs::path kSource = CAREPATH_SOURCE_DIR;
const fs::path kShared = CAREPATH_SHARED_DIR;

prism::ConstantValues constants_of(const prism::ModelSource& source, const std::string& text) {
  const auto settings = prism::parse_constant_settings(text);
  const auto all = prism::expand_constant_settings(settings, source.undefined_constants(), /*allow_extra=*/true);
  if (all.size() != 1)
    throw std::runtime_error("constants '" + text + "' give " + std::to_string(all.size()) + " settings");
  return all.front();
}

prism::BuildOptions one_thread() {
  prism::BuildOptions o;
  o.threads = 1;
  return o;
}

}  // namespace

// ---- York: the seed framework's Model_N.prism shape ----------------------------------------------------

TEST(PrismYorkCorpus, EveryModelThroughTheFrontEndMatchesPrismExact) {
  const fs::path york = kSource / "tests/data/york";
  const auto rows = carepath::test::read_csv((york / "results.csv").string());
  ASSERT_EQ(rows.size(), 230u);
  std::map<std::string, std::vector<const carepath::test::CsvRow*>> by_model;
  for (const auto& row : rows) by_model[row.at("model_file")].push_back(&row);
  ASSERT_EQ(by_model.size(), 46u);
  Solver solver;
  std::size_t checked = 0;
  for (const auto& [file, model_rows] : by_model) {
    SCOPED_TRACE(file);
    const auto source = prism::ModelSource::read(york / "models" / file);
    EXPECT_EQ(source.type(), ModelType::kMdp);
    const auto built = prism::build(source, {}, one_thread());
    EXPECT_EQ(built.statistics.states, std::stoul(model_rows.front()->at("states")));
    EXPECT_EQ(built.statistics.transitions, std::stoul(model_rows.front()->at("transitions")));
    EXPECT_EQ(built.statistics.choices, std::stoul(model_rows.front()->at("choices")));
    const auto props = prism::PropertySource::read(york / "york.props", source);
    for (const auto* row : model_rows) {
      const std::ptrdiff_t k = [&] {
        for (std::size_t i = 0; i < props.size(); ++i) {
          if (carepath::test::without_blanks(props.text(i)) == carepath::test::without_blanks(row->at("property")))
            return static_cast<std::ptrdiff_t>(i);
        }
        return std::ptrdiff_t{-1};
      }();
      ASSERT_GE(k, 0) << row->at("property") << " is not in york.props";
      const Result r = check(built.model, props.instantiate(static_cast<std::size_t>(k), built, {}), {}, solver);
      // The property language's own path (PropertySource::check, what carepath check and carepath test run).
      const prism::PropertyResult full = props.check(static_cast<std::size_t>(k), built, {}, {}, solver);
      const double expected = carepath::test::parse_value(row->at("value_precise"));
      if (std::isinf(expected)) {
        EXPECT_TRUE(std::isinf(r.value)) << row->at("property");
        EXPECT_TRUE(std::isinf(full.value.real)) << row->at("property");
      } else {
        EXPECT_NEAR(r.value, expected, 1e-12 * std::max(1.0, std::abs(expected))) << row->at("property");
        EXPECT_NEAR(full.value.real, expected, 1e-12 * std::max(1.0, std::abs(expected))) << row->at("property");
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 230u);
}

// ---- Case studies: the sources of PRISM's explicit exports -----------------------------------------------

namespace {

struct Benchmark {
  std::string name;
  fs::path dir;
  fs::path source;
  std::string constants;
  std::size_t states = 0, transitions = 0, choices = 0;
  std::vector<std::string> properties;
  std::vector<std::string> precise;  ///< value_precise: PRISM -exact's value (or interval iteration at 1e-12)
};

// In-repo copies first; then the shared corpus up to kMaxStates (all of it with CAREPATH_LARGE_CORPUS=1).
std::vector<Benchmark> benchmarks() {
  const bool large = std::getenv("CAREPATH_LARGE_CORPUS") != nullptr;
  const std::size_t max_states = large ? SIZE_MAX : 100'000;
  std::vector<Benchmark> out;
  std::set<std::string> seen;
  for (const fs::path& root : {kSource / "tests/data/benchmarks", kShared / "reference/benchmarks"}) {
    if (!fs::exists(root / "results.csv")) continue;
    std::map<std::string, Benchmark> found;
    for (const auto& row : carepath::test::read_csv((root / "results.csv").string())) {
      const std::string& name = row.at("benchmark");
      if (seen.count(name) != 0 || std::stoul(row.at("states")) > max_states) continue;
      Benchmark& b = found[name];
      if (b.name.empty()) {
        b.name = name;
        b.dir = root / name;
        for (const char* ext : {".nm", ".pm", ".sm"}) {
          if (fs::exists(b.dir / (name + ext))) b.source = b.dir / (name + ext);
        }
        b.constants = row.at("constants");
        b.states = std::stoul(row.at("states"));
        b.transitions = std::stoul(row.at("transitions"));
        b.choices = row.at("type") == "DTMC" ? b.states : std::stoul(row.at("choices"));
      }
      b.properties.push_back(row.at("property"));
      b.precise.push_back(row.at("value_precise"));
    }
    for (auto& [name, b] : found) {
      if (b.source.empty()) continue;
      seen.insert(name);
      out.push_back(std::move(b));
    }
  }
  return out;
}

// The exported files by name, and PRISM's files beside the source: the reward files are matched by their
// first line (`# Reward structure "name"`), PRISM's being named after the structure.
void expect_export_equal(const prism::BuiltModel& built, const Benchmark& b) {
  std::map<std::string, std::string> ours;
  prism::export_explicit(built, b.name, [&](const std::string& file, const std::string& text) { ours[file] = text; });
  std::map<std::string, std::string> prism_rewards;  // "srew: # Reward structure ..." -> PRISM's text
  for (const auto& entry : fs::directory_iterator(b.dir)) {
    fs::path plain = entry.path();
    if (plain.extension() == ".gz") plain.replace_extension();  // PRISM's larger exports are compressed
    const std::string ext = plain.extension().string();
    if (ext != ".srew" && ext != ".trew") continue;
    const std::string text = carepath::test::read_text(entry.path());
    prism_rewards[ext + text.substr(0, text.find('\n'))] = text;
  }
  std::size_t reward_files = 0;
  for (const auto& [file, text] : ours) {
    const std::string ext = fs::path(file).extension().string();
    if (ext == ".srew" || ext == ".trew") {
      const auto it = prism_rewards.find(ext + text.substr(0, text.find('\n')));
      ASSERT_NE(it, prism_rewards.end()) << b.name << ": PRISM wrote no file like our " << file;
      EXPECT_TRUE(it->second == text) << b.name << ": " << file << " differs from PRISM's";
      ++reward_files;
    } else {
      fs::path theirs = b.dir / file;
      if (!fs::exists(theirs)) theirs += ".gz";
      ASSERT_TRUE(fs::exists(theirs)) << b.name << ": no PRISM file " << file;
      EXPECT_TRUE(carepath::test::read_text(theirs) == text) << b.name << ": " << file << " differs from PRISM's";
    }
  }
  EXPECT_EQ(reward_files, prism_rewards.size()) << b.name;
}

}  // namespace

TEST(PrismBenchmarkSources, CountsExportsAndValuesMatchPrismsExplicitExport) {
  const auto all = benchmarks();
  ASSERT_GE(all.size(), 5u) << "the in-repo benchmark sources are missing";
  if (!fs::exists(kShared / "reference/benchmarks")) {
    std::cout << "note: " << kShared.string() << "/reference/benchmarks not found; checking the in-repo copies only\n";
  }
  Solver solver;
  for (const auto& b : all) {
    SCOPED_TRACE(b.name);
    const auto source = prism::ModelSource::read(b.source);
    prism::BuiltModel built = prism::build(source, constants_of(source, b.constants));
    EXPECT_EQ(built.statistics.states, b.states);
    EXPECT_EQ(built.statistics.transitions, b.transitions);
    EXPECT_EQ(built.statistics.choices, b.choices);
    EXPECT_EQ(built.model.state_count(), b.states);
    const auto props = prism::PropertySource::read(b.dir / (b.name + ".props"), source);
    props.define_labels(built, {});  // PRISM exported with the properties' labels (:proplabels)
    expect_export_equal(built, b);

    const Model explicit_model = read_prism_explicit(find_prism_export(b.dir));
    for (std::size_t p = 0; p < b.properties.size(); ++p) {
      const std::string& text = b.properties[p];
      std::ptrdiff_t k = -1;
      for (std::size_t i = 0; i < props.size(); ++i) {
        if (carepath::test::without_blanks(props.text(i)) == carepath::test::without_blanks(text))
          k = static_cast<std::ptrdiff_t>(i);
      }
      ASSERT_GE(k, 0) << text;
      const Result ours = check(built.model, props.instantiate(static_cast<std::size_t>(k), built, {}), {}, solver);
      const Result theirs = check(explicit_model, parse_property(text), {}, solver);
      const prism::PropertyResult full = props.check(static_cast<std::size_t>(k), built, {}, {}, solver);
      if (std::isinf(theirs.value)) {
        EXPECT_TRUE(std::isinf(ours.value)) << text;
        EXPECT_TRUE(std::isinf(full.value.real)) << text;
      } else {
        EXPECT_NEAR(ours.value, theirs.value, 1e-12 * std::max(1.0, std::abs(theirs.value))) << text;
        EXPECT_NEAR(full.value.real, theirs.value, 1e-12 * std::max(1.0, std::abs(theirs.value))) << text;
      }
      // Sound mode through the property language: within 1e-6 relative of PRISM's precise value, and the
      // bounds contain it.
      SolverOptions sound;
      sound.sound = true;
      const prism::PropertyResult bounded = props.check(static_cast<std::size_t>(k), built, {}, sound, solver);
      const double precise = carepath::test::parse_value(b.precise[p]);
      if (std::isinf(precise)) {
        EXPECT_TRUE(std::isinf(bounded.value.real)) << text;
      } else {
        EXPECT_NEAR(bounded.value.real, precise, 1e-6 * std::max(1.0, std::abs(precise))) << text;
        ASSERT_TRUE(bounded.solve.has_value()) << text;
        EXPECT_EQ(bounded.guarantee, Guarantee::kSoundBounds) << text;
        EXPECT_LE(bounded.solve->lower, precise * (1 + 1e-12) + 1e-300) << text;
        EXPECT_GE(bounded.solve->upper, precise * (1 - 1e-12)) << text;
      }
    }
  }
}

TEST(PrismBenchmarkSources, ThreadCountsBuildTheSameModel) {
  const fs::path dir = kSource / "tests/data/benchmarks/csma2_2";
  const auto source = prism::ModelSource::read(dir / "csma2_2.nm");
  prism::BuildOptions one = one_thread(), two;
  two.threads = 2;
  const auto a = prism::build(source, {}, one);
  const auto b = prism::build(source, {}, two);
  std::map<std::string, std::string> files_a, files_b;
  prism::export_explicit(a, "m", [&](const std::string& f, const std::string& t) { files_a[f] = t; });
  prism::export_explicit(b, "m", [&](const std::string& f, const std::string& t) { files_b[f] = t; });
  EXPECT_EQ(a.statistics.states, 1038u);
  EXPECT_TRUE(files_a == files_b);
}

// ---- PRISM's regression suite ----------------------------------------------------------------------------

namespace {

const fs::path kPrismTests = kShared / "reference/prism-tests";
const fs::path kPrismSizes = kShared / "reference/prism-tests-sizes.json";

}  // namespace

TEST(PrismRegressionSuite, EveryConfigurationPrismBuiltHasPrismsSizes) {
  if (!fs::exists(kPrismSizes) || !fs::exists(kPrismTests)) {
    GTEST_SKIP() << kPrismSizes.string() << " or " << kPrismTests.string() << " not found (../shared is not here)";
  }
  const auto sizes = nlohmann::json::parse(carepath::test::read_text(kPrismSizes));
  std::size_t compared = 0, refused = 0;
  for (const auto& entry : sizes.at("models")) {
    const std::string file = entry.at("model");
    const std::string constants = entry.at("constants");
    SCOPED_TRACE(file + " -const " + constants);
    const bool prism_built = entry.at("error").is_null();
    // PRISM's explicit engine refuses system...endsystem; carepath builds it, and its symbolic engines'
    // export beside the model gives the counts.
    const bool system_construct = file == "functionality/language/system.sm";
    const auto count = [&](const char* field) {
      return entry.at(field).is_null() ? ~std::uint64_t{0} : entry.at(field).get<std::uint64_t>();
    };
    try {
      const auto source = prism::ModelSource::read(kPrismTests / file);
      const auto built = prism::build(source, constants_of(source, constants));
      if (system_construct) {
        EXPECT_EQ(built.statistics.states, 4u);
        EXPECT_EQ(built.statistics.transitions, 7u);
        ++compared;
        continue;
      }
      ASSERT_TRUE(prism_built) << "PRISM refused it (" << entry.at("error").get<std::string>()
                               << "); carepath built it";
      EXPECT_EQ(built.statistics.states, count("states"));
      EXPECT_EQ(built.statistics.transitions, count("transitions"));
      // PRISM gives no choice count for DTMCs and CTMCs: one choice per state.
      EXPECT_EQ(built.statistics.choices, entry.at("choices").is_null() ? count("states") : count("choices"));
      EXPECT_EQ(built.statistics.initial_states, count("initial_states"));
      EXPECT_EQ(built.statistics.deadlocks, count("deadlocks"));
      ++compared;
    } catch (const ModelError& e) {
      // Only where PRISM refused too, or for PRISM's system...endsystem, which its explicit engine refuses
      // and carepath builds; the message must say why.
      EXPECT_FALSE(prism_built) << "carepath refused what PRISM built: " << e.what();
      EXPECT_GT(std::string(e.what()).size(), file.size() + 10) << e.what();
      ++refused;
    }
  }
  EXPECT_EQ(compared, 153u);  // 152 that PRISM's explicit engine built, and system.sm
  EXPECT_EQ(compared + refused, sizes.at("models").size());
}

TEST(PrismRegressionSuite, EveryModelFileBuildsOrIsRefusedWithAReason) {
  if (!fs::exists(kPrismTests)) GTEST_SKIP() << kPrismTests.string() << " not found (../shared is not here)";
  // The constants PRISM's test runner used, by model (the first configuration).
  std::map<std::string, std::string> constants;
  if (fs::exists(kPrismSizes)) {
    const auto sizes = nlohmann::json::parse(carepath::test::read_text(kPrismSizes));
    for (const auto& entry : sizes.at("models")) {
      constants.emplace(entry.at("model").get<std::string>(), entry.at("constants").get<std::string>());
    }
  }
  std::size_t files = 0, built_count = 0;
  std::map<std::string, std::size_t> reasons;
  for (const auto& entry : fs::recursive_directory_iterator(kPrismTests)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".pm" && ext != ".nm" && ext != ".sm" && ext != ".prism") continue;
    ++files;
    const std::string relative = fs::relative(entry.path(), kPrismTests).string();
    SCOPED_TRACE(relative);
    try {
      const auto source = prism::ModelSource::read(entry.path());
      const auto it = constants.find(relative);
      (void)prism::build(source, constants_of(source, it == constants.end() ? "" : it->second));
      ++built_count;
    } catch (const prism::LanguageError& e) {
      EXPECT_FALSE(e.problem().empty());
      EXPECT_EQ(e.file(), entry.path().string()) << e.what();
      ++reasons[e.problem().substr(0, 40)];
    } catch (const std::invalid_argument& e) {  // a constant the suite never set
      ++reasons[std::string("constants: ") + e.what()];
    }
  }
  EXPECT_EQ(files, 161u);
  EXPECT_EQ(built_count, 141u);  // all but 19 PTAs and one probability sum of 2 (PRISM refuses both)
  for (const auto& [reason, count] : reasons) std::cout << "  refused " << count << "x: " << reason << "\n";
}
