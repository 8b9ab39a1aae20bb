// Planning a case from a CT in one go (io::planCase) on the demo phantom: markers, trajectory, box mesh and
// supports against the phantom's truth, the closed-loop scenario built from the planned case, and the
// refusals (a tilted foam for the box mesher, no thread, too few markers, cancelling).
#include "needlesteer/io/files/case_planning.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>

#include "needlesteer/io/files/case_scenario.hpp"
#include "needlesteer/io/imaging/phantom.hpp"
#include "temp_dir.hpp"

using namespace needlesteer;
using namespace needlesteer::io;

namespace {

using P3 = std::array<double, 3>;

double dist(const P3& a, const P3& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

const Phantom& paperPhantom() {
  static const Phantom p = makePhantom();
  return p;
}

CasePlanningOptions boxOptions() {
  CasePlanningOptions o;
  o.name = "phantom";
  o.parameters.cgalMesher = false;
  return o;
}

struct Planned {
  engine::Result<CasePlan> plan = engine::makeError("not planned");
  std::vector<double> progress;
};

// The paper's phantom planned with the box mesher, once for the tests that read it.
const Planned& boxPlan() {
  static const Planned p = [] {
    Planned x;
    CasePlanningOptions o = boxOptions();
    o.progress = [&x](double f) {
      x.progress.push_back(f);
      return true;
    };
    x.plan = planCase(paperPhantom().volume, o);
    return x;
  }();
  return p;
}

}  // namespace

TEST(ControlPointsFromCenterline, BothEndsAndOneEveryTenMillimetres) {
  std::vector<PointMm> line;
  for (int i = 0; i <= 320; ++i) line.push_back({0.25 * i, 30.0, 5.0});  // 80 mm
  const auto cps = controlPointsFromCenterline(line, kThreadControlPointSpacingMm);
  ASSERT_EQ(cps.size(), 9u);
  EXPECT_EQ(cps.front(), line.front());
  EXPECT_EQ(cps.back(), line.back());
  for (size_t i = 1; i < cps.size(); ++i) EXPECT_NEAR(cps[i][0] - cps[i - 1][0], 10.0, 1e-9);
  EXPECT_EQ(controlPointsFromCenterline({{1, 2, 3}}, 10.0).size(), 1u);
}

TEST(PlanCase, BoxPlanOfThePhantomMatchesItsTruth) {
  const Planned& p = boxPlan();
  ASSERT_TRUE(p.plan.ok()) << p.plan.error();
  const Case& c = p.plan->plannedCase;
  const PhantomTruth& truth = paperPhantom().truth;
  EXPECT_EQ(c.name, "phantom");
  EXPECT_EQ(c.image.size, paperPhantom().volume.size);
  EXPECT_FALSE(c.parameters.cgalMesher);
  ASSERT_TRUE(c.labels && c.surface && c.mesh);
  EXPECT_EQ(c.mesh->tetCount(), 2592);
  EXPECT_EQ(c.mesh->nodeCount(), 700);
  // Every marker of the truth found within 0.3 mm.
  ASSERT_EQ(c.markers.size(), 25u);
  for (const auto& m : truth.markerCentres) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& q : c.markers) best = std::min(best, dist(m, q));
    EXPECT_LT(best, 0.3) << "marker at " << m[0] << ", " << m[1] << ", " << m[2];
  }
  EXPECT_EQ(c.obstacles.size(), 1u);
  // The trajectory from the thread: control points every 10 mm, starting at its entry.
  EXPECT_EQ(c.trajectory.source, TrajectorySource::Thread);
  EXPECT_GE(c.trajectory.controlPoints.size(), 8u);
  EXPECT_LE(c.trajectory.controlPoints.size(), 10u);
  ASSERT_GE(c.trajectory.curve.size(), 2u);
  EXPECT_LT(dist(c.trajectory.curve.front(), truth.threadCenterline.front()), 1.0);
  EXPECT_EQ(c.trajectory.embedding.size(), c.trajectory.curve.size());
  EXPECT_EQ(c.trajectory.pointsOutsideMesh, 0);
  EXPECT_NEAR(measureTrajectory(c.trajectory.curve, c.obstacles).lengthMm, truth.threadLength, 2.0);
  // The corner edges of the 24 × 6 × 3 box: 4 edges of 3 + 1 nodes.
  EXPECT_EQ(c.model.supports.kind, engine::SupportSelector::Kind::cornerEdges);
  EXPECT_EQ(p.plan->supportNodes.size(), 16u);
  for (const auto& w : p.plan->warnings) ADD_FAILURE() << "warning: " << w;
  // Progress: non-decreasing, to 1.
  ASSERT_FALSE(p.progress.empty());
  for (size_t i = 1; i < p.progress.size(); ++i) EXPECT_GE(p.progress[i], p.progress[i - 1]);
  EXPECT_DOUBLE_EQ(p.progress.back(), 1.0);
  // The foam is aligned with the image's axes.
  auto tilt = foamTiltDegrees(*c.labels);
  ASSERT_TRUE(tilt.ok()) << tilt.error();
  EXPECT_LT(*tilt, 0.5);
}

