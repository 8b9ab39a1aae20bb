// The model a simulation is built from (model_geometry.hpp), checked against what does not come from it:
// the box's own geometry by hand (its faces, its corner edges, boxCornerNodes of the paper's scene), a box
// turned by a known rotation (the oriented box's axes are the rotation's columns, the supports the same
// node indices), the paper's scene rebuilt as a model (the same closed loop to the last bit), and the
// paper's scene turned obliquely about two axes (the same tip errors: the mechanics do not depend on the
// frame, there is no gravity).
#include "needlesteer/engine/model_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "needlesteer/engine/closed_loop.hpp"
#include "needlesteer/engine/paper_scene.hpp"
#include "needlesteer/engine/paper_setup.hpp"

namespace ne = needlesteer::engine;
using ne::Vec3;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

ne::Mat3 rotation(double rx, double ry, double rz) {
  return (Eigen::AngleAxisd(rz * kDeg, Vec3::UnitZ()) * Eigen::AngleAxisd(ry * kDeg, Vec3::UnitY()) *
          Eigen::AngleAxisd(rx * kDeg, Vec3::UnitX()))
      .toRotationMatrix();
}

// The paper's scene as a model: its box, its corner nodes, its 5 × 5 markers on the top face, its needle.
ne::ModelGeometry paperModel() {
  const ne::SceneDescription d = ne::paperSceneDescription();
  ne::ModelGeometry g;
  g.source = "the paper's box";
  g.mesh = d.mesh;
  g.supports = ne::boxCornerNodes(d.mesh);
  const Vec3 size = ne::paper::kFoamSize;
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 5; ++c) g.markers.emplace_back((c + 0.5) * size.x() / 5, (r + 0.5) * size.y() / 5, size.z());
  g.needle = d.needle;
  g.needleBase = d.needleBase;
  return g;
}

// Everything turned by R about c.
void turn(ne::ModelGeometry& g, const ne::Mat3& R, const Vec3& c) {
  for (Vec3& p : g.mesh.nodes) p = c + R * (p - c);
  for (Vec3& p : g.markers) p = c + R * (p - c);
  g.needleBase.position = c + R * (g.needleBase.position - c);
  g.needleBase.orientation = ne::Quat(R) * g.needleBase.orientation;
}

}  // namespace

TEST(ModelGeometry, TheOrientedBoxOfATurnedBoxIsTheTurn) {
  const ne::TetMesh box = ne::makeBoxTetMesh(Vec3(0.100, 0.050, 0.015), {10, 5, 3});
  const ne::Mat3 R = rotation(15, 10, 30);
  const Vec3 c(0.05, 0.025, 0.0075);
  std::vector<Vec3> turned;
  for (const Vec3& p : box.nodes) turned.push_back(c + R * (p - c));
  const ne::OrientedBox b = ne::orientedBoundingBox(turned);
  EXPECT_NEAR(b.halfExtent[0], 0.050, 1e-12);
  EXPECT_NEAR(b.halfExtent[1], 0.025, 1e-12);
  EXPECT_NEAR(b.halfExtent[2], 0.0075, 1e-12);
  EXPECT_NEAR((b.centre - c).norm(), 0.0, 1e-12);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(std::abs(b.axes.col(a).dot(R.col(a))), 1.0, 1e-12) << "axis " << a;
  EXPECT_NEAR(b.axes.determinant(), 1.0, 1e-12);
}

