// A simulation's geometry in a scenario file (docs/scenario-format.md, "The model's geometry"): read from a
// mesh file (relative to the scenario's folder) or inline, written inline by toScenarioJson and read back
// field by field (mesh and markers bit for bit, one pointer when both simulations share it), absent from
// a box scenario's text, and every error naming the file, the JSON path and the reason.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "needlesteer/io/files/scenario_file.hpp"
#include "needlesteer/io/meshing/tet_mesh_file.hpp"
#include "temp_dir.hpp"

using namespace needlesteer;
using namespace needlesteer::io;
using engine::Vec3;

namespace {

const std::string kData = NEEDLESTEER_TEST_DATA_DIR "/scenarios/";

// A foam that is not the paper's: 80 × 40 × 15 mm, 8 × 4 × 3 cells, two regions (x < 40 mm and beyond),
// fixed at its corner edges, 4 markers on its top face, the needle's tip 0.5 mm before the x = 0 face
// pointing +x.
std::shared_ptr<const engine::ModelGeometry> boxGeometry(std::array<int, 3> cells = {8, 4, 3}) {
  engine::ModelGeometry g;
  g.source = "test box 80 x 40 x 15 mm";
  g.mesh = engine::makeBoxTetMesh({0.08, 0.04, 0.015}, cells);
  for (int e = 0; e < g.mesh.tetCount(); ++e) {
    Vec3 c = Vec3::Zero();
    for (int n : g.mesh.tets[static_cast<std::size_t>(e)])
      c += g.mesh.nodes[static_cast<std::size_t>(n)] / 4.0;
    g.mesh.regions.push_back(c.x() > 0.04 ? 1 : 0);
  }
  auto supports = engine::selectSupports(g.mesh, engine::SupportSelector{});
  EXPECT_TRUE(supports.ok()) << supports.error();
  g.supports = *supports;
  // Values whose shortest decimal form is long.
  g.markers = {{0.02, 0.01, 0.015}, {0.06, 0.01, 0.015}, {0.02, 0.03, 0.015}, {0.1 / 3, 0.07 / 3, 0.015}};
  g.markerSnapDistance = 0.0025;
  g.needle.length = 0.1;
  g.needle.outerDiameter = 0.9e-3;
  g.needle.innerDiameter = 0.6e-3;
  g.needle.beamCount = 20;
  g.needleBase = engine::needleStartPose({-0.0005, 0.02, 0.0075}, Vec3::UnitX(), g.needle.length, 0.0);
  auto made = engine::makeModelGeometry(std::move(g));
  EXPECT_TRUE(made.ok()) << made.error();
  return made.ok() ? *made : nullptr;
}

engine::Scenario boxScenario(std::shared_ptr<const engine::ModelGeometry> plant,
                             std::shared_ptr<const engine::ModelGeometry> controller) {
  engine::Scenario s = engine::paperScenario();
  s.name = "box 80 x 40 x 15";
  s.trajectory = {{0.001, 0.02, 0.0075}, {0.04, 0.022, 0.0075}, {0.07, 0.026, 0.0075}};
  s.hasObstacle = false;
  s.plant.geometry = std::move(plant);
  s.controller.geometry = std::move(controller);
  return s;
}

Vec3 tipOf(const engine::ModelGeometry& g) {
  return g.needleBase.position + g.needleBase.orientation * Vec3(g.needle.length, 0, 0);
}

void expectSameGeometry(const engine::ModelGeometry& a, const engine::ModelGeometry& b,
                        const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(a.source, b.source);
  ASSERT_EQ(a.mesh.nodes.size(), b.mesh.nodes.size());
  for (std::size_t i = 0; i < a.mesh.nodes.size(); ++i) {
    ASSERT_EQ(a.mesh.nodes[i], b.mesh.nodes[i]) << "node " << i;  // bit for bit
  }
  EXPECT_EQ(a.mesh.tets, b.mesh.tets);
  EXPECT_EQ(a.mesh.regions, b.mesh.regions);
  EXPECT_EQ(a.supports, b.supports);
  ASSERT_EQ(a.markers.size(), b.markers.size());
  for (std::size_t k = 0; k < a.markers.size(); ++k) EXPECT_EQ(a.markers[k], b.markers[k]) << "M" << k;
  EXPECT_EQ(a.markerSnapDistance, b.markerSnapDistance);
  EXPECT_EQ(a.needle.length, b.needle.length);
  EXPECT_EQ(a.needle.outerDiameter, b.needle.outerDiameter);
  EXPECT_EQ(a.needle.innerDiameter, b.needle.innerDiameter);
  EXPECT_EQ(a.needle.beamCount, b.needle.beamCount);
  // The tip and direction are written; the base pose comes back to rounding.
  EXPECT_LT((a.needleBase.position - b.needleBase.position).norm(), 1e-15);
  EXPECT_LT(a.needleBase.orientation.angularDistance(b.needleBase.orientation), 1e-12);
  EXPECT_LT((tipOf(a) - tipOf(b)).norm(), 1e-15);
  ASSERT_EQ(a.embeddedMarkers.size(), b.embeddedMarkers.size());
  for (std::size_t k = 0; k < a.embeddedMarkers.size(); ++k) {
    EXPECT_EQ(a.embeddedMarkers[k].tet, b.embeddedMarkers[k].tet) << "M" << k;
    EXPECT_EQ(a.embeddedMarkers[k].nodes, b.embeddedMarkers[k].nodes) << "M" << k;
    EXPECT_EQ(a.embeddedMarkers[k].weights, b.embeddedMarkers[k].weights) << "M" << k;
  }
}

// The written scenario of boxScenario with both simulations on boxGeometry(), as JSON to change.
nlohmann::json sharedBoxJson() {
  const auto g = boxGeometry();
  return nlohmann::json::parse(toScenarioJson(boxScenario(g, g)));
}

// The ```json block of a documentation page that holds `needle`.
std::string jsonBlockWith(const std::string& path, const std::string& needle) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string page = ss.str();
  for (auto open = page.find("```json\n"); open != std::string::npos;
       open = page.find("```json\n", open + 1)) {
    const auto start = open + 8;
    const auto end = page.find("```", start);
    if (end == std::string::npos) break;
    const std::string block = page.substr(start, end - start);
    if (block.find(needle) != std::string::npos) return block;
  }
  return {};
}

