// The closed loop of Fig. 11 (§VI-A) and the scenario overrides. Errors are measured in the PLANT, an
// independent simulation (its own scene, mesh and state) that only receives the robot poses: the
// controller's own estimate of its error never enters these numbers.
#include "needlesteer/engine/closed_loop.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace ne = needlesteer::engine;

namespace {

// The paper's mesh (2592 tetrahedra, warped solver): a run takes a few seconds. Coarser meshes
// (16 × 4 × 2, 12 × 3 × 2) do not work: the controller gets stuck at 13 mm (d_n = 7 mm is below their
// element size, the over-constrained case of §VI-A) or its first solve does not converge.
ne::Scenario coarseScenario() { return ne::paperScenario(); }

void print(const char* what, const ne::ClosedLoopReport& r) {
  std::printf("%s: %s after %d commands (%s), tip error mean %.3f mm max %.3f mm, depth %.2f mm, shaft mean %.3f "
              "max %.3f mm (%d nodes), obstacle clearance %.2f mm, %.0f commands/s\n",
              what, r.status.c_str(), r.commands, r.message.c_str(), r.meanError * 1e3, r.maxError * 1e3,
              r.finalDepth * 1e3, r.shaftMeanError * 1e3, r.shaftMaxError * 1e3, r.shaftNodes,
              r.obstacleClearance * 1e3, r.commandsPerSecond);
}

}  // namespace

TEST(Scenario, PaperScenarioIsTheCurvedPathOfSectionVIA) {
  const ne::Scenario s = ne::paperScenario();
  EXPECT_EQ(s.plant.cells, (std::array<int, 3>{24, 6, 3}));  // 2592 tetrahedra
  EXPECT_DOUBLE_EQ(s.plant.tissueE, 1300.0);
  EXPECT_DOUBLE_EQ(s.plant.tissueNu, 0.45);
  EXPECT_DOUBLE_EQ(s.plant.muN, 0.1);
  EXPECT_DOUBLE_EQ(s.plant.dN, 0.007);
  EXPECT_EQ(s.plant.solver, ne::TissueSolverMode::warped);
  EXPECT_EQ(ne::sceneDescription(s.plant).markers.size(), 25u);
  ASSERT_GE(s.trajectory.size(), 2u);
  EXPECT_NEAR(s.trajectory.back().x(), 0.080, 1e-12);
  EXPECT_NEAR(s.trajectory.back().y() - 0.030, 0.010, 1e-12);  // 10 mm off the straight line
  for (const auto& p : s.trajectory) EXPECT_NEAR(p.z(), 0.005, 1e-15);
  // The straight line y = 30 mm crosses the obstacle, the curve does not.
  EXPECT_LT(std::abs(s.obstacle.center.y() - 0.030), s.obstacle.radius);
  for (const auto& p : s.trajectory)
    EXPECT_GT(std::hypot(p.x() - s.obstacle.center.x(), p.y() - s.obstacle.center.y()), s.obstacle.radius);
}

TEST(Scenario, DottedKeyOverrides) {
  ne::Scenario s = ne::paperScenario();
  ASSERT_TRUE(ne::applyOverride(s, "controller.tissue.E", "1040").ok());
  EXPECT_DOUBLE_EQ(s.controller.tissueE, 1040.0);
  EXPECT_DOUBLE_EQ(s.plant.tissueE, 1300.0);
  ASSERT_TRUE(ne::applyOverride(s, "plant.markers.noise", "1e-4").ok());
  EXPECT_DOUBLE_EQ(s.plant.markerNoise, 1e-4);
  ASSERT_TRUE(ne::applyOverride(s, "mu_n", "0.3").ok());
  EXPECT_DOUBLE_EQ(s.plant.muN, 0.3);
  EXPECT_DOUBLE_EQ(s.controller.muN, 0.3);
  ASSERT_TRUE(ne::applyOverride(s.plant, "d_n", "0.01").ok());
  ASSERT_TRUE(ne::applyOverride(s.plant, "needle.E", "1.5e11").ok());
  ASSERT_TRUE(ne::applyOverride(s.plant, "tissue.nu", "0.4").ok());
  ASSERT_TRUE(ne::applyOverride(s.plant, "solver.tissue", "exact").ok());
  EXPECT_DOUBLE_EQ(s.plant.dN, 0.01);
  EXPECT_DOUBLE_EQ(s.plant.needleE, 1.5e11);
  EXPECT_DOUBLE_EQ(s.plant.tissueNu, 0.4);
  EXPECT_EQ(s.plant.solver, ne::TissueSolverMode::exact);
  ASSERT_TRUE(ne::applyOverride(s, "trajectory.points", "0.001,0.03,0.005;0.05,0.032,0.005").ok());
  EXPECT_EQ(s.trajectory.size(), 2u);
  EXPECT_DOUBLE_EQ(s.trajectory[1].y(), 0.032);

  needlesteer::engine::Status bad = ne::applyOverride(s, "tissue.Young", "1000");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("tissue.Young"), std::string::npos) << bad.error();
  bad = ne::applyOverride(s, "plant.mu_n", "2");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("mu_n"), std::string::npos) << bad.error();
  bad = ne::applyOverride(s, "tissue.E", "soft");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("tissue.E"), std::string::npos) << bad.error();
}

