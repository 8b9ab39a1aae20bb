// Scene files: the examples parse, the three mesh sources agree, every mistake gets a message naming the
// file and the JSON path (or the line, or the element), and the physics through a file matches beam theory.
#include "needlesteer/io/files/scene_file.hpp"
#include "needlesteer/io/meshing/tet_mesh_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "needlesteer/engine/paper_scene.hpp"

namespace ne = needlesteer::engine;
namespace nio = needlesteer::io;

namespace {

const std::string kScenes = std::string(NEEDLESTEER_TEST_DATA_DIR) + "/scenes";

std::string scenePath(const std::string& name) { return kScenes + "/" + name; }

// A fresh folder for files written by a test.
std::filesystem::path scratchDir(const std::string& name) {
  auto dir = std::filesystem::path(NEEDLESTEER_BINARY_DIR) / "test_scratch" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

// The error of parsing `text` (which must fail).
std::string parseError(const std::string& text, const std::string& baseDir = kScenes) {
  auto f = nio::parseSceneJson(text, baseDir, "scene.json");
  EXPECT_FALSE(f.ok()) << "parsed without error:\n" << text;
  return f.ok() ? std::string() : f.error();
}

std::string loadError(const std::string& name) {
  auto f = nio::loadSceneFile(scenePath(name));
  EXPECT_FALSE(f.ok()) << name << " loaded without error";
  return f.ok() ? std::string() : f.error();
}

void expectSameMesh(const ne::TetMesh& a, const ne::TetMesh& b, const std::string& what) {
  ASSERT_EQ(a.nodeCount(), b.nodeCount()) << what;
  ASSERT_EQ(a.tets, b.tets) << what;
  EXPECT_EQ(a.regions, b.regions) << what;
  for (int i = 0; i < a.nodeCount(); ++i)
    EXPECT_LT((a.nodes[static_cast<size_t>(i)] - b.nodes[static_cast<size_t>(i)]).norm(), 1e-15) << what << " node " << i;
}

// A minimal valid scene with `extra` top-level members (a JSON fragment ending in a comma, or empty).
std::string withBox(const std::string& extra) {
  return "{" + extra + R"( "mesh": { "box": { "size": [0.01, 0.01, 0.01], "cells": [2, 2, 1] } }, "fixed_nodes": "box_corners" })";
}

}  // namespace

TEST(SceneFile, EveryExampleParsesAndBuildsAScene) {
  for (const char* name : {"cantilever_needle.json", "paper_insertion.json", "unit_cube.json"}) {
    auto f = nio::loadSceneFile(scenePath(name));
    ASSERT_TRUE(f.ok()) << f.error();
    EXPECT_EQ(f->sourceName, scenePath(name));
    auto s = nio::createScene(*f);
    ASSERT_TRUE(s.ok()) << name << ": " << s.error();
    EXPECT_FALSE(f->report.empty()) << name;
  }
}

TEST(SceneFile, PaperInsertionIsThePapersSceneAndPushes20mm) {
  auto f = nio::loadSceneFile(scenePath("paper_insertion.json"));
  ASSERT_TRUE(f.ok()) << f.error();
  const ne::SceneDescription ref = ne::paperSceneDescription();
  const auto& d = f->description;
  EXPECT_EQ(d.mesh.tetCount(), 2592);
  expectSameMesh(d.mesh, ref.mesh, "box mesh");
  EXPECT_EQ(d.fixedNodes, ref.fixedNodes);
  ASSERT_EQ(d.materials.size(), 1u);
  EXPECT_DOUBLE_EQ(d.materials[0].youngModulus, 1300.0);
  EXPECT_LT((d.needleBase.position - ref.needleBase.position).norm(), 1e-15);
  EXPECT_LT(d.needleBase.orientation.angularDistance(ref.needleBase.orientation), 1e-12);
  ASSERT_EQ(d.markers.size(), ref.markers.size());
  Eigen::Matrix3Xd rest(3, ref.mesh.nodeCount());
  for (int i = 0; i < ref.mesh.nodeCount(); ++i) rest.col(i) = ref.mesh.nodes[static_cast<size_t>(i)];
  for (size_t i = 0; i < d.markers.size(); ++i)
    EXPECT_LT((d.markers[i].position(rest) - ref.markers[i].position(rest)).norm(), 1e-12) << "marker " << i;
  EXPECT_EQ(f->steps, 80);
  ASSERT_TRUE(f->push.has_value());
  const ne::Vec3 moved = f->robotPoseAt(f->steps).position - d.needleBase.position;
  EXPECT_NEAR(moved.x(), 0.020, 1e-15);
  EXPECT_NEAR(moved.tail<2>().norm(), 0.0, 1e-15);
  ASSERT_EQ(f->report.size(), 4u);
  EXPECT_EQ(f->report[2].kind, nio::ReportPoint::Kind::Marker);
  EXPECT_EQ(f->report[2].index, 12);
}

TEST(SceneFile, InlineMshV22MshV41AndVtuGiveTheSameMesh) {
  auto inlineFile = nio::loadSceneFile(scenePath("unit_cube.json"));
  ASSERT_TRUE(inlineFile.ok()) << inlineFile.error();
  const ne::TetMesh& ref = inlineFile->description.mesh;
  ASSERT_EQ(ref.tetCount(), 6);
  EXPECT_NEAR(ref.totalVolume(), 1e-6, 1e-18);

  for (const char* msh : {"unit_cube_v22.msh", "unit_cube_v41.msh"}) {
    // Through a scene file: the path is relative to the scene's folder, the file is in millimetres.
    auto f = nio::parseSceneJson(std::string(R"({ "mesh": { "file": ")") + msh + R"(", "scale": 0.001 },
                                     "materials": [{}, {}], "fixed_nodes": [0, 1, 2, 3] })",
                                 kScenes, "cube.json");
    ASSERT_TRUE(f.ok()) << f.error();
    expectSameMesh(f->description.mesh, ref, msh);
  }

