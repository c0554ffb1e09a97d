// Environment files: the three examples load with the facts of ../shared/environments/README.md, writing
// then reading gives an equal environment, and each kind of malformed file gets its own clear error.
#include <carepath/core/environment_io.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>

using namespace carepath::core;
using nlohmann::json;

namespace {

std::string example(const std::string& name) {
  return std::string(CAREPATH_SOURCE_DIR) + "/examples/environments/" + name;
}

json minimal() {
  return json::parse(R"({
    "format": "york-env/1", "name": "mini", "directed": false,
    "nodes": [{"id": 1}, {"id": 2}, {"id": 3}],
    "edges": [{"from": 1, "to": 2, "distance": 1.0, "risk": "L"},
              {"from": 2, "to": 3, "distance": 0.5, "risk": "H"}],
    "risk_levels": {"in_use": {"levels": [{"name": "L", "success": 0.999}, {"name": "H", "success": 0.95}]}},
    "safe_nodes": [3], "missions": []})");
}

// Expects parse_environment to fail with a message containing the file name, `pointer` and `problem`.
void expect_error(const std::string& text, const std::string& pointer, const std::string& problem) {
  try {
    (void)parse_environment(text, "case.json");
    FAIL() << "expected an error with " << pointer << ": " << problem;
  } catch (const EnvironmentError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("case.json: ", 0), 0u) << what;
    EXPECT_NE(what.find(pointer), std::string::npos) << what;
    EXPECT_NE(what.find(problem), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "message must be one line: " << what;
  }
}
void expect_error(const json& doc, const std::string& pointer, const std::string& problem) {
  expect_error(doc.dump(), pointer, problem);
}

}  // namespace

TEST(EnvironmentFile, BungalowHasTheDocumentedFacts) {
  const auto loaded = read_environment(example("bungalow.json"));
  const Environment& env = loaded.environment;
  EXPECT_TRUE(loaded.warnings.empty());
  EXPECT_EQ(env.node_count(), 30u);
  EXPECT_EQ(env.edge_count(), 60u);
  EXPECT_EQ(env.directed_edge_count(), 120u);
  EXPECT_TRUE(env.has_positions());
  EXPECT_EQ(std::vector<NodeId>(env.safe_nodes().begin(), env.safe_nodes().end()),
            (std::vector<NodeId>{13, 14, 20, 24}));
  EXPECT_EQ(env.risk_levels().size(), 9u);
  ASSERT_NE(env.find_mission("paper_evaluation"), nullptr);
  EXPECT_EQ(env.find_mission("paper_evaluation")->end, std::optional<NodeId>(22));
  EXPECT_EQ(env.find_mission("paper_figure3_example")->agent_start, std::optional<NodeId>(25));
  const EdgeId e = env.find_edge(1, 2);  // {"from": 1, "to": 2, "distance": 0.7, "risk": "ML"}
  ASSERT_NE(e, kNoEdge);
  EXPECT_DOUBLE_EQ(env.edge(e).distance, 0.7);
  EXPECT_EQ(env.risk_levels()[env.edge(e).risk].name, "ML");
  EXPECT_DOUBLE_EQ(env.edge(e).outcome.success, 0.995);
  EXPECT_EQ(env.edge(e).outcome.fail, 0.0);
}

TEST(EnvironmentFile, OtherExamplesHaveTheDocumentedCounts) {
  const auto living = read_environment(example("living_area.json"));
  EXPECT_EQ(living.environment.node_count(), 20u);
  EXPECT_EQ(living.environment.edge_count(), 44u);
  const auto cobot = read_environment(example("csi_cobot.json"));
  EXPECT_EQ(cobot.environment.node_count(), 38u);
  EXPECT_EQ(cobot.environment.edge_count(), 77u);
}