// Equal parameters (the paper's first experiment, on coarse meshes): the plant's tip, driven only by
// the controller's poses, follows the curved path 10 mm off the straight line, i.e. the foam had to be
// deformed and the needle steered around the obstacle.
TEST(ClosedLoop, EqualParametersFollowTheCurvedTrajectoryInThePlant) {
  auto r = ne::runClosedLoop(coarseScenario());
  ASSERT_TRUE(r.ok()) << r.error();
  print("equal parameters", *r);
  EXPECT_TRUE(r->finite);
  // Measured: mean 0.009 mm, max 0.91 mm (at puncture), 78.1 mm deep; the run ends `stuck` at
  // 78 mm when the controller's own step diverges (rolled back), 2 mm before the end of the path.
  EXPECT_NE(r->status, "plant_failed") << r->message;
  EXPECT_GT(r->finalDepth, 0.075);
  EXPECT_LT(r->meanError, 0.1e-3);
  EXPECT_LT(r->maxError, 1.2e-3);
  EXPECT_LT(r->shaftMaxError, 1.5e-3);
  // The tip ended about 10 mm off the straight line: the curve was followed, not the straight line.
  EXPECT_GT(r->samples.back().plantTip.y() - 0.030, 0.008);
  EXPECT_GT(r->shaftNodes, 5);
  EXPECT_GT(r->obstacleClearance, 0.0);
  EXPECT_GT(r->commandsPerSecond, 0.0);
}

// The controller's foam 20 % softer than the plant's: the registration on the plant's markers keeps
// the tip on the path, with a looser bound (the paper: 0.75 to 1.1 mm mean).
TEST(ClosedLoop, ControllerStiffnessOffByTwentyPercentStillFollows) {
  ne::Scenario s = coarseScenario();
  ASSERT_TRUE(ne::applyOverride(s, "controller.tissue.E", "1040").ok());
  auto r = ne::runClosedLoop(s);
  ASSERT_TRUE(r.ok()) << r.error();
  print("controller E -20%", *r);
  EXPECT_TRUE(r->finite);
  // Measured: mean 0.22 mm, max 0.91 mm, 75.8 mm deep (the paper: 0.75 to 1.1 mm mean).
  EXPECT_NE(r->status, "plant_failed") << r->message;
  EXPECT_GT(r->finalDepth, 0.072);
  EXPECT_LT(r->meanError, 1.1e-3);
  EXPECT_LT(r->maxError, 2.0e-3);
}

// μ_n = 1 in both: the shaft sticks to the foam, the controller ends stuck (the paper's μ_n > 0.6) and
// nothing diverges.
TEST(ClosedLoop, StickyNeedleEndsStuckWithoutNaN) {
  ne::Scenario s = coarseScenario();
  ASSERT_TRUE(ne::applyOverride(s, "mu_n", "1").ok());
  auto r = ne::runClosedLoop(s);
  ASSERT_TRUE(r.ok()) << r.error();
  print("mu_n = 1", *r);
  EXPECT_EQ(r->status, "stuck");
  EXPECT_FALSE(r->message.empty());
  EXPECT_TRUE(r->finite);
  EXPECT_LT(r->finalDepth, 0.040);
}