TEST(ModelGeometry, SupportSelectorsOnABoxByHand) {
  const ne::TetMesh paper = ne::paperSceneDescription().mesh;  // 25 × 7 × 4 nodes, 120 × 60 × 10 mm
  auto corners = ne::selectSupports(paper, {});
  ASSERT_TRUE(corners.ok()) << corners.error();
  EXPECT_EQ(*corners, ne::boxCornerNodes(paper));
  EXPECT_EQ(corners->size(), 4u * 4u);  // 4 edges of 4 nodes through the thickness

  ne::SupportSelector bottom;
  bottom.kind = ne::SupportSelector::Kind::faces;
  bottom.faces = {"thickness-"};
  auto b = ne::selectSupports(paper, bottom);
  ASSERT_TRUE(b.ok()) << b.error();
  EXPECT_EQ(b->size(), 25u * 7u);
  for (int i : *b) EXPECT_NEAR(paper.nodes[static_cast<size_t>(i)].z(), 0.0, 1e-12);
  bottom.faces = {"length-", "length+"};  // the entry face x = 0 and the far face x = 120 mm
  b = ne::selectSupports(paper, bottom);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(b->size(), 2u * 7u * 4u);

  ne::SupportSelector plane;
  plane.kind = ne::SupportSelector::Kind::nearPlane;
  plane.point = Vec3(0.060, 0, 0);
  plane.normal = Vec3(2, 0, 0);  // not unit: normalised
  plane.tolerance = 1e-6;
  auto p = ne::selectSupports(paper, plane);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->size(), 7u * 4u);  // the node plane x = 60 mm (12 of 24 cells of 5 mm)

  ne::SupportSelector inside;
  inside.kind = ne::SupportSelector::Kind::insideBox;
  inside.boxMin = Vec3(-1, -1, -1);
  inside.boxMax = Vec3(0.0101, 1, 1);  // x = 0, 5 and 10 mm
  auto in = ne::selectSupports(paper, inside);
  ASSERT_TRUE(in.ok());
  EXPECT_EQ(in->size(), 3u * 7u * 4u);

  // Errors name the selector and the reason.
  bottom.faces = {"top"};
  auto bad = ne::selectSupports(paper, bottom);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("unknown face 'top'"), std::string::npos) << bad.error();
  inside.boxMin = Vec3(1, 1, 1);
  inside.boxMax = Vec3(2, 2, 2);
  bad = ne::selectSupports(paper, inside);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("selects no node"), std::string::npos) << bad.error();
  ne::SupportSelector idx;
  idx.kind = ne::SupportSelector::Kind::indices;
  idx.indices = {0, 700};
  bad = ne::selectSupports(paper, idx);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("node 700 is not in the mesh (700 nodes)"), std::string::npos) << bad.error();
}

TEST(ModelGeometry, ATurnedFoamKeepsItsCornerEdges) {
  const ne::TetMesh paper = ne::paperSceneDescription().mesh;
  ne::TetMesh turned = paper;
  const Vec3 c(0.060, 0.030, 0.005);
  const ne::Mat3 R = rotation(15, 10, 0);
  for (Vec3& p : turned.nodes) p = c + R * (p - c);
  auto s = ne::selectSupports(turned, {});
  ASSERT_TRUE(s.ok()) << s.error();
  EXPECT_EQ(*s, ne::boxCornerNodes(paper));  // the same nodes: the corner edges in the foam's own axes
}

TEST(ModelGeometry, ValidationNamesWhatIsWrong) {
  ne::ModelGeometry g = paperModel();
  ASSERT_TRUE(g.validate().ok()) << g.validate().error();

  ne::ModelGeometry free = g;
  free.supports.clear();
  ASSERT_FALSE(free.validate().ok());
  EXPECT_NE(free.validate().error().find("no supports"), std::string::npos);

  ne::ModelGeometry line = g;  // one corner edge: the foam could turn about it
  line.supports.clear();
  for (int i : g.supports)
    if (g.mesh.nodes[static_cast<size_t>(i)].x() < 1e-9 && g.mesh.nodes[static_cast<size_t>(i)].y() < 1e-9) line.supports.push_back(i);
  ASSERT_EQ(line.supports.size(), 4u);
  ASSERT_FALSE(line.validate().ok());
  EXPECT_NE(line.validate().error().find("lie on one line"), std::string::npos) << line.validate().error();

  ne::ModelGeometry two = g;
  two.markers.resize(2);
  ASSERT_FALSE(two.validate().ok());
  EXPECT_NE(two.validate().error().find("2 markers"), std::string::npos);

  ne::ModelGeometry away = g;
  away.markers[1].z() += 0.010;  // 10 mm above the top face
  ASSERT_FALSE(away.validate().ok());
  EXPECT_NE(away.validate().error().find("marker M1 at (36.00, 6.00, 20.00) mm is 10.00 mm from the mesh"),
            std::string::npos)
      << away.validate().error();
  away.markers[1].z() -= 0.0085;  // a bead's centre 1.5 mm above the face: carried by the surface
  auto made = ne::makeModelGeometry(away);
  ASSERT_TRUE(made.ok()) << made.error();
  const Vec3 onFace = (*made)->embeddedMarkers[1].position(away.mesh.restPositions());
  EXPECT_NEAR((onFace - Vec3(0.036, 0.006, 0.010)).norm(), 0.0, 1e-9);

  ne::ModelGeometry inside = g;
  inside.needleBase.position.x() += 0.005;  // the tip 4.5 mm into the foam
  ASSERT_FALSE(inside.validate().ok());
  EXPECT_NE(inside.validate().error().find("starts inside the foam"), std::string::npos);
}

