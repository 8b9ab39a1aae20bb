// Scenario files (docs/scenario-format.md): every value of a file lands in its field (SI units), the dotted
// keys the issue requires (tissue.E, tissue.nu, mu_n, d_n, needle.E, markers.noise) change exactly their
// field on the side they name, and unknown keys, wrong JSON types, out-of-range values and bad JSON are
// errors naming the file and the key.
#include "needlesteer/io/files/scenario_file.hpp"

#include "temp_dir.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <functional>
#include <sstream>

using namespace needlesteer;
using namespace needlesteer::io;

namespace {

const std::string kData = NEEDLESTEER_TEST_DATA_DIR "/scenarios/";

void expectError(const std::string& json, const std::vector<std::string>& parts) {
  auto r = parseScenarioJson(json, "my_scenario.json");
  ASSERT_FALSE(r.ok()) << json;
  EXPECT_NE(r.error().find("my_scenario.json"), std::string::npos) << r.error();
  for (const auto& p : parts) EXPECT_NE(r.error().find(p), std::string::npos) << "'" << p << "' not in: " << r.error();
}

struct RequiredKey {
  std::string key;
  std::string json;   // the value as JSON and as the command line's text
  double expected;
  std::function<double(const engine::ModelParameters&)> field;
};

// The issue's required keys with a value different from the paper's default.
std::vector<RequiredKey> requiredKeys() {
  return {{"tissue.E", "1040", 1040.0, [](const engine::ModelParameters& m) { return m.tissueE; }},
          {"tissue.nu", "0.3", 0.3, [](const engine::ModelParameters& m) { return m.tissueNu; }},
          {"mu_n", "0.4", 0.4, [](const engine::ModelParameters& m) { return m.muN; }},
          {"d_n", "0.02", 0.02, [](const engine::ModelParameters& m) { return m.dN; }},
          {"needle.E", "5e10", 5e10, [](const engine::ModelParameters& m) { return m.needleE; }},
          {"markers.noise", "0.0001", 1e-4, [](const engine::ModelParameters& m) { return m.markerNoise; }}};
}

// {"a": {"b": V}} for the dotted key "a.b".
std::string nested(const std::string& key, const std::string& value) {
  std::string open, close;
  std::size_t start = 0;
  for (std::size_t dot = key.find('.'); ; dot = key.find('.', start)) {
    const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    open += "{\"" + part + "\": ";
    close += "}";
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return open + value + close;
}

}  // namespace

TEST(ScenarioFile, EveryValueOfAFileLandsInItsField) {
  test::TempDir dir("scenario_full");
  const std::string path = dir.write("full.json", R"({
    "name": "full",
    "model": {"mu_n": 0.3, "d_n": 0.01},
    "plant": {"tissue": {"E": 1500, "nu": 0.42, "cells": [12, 4, 2]}, "needle": {"E": 1.9e11},
              "markers": {"noise": 5e-5, "latency": 2, "seed": 9, "hold": true}, "solver": {"step_length": 0.9}},
    "controller": {"tissue": {"E": 1200}, "solver": {"tissue": "exact", "tissue_tangent": "full", "needle_tangent": "full"},
                   "eta": 0.5, "max_speed": 0.01,
                   "jacobian_markers": "forces"},
    "trajectory": {"points": [[0.001, 0.03, 0.005], [0.04, 0.032, 0.005], [0.07, 0.036, 0.004]]},
    "obstacle": {"center": [0.05, 0.02, 0.005], "radius": 0.002},
    "max_commands": 700
  })");
  auto r = readScenarioFile(path);
  ASSERT_TRUE(r.ok()) << r.error();
  const engine::Scenario& s = *r;
  EXPECT_EQ(s.name, "full");
  // "model" applies to both simulations.
  EXPECT_DOUBLE_EQ(s.plant.muN, 0.3);
  EXPECT_DOUBLE_EQ(s.controller.muN, 0.3);
  EXPECT_DOUBLE_EQ(s.plant.dN, 0.01);
  EXPECT_DOUBLE_EQ(s.controller.dN, 0.01);
  EXPECT_DOUBLE_EQ(s.plant.tissueE, 1500);
  EXPECT_DOUBLE_EQ(s.plant.tissueNu, 0.42);
  EXPECT_EQ(s.plant.cells, (std::array<int, 3>{12, 4, 2}));
  EXPECT_DOUBLE_EQ(s.plant.needleE, 1.9e11);
  EXPECT_DOUBLE_EQ(s.plant.markerNoise, 5e-5);
  EXPECT_EQ(s.plant.markerLatency, 2);
  EXPECT_EQ(s.plant.markerSeed, 9u);
  EXPECT_TRUE(s.plant.holdMarkers);
  EXPECT_DOUBLE_EQ(s.plant.stepLength, 0.9);
  EXPECT_DOUBLE_EQ(s.controller.stepLength, 0.7);  // the paper's, untouched
  EXPECT_DOUBLE_EQ(s.controller.tissueE, 1200);
  EXPECT_EQ(s.controller.solver, engine::TissueSolverMode::exact);
  EXPECT_EQ(s.plant.solver, engine::TissueSolverMode::warped);  // the paper's, untouched
  EXPECT_EQ(s.controller.tissueTangent, engine::TissueTangent::full);
  EXPECT_EQ(s.controller.needleTangent, engine::BeamTangent::full);
  EXPECT_EQ(s.plant.tissueTangent, engine::TissueTangent::material);
  EXPECT_DOUBLE_EQ(s.controller.tissueNu, 0.45);
  EXPECT_DOUBLE_EQ(s.eta, 0.5);
  EXPECT_DOUBLE_EQ(s.maxSpeed, 0.01);
  EXPECT_EQ(s.jacobianMarkers, engine::JacobianMarkers::forces);
  ASSERT_EQ(s.trajectory.size(), 3u);
  EXPECT_DOUBLE_EQ(s.trajectory[1].y(), 0.032);
  EXPECT_DOUBLE_EQ(s.trajectory[2].z(), 0.004);
  EXPECT_TRUE(s.hasObstacle);
  EXPECT_DOUBLE_EQ(s.obstacle.center.x(), 0.05);
  EXPECT_DOUBLE_EQ(s.obstacle.radius, 0.002);
  EXPECT_EQ(s.maxCommands, 700);

