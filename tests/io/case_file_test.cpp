// Case files: save → open gives back every field bit for bit; corrupt, missing and foreign inputs are
// errors naming the file; the trajectory's length, curvature and clearance against closed forms.
#include "needlesteer/io/files/case_file.hpp"

#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>

using namespace needlesteer;
using namespace needlesteer::io;
namespace fs = std::filesystem;

namespace {

// Doubles that a decimal writer with too few digits would not give back (1/3, π·1e-3, denormals, −0).
Case sampleCase() {
  Case c;
  c.name = "unit test case — é";
  c.image = {"/data/ct/series 1", "1.2.826.0.1.3680043.2.1125.1", "DICOM series", "foam phantom", {7, 5, 3},
             {0.5, 0.5, 1.0 / 3.0}, {-12.25, 3.0e-17, 1e300}, {1, 0, 0, 0, std::cos(0.3), -std::sin(0.3), 0, std::sin(0.3), std::cos(0.3)}};
  LabelImage l;
  l.size = {7, 5, 3};
  l.spacing = {0.5, 0.5, 1.0 / 3.0};
  l.origin = {-12.25, 3.0e-17, 4.9406564584124654e-324};
  l.labels.resize(7 * 5 * 3);
  for (size_t i = 0; i < l.labels.size(); ++i) l.labels[i] = static_cast<std::uint8_t>(i % 5);
  l.labels[10] = 255;
  c.labels = l;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-100, 100);
  auto randomPoint = [&] { return PointMm{u(rng), u(rng), u(rng)}; };
  for (int i = 0; i < 40; ++i) c.threadCenterline.push_back(randomPoint());
  for (int i = 0; i < 25; ++i) c.markers.push_back(randomPoint());
  c.markers[3] = {-0.0, M_PI, std::nextafter(1.0, 2.0)};
  c.obstacles.push_back({{60.0, 30.0, 5.0}, 3.0 + 1e-15, 0.0, 10.0});
  SurfaceMesh s;
  for (int i = 0; i < 9; ++i) s.points.push_back(randomPoint());
  s.triangles = {{0, 1, 2}, {2, 3, 4}, {5, 6, 7}, {6, 7, 8}};
  c.surface = s;
  auto box = boxTetMesh({0, 0, 0}, {120, 60, 10}, {4, 2, 1});
  EXPECT_TRUE(box.ok());
  engine::TetMesh m = *box;
  m.nodes[5].x() += 1.0 / 7.0 * 1e-3;  // a coordinate with all 53 bits used
  m.regions.assign(m.tets.size(), kLabelFoam);
  m.regions[2] = kLabelObstacle;
  c.mesh = m;
  c.trajectory.source = TrajectorySource::Manual;
  c.trajectory.controlPoints = {{1, 30, 5}, {40, 32.5, 5}, {80, 40, 5}};
  c.trajectory.curve = sampleTrajectory(c.trajectory.controlPoints, 0.7);
  embedTrajectory(c);
  c.parameters.foamThresholdHu = -912.5;
  c.parameters.cgalMesher = true;
  c.parameters.targetTets = 4321;
  c.parameters.boxCells = {12, 3, 2};
  c.parameters.curveStep = 0.1;
  c.parameters.tissueE = 1234.5678901234567;
  c.parameters.maxCommands = 77;
  return c;
}

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void replaceOnce(const fs::path& p, const std::string& from, const std::string& to) {
  std::string text = readText(p);
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  writeText(p, text);
}

}  // namespace