class RoundTrip : public ::testing::TestWithParam<const char*> {};
TEST_P(RoundTrip, WritingThenReadingGivesAnEqualEnvironment) {
  const auto original = read_environment(example(GetParam()));
  const auto path = std::filesystem::temp_directory_path() / (std::string("carepath_roundtrip_") + GetParam());
  save_environment(path, original.environment);
  const auto again = read_environment(path);
  std::filesystem::remove(path);
  EXPECT_TRUE(again.environment == original.environment);
  EXPECT_EQ(environment_to_json(again.environment), environment_to_json(original.environment));
}
INSTANTIATE_TEST_SUITE_P(Examples, RoundTrip, ::testing::Values("bungalow.json", "living_area.json", "csi_cobot.json"));

TEST(EnvironmentFile, ExplicitTripleExtensionLoadsAndRoundTrips) {
  json doc = minimal();
  doc["risk_levels"]["in_use"]["levels"][1] = json{{"name", "H"}, {"success", 0.95}, {"retry", 0.03}, {"fail", 0.02}};
  const auto loaded = parse_environment(doc.dump(), "ext.json");
  const auto& level = loaded.environment.risk_levels()[*loaded.environment.find_risk_level("H")];
  EXPECT_TRUE(level.explicit_triple);
  EXPECT_DOUBLE_EQ(level.outcome.fail, 0.02);
  const auto again = parse_environment(environment_to_json(loaded.environment), "ext2.json");
  EXPECT_TRUE(again.environment == loaded.environment);
}

TEST(EnvironmentFile, DisconnectedGraphLoadsWithAWarning) {
  json doc = minimal();
  doc["nodes"].push_back(json{{"id", 4}});
  const auto loaded = parse_environment(doc.dump(), "case.json");
  ASSERT_EQ(loaded.warnings.size(), 1u);
  EXPECT_NE(loaded.warnings[0].find("case.json"), std::string::npos);
  EXPECT_NE(loaded.warnings[0].find("not connected (2 components)"), std::string::npos) << loaded.warnings[0];
}

TEST(EnvironmentFile, MissingFileIsNamed) {
  try {
    (void)read_environment("/nonexistent/home.json");
    FAIL();
  } catch (const EnvironmentError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/home.json: cannot open"), std::string::npos) << e.what();
  }
}

TEST(MalformedEnvironment, InvalidJson) {
  expect_error(std::string("{\"format\": \"york-env/1\",\n \"nodes\": [}"), "", "invalid JSON at line 2");
}

TEST(MalformedEnvironment, TopLevelNotAnObject) {
  expect_error(std::string("[1, 2]"), "", "expected an object");
}

TEST(MalformedEnvironment, UnknownFormatVersion) {
  json doc = minimal();
  doc["format"] = "york-env/2";
  expect_error(doc, "/format", "unknown format version 'york-env/2'");
}

TEST(MalformedEnvironment, MissingFormat) {
  json doc = minimal();
  doc.erase("format");
  expect_error(doc, "case.json: missing required field 'format'", "");
}

TEST(MalformedEnvironment, MissingNodes) {
  json doc = minimal();
  doc.erase("nodes");
  expect_error(doc, "missing required field 'nodes'", "");
}

TEST(MalformedEnvironment, EmptyNodes) {
  json doc = minimal();
  doc["nodes"] = json::array();
  expect_error(doc, "/nodes", "no nodes defined");
}

TEST(MalformedEnvironment, MissingEdges) {
  json doc = minimal();
  doc.erase("edges");
  expect_error(doc, "missing required field 'edges'", "");
}

TEST(MalformedEnvironment, EdgeToUnknownNode) {
  json doc = minimal();
  doc["edges"][1]["to"] = 9;
  expect_error(doc, "/edges/1/to", "edge end 9 is not a node");
}

TEST(MalformedEnvironment, DuplicateEdge) {
  json doc = minimal();
  doc["edges"].push_back(json{{"from", 2}, {"to", 1}, {"distance", 1.0}, {"risk", "L"}});
  expect_error(doc, "/edges/2", "duplicate edge 2-1");
}

TEST(MalformedEnvironment, SelfLoop) {
  json doc = minimal();
  doc["edges"][0]["to"] = 1;
  expect_error(doc, "/edges/0", "self-loop at node 1");
}