  auto none = parseScenarioJson(R"({"obstacle": null})", "none.json");
  ASSERT_TRUE(none.ok()) << none.error();
  EXPECT_FALSE(none->hasObstacle);
}

TEST(ScenarioFile, ProjectFileAndThePaperDefaults) {
  auto r = loadScenario(kData + "softer_controller.json");
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r->name, "softer-controller");
  EXPECT_DOUBLE_EQ(r->plant.tissueE, 1300);
  EXPECT_DOUBLE_EQ(r->controller.tissueE, 1040);
  // Everything else is the paper's (§VI-A, docs/scenario-format.md).
  auto paper = loadScenario("paper");
  ASSERT_TRUE(paper.ok());
  EXPECT_DOUBLE_EQ(paper->plant.tissueE, 1300);
  EXPECT_DOUBLE_EQ(paper->plant.tissueNu, 0.45);
  EXPECT_DOUBLE_EQ(paper->plant.muN, 0.1);
  EXPECT_DOUBLE_EQ(paper->plant.dN, 0.007);
  EXPECT_DOUBLE_EQ(paper->plant.needleE, 200e9);
  EXPECT_EQ(paper->plant.cells, (std::array<int, 3>{24, 6, 3}));
  EXPECT_EQ(r->trajectory.size(), paper->trajectory.size());
  EXPECT_DOUBLE_EQ(r->controller.muN, paper->controller.muN);
}

TEST(ScenarioFile, RequiredKeysChangeTheirFieldOnTheirSideOnly) {
  const engine::Scenario paper = engine::paperScenario();
  for (const auto& k : requiredKeys()) {
    ASSERT_NE(k.field(paper.controller), k.expected) << k.key << ": pick a value other than the default";
    for (const std::string side : {"plant", "controller"}) {
      const std::string other = side == "plant" ? "controller" : "plant";
      // As a file ...
      auto r = parseScenarioJson(nested(side + "." + k.key, k.json), "required.json");
      ASSERT_TRUE(r.ok()) << k.key << ": " << r.error();
      const auto& mine = side == "plant" ? r->plant : r->controller;
      const auto& theirs = side == "plant" ? r->controller : r->plant;
      EXPECT_DOUBLE_EQ(k.field(mine), k.expected) << side << "." << k.key;
      EXPECT_DOUBLE_EQ(k.field(theirs), k.field(paper.plant)) << other << " changed by " << side << "." << k.key;
      // ... and as the command line's --plant/--controller KEY=VALUE.
      engine::Scenario s = paper;
      ASSERT_TRUE(engine::applyOverride(s, side + "." + k.key, k.json).ok()) << k.key;
      EXPECT_DOUBLE_EQ(k.field(side == "plant" ? s.plant : s.controller), k.expected);
      EXPECT_DOUBLE_EQ(k.field(side == "plant" ? s.controller : s.plant), k.field(paper.plant));
    }
    // In "model", both sides.
    auto both = parseScenarioJson("{\"model\": " + nested(k.key, k.json) + "}", "model.json");
    ASSERT_TRUE(both.ok()) << k.key << ": " << both.error();
    EXPECT_DOUBLE_EQ(k.field(both->plant), k.expected) << k.key;
    EXPECT_DOUBLE_EQ(k.field(both->controller), k.expected) << k.key;
  }
}