TEST(CaseFile, SaveThenOpenGivesBackEveryFieldBitForBit) {
  test::TempDir dir("case_roundtrip");
  const Case c = sampleCase();
  ASSERT_EQ(c.trajectory.embedding.size(), c.trajectory.curve.size());
  EXPECT_EQ(c.trajectory.pointsOutsideMesh, 0);
  const std::string folder = (dir / "plan.nscase").string();
  const auto saved = saveCase(c, folder);
  ASSERT_TRUE(saved.ok()) << saved.error();
  EXPECT_TRUE(fs::is_regular_file(dir / "plan.nscase" / "case.json"));
  EXPECT_TRUE(fs::is_regular_file(dir / "plan.nscase" / "labels.nrrd"));
  EXPECT_TRUE(fs::is_regular_file(dir / "plan.nscase" / "mesh.vtu"));
  EXPECT_TRUE(fs::is_regular_file(dir / "plan.nscase" / "surface.vtp"));
  const auto opened = openCase(folder);
  ASSERT_TRUE(opened.ok()) << opened.error();
  EXPECT_EQ(firstDifference(c, *opened), "");
  // Field by field, the bits of a few doubles that round-tripping through too few digits would change.
  const Case& o = *opened;
  EXPECT_EQ(std::memcmp(&o.image.spacing[2], &c.image.spacing[2], sizeof(double)), 0);
  EXPECT_TRUE(std::signbit(o.markers[3][0]));
  EXPECT_EQ(o.markers[3][2], std::nextafter(1.0, 2.0));
  EXPECT_EQ(o.labels->origin[2], 4.9406564584124654e-324);
  EXPECT_EQ(o.mesh->nodes[5].x(), c.mesh->nodes[5].x());
  EXPECT_EQ(o.mesh->regions, c.mesh->regions);
  EXPECT_EQ(o.labels->labels, c.labels->labels);
  EXPECT_EQ(o.trajectory.embedding[3].weights, c.trajectory.embedding[3].weights);
  EXPECT_EQ(o.parameters, c.parameters);
  // Opening the case.json itself is the same.
  const auto viaJson = openCase(folder + "/case.json");
  ASSERT_TRUE(viaJson.ok()) << viaJson.error();
  EXPECT_TRUE(*viaJson == c);
}

TEST(CaseFile, AnEmptyCaseRoundTrips) {
  test::TempDir dir("case_empty");
  Case c;
  ASSERT_TRUE(saveCase(c, (dir / "empty.nscase").string()).ok());
  const auto o = openCase((dir / "empty.nscase").string());
  ASSERT_TRUE(o.ok()) << o.error();
  EXPECT_TRUE(*o == c);
  EXPECT_FALSE(o->labels.has_value());
  EXPECT_FALSE(o->mesh.has_value());
}

TEST(CaseFile, SavingAgainReplacesTheCaseAndLeavesNoTemporaryFolder) {
  test::TempDir dir("case_replace");
  Case c = sampleCase();
  const std::string folder = (dir / "p.nscase").string();
  ASSERT_TRUE(saveCase(c, folder).ok());
  c.mesh.reset();
  c.trajectory.embedding.clear();
  c.name = "second";
  ASSERT_TRUE(saveCase(c, folder).ok());
  EXPECT_FALSE(fs::exists(dir / "p.nscase" / "mesh.vtu"));
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1);
  const auto o = openCase(folder);
  ASSERT_TRUE(o.ok()) << o.error();
  EXPECT_EQ(o->name, "second");
}

TEST(CaseFile, RefusesToReplaceAFolderThatIsNotACase) {
  test::TempDir dir("case_foreign");
  fs::create_directories(dir / "photos");
  writeText(dir / "photos" / "holiday.jpg", "not a case");
  const auto st = saveCase(Case{}, (dir / "photos").string());
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().find("not a NeedleSteer case"), std::string::npos) << st.error();
  EXPECT_TRUE(fs::exists(dir / "photos" / "holiday.jpg"));
}

TEST(CaseFile, MissingCaseAndMissingSidecarAreNamed) {
  test::TempDir dir("case_missing");
  auto none = openCase((dir / "nothing.nscase").string());
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().find("nothing.nscase: no such case folder"), std::string::npos) << none.error();
  fs::create_directories(dir / "empty.nscase");
  auto noJson = openCase((dir / "empty.nscase").string());
  ASSERT_FALSE(noJson.ok());
  EXPECT_NE(noJson.error().find("case.json: no such file"), std::string::npos) << noJson.error();

  const std::string folder = (dir / "p.nscase").string();
  ASSERT_TRUE(saveCase(sampleCase(), folder).ok());
  fs::remove(dir / "p.nscase" / "mesh.vtu");
  auto noMesh = openCase(folder);
  ASSERT_FALSE(noMesh.ok());
  EXPECT_NE(noMesh.error().find("mesh.vtu: no such file"), std::string::npos) << noMesh.error();
}