TEST(MalformedEnvironment, ZeroDistance) {
  json doc = minimal();
  doc["edges"][0]["distance"] = 0.0;
  expect_error(doc, "/edges/0/distance", "not a positive finite number");
}

TEST(MalformedEnvironment, NegativeDistance) {
  json doc = minimal();
  doc["edges"][0]["distance"] = -1.5;
  expect_error(doc, "/edges/0/distance", "distance -1.5 is not a positive finite number");
}

TEST(MalformedEnvironment, DistanceTooLargeForPathLengths) {
  // 1e308 is finite, but two such edges in a row sum to infinity: refused at the edge, not "no path" later.
  json doc = minimal();
  doc["edges"][0]["distance"] = 1e308;
  expect_error(doc, "/edges/0/distance", "is not a positive finite number of at most 1e12");
  doc["edges"][0]["distance"] = 1e12;  // the largest accepted
  EXPECT_NO_THROW((void)parse_environment(doc.dump(), "env.json"));
}

TEST(MalformedEnvironment, NonFiniteDistance) {
  std::string text = minimal().dump();
  const auto at = text.find("1.0");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 3, "1e999");  // overflows to infinity: the JSON parser itself rejects it
  expect_error(text, "invalid JSON at line 1", "number 1e999 is not a finite double");
}

TEST(MalformedEnvironment, DistanceNotANumber) {
  json doc = minimal();
  doc["edges"][0]["distance"] = "far";
  expect_error(doc, "/edges/0/distance", "expected a number, found string");
}

TEST(MalformedEnvironment, UnknownRiskLevel) {
  json doc = minimal();
  doc["edges"][0]["risk"] = "XX";
  expect_error(doc, "/edges/0/risk", "unknown risk level 'XX'");
}

TEST(MalformedEnvironment, ProbabilityAboveOne) {
  json doc = minimal();
  doc["risk_levels"]["in_use"]["levels"][0]["success"] = 1.2;
  expect_error(doc, "/risk_levels/in_use/levels/0/success", "probability 1.2 is outside [0, 1]");
}

TEST(MalformedEnvironment, NegativeProbability) {
  json doc = minimal();
  doc["risk_levels"]["in_use"]["levels"][1] = json{{"name", "H"}, {"success", 0.95}, {"retry", 0.06}, {"fail", -0.01}};
  expect_error(doc, "/risk_levels/in_use/levels/1/fail", "outside [0, 1]");
}

TEST(MalformedEnvironment, TripleNotSummingToOne) {
  json doc = minimal();
  doc["risk_levels"]["in_use"]["levels"][1] = json{{"name", "H"}, {"success", 0.95}, {"retry", 0.03}, {"fail", 0.03}};
  expect_error(doc, "/risk_levels/in_use/levels/1", "sums to 1.01");
}

TEST(MalformedEnvironment, HalfATriple) {
  json doc = minimal();
  doc["risk_levels"]["in_use"]["levels"][1]["fail"] = 0.01;
  expect_error(doc, "/risk_levels/in_use/levels/1", "give both 'retry' and 'fail'");
}

TEST(MalformedEnvironment, DuplicateRiskLevel) {
  json doc = minimal();
  doc["risk_levels"]["in_use"]["levels"][1]["name"] = "L";
  expect_error(doc, "/risk_levels/in_use/levels/1", "duplicate risk level 'L'");
}

TEST(MalformedEnvironment, NonContiguousIds) {
  json doc = minimal();
  doc["nodes"][2]["id"] = 5;
  expect_error(doc, "/nodes/2/id", "not contiguous");
}

TEST(MalformedEnvironment, NodeIdZero) {
  json doc = minimal();
  doc["nodes"][0]["id"] = 0;
  expect_error(doc, "/nodes/0/id", "node id 0 is reserved");
}

TEST(MalformedEnvironment, DuplicateNodeId) {
  json doc = minimal();
  doc["nodes"][2]["id"] = 2;
  expect_error(doc, "/nodes/2/id", "duplicate node id 2");
}

TEST(MalformedEnvironment, FractionalNodeId) {
  json doc = minimal();
  doc["edges"][0]["from"] = 1.5;
  expect_error(doc, "/edges/0/from", "expected an integer node id, found a fractional number");
}