TEST(PlanCase, ThePlannedCaseRunsAsAScenarioAndSurvivesItsFile) {
  const Planned& p = boxPlan();
  ASSERT_TRUE(p.plan.ok()) << p.plan.error();
  const Case& c = p.plan->plannedCase;
  auto scenario = caseScenario(c);
  ASSERT_TRUE(scenario.ok()) << scenario.error();
  const auto& g = scenario->plant.geometry;
  ASSERT_TRUE(g);
  EXPECT_EQ(g->markers.size(), 25u);
  EXPECT_EQ(g->supports, p.plan->supportNodes);
  // The needle's tip 0.5 mm before the foam's x = 0 face, pointing into it.
  const engine::Vec3 tip = g->needleBase.position + g->needleBase.orientation * engine::Vec3(g->needle.length, 0, 0);
  EXPECT_NEAR(tip.x() * 1e3, paperPhantom().truth.foamMin[0] - 0.5, 0.05);
  EXPECT_GT((g->needleBase.orientation * engine::Vec3::UnitX()).x(), 0.99);
  test::TempDir dir("case_planning");
  const std::string folder = (dir / "phantom.nscase").string();
  ASSERT_TRUE(saveCase(c, folder).ok());
  auto opened = openCase(folder);
  ASSERT_TRUE(opened.ok()) << opened.error();
  EXPECT_EQ(firstDifference(*opened, c), "");
}

// The controller's path starts 1 mm of arc length inside the foam, as the paper's does (its path starts at
// x = 1 mm): the phantom's thread enters the x = 0 face at right angles, so the start is 1 mm from that
// face. (It used to be the next curve sample at or past 1 mm: 1.95 mm in, on a curve sampled every 0.98 mm.)
TEST(PlanCase, TheControllersPathStartsOneMillimetreInside) {
  const Planned& p = boxPlan();
  ASSERT_TRUE(p.plan.ok()) << p.plan.error();
  auto scenario = caseScenario(p.plan->plannedCase);
  ASSERT_TRUE(scenario.ok()) << scenario.error();
  ASSERT_GE(scenario->trajectory.size(), 2u);
  EXPECT_NEAR(scenario->trajectory.front().x() * 1e3, paperPhantom().truth.foamMin[0] + 1.0, 0.02);
}