  const auto dir = scratchDir("scene_file_vtu");
  const std::string vtu = (dir / "cube.vtu").string();
  ASSERT_TRUE(nio::writeVtuTetMesh(ref, vtu).ok());
  auto f = nio::parseSceneJson(R"({ "mesh": { "file": "cube.vtu" }, "materials": [{}, {}], "fixed_nodes": [0, 1, 2, 3] })",
                               dir.string(), "cube.json");
  ASSERT_TRUE(f.ok()) << f.error();
  expectSameMesh(f->description.mesh, ref, "vtu");
}

TEST(SceneFile, KeyframesInterpolateAndHoldTheLast) {
  auto f = nio::parseSceneJson(withBox(R"("robot": { "keyframes": [
      { "step": 4, "position": [0.004, 0, 0] },
      { "step": 8, "position": [0.004, 0.002, 0], "direction": [0, 1, 0] } ] },)"),
                               "", "scene.json");
  ASSERT_TRUE(f.ok()) << f.error();
  EXPECT_EQ(f->steps, 8);  // the default: the last keyframe
  EXPECT_LT((f->robotPoseAt(0).position - ne::Vec3::Zero()).norm(), 1e-15);
  EXPECT_LT((f->robotPoseAt(1).position - ne::Vec3(0.001, 0, 0)).norm(), 1e-15);
  EXPECT_LT((f->robotPoseAt(6).position - ne::Vec3(0.004, 0.001, 0)).norm(), 1e-15);
  EXPECT_LT((f->robotPoseAt(20).position - ne::Vec3(0.004, 0.002, 0)).norm(), 1e-15);
  // Half way from +x to +y: the needle axis turned by 45°.
  const ne::Vec3 axis = f->robotPoseAt(6).orientation * ne::Vec3::UnitX();
  EXPECT_LT((axis - ne::Vec3(1, 1, 0).normalized()).norm(), 1e-12);
}