TEST(MalformedEnvironment, SafeNodeUnknown) {
  json doc = minimal();
  doc["safe_nodes"] = json::array({7});
  expect_error(doc, "/safe_nodes/0", "safe node 7 is not a node");
}

TEST(MalformedEnvironment, MissionTaskUnknown) {
  json doc = minimal();
  doc["missions"] = json::array({json{{"name", "m"}, {"unordered_tasks", {1, 8}}, {"end", 3}}});
  expect_error(doc, "/missions/0", "task 8 is not a node");
}

TEST(MalformedEnvironment, PositionWithoutY) {
  json doc = minimal();
  doc["nodes"][0]["x"] = 3.0;
  expect_error(doc, "/nodes/0", "needs both 'x' and 'y'");
}

// Issue 23: an id far above the node count is refused before anything is sized by it (a node 100000000
// in a two-node file took 5.5 GB and 17 s; 4294967293 ended in std::bad_alloc).
TEST(HostileEnvironment, AHugeNodeIdIsRefusedBeforeSizingAnything) {
  for (const std::int64_t id : {std::int64_t{100000000}, std::int64_t{4294967293}}) {
    json doc = minimal();
    doc["nodes"][1]["id"] = id;
    const auto t0 = std::chrono::steady_clock::now();
    expect_error(doc, "/nodes/1/id", "node ids are not contiguous from 1: id " + std::to_string(id));
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5)) << "a guard against sizing, not a timing";
  }
}

TEST(HostileEnvironment, TheBuilderRefusesAnIdAboveTheLimit) {
  EnvironmentBuilder b;
  try {
    b.add_node(kMaxNodeId + 1);
    FAIL() << "expected an error";
  } catch (const EnvironmentError& e) {
    EXPECT_NE(std::string(e.what()).find("larger than the most nodes an environment may have"), std::string::npos)
        << e.what();
  }
}

TEST(HostileEnvironment, AFolderIsNamedAsOne) {
  try {
    (void)read_environment(CAREPATH_SOURCE_DIR "/examples");
    FAIL() << "expected an error";
  } catch (const EnvironmentError& e) {
    EXPECT_NE(std::string(e.what()).find("is a folder, not a file"), std::string::npos) << e.what();
  }
}

// Issue 21: carepath-mission/1 — phases (unordered robot tasks, human tasks, an end, where the robot waits) and
// timed task events, inside a york-env/1 mission.
namespace {
json phased_mission() {
  return json::parse(R"({"name": "two_rooms", "format": "carepath-mission/1",
    "phases": [{"unordered": [1, 2], "human": [3], "end": 3, "wait_at": "end"},
               {"unordered": [], "end": 1}],
    "events": [{"at_step": 4, "add": 2, "phase": 1}, {"at_phase": 1, "cancel": 2}, {"at_step": 0, "prioritise": 2}]})");
}
}  // namespace