TEST(CaseFile, WrongVersionAndForeignJsonAreRejected) {
  test::TempDir dir("case_version");
  const std::string folder = (dir / "p.nscase").string();
  ASSERT_TRUE(saveCase(sampleCase(), folder).ok());
  const fs::path json = dir / "p.nscase" / "case.json";
  replaceOnce(json, "\"version\": 1", "\"version\": 2");
  auto v2 = openCase(folder);
  ASSERT_FALSE(v2.ok());
  EXPECT_NE(v2.error().find("case.json: /version: schema version 2 is not supported"), std::string::npos) << v2.error();
  writeText(json, "{\"format\": \"something.else\", \"version\": 1}");
  auto other = openCase(folder);
  ASSERT_FALSE(other.ok());
  EXPECT_NE(other.error().find("not a NeedleSteer case"), std::string::npos) << other.error();
}

TEST(CaseFile, MalformedJsonNamesTheFileAndLine) {
  test::TempDir dir("case_corrupt");
  const std::string folder = (dir / "p.nscase").string();
  ASSERT_TRUE(saveCase(sampleCase(), folder).ok());
  const fs::path json = dir / "p.nscase" / "case.json";
  std::string text = readText(json);
  text.resize(text.size() / 2);  // cut off half-way, as a crash during a plain write would
  writeText(json, "\n\n" + text);
  auto cut = openCase(folder);
  ASSERT_FALSE(cut.ok());
  EXPECT_NE(cut.error().find("case.json:"), std::string::npos) << cut.error();
  EXPECT_NE(cut.error().find("malformed JSON"), std::string::npos) << cut.error();
  writeText(json, "{\n\"format\": \"needlesteer.case\",\n\"version\": 1,,\n}");
  auto comma = openCase(folder);
  ASSERT_FALSE(comma.ok());
  EXPECT_NE(comma.error().find("case.json:3: malformed JSON"), std::string::npos) << comma.error();
}

TEST(CaseFile, BadValuesAndMismatchedSidecarsAreNamedByPath) {
  test::TempDir dir("case_values");
  const std::string folder = (dir / "p.nscase").string();
  ASSERT_TRUE(saveCase(sampleCase(), folder).ok());
  const fs::path json = dir / "p.nscase" / "case.json";
  const std::string good = readText(json);
  replaceOnce(json, "\"source\": \"manual\"", "\"source\": \"guess\"");
  auto source = openCase(folder);
  ASSERT_FALSE(source.ok());
  EXPECT_NE(source.error().find("/trajectory/source: must be"), std::string::npos) << source.error();
  writeText(json, good);
  replaceOnce(json, "\"mesher\": \"cgal\"", "\"mesher\": 3");
  auto mesher = openCase(folder);
  ASSERT_FALSE(mesher.ok());
  EXPECT_NE(mesher.error().find("/parameters/mesher: must be a string"), std::string::npos) << mesher.error();
  writeText(json, good);
  // Labels truncated: the voxel count no longer matches.
  const fs::path labels = dir / "p.nscase" / "labels.nrrd";
  std::string nrrd = readText(labels);
  nrrd.resize(nrrd.size() - 10);
  writeText(labels, nrrd);
  auto truncated = openCase(folder);
  ASSERT_FALSE(truncated.ok());
  EXPECT_NE(truncated.error().find("labels.nrrd: truncated: 95 of 105 voxels"), std::string::npos) << truncated.error();
}