TEST(ScenarioFile, UnknownKeysAreNamed) {
  auto r = loadScenario(kData + "bad_key.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("bad_key.json"), std::string::npos) << r.error();
  EXPECT_NE(r.error().find("plant.tissue.Young"), std::string::npos) << r.error();
  expectError(R"({"controller": {"mu": 0.2}})", {"controller.mu"});
  expectError(R"({"trajectory": {"spline": [1, 2]}})", {"trajectory.spline"});
  expectError(R"({"model": {"max_commands": 10}})", {"model.max_commands", "not a model key"});
  expectError(R"({"model": {"tissue": {"G": 10}}})", {"model.tissue.G"});
  engine::Scenario s = engine::paperScenario();
  auto st = engine::applyOverride(s, "controller.tissue.Young", "1000");
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().find("controller.tissue.Young"), std::string::npos) << st.error();
}

TEST(ScenarioFile, WrongTypesAreNamed) {
  expectError(R"({"plant": {"tissue": {"E": "1300"}}})", {"plant.tissue.E", "expected a number", "\"1300\""});
  expectError(R"({"controller": {"mu_n": true}})", {"controller.mu_n", "expected a number"});
  expectError(R"({"plant": {"markers": {"hold": 1}}})", {"plant.markers.hold", "true or false"});
  expectError(R"({"name": 5})", {"name", "expected a string"});
  expectError(R"({"plant": {"tissue": {"cells": 24}}})", {"plant.tissue.cells", "expected an array"});
  expectError(R"({"plant": {"tissue": {"cells": [24, 6]}}})", {"plant.tissue.cells"});
  expectError(R"({"trajectory": {"points": [["a", 0, 0], [1, 0, 0]]}})", {"trajectory.points"});
  expectError(R"({"obstacle": {"center": [0.06, 0.03, 0.005]}})", {"obstacle"});
  expectError(R"({"model": 3})", {"model must be an object"});
  expectError(R"([1, 2])", {"a JSON object"});
}

TEST(ScenarioFile, OutOfRangeValuesAreNamed) {
  expectError(R"({"plant": {"tissue": {"E": -1300}}})", {"plant.tissue.E", "(0, 1e+09] Pa"});
  expectError(R"({"controller": {"tissue": {"E": 0}}})", {"controller.tissue.E", "(0, 1e+09] Pa"});
  expectError(R"({"controller": {"tissue": {"nu": 0.5}}})", {"controller.tissue.nu", "0.5"});
  expectError(R"({"plant": {"tissue": {"nu": 0.7}}})", {"plant.tissue.nu"});
  expectError(R"({"model": {"mu_n": 1.5}})", {"mu_n", "[0, 1]"});
  expectError(R"({"plant": {"d_n": 0}})", {"plant.d_n", "(0, 1] m"});
  expectError(R"({"plant": {"needle": {"E": -2e11}}})", {"plant.needle.E", "(0, 1e+12] Pa"});
  expectError(R"({"plant": {"markers": {"noise": -1e-4}}})", {"plant.markers.noise", "[0, 0.01] m"});
  expectError(R"({"max_commands": 0})", {"max_commands"});
}

TEST(ScenarioFile, BadJsonAndMissingFilesNameTheFile) {
  test::TempDir dir("scenario_bad");
  const std::string truncated = dir.write("truncated.json", "{\"plant\": {\"tissue\": {\"E\": 13");
  auto r = readScenarioFile(truncated);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find(truncated), std::string::npos) << r.error();
  EXPECT_NE(r.error().find("malformed JSON"), std::string::npos) << r.error();
  const std::string empty = dir.write("empty.json", "");
  r = readScenarioFile(empty);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find(empty), std::string::npos) << r.error();
  const std::string missing = (dir / "no_such.json").string();
  r = loadScenario(missing);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find(missing), std::string::npos) << r.error();
  EXPECT_NE(r.error().find("cannot open"), std::string::npos) << r.error();
}