TEST(MissionFile, PhasesAndEventsReadAndWriteBack) {
  json doc = minimal();
  doc["missions"] = json::array({phased_mission()});
  const Environment env = parse_environment(doc.dump(), "case.json").environment;
  const Mission* m = env.find_mission("two_rooms");
  ASSERT_NE(m, nullptr);
  ASSERT_EQ(m->phases.size(), 2u);
  EXPECT_EQ(m->phases[0].unordered, (std::vector<NodeId>{1, 2}));
  EXPECT_EQ(m->phases[0].human, (std::vector<NodeId>{3}));
  EXPECT_EQ(m->phases[0].end, 3u);
  EXPECT_EQ(m->phases[0].wait_at, WaitAt::kEnd);
  EXPECT_EQ(m->phases[1].wait_at, WaitAt::kStart);  // the default: the original's agent waits for the human
  ASSERT_EQ(m->events.size(), 3u);
  EXPECT_EQ(m->events[0].trigger, TaskEvent::Trigger::kStep);
  EXPECT_EQ(m->events[0].at, 4u);
  EXPECT_EQ(m->events[0].change, TaskEvent::Change::kAdd);
  EXPECT_EQ(m->events[0].phase, std::optional<std::uint32_t>{1});
  EXPECT_EQ(m->events[1].trigger, TaskEvent::Trigger::kPhaseStart);
  EXPECT_EQ(m->events[1].change, TaskEvent::Change::kCancel);
  EXPECT_EQ(m->events[2].change, TaskEvent::Change::kPrioritise);
  EXPECT_EQ(m->events[2].at, 0u);
  EXPECT_EQ(mission_phases(*m), m->phases);
  // Written and read again: the same environment (the writer keeps the extension and its format tag).
  const Environment back = parse_environment(environment_to_json(env), "back.json").environment;
  EXPECT_EQ(back, env);
  // A mission of the original form is one phase of its tasks closed by its end.
  doc["missions"] = json::array({json{{"name", "m"}, {"unordered_tasks", {1, 2}}, {"end", 3}}});
  const Environment plain = parse_environment(doc.dump(), "case.json").environment;
  const auto phases = mission_phases(plain.missions()[0]);
  ASSERT_EQ(phases.size(), 1u);
  EXPECT_EQ(phases[0].unordered, (std::vector<NodeId>{1, 2}));
  EXPECT_TRUE(phases[0].human.empty());
  EXPECT_EQ(phases[0].end, 3u);
}

TEST(MalformedMission, EachInconsistencyNamesItsField) {
  auto with = [](auto edit) {
    json doc = minimal();
    json m = phased_mission();
    edit(m);
    doc["missions"] = json::array({m});
    return doc;
  };
  expect_error(with([](json& m) { m["phases"][0]["unordered"][1] = 9; }), "/missions/0/phases/0/unordered/1",
               "task 9 is not a node (the environment has nodes 1..3)");
  expect_error(with([](json& m) { m["phases"][0]["human"][0] = 4; }), "/missions/0/phases/0/human/0",
               "human task 4 is not a node");
  expect_error(with([](json& m) { m["human_present"] = false; }), "/missions/0/phases/0/human",
               "human tasks in a mission with \"human_present\": false");
  expect_error(with([](json& m) { m["events"][0]["at_step"] = -1; }), "/missions/0/events/0/at_step",
               "step -1 is before step 0");
  expect_error(with([](json& m) { m["phases"][1].erase("end"); }), "/missions/0/phases/1/end", "the phase has no end");
  expect_error(with([](json& m) { m["phases"][1]["end"] = nullptr; }), "/missions/0/phases/1/end",
               "the phase has no end");
  expect_error(with([](json& m) { m["events"][1]["at_phase"] = 2; }), "/missions/0/events/1/at_phase",
               "phase 2 does not exist (the mission has 2 phases, numbered from 0)");
  expect_error(with([](json& m) { m["events"][0]["phase"] = 5; }), "/missions/0/events/0/phase",
               "phase 5 does not exist");
  expect_error(with([](json& m) { m["events"][2]["add"] = 1; }), "/missions/0/events/2",
               "give exactly one of 'add', 'cancel' and 'prioritise'");
  expect_error(with([](json& m) { m["events"][2].erase("at_step"); }), "/missions/0/events/2",
               "give exactly one of 'at_step'");
  expect_error(with([](json& m) { m["events"][1]["phase"] = 0; }), "/missions/0/events/1/phase",
               "'phase' is for 'add' events only");
  expect_error(with([](json& m) { m["phases"][0]["wait_at"] = "middle"; }), "/missions/0/phases/0/wait_at",
               "unknown wait_at 'middle'");
  expect_error(with([](json& m) { m["phases"] = json::array(); }), "/missions/0/phases", "no phases");
  expect_error(with([](json& m) { m["end"] = 2; }), "/missions/0/phases", "give either 'phases' or 'unordered_tasks'");
  expect_error(with([](json& m) { m.erase("format"); }), "/missions/0",
               "add \"format\": \"carepath-mission/1\" to the mission");
  expect_error(with([](json& m) { m["format"] = "carepath-mission/9"; }), "/missions/0/format",
               "unknown mission format 'carepath-mission/9'");
}