TEST(SceneFile, DefaultsAreTheEngineDefaults) {
  auto f = nio::parseSceneJson(withBox(""), "", "scene.json");
  ASSERT_TRUE(f.ok()) << f.error();
  const ne::SceneDescription def;
  const auto& d = f->description;
  EXPECT_EQ(d.needle.beamCount, def.needle.beamCount);
  EXPECT_DOUBLE_EQ(d.needle.outerDiameter, def.needle.outerDiameter);
  EXPECT_DOUBLE_EQ(d.insertion.punctureForce, def.insertion.punctureForce);
  EXPECT_DOUBLE_EQ(d.insertion.spacing, def.insertion.spacing);
  EXPECT_DOUBLE_EQ(d.needleRegularisation, def.needleRegularisation);
  EXPECT_DOUBLE_EQ(d.solver.tolerance, def.solver.tolerance);
  EXPECT_EQ(d.tissueSolver, ne::TissueSolverMode::exact);
  EXPECT_EQ(d.tissueTangent, ne::TissueTangent::material);
  EXPECT_EQ(d.needleTangent, ne::BeamTangent::material);
  auto full = nio::parseSceneJson(withBox(R"("solver": { "tissue_tangent": "full", "needle_tangent": "full" },)"), "", "scene.json");
  ASSERT_TRUE(full.ok()) << full.error();
  EXPECT_EQ(full->description.tissueTangent, ne::TissueTangent::full);
  EXPECT_EQ(full->description.needleTangent, ne::BeamTangent::full);
  EXPECT_EQ(f->steps, 1);
  ASSERT_EQ(f->report.size(), 1u);
  EXPECT_EQ(f->report[0].name, "needle_tip");
  EXPECT_EQ(f->tissueLoads.size(), 0);
}

TEST(SceneFile, BadFilesNameTheFileThePathAndWhy) {
  EXPECT_NE(loadError("bad_unknown_key.json").find("bad_unknown_key.json: /needle/outer_diamter: unknown key"),
            std::string::npos)
      << loadError("bad_unknown_key.json");
  EXPECT_NE(loadError("bad_wrong_type.json").find("bad_wrong_type.json: /steps: must be an integer, got string \"ten\""),
            std::string::npos)
      << loadError("bad_wrong_type.json");
  EXPECT_NE(loadError("bad_negative.json").find("bad_negative.json: /needle/outer_diameter: must be > 0, got -1"),
            std::string::npos)
      << loadError("bad_negative.json");
  EXPECT_NE(loadError("bad_nan.json").find("/materials/0/young_modulus: must be a number, got string \"nan\""),
            std::string::npos)
      << loadError("bad_nan.json");
  EXPECT_NE(loadError("bad_infinite.json").find("bad_infinite.json: /insertion/puncture_force: must be a finite number, got 1e999"),
            std::string::npos)
      << loadError("bad_infinite.json");
  // The missing comma is at the end of line 3; the parser notices at the end of the next key, line 4.
  EXPECT_NE(loadError("bad_malformed.json").find("bad_malformed.json: line 4, column 9: malformed JSON: syntax error"),
            std::string::npos)
      << loadError("bad_malformed.json");
  EXPECT_NE(loadError("bad_inverted.json").find("/mesh: tetrahedron 1 (nodes 1, 3, 2, 4): inverted"), std::string::npos)
      << loadError("bad_inverted.json");
  const std::string hex = loadError("bad_hexahedron.json");
  EXPECT_NE(hex.find("bad_hexahedron.json: /mesh/file: "), std::string::npos) << hex;
  EXPECT_NE(hex.find("bad_hexahedron.msh: line 17: element 1 has type 5 (8-node hexahedron)"), std::string::npos) << hex;
  EXPECT_NE(loadError("no_such_scene.json").find("no_such_scene.json: no such file"), std::string::npos);
}