namespace {

// Field by field, exactly (a recording's scenario must re-simulate the very same run).
void expectSameModel(const engine::ModelParameters& a, const engine::ModelParameters& b, const std::string& side) {
  EXPECT_EQ(a.tissueE, b.tissueE) << side;
  EXPECT_EQ(a.tissueNu, b.tissueNu) << side;
  EXPECT_EQ(a.cells, b.cells) << side;
  EXPECT_EQ(a.solver, b.solver) << side;
  EXPECT_EQ(a.muN, b.muN) << side;
  EXPECT_EQ(a.dN, b.dN) << side;
  EXPECT_EQ(a.needleE, b.needleE) << side;
  EXPECT_EQ(a.markerNoise, b.markerNoise) << side;
  EXPECT_EQ(a.markerLatency, b.markerLatency) << side;
  EXPECT_EQ(a.markerSeed, b.markerSeed) << side;
  EXPECT_EQ(a.holdMarkers, b.holdMarkers) << side;
  EXPECT_EQ(a.stepLength, b.stepLength) << side;
  EXPECT_EQ(a.maxStepMove, b.maxStepMove) << side;
  EXPECT_EQ(a.newtonIterations, b.newtonIterations) << side;
  EXPECT_EQ(a.newtonTolerance, b.newtonTolerance) << side;
  EXPECT_EQ(a.axialLaw, b.axialLaw) << side;
  EXPECT_EQ(a.needleTangent, b.needleTangent) << side;
  EXPECT_EQ(a.tissueTangent, b.tissueTangent) << side;
}

void expectSameScenario(const engine::Scenario& a, const engine::Scenario& b) {
  EXPECT_EQ(a.name, b.name);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) EXPECT_EQ(a.trajectory[i], b.trajectory[i]) << "point " << i;
  EXPECT_EQ(a.hasObstacle, b.hasObstacle);
  if (a.hasObstacle && b.hasObstacle) {
    EXPECT_EQ(a.obstacle.center, b.obstacle.center);
    EXPECT_EQ(a.obstacle.radius, b.obstacle.radius);
  }
  EXPECT_EQ(a.maxCommands, b.maxCommands);
  EXPECT_EQ(a.eta, b.eta);
  EXPECT_EQ(a.maxSpeed, b.maxSpeed);
  EXPECT_EQ(a.jacobianMarkers, b.jacobianMarkers);
  expectSameModel(a.plant, b.plant, "plant");
  expectSameModel(a.controller, b.controller, "controller");
  EXPECT_EQ(a.loop, b.loop);
  EXPECT_EQ(a.robotTicks, b.robotTicks);
  EXPECT_EQ(a.maxLead, b.maxLead);
}

engine::Scenario roundTrip(const engine::Scenario& s) {
  const std::string text = toScenarioJson(s);
  auto back = parseScenarioJson(text, "written.json");
  EXPECT_TRUE(back.ok()) << back.error() << "\n" << text;
  return back.ok() ? *back : engine::Scenario{};
}

// The ```json block of a documentation page.
std::string firstJsonBlock(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string page = ss.str();
  const auto open = page.find("```json\n");
  if (open == std::string::npos) return {};
  const auto start = open + 8;
  const auto end = page.find("```", start);
  return end == std::string::npos ? std::string{} : page.substr(start, end - start);
}

}  // namespace

TEST(ScenarioFile, WrittenPaperScenarioReadsBackFieldByField) {
  const engine::Scenario paper = engine::paperScenario();
  expectSameScenario(roundTrip(paper), paper);
  // The documented form: nested keys, SI units.
  const auto j = nlohmann::json::parse(toScenarioJson(paper));
  EXPECT_EQ(j["plant"]["tissue"]["E"].get<double>(), 1300.0);
  EXPECT_EQ(j["controller"]["d_n"].get<double>(), 0.007);
  EXPECT_EQ(j["controller"]["max_speed"].get<double>(), 0.025);
  EXPECT_EQ(j["plant"]["tissue"]["cells"], nlohmann::json::parse("[24, 6, 3]"));
  EXPECT_EQ(j["obstacle"]["radius"].get<double>(), 0.003);
  EXPECT_EQ(j["trajectory"]["points"].size(), 17u);
  EXPECT_EQ(j["loop"]["mode"], "synchronous");
}