TEST(ModelGeometry, TheNeedleStartsBeforeTheEntryAlongThePath) {
  const Vec3 entry(0.01, 0.02, 0.03), dir = Vec3(1, 2, -2) / 3.0;
  const ne::Pose p = ne::needleStartPose(entry, 3.0 * dir, 0.12, 0.0005);
  const Vec3 tip = p.position + p.orientation * Vec3(0.12, 0, 0);
  EXPECT_NEAR((tip - (entry - 0.0005 * dir)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((p.orientation * Vec3::UnitX() - dir).norm(), 0.0, 1e-15);

  const ne::TetMesh box = ne::makeBoxTetMesh(Vec3(0.120, 0.060, 0.010), {24, 6, 3});
  // From 5 mm inside, against +x: the entry face x = 0.
  auto e = ne::entryOnSurface(box, Vec3(0.005, 0.030, 0.005), Vec3::UnitX());
  ASSERT_TRUE(e.ok()) << e.error();
  EXPECT_NEAR((*e - Vec3(0, 0.030, 0.005)).norm(), 0.0, 1e-9);
  // Obliquely: back along (1, 1, 0)/√2 from (3, 33, 5) mm reaches x = 0 at (0, 30, 5) mm.
  e = ne::entryOnSurface(box, Vec3(0.003, 0.033, 0.005), Vec3(1, 1, 0));
  ASSERT_TRUE(e.ok());
  EXPECT_NEAR((*e - Vec3(0, 0.030, 0.005)).norm(), 0.0, 1e-9);
  // Outside already: itself.
  e = ne::entryOnSurface(box, Vec3(-0.001, 0.030, 0.005), Vec3::UnitX());
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(*e, Vec3(-0.001, 0.030, 0.005));
}

TEST(ModelGeometry, ThePapersBoxAsAModelRunsTheSameClosedLoop) {
  ne::Scenario box = ne::paperScenario();
  box.maxCommands = 120;
  ne::Scenario model = box;
  auto g = ne::makeModelGeometry(paperModel());
  ASSERT_TRUE(g.ok()) << g.error();
  model.plant.geometry = model.controller.geometry = *g;
  // Markers 24 and 12 mm apart, paired by name instead of to the nearest: the same pairs here.
  auto a = ne::runClosedLoop(box), b = ne::runClosedLoop(model);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->samples.size(), b->samples.size());
  for (std::size_t k = 0; k < a->samples.size(); ++k) {
    ASSERT_EQ(a->samples[k].tipError, b->samples[k].tipError) << "command " << k;
    ASSERT_EQ(a->samples[k].plantTip, b->samples[k].plantTip) << "command " << k;
  }
}

TEST(ModelGeometry, ATurnedFoamGivesTheSameInsertion) {
  // The paper's set-up lying obliquely, 15° about x and 10° about y, the whole insertion. The mechanics do
  // not depend on the frame (no gravity), but the Gauss-Seidel solves stop at a tolerance, so the two runs
  // differ by that much from the first contact on (measured: 2.5e-5 m at command 2, then a puncture one
  // command apart): the same outcome is asked for, within the run-to-run spread of the threaded loop
  // (mean 0.055-0.089 mm over 35 runs, docs/validation.md).
  ne::Scenario flat = ne::paperScenario();
  flat.hasObstacle = false;  // its clearance is measured about the vertical
  auto g0 = ne::makeModelGeometry(paperModel());
  ASSERT_TRUE(g0.ok());
  flat.plant.geometry = flat.controller.geometry = *g0;
  ne::Scenario oblique = flat;
  const ne::Mat3 R = rotation(15, 10, 0);
  const Vec3 c(0.060, 0.030, 0.005);
  ne::ModelGeometry turned = paperModel();
  turn(turned, R, c);
  auto g1 = ne::makeModelGeometry(turned);
  ASSERT_TRUE(g1.ok()) << g1.error();
  oblique.plant.geometry = oblique.controller.geometry = *g1;
  for (Vec3& p : oblique.trajectory) p = c + R * (p - c);
  auto a = ne::runClosedLoop(flat), b = ne::runClosedLoop(oblique);
  ASSERT_TRUE(a.ok()) << a.error();
  ASSERT_TRUE(b.ok()) << b.error();
  std::printf("flat: %s after %d commands, mean %.3f max %.3f mm, depth %.2f mm; turned: %s after %d, mean %.3f "
              "max %.3f mm, depth %.2f mm\n",
              a->status.c_str(), a->commands, a->meanError * 1e3, a->maxError * 1e3, a->finalDepth * 1e3,
              b->status.c_str(), b->commands, b->meanError * 1e3, b->maxError * 1e3, b->finalDepth * 1e3);
  EXPECT_EQ(a->status, "reached");
  EXPECT_EQ(b->status, "reached");
  EXPECT_NEAR(a->meanError, b->meanError, 0.035e-3);
  EXPECT_NEAR(a->finalDepth, b->finalDepth, 0.5e-3);
  // The paper's figures (§VI-A) hold for the turned foam.
  EXPECT_LT(b->meanError, 0.75e-3);
  EXPECT_LT(b->maxError, 1.2e-3);
}