TEST(TrajectoryGeometry, LengthAndCurvatureOfAnArcAgainstClosedForm) {
  // A quarter circle of radius 40 mm sampled at 91 points: curvature exactly 1/40 at each triple, and
  // the chord length 2R·sin(Δ/2) per segment.
  const double r = 40.0;
  const int n = 90;
  std::vector<PointMm> arc;
  for (int i = 0; i <= n; ++i) {
    const double a = M_PI / 2 * i / n;
    arc.push_back({10 + r * std::cos(a), 20 + r * std::sin(a), 5.0});
  }
  const TrajectoryMetrics m = measureTrajectory(arc, {});
  EXPECT_NEAR(m.lengthMm, n * 2 * r * std::sin(M_PI / 4 / n), 1e-10);
  EXPECT_NEAR(m.lengthMm, M_PI / 2 * r, 0.01);  // and the arc length within the chord error
  EXPECT_NEAR(m.maxCurvature, 1.0 / r, 1e-12);
  EXPECT_TRUE(std::isinf(m.minClearanceMm));
  // A straight polyline: no curvature, length as summed.
  const TrajectoryMetrics line = measureTrajectory({{0, 0, 0}, {3, 4, 0}, {6, 8, 0}}, {});
  EXPECT_DOUBLE_EQ(line.lengthMm, 10.0);
  EXPECT_EQ(line.maxCurvature, 0.0);
}

TEST(TrajectoryGeometry, ClearanceToAVerticalCylinder) {
  const CaseObstacle o{{60, 30, 5}, 3.0, 0.0, 10.0};
  EXPECT_DOUBLE_EQ(obstacleClearance({60, 40, 5}, o), 7.0);   // beside it
  EXPECT_DOUBLE_EQ(obstacleClearance({60, 31, 5}, o), -2.0);  // inside: negative
  EXPECT_DOUBLE_EQ(obstacleClearance({60, 30, 14}, o), 4.0);  // above the axis
  EXPECT_DOUBLE_EQ(obstacleClearance({60 + 6, 30, 14}, o), 5.0);  // beyond the rim: (3, 4, 5)
  // The straight line y = 40 passes 7 mm from it, at x = 60.
  std::vector<PointMm> line;
  for (int x = 0; x <= 100; ++x) line.push_back({double(x), 40, 5});
  const TrajectoryMetrics m = measureTrajectory(line, {o});
  EXPECT_DOUBLE_EQ(m.minClearanceMm, 7.0);
  EXPECT_EQ(m.closestObstacle, 0);
  EXPECT_DOUBLE_EQ(m.clearanceAtMm, 60.0);
}

TEST(TrajectoryGeometry, TheSplinePassesThroughItsControlPointsAndFollowsACircle) {
  // Control points on a circle of radius 50: the centripetal spline stays near it.
  std::vector<PointMm> cps;
  const double r = 50.0;
  for (int i = 0; i <= 6; ++i) {
    const double a = M_PI / 2 * i / 6;
    cps.push_back({r * std::cos(a), r * std::sin(a), 0});
  }
  const auto curve = sampleTrajectory(cps, 0.5);
  ASSERT_GT(curve.size(), 100u);
  EXPECT_EQ(curve.front(), cps.front());
  EXPECT_EQ(curve.back(), cps.back());
  for (const auto& c : cps) EXPECT_NE(std::find(curve.begin(), curve.end(), c), curve.end());
  // Every sample within 1 % of the radius.
  double worst = 0;
  for (const auto& p : curve) worst = std::max(worst, std::abs(std::hypot(p[0], p[1]) - r));
  EXPECT_LT(worst, 0.5);
  const TrajectoryMetrics m = measureTrajectory(curve, {});
  EXPECT_NEAR(m.lengthMm, M_PI / 2 * r, 0.3);
  // Two points: a straight segment, one sample per step.
  const auto straight = sampleTrajectory({{0, 0, 0}, {10, 0, 0}}, 1.0);
  ASSERT_EQ(straight.size(), 11u);
  EXPECT_DOUBLE_EQ(straight[4][0], 4.0);
  EXPECT_EQ(sampleTrajectory({{1, 2, 3}}, 1.0).size(), 0u);
}

TEST(TrajectoryGeometry, ObstacleCylinderFromARegionKeepsItsVolume) {
  ObstacleRegion r;
  r.centroid = {60, 30, 5};
  r.boundsMin = {57, 27, 0};
  r.boundsMax = {63, 33, 10};
  r.volume = M_PI * 9 * 10;
  const CaseObstacle o = obstacleCylinder(r);
  EXPECT_NEAR(o.radius, 3.0, 1e-12);
  EXPECT_EQ(o.zMin, 0.0);
  EXPECT_EQ(o.zMax, 10.0);
}