TEST(SceneFile, MoreMistakesGetClearMessages) {
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases = {
      {R"({ "steps": 1, "steps": 2, "mesh": {} })", "scene.json: /steps: key given more than once"},
      {withBox(R"("loads": { "needle": [{ "node": 1 }, { "node": 1, "node": 2 }] },)"), "scene.json: /loads/needle/1/node: key given more than once"},
      {withBox(R"("needle": { "lenght": 0.1 },)"), "/needle/lenght: unknown key (did you mean \"length\"?"},
      {withBox(R"("needle": { "beams": 0 },)"), "/needle/beams: must be >= 1, got 0"},
      {withBox(R"("needle": { "beams": 2.5 },)"), "/needle/beams: must be an integer, got 2.5"},
      {withBox(R"("needle": { "inner_diameter": 2e-3 },)"), "/needle/inner_diameter: inner diameter 0.002 m must be smaller"},
      {withBox(R"("needle": { "base": { "orientation": [2, 0, 0, 0] } },)"), "/needle/base/orientation: must be a unit quaternion"},
      {withBox(R"("needle": { "base": { "direction": [0, 0, 0] } },)"), "/needle/base/direction: must be a non-zero direction"},
      {withBox(R"("insertion": { "axial_resistance": 1.5 },)"), "/insertion/axial_resistance: must lie in [0, 1], got 1.5"},
      {withBox(R"("materials": [{ "poisson_ratio": 0.5 }],)"), "/materials/0/poisson_ratio: must lie in (-1, 0.5), got 0.5"},
      {withBox(R"("solver": { "warm_start": 1 },)"), "/solver/warm_start: must be true or false, got 1"},
      {withBox(R"("solver": { "eliminate_bilateral": "yes" },)"), "/solver/eliminate_bilateral: must be true or false, got string \"yes\""},
      {withBox(R"("solver": { "tissue_solver": "fast" },)"), "/solver/tissue_solver: must be \"exact\", \"warped\" or \"pcg\", got string \"fast\""},
      {withBox(R"("solver": { "tissue_tangent": "geometric" },)"), "/solver/tissue_tangent: must be \"material\" or \"full\", got string \"geometric\""},
      {withBox(R"("solver": { "needle_tangent": true },)"), "/solver/needle_tangent: must be \"material\" or \"full\", got true"},
      {withBox(R"("report": ["needle_tip", "tissue_node:18"],)"), "/report/1: \"tissue_node:18\": index 18 is out of range [0, 18)"},
      {withBox(R"("report": ["needle_top"],)"), "/report/0: unknown point \"needle_top\""},
      {withBox(R"("loads": { "needle": [{ "node": 29, "force": [0, 0, 1] }] },)"), "/loads/needle/0/node: needle node 29 is out of range [0, 29)"},
      {withBox(R"("observations": { "markers": [[0.005, 0.005, 0.02]] },)"), "/observations/markers/0: the point (0.005, 0.005, 0.02) m lies outside the mesh"},
      {withBox(R"("robot": { "keyframes": [{ "step": 3, "position": [0, 0, 0] }, { "step": 3, "position": [0, 0, 0] }] },)"),
       "/robot/keyframes/1/step: must be greater than the previous keyframe's step 3"},
      {withBox(R"("robot": { "push": { "direction": [1, 0, 0] } },)"), "/robot/push/speed_m_per_step: is required"},
      {R"({ "mesh": { "box": { "size": [0.01, 0.01, 0.01] } }, "fixed_nodes": [8] })", "/fixed_nodes/0: node 8 is out of range [0, 8)"},
      {R"({ "mesh": { "box": { "size": [0.01, -0.01, 0.01] } } })", "/mesh/box/size/1: must be > 0, got -0.01"},
      {R"({ "mesh": { "box": { "size": [0.01, 0.01, 0.01] }, "scale": 2 } })", "/mesh/scale: is only allowed with \"file\""},
      {R"({ "mesh": { "file": "missing.msh" } })", "/mesh/file: " + kScenes + "/missing.msh: no such file"},
      {R"({ "mesh": { "file": "cube.stl" } })", "/mesh/file: unknown mesh file type '.stl'"},
      {R"({ "mesh": { "nodes": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [5, 5, 5]], "tets": [[0, 1, 2, 3]] } })",
       "/mesh: node 4 belongs to no tetrahedron and is not fixed"},
      {R"({ "mesh": { "nodes": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], "tets": [[0, 1, 2, 4]] } })",
       "/mesh/tets/0/3: node 4 is out of range [0, 4)"},
      {R"({ "mesh": { "nodes": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], "tets": [[0, 1, 2, 3]], "regions": [1] },
          "materials": [{}] })",
       "/materials: has 1 material(s) but the mesh has 2 regions"},
      {R"({ "mesh": { "box": { "size": [0.01, 0.01, 0.01] } }, "steps": -1 })", "/steps: must be >= 0, got -1"},
      {R"({ "version": 2, "mesh": {} })", "/version: unsupported version 2"},
      {R"([1, 2])", "scene.json: must be an object, got an array"},
      {R"({ "mesh": { "box": { "size": [0.01, 0.01, 0.01] } })", "scene.json: line 1, column 52: malformed JSON"},
      {"", "scene.json: line 1, column 1: malformed JSON"},
      {R"({ "mesh": { "box": { "size": [0.01, 1e400, 0.01] } } })", "scene.json: /mesh/box/size/1: must be a finite number, got 1e400"},
  };
  for (const auto& c : cases) {
    const std::string e = parseError(c.text);
    EXPECT_NE(e.find(c.expected), std::string::npos) << "expected: " << c.expected << "\ngot:      " << e;
  }
}