void expectError(const nlohmann::json& j, const std::vector<std::string>& parts) {
  auto r = parseScenarioJson(j.dump(), "my_scenario.json");
  ASSERT_FALSE(r.ok()) << "accepted";
  EXPECT_NE(r.error().find("my_scenario.json: "), std::string::npos) << r.error();
  for (const auto& p : parts)
    EXPECT_NE(r.error().find(p), std::string::npos) << "'" << p << "' not in: " << r.error();
}

}  // namespace

TEST(ScenarioGeometry, SharedGeometryIsWrittenOnceAndReadBackFieldByField) {
  const auto g = boxGeometry();
  ASSERT_TRUE(g);
  const engine::Scenario s = boxScenario(g, g);
  const std::string text = toScenarioJson(s);
  const auto j = nlohmann::json::parse(text);
  ASSERT_TRUE(j.contains("model")) << text.substr(0, 2000);
  ASSERT_TRUE(j["model"].contains("geometry"));
  EXPECT_FALSE(j["plant"].contains("geometry"));
  EXPECT_FALSE(j["controller"].contains("geometry"));
  // Inline, in metres, supports resolved to their indices.
  const auto& gj = j["model"]["geometry"];
  EXPECT_EQ(gj["source"], "test box 80 x 40 x 15 mm");
  EXPECT_EQ(gj["mesh"]["nodes"].size(), g->mesh.nodes.size());
  EXPECT_EQ(gj["mesh"]["tets"].size(), g->mesh.tets.size());
  EXPECT_EQ(gj["mesh"]["regions"].size(), g->mesh.tets.size());
  EXPECT_EQ(gj["supports"]["indices"].get<std::vector<int>>(), g->supports);
  EXPECT_EQ(gj["markers"].size(), 4u);
  EXPECT_EQ(gj["marker_snap_distance"].get<double>(), 0.0025);
  EXPECT_EQ(gj["needle"]["beams"].get<int>(), 20);
  const Vec3 tip(gj["needle"]["tip"][0].get<double>(), gj["needle"]["tip"][1].get<double>(),
                 gj["needle"]["tip"][2].get<double>());
  EXPECT_LT((tip - Vec3(-0.0005, 0.02, 0.0075)).norm(), 1e-15);
  EXPECT_LT((Vec3(gj["needle"]["direction"][0].get<double>(), gj["needle"]["direction"][1].get<double>(),
                  gj["needle"]["direction"][2].get<double>()) -
             Vec3::UnitX())
                .norm(),
            1e-15);
  // One row a line, not one number a line.
  const auto lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  EXPECT_LT(lines, g->mesh.nodes.size() + g->mesh.tets.size() + 200) << "lines: " << lines;
  EXPECT_NE(text.find("\"nodes\": [\n          [0.0,0.0,0.0],\n"), std::string::npos) << text.substr(0, 600);

  auto back = parseScenarioJson(text, "written.json");
  ASSERT_TRUE(back.ok()) << back.error();
  ASSERT_TRUE(back->plant.geometry);
  EXPECT_EQ(back->plant.geometry, back->controller.geometry);  // still one geometry
  expectSameGeometry(*g, *back->plant.geometry, "shared");
  // The rest of the scenario as before.
  EXPECT_EQ(back->trajectory, s.trajectory);
  EXPECT_FALSE(back->hasObstacle);
  EXPECT_EQ(back->plant.cells, s.plant.cells);  // kept, unused with a geometry
  // The simulations are built from it, not from tissue.cells.
  EXPECT_EQ(engine::sceneDescription(back->plant).mesh.nodeCount(), g->mesh.nodeCount());
  // A recording of it replays the same geometry.
  auto recorded = parseRecordedScenarioJson(text, "recording");
  ASSERT_TRUE(recorded.ok()) << recorded.error();
  ASSERT_TRUE(recorded->controller.geometry);
  expectSameGeometry(*g, *recorded->controller.geometry, "recorded");
  // And written again, it reads back the same once more.
  auto twice = parseScenarioJson(toScenarioJson(*back), "twice.json");
  ASSERT_TRUE(twice.ok()) << twice.error();
  expectSameGeometry(*g, *twice->plant.geometry, "twice");
}