TEST(ScenarioFile, EveryChangedFieldIsWrittenAndReadBackExactly) {
  const engine::Scenario paper = engine::paperScenario();
  engine::Scenario s = paper;
  s.name = "every \"field\" changed, ünïcode";
  // Values whose shortest decimal form needs 16–17 digits.
  s.trajectory = {{0.1 / 3, 0.03 + 1e-17, 0.005}, {0.04, 0.1 + 0.2 - 0.3 + 0.03, 0.004999999999999999},
                  {2.0 / 30, 0.036, 0.0051}};
  s.obstacle.center = {0.05, 0.0212345678901234, 0.0049};
  s.obstacle.radius = 1.0 / 700;
  s.maxCommands = 321;
  s.eta = 0.35;
  s.maxSpeed = 0.0125;
  s.jacobianMarkers = engine::JacobianMarkers::forces;
  s.loop = engine::LoopMode::threaded;
  s.robotTicks = 7;
  s.maxLead = 3;
  auto change = [](engine::ModelParameters& m, double k) {
    m.tissueE = 1300.0 * k / 3;
    m.tissueNu = 0.4 + k / 1000;
    m.cells = {10 + static_cast<int>(k), 5, 2};
    m.solver = engine::TissueSolverMode::exact;
    m.stepLength = 0.5 + k / 20;
    m.maxStepMove = 1e-3 / k;
    m.muN = 0.1 * k / 7;
    m.dN = 0.0123456789 * k;
    m.needleE = 1.9e11 + k;
    m.markerNoise = 1e-4 / k;
    m.markerLatency = static_cast<int>(k);
    m.markerSeed = 40000u + static_cast<unsigned>(k);
    m.holdMarkers = true;
    m.newtonIterations = 10 + static_cast<int>(k);
    m.newtonTolerance = 1e-7 * k;
    m.axialLaw = engine::InsertionParameters::AxialLaw::coulomb;
    m.needleTangent = engine::BeamTangent::full;
    m.tissueTangent = engine::TissueTangent::full;
  };
  change(s.plant, 1);
  change(s.controller, 2);
  // The test sees the writer miss a field only if the field differs from the paper's.
  EXPECT_NE(s.plant.tissueE, paper.plant.tissueE);
  EXPECT_NE(s.controller.markerNoise, paper.controller.markerNoise);
  EXPECT_NE(s.plant.markerLatency, paper.plant.markerLatency);
  EXPECT_NE(s.plant.muN, s.controller.muN);
  expectSameScenario(roundTrip(s), s);

  engine::Scenario none = s;
  none.hasObstacle = false;
  expectSameScenario(roundTrip(none), none);
  EXPECT_TRUE(nlohmann::json::parse(toScenarioJson(none))["obstacle"].is_null());
}

// A recording written before solver.step_length and controller.jacobian_markers existed holds every
// other field; replaying it must re-simulate with the values of its time (full steps, held markers),
// not with today's defaults, while a recording that has the keys keeps them.
TEST(ScenarioFile, RecordedScenarioWithoutTheNewerKeysGetsTheValuesOfItsTime) {
  engine::Scenario s = engine::paperScenario();
  s.plant.holdMarkers = true;
  auto j = nlohmann::json::parse(toScenarioJson(s));
  for (const char* side : {"plant", "controller"}) {
    j[side]["solver"].erase("step_length");
    j[side]["solver"].erase("max_step_move");
  }
  j["controller"].erase("jacobian_markers");
  j["loop"].erase("max_lead");
  const std::string old = j.dump();
  auto recorded = parseRecordedScenarioJson(old, "old recording");
  ASSERT_TRUE(recorded.ok()) << recorded.error();
  EXPECT_EQ(recorded->plant.stepLength, 1.0);
  EXPECT_EQ(recorded->controller.stepLength, 1.0);
  EXPECT_EQ(recorded->jacobianMarkers, engine::JacobianMarkers::held);
  EXPECT_EQ(recorded->plant.maxStepMove, 0.0);  // no step cut then
  EXPECT_EQ(recorded->maxLead, 3);              // the lead the threaded loop allowed then
  EXPECT_TRUE(recorded->plant.holdMarkers);
  auto plain = parseScenarioJson(old, "a scenario file");
  ASSERT_TRUE(plain.ok()) << plain.error();
  EXPECT_EQ(plain->controller.stepLength, 0.7);
  EXPECT_EQ(plain->maxLead, engine::paperScenario().maxLead);
  EXPECT_EQ(plain->jacobianMarkers, engine::JacobianMarkers::forces);
  auto current = parseRecordedScenarioJson(toScenarioJson(engine::paperScenario()), "new recording");
  ASSERT_TRUE(current.ok()) << current.error();
  expectSameScenario(*current, engine::paperScenario());
  EXPECT_FALSE(parseRecordedScenarioJson("{", "broken").ok());
}