TEST(SceneFile, BadMeshFilesNameTheLineOrTheElement) {
  const auto dir = scratchDir("scene_file_bad_meshes");
  // An inverted tetrahedron in a Gmsh file: validate() names it (0-based, in file order).
  writeText(dir / "inverted.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n5\n1 0 0 0\n2 1 0 0\n3 0 1 0\n"
                                  "4 0 0 1\n5 1 1 1\n$EndNodes\n$Elements\n2\n1 4 0 1 2 3 4\n2 4 0 2 4 3 5\n$EndElements\n");
  auto m = nio::readGmshTetMesh((dir / "inverted.msh").string());
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().find("inverted.msh: tetrahedron 1 (nodes 1, 3, 2, 4): inverted"), std::string::npos) << m.error();
  writeText(dir / "badnode.msh", "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 4 1 4\n3 1 0 4\n1\n2\n3\n4\n0 0 0\n"
                                 "1 0 0\n0 1 0\n0 0 one\n$EndNodes\n");
  m = nio::readGmshTetMesh((dir / "badnode.msh").string());
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().find("badnode.msh: line 14: expected a coordinate, got 'one'"), std::string::npos) << m.error();
  writeText(dir / "binary.msh", "$MeshFormat\n4.1 1 8\n$EndMeshFormat\n");
  m = nio::readGmshTetMesh((dir / "binary.msh").string());
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().find("binary.msh: line 2: binary .msh files are not supported"), std::string::npos) << m.error();
  // A .vtu (hand-written, ASCII) with a triangle among its cells.
  writeText(dir / "triangle.vtu", R"(<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">
  <UnstructuredGrid>
    <Piece NumberOfPoints="4" NumberOfCells="2">
      <Points>
        <DataArray type="Float64" NumberOfComponents="3" format="ascii">0 0 0 1 0 0 0 1 0 0 0 1</DataArray>
      </Points>
      <Cells>
        <DataArray type="Int64" Name="connectivity" format="ascii">0 1 2 3 0 1 2</DataArray>
        <DataArray type="Int64" Name="offsets" format="ascii">4 7</DataArray>
        <DataArray type="UInt8" Name="types" format="ascii">10 5</DataArray>
      </Cells>
    </Piece>
  </UnstructuredGrid>
</VTKFile>
)");
  m = nio::readVtuTetMesh((dir / "triangle.vtu").string());
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().find("triangle.vtu: cell 1 has VTK cell type 5; only VTK_TETRA (10) cells are supported"),
            std::string::npos)
      << m.error();
  writeText(dir / "garbage.vtu", "not xml at all\n");
  m = nio::readVtuTetMesh((dir / "garbage.vtu").string());
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().find("garbage.vtu: "), std::string::npos) << m.error();
}