TEST(ScenarioGeometry, EachSimulationKeepsItsOwnGeometry) {
  const auto plant = boxGeometry({16, 8, 3});  // a finer plant
  const auto controller = boxGeometry();
  ASSERT_TRUE(plant && controller);
  const std::string text = toScenarioJson(boxScenario(plant, controller));
  const auto j = nlohmann::json::parse(text);
  EXPECT_FALSE(j.contains("model"));
  EXPECT_TRUE(j["plant"].contains("geometry"));
  EXPECT_TRUE(j["controller"].contains("geometry"));
  auto back = parseScenarioJson(text, "written.json");
  ASSERT_TRUE(back.ok()) << back.error();
  expectSameGeometry(*plant, *back->plant.geometry, "plant");
  expectSameGeometry(*controller, *back->controller.geometry, "controller");

  // Only one side with a geometry: the other stays the paper's box.
  auto one = parseScenarioJson(toScenarioJson(boxScenario(plant, nullptr)), "one.json");
  ASSERT_TRUE(one.ok()) << one.error();
  ASSERT_TRUE(one->plant.geometry);
  EXPECT_EQ(one->plant.geometry->mesh.nodeCount(), plant->mesh.nodeCount());
  EXPECT_FALSE(one->controller.geometry);

  // "model" for both, then a side's own: null is the paper's box.
  auto file = sharedBoxJson();
  file["plant"]["geometry"] = nullptr;
  auto mixed = parseScenarioJson(file.dump(), "mixed.json");
  ASSERT_TRUE(mixed.ok()) << mixed.error();
  EXPECT_FALSE(mixed->plant.geometry);
  ASSERT_TRUE(mixed->controller.geometry);
  EXPECT_EQ(mixed->controller.geometry->mesh.nodeCount(), controller->mesh.nodeCount());
}