// A plant on another case's model: the same scan, another mesh; both needles start at one pose.
TEST(PlanCase, APlantCaseGivesThePlantItsOwnModel) {
  const Planned& p = boxPlan();
  ASSERT_TRUE(p.plan.ok()) << p.plan.error();
  auto scenario = caseScenario(p.plan->plannedCase);
  ASSERT_TRUE(scenario.ok()) << scenario.error();
  // The plant's case: the same foam meshed on finer cells.
  CasePlanningOptions o = boxOptions();
  o.parameters.boxCells = {48, 12, 6};
  auto finer = planCase(paperPhantom().volume, o);
  ASSERT_TRUE(finer.ok()) << finer.error();
  ASSERT_TRUE(setPlantCase(*scenario, finer->plannedCase).ok());
  ASSERT_TRUE(scenario->plant.geometry && scenario->controller.geometry);
  EXPECT_EQ(scenario->plant.geometry->mesh.tetCount(), 8 * scenario->controller.geometry->mesh.tetCount());
  EXPECT_EQ(scenario->plant.geometry->needleBase.position, scenario->controller.geometry->needleBase.position);
  // Markers are paired by name: a plant case with one marker fewer is refused, naming the counts.
  Case fewer = finer->plannedCase;
  fewer.markers.pop_back();
  auto again = caseScenario(p.plan->plannedCase);
  ASSERT_TRUE(again.ok());
  const auto st = setPlantCase(*again, fewer);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().find("24 markers, the case has 25"), std::string::npos) << st.error();
}

TEST(PlanCase, BoxMesherRefusesATiltedFoam) {
  PhantomOptions o;
  o.pose = {15.0, 10.0, 0.0};
  const Phantom tilted = makePhantom(o);
  auto plan = planCase(tilted.volume, boxOptions());
  ASSERT_FALSE(plan.ok());
  EXPECT_NE(plan.error().find("CGAL"), std::string::npos) << plan.error();
  EXPECT_NE(plan.error().find("box mesher"), std::string::npos) << plan.error();
}

TEST(PlanCase, NoThreadNoTrajectory) {
  Phantom ph = paperPhantom();
  // The thread's voxels become foam: every voxel within 1 mm of its centreline.
  Volume& v = ph.volume;
  for (const auto& q : ph.truth.threadCenterline) {
    const auto c = v.nearestIndex(q);
    for (int k = c[2] - 3; k <= c[2] + 3; ++k)
      for (int j = c[1] - 3; j <= c[1] + 3; ++j)
        for (int i = c[0] - 3; i <= c[0] + 3; ++i)
          if (v.contains(i, j, k) && dist(v.indexToPhysical({double(i), double(j), double(k)}), q) <= 1.0)
            v.at(i, j, k) = static_cast<Voxel>(ph.truth.foamHu);
  }
  auto plan = planCase(v, boxOptions());
  ASSERT_FALSE(plan.ok());
  EXPECT_NE(plan.error().find("no trajectory can be planned without a thread"), std::string::npos) << plan.error();
}

TEST(PlanCase, FewerThanThreeMarkersAreRefused) {
  Phantom ph = paperPhantom();
  // Everything above the foam's top face (where the beads rest) becomes air.
  Volume& v = ph.volume;
  for (int k = 0; k < v.size[2]; ++k)
    for (int j = 0; j < v.size[1]; ++j)
      for (int i = 0; i < v.size[0]; ++i)
        if (v.indexToPhysical({double(i), double(j), double(k)})[2] > ph.truth.foamMax[2]) v.at(i, j, k) = kAirHu;
  auto plan = planCase(v, boxOptions());
  ASSERT_FALSE(plan.ok());
  EXPECT_NE(plan.error().find("at least 3"), std::string::npos) << plan.error();
}

TEST(PlanCase, CancelledBeforeItStarts) {
  std::atomic<bool> cancel{true};
  CasePlanningOptions o = boxOptions();
  o.cancel = &cancel;
  auto plan = planCase(paperPhantom().volume, o);
  ASSERT_FALSE(plan.ok());
  EXPECT_NE(plan.error().find("cancelled"), std::string::npos) << plan.error();
}

TEST(PlanCase, SupportsThatSelectNothingAreAnError) {
  CasePlanningOptions o = boxOptions();
  o.supports.kind = engine::SupportSelector::Kind::indices;
  o.supports.indices = {100000};
  auto plan = planCase(paperPhantom().volume, o);
  ASSERT_FALSE(plan.ok());
  EXPECT_NE(plan.error().find("supports"), std::string::npos) << plan.error();
}