TEST(ScenarioFile, TheDocumentedExampleReadsTheSameAfterWriting) {
  const std::string example = firstJsonBlock(NEEDLESTEER_TEST_DATA_DIR "/../../docs/scenario-format.md");
  ASSERT_FALSE(example.empty()) << "no ```json block in docs/scenario-format.md";
  auto r = parseScenarioJson(example, "docs/scenario-format.md");
  ASSERT_TRUE(r.ok()) << r.error();
  // The values the page shows.
  EXPECT_EQ(r->name, "softer-controller");
  EXPECT_EQ(r->plant.tissueE, 1300.0);
  EXPECT_EQ(r->controller.tissueE, 1040.0);
  EXPECT_EQ(r->plant.markerNoise, 1e-4);
  EXPECT_EQ(r->controller.markerNoise, 0.0);
  EXPECT_EQ(r->plant.markerSeed, 7u);
  EXPECT_EQ(r->controller.muN, 0.1);
  EXPECT_EQ(r->plant.dN, 0.007);
  ASSERT_EQ(r->trajectory.size(), 3u);
  EXPECT_EQ(r->trajectory[1], engine::Vec3(0.04, 0.0325, 0.005));
  expectSameScenario(roundTrip(*r), *r);
}

namespace needlesteer::io {
namespace {

// Issue 18's attacks on the scenario parser: each was accepted (or crashed) before.
TEST(ScenarioFileLimits, AKeyGivenTwiceIsRefusedWithItsPath) {
  auto r = parseScenarioJson(R"({"plant": {"tissue": {"E": 1000, "E": 2000}}})", "twice.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("twice.json: /plant/tissue/E: key given more than once"), std::string::npos) << r.error();
  EXPECT_FALSE(parseScenarioJson(R"({"name": "a", "name": "b"})", "n.json").ok());
}

TEST(ScenarioFileLimits, ValuesNoSetUpCouldMeanAreRefusedWithTheRealLimit) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"controller": {"max_speed": 1e308}})", "'controller.max_speed': must be in (0, 1] m/s"},
      {R"({"markers": {"noise": 1e300}})", "'markers.noise': must be in [0, 0.01] m"},
      {R"({"markers": {"latency": 1000000000}})", "'markers.latency': expected an integer in [0, 1000]"},
      {R"({"max_commands": 2147483646})", "'max_commands': expected an integer in [1, 1000000]"},
      {R"({"model": {"tissue": {"E": 1e300}}})", "'tissue.E': must be in (0, 1e+09] Pa"},
  };
  for (const auto& [text, expected] : cases) {
    auto r = parseScenarioJson(text, "limits.json");
    ASSERT_FALSE(r.ok()) << text;
    EXPECT_NE(r.error().find(expected), std::string::npos) << text << ": " << r.error();
  }
  EXPECT_TRUE(parseScenarioJson(R"({"max_commands": 1000000, "markers": {"latency": 1000}})", "ok.json").ok());
}

TEST(ScenarioFileLimits, ABoxTooLargeForThisMachineIsRefusedBeforeAnythingIsAllocated) {
  // Inside tissue.cells' range [1, 200]; 200 × 100 × 50 took bad_alloc (SIGABRT) here before. This box
  // (8 million cells, 752 GB at the measured 47 KB per cell and simulation) is too large for any machine
  // that runs these tests.
  auto r = parseScenarioJson(R"({"tissue": {"cells": [200, 200, 200]}})", "cells.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("need about 752.0 GB"), std::string::npos) << r.error();
  EXPECT_NE(r.error().find("more than half of this machine's"), std::string::npos) << r.error();
}

TEST(ScenarioFileLimits, AHugeKeyIsNotEchoedWhole) {
  const std::string key(1000000, 'k');
  auto r = parseScenarioJson("{\"" + key + "\": 1}", "key.json");
  ASSERT_FALSE(r.ok());
  EXPECT_LT(r.error().size(), 200u) << r.error().substr(0, 300);
  EXPECT_NE(r.error().find("(1000000 bytes)"), std::string::npos) << r.error().substr(0, 300);
}

}  // namespace
}  // namespace needlesteer::io