TEST(ScenarioGeometry, BoxScenarioIsWrittenWithoutGeometry) {
  const engine::Scenario paper = engine::paperScenario();
  const std::string text = toScenarioJson(paper);
  EXPECT_EQ(text.find("geometry"), std::string::npos);
  const auto j = nlohmann::json::parse(text);
  EXPECT_FALSE(j.contains("model"));
  EXPECT_FALSE(j["plant"].contains("geometry"));
  EXPECT_FALSE(j["controller"].contains("geometry"));
  auto back = parseScenarioJson(text, "paper.json");
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_FALSE(back->plant.geometry);
  EXPECT_FALSE(back->controller.geometry);
  // A recording from before geometries: the paper's box.
  auto recorded = parseRecordedScenarioJson(text, "old recording");
  ASSERT_TRUE(recorded.ok()) << recorded.error();
  EXPECT_FALSE(recorded->plant.geometry);
  EXPECT_FALSE(recorded->controller.geometry);
}

TEST(ScenarioGeometry, NameHoldingAPlaceholderStillRoundTrips) {
  const auto g = boxGeometry({4, 2, 1});
  ASSERT_TRUE(g);
  engine::Scenario s = boxScenario(g, g);
  s.name = std::string("\x01needlesteer:array:0\x01");
  auto back = parseScenarioJson(toScenarioJson(s), "odd.json");
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back->name, s.name);
  expectSameGeometry(*g, *back->plant.geometry, "odd name");
}

TEST(ScenarioGeometry, MeshFileIsTakenFromTheScenarioFolder) {
  // tests/data/scenarios/small_foam.json names "small_foam.msh" (Gmsh 2.2, mm, two physical volumes).
  auto r = loadScenario(kData + "small_foam.json");
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_TRUE(r->plant.geometry);
  EXPECT_EQ(r->plant.geometry, r->controller.geometry);
  const engine::ModelGeometry& g = *r->plant.geometry;
  EXPECT_NE(g.source.find("small_foam.msh"), std::string::npos) << g.source;
  ASSERT_EQ(g.mesh.nodeCount(), 12);
  EXPECT_EQ(g.mesh.tetCount(), 12);
  EXPECT_LT((g.mesh.nodes[2] - Vec3(0.04, 0, 0)).norm(), 1e-15);  // scale 0.001
  EXPECT_EQ(*std::max_element(g.mesh.regions.begin(), g.mesh.regions.end()), 1);
  // Corner edges: the 8 nodes at x = 0 and x = 40 mm, not the middle ones.
  EXPECT_EQ(g.supports, (std::vector<int>{0, 2, 3, 5, 6, 8, 9, 11}));
  ASSERT_EQ(g.markers.size(), 3u);
  EXPECT_EQ(g.markers[2], Vec3(0.02, 0.015, 0.01));
  EXPECT_EQ(g.markerSnapDistance, 3e-3);  // the default
  EXPECT_EQ(g.needle.length, engine::NeedleProperties{}.length);
  EXPECT_EQ(g.needle.beamCount, engine::NeedleProperties{}.beamCount);
  EXPECT_LT((tipOf(g) - Vec3(-0.0005, 0.01, 0.005)).norm(), 1e-15);
  EXPECT_EQ(r->plant.tissueE, 1500.0);  // the other model keys as before
  EXPECT_EQ(r->controller.tissueE, 1500.0);
  EXPECT_FALSE(r->hasObstacle);
  // Written, it is inline: it reads back without the file.
  auto back = parseScenarioJson(toScenarioJson(*r), "written.json");
  ASSERT_TRUE(back.ok()) << back.error();
  expectSameGeometry(g, *back->plant.geometry, "from .msh");
}