// The needle held by the robot at its base (the 6-DoF bilateral constraint H_χ with k_n on the base
// node) and pulled down at its tip: a Timoshenko cantilever, δ = PL³/3EI + PL/(κGA).
TEST(SceneFile, CantileverNeedleThroughTheFileMatchesBeamTheory) {
  auto f = nio::loadSceneFile(scenePath("cantilever_needle.json"));
  ASSERT_TRUE(f.ok()) << f.error();
  auto s = nio::createScene(*f);
  ASSERT_TRUE(s.ok()) << s.error();
  for (int k = 1; k <= f->steps; ++k) {
    s->setRobotPose(f->robotPoseAt(k));
    auto r = s->step();
    ASSERT_TRUE(r.ok()) << "step " << k << ": " << r.error();
  }
  const ne::NeedleProperties& n = f->description.needle;
  const double P = -f->needleLoads[6 * n.beamCount + 2];
  ASSERT_DOUBLE_EQ(P, 2e-3);
  const double L = n.length;
  const double expected = P * L * L * L / (3 * n.youngModulus * n.secondMoment()) + P * L / (n.shearModulus() * n.shearArea());
  const ne::Vec3 tip = nio::reportPosition(*s, *f, f->report[0]);
  const double deflection = -tip.z();
  EXPECT_NEAR(deflection / expected, 1.0, 0.01) << "tip deflection " << deflection * 1e3 << " mm, beam theory "
                                                << expected * 1e3 << " mm";
  // The base stays where the robot holds it, and the robot's force and moment balance the load (statics):
  // λ of the base block is the wrench on the needle's base node, (0, 0, P) and (0, −PL, 0).
  EXPECT_LT(nio::reportPosition(*s, *f, f->report[2]).norm(), 1e-9);
  const Eigen::VectorXd base = s->lambda().segment<6>(s->baseRow());
  EXPECT_NEAR(base[2], P, 1e-6 * P);
  EXPECT_NEAR(base[4], -P * L, 1e-2 * P * L);  // about the base node, which moves by the axial shortening
  EXPECT_NEAR(base.head<2>().norm() + base[3] + base[5], 0.0, 1e-9);
  RecordProperty("tip_deflection_mm", std::to_string(deflection * 1e3));
  RecordProperty("beam_theory_mm", std::to_string(expected * 1e3));
}

// The complete example of docs/scene-format.md is a valid scene, and the same scene as the test file.
TEST(SceneFile, TheDocumentedExampleParses) {
  const std::string doc = std::string(NEEDLESTEER_TEST_DATA_DIR) + "/../../docs/scene-format.md";
  std::ifstream in(doc);
  ASSERT_TRUE(in) << doc;
  std::stringstream text;
  text << in.rdbuf();
  const std::string md = text.str();
  const size_t heading = md.find("## A complete example");
  ASSERT_NE(heading, std::string::npos);
  const size_t open = md.find("```json\n", heading);
  ASSERT_NE(open, std::string::npos);
  const size_t close = md.find("```", open + 8);
  ASSERT_NE(close, std::string::npos);
  auto f = nio::parseSceneJson(md.substr(open + 8, close - open - 8), "", "scene-format.md");
  ASSERT_TRUE(f.ok()) << f.error();
  auto ref = nio::loadSceneFile(scenePath("paper_insertion.json"));
  ASSERT_TRUE(ref.ok()) << ref.error();
  EXPECT_EQ(f->description.mesh.tets, ref->description.mesh.tets);
  EXPECT_EQ(f->description.fixedNodes, ref->description.fixedNodes);
  EXPECT_EQ(f->steps, ref->steps);
  EXPECT_EQ(f->description.markers.size(), 3u);
  EXPECT_LT((f->robotPoseAt(80).position - ref->robotPoseAt(80).position).norm(), 1e-15);
}

namespace {

// Issue 18: a step count of 2147483647 ran until killed; a 50 MB key was echoed whole into the error.
TEST(SceneFileLimits, StepsBeyondTheLimitAndHugeKeysAreRefusedBriefly) {
  auto f = nio::parseSceneJson(withBox(R"("steps": 2147483647,)"), "", "steps.json");
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.error().find("steps.json: /steps: at most 1000000 steps, got 2147483647"), std::string::npos) << f.error();
  EXPECT_TRUE(nio::parseSceneJson(withBox(R"("steps": 1000000,)"), "", "ok.json").ok());
  const std::string key(5000000, 'x');
  auto k = nio::parseSceneJson(withBox("\"" + key + "\": 1,"), "", "key.json");
  ASSERT_FALSE(k.ok());
  EXPECT_LT(k.error().size(), 400u);
  EXPECT_NE(k.error().find("... (5000000 bytes): unknown key"), std::string::npos) << k.error().substr(0, 400);
}

}  // namespace