TEST(ScenarioGeometry, TheDocumentedExampleIsTheProjectFile) {
  const std::string example =
      jsonBlockWith(NEEDLESTEER_TEST_DATA_DIR "/../../docs/scenario-format.md", "\"geometry\"");
  ASSERT_FALSE(example.empty()) << "no ```json block with a geometry in docs/scenario-format.md";
  auto doc = parseScenarioJson(example, "docs/scenario-format.md", kData);
  ASSERT_TRUE(doc.ok()) << doc.error();
  auto file = loadScenario(kData + "small_foam.json");
  ASSERT_TRUE(file.ok()) << file.error();
  EXPECT_EQ(nlohmann::json::parse(example), nlohmann::json::parse(std::ifstream(kData + "small_foam.json")));
  expectSameGeometry(*file->plant.geometry, *doc->plant.geometry, "documented");
}

TEST(ScenarioGeometry, VtuFileInMillimetresWithFaceSupports) {
  test::TempDir dir("scenario_geometry_vtu");
  ASSERT_TRUE(
      writeVtuTetMesh(engine::makeBoxTetMesh({80, 40, 15}, {8, 4, 3}), (dir / "foam.vtu").string()).ok());
  const std::string path = dir.write("case.json", R"({
    "plant": {"geometry": {
      "mesh": {"file": "foam.vtu", "scale": 0.001},
      "supports": {"faces": ["length-"]},
      "markers": [[0.02, 0.01, 0.015], [0.06, 0.01, 0.015], [0.04, 0.03, 0.015]],
      "marker_snap_distance": 0.002,
      "needle": {"length": 0.1, "outer_diameter": 0.001, "inner_diameter": 0, "beams": 12,
                 "tip": [-0.001, 0.02, 0.0075], "direction": [2, 0, 0]}
    }},
    "trajectory": {"points": [[0.001, 0.02, 0.0075], [0.04, 0.022, 0.0075]]}
  })");
  auto r = readScenarioFile(path);
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_TRUE(r->plant.geometry);
  EXPECT_FALSE(r->controller.geometry);  // the paper's box
  const engine::ModelGeometry& g = *r->plant.geometry;
  EXPECT_EQ(g.mesh.nodeCount(), 9 * 5 * 4);
  EXPECT_EQ(g.mesh.tetCount(), 6 * 8 * 4 * 3);
  EXPECT_LT((g.mesh.nodes.back() - Vec3(0.08, 0.04, 0.015)).norm(), 1e-15);
  ASSERT_EQ(g.supports.size(), 5u * 4u);  // the x = 0 face
  for (int n : g.supports) EXPECT_EQ(g.mesh.nodes[static_cast<std::size_t>(n)].x(), 0.0) << n;
  EXPECT_EQ(g.markerSnapDistance, 0.002);
  EXPECT_EQ(g.needle.length, 0.1);
  EXPECT_EQ(g.needle.innerDiameter, 0.0);
  EXPECT_EQ(g.needle.beamCount, 12);
  // The base is the tip less the needle's length along the (normalised) direction.
  EXPECT_LT((g.needleBase.position - Vec3(-0.101, 0.02, 0.0075)).norm(), 1e-15);
  EXPECT_LT((g.needleBase.orientation * Vec3::UnitX() - Vec3::UnitX()).norm(), 1e-15);
  EXPECT_NE(g.source.find("foam.vtu"), std::string::npos) << g.source;
}

TEST(ScenarioGeometry, ErrorsNameTheFileThePathAndTheReason) {
  {
    auto j = sharedBoxJson();
    j["model"]["geometry"]["supports"] = {{"faces", {"top"}}};
    expectError(j, {"/model/geometry/supports", "unknown face 'top'"});
  }
  {
    auto j = sharedBoxJson();
    j["model"]["geometry"]["markers"][3] = {0.02, 0.01, 0.025};  // 10 mm above the top face
    expectError(j, {"/model/geometry/markers/3", "marker M3", "10.00 mm from the mesh"});
  }
  {
    auto j = sharedBoxJson();
    j["model"]["geometry"]["supports"] = {{"inside_box", {{"min", {1, 1, 1}}, {"max", {2, 2, 2}}}}};
    expectError(j, {"/model/geometry/supports", "selects no node"});
  }
  {
    auto j = sharedBoxJson();
    j["model"]["geometry"]["needle"]["tip"] = {0.01, 0.02, 0.0075};
    expectError(j, {"/model/geometry/needle/tip", "inside"});
  }
  {
    auto j = sharedBoxJson();
    j["model"]["geometry"]["mesh"]["nodes"][5] = {0.01, 0.02};
    expectError(j, {"/model/geometry/mesh/nodes/5", "array of 3 numbers"});
    j["model"]["geometry"]["mesh"]["nodes"][5] = {0.01, "0.02", 0};
    expectError(j, {"/model/geometry/mesh/nodes/5/1", "must be a number"});
  }
  {
    // Refused on its size, before its values are read.
    auto j = sharedBoxJson();
    j["model"]["geometry"]["mesh"]["tets"] = "TETS";
    std::string text = j.dump();
    std::string tets = "[";
    for (int e = 0; e < 2'000'001; ++e) tets += e ? ",[]" : "[]";
    text.replace(text.find("\"TETS\""), 6, tets + "]");
    auto r = parseScenarioJson(text, "my_scenario.json");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(
        r.error().find(
            "my_scenario.json: /model/geometry/mesh/tets: has 2000001 tetrahedra, more than the 2000000"),
        std::string::npos)
        << r.error();
  }
  {
    auto j = sharedBoxJson();
    j["model"]["geometry"]["marker"] = j["model"]["geometry"]["markers"];
    expectError(j, {"/model/geometry/marker", "unknown key", "did you mean \"markers\""});
  }
  {
    auto j = sharedBoxJson();
    j["controller"]["geometry"] = j["model"]["geometry"];
    j["controller"]["geometry"]["needle"].erase("tip");
    expectError(j, {"/controller/geometry/needle/tip", "is required"});
  }
  {
    auto j = sharedBoxJson();
    j["model"]["geometry"]["mesh"]["file"] = "foam.msh";
    expectError(j, {"/model/geometry/mesh", "give either \"file\""});
  }
  {
    auto j = sharedBoxJson();
    j["geometry"] = j["model"]["geometry"];
    expectError(j, {"geometry", "belongs in \"model\""});
  }
  {
    auto r = parseScenarioJson(std::string(100000, '['), "deep.json");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().find("deep.json: "), std::string::npos) << r.error();
    EXPECT_NE(r.error().find("64 levels"), std::string::npos) << r.error();
  }
  // A mesh file that is not there: its path (in the scenario's folder) and the JSON path.
  test::TempDir dir("scenario_geometry_missing");
  const std::string path = dir.write("case.json", R"({"model": {"geometry": {
    "mesh": {"file": "no_such.msh", "scale": 0.001},
    "markers": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
    "needle": {"tip": [-1, 0, 0], "direction": [1, 0, 0]}}}})");
  auto r = readScenarioFile(path);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find(path + ": /model/geometry/mesh/file: "), std::string::npos) << r.error();
  EXPECT_NE(r.error().find((dir / "no_such.msh").string()), std::string::npos) << r.error();
  EXPECT_NE(r.error().find("no such file"), std::string::npos) << r.error();
}
