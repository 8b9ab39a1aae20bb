// The fast tissue solver (compliance warping on a rest factorisation) against the exact one (a fresh
// CHOLMOD factorisation every step) on the paper's scene: 2592 tetrahedra, 28 beams, 25 markers,
// 80 mm of insertion with a lateral drift and a yaw of the base that deform the foam.
#include <gtest/gtest.h>

#include "needlesteer/engine/paper_scene.hpp"

namespace ne = needlesteer::engine;

TEST(SceneModes, WarpedNeedleStaysWithinTwentiethOfAMillimetreOfExact) {
  auto exactDesc = ne::paperSceneDescription();
  exactDesc.tissueSolver = ne::TissueSolverMode::exact;
  auto warpedDesc = exactDesc;
  warpedDesc.tissueSolver = ne::TissueSolverMode::warped;
  auto exact = ne::Scene::create(exactDesc), warped = ne::Scene::create(warpedDesc);
  ASSERT_TRUE(exact.ok() && warped.ok());
  std::vector<ne::Vec3> markers;
  for (const auto& m : exactDesc.markers) markers.push_back(m.position(exact->tissue().positions()));
  exact->setObservations(markers);
  warped->setObservations(markers);
  ne::Pose pose = exact->robotPose();
  double maxTip = 0.0, maxShaft = 0.0, maxDisplacement = 0.0;
  for (int i = 0; i < 330; ++i) {
    pose.position.x() += 0.26e-3;  // 25 mm/s at the paper's 94 commands per second
    if (i > 60) {
      pose.position.y() += 0.08e-3;
      pose.orientation = ne::Quat(Eigen::AngleAxisd(-0.0012, ne::Vec3::UnitZ())) * pose.orientation;
    }
    exact->setRobotPose(pose);
    warped->setRobotPose(pose);
    ASSERT_TRUE(exact->step().ok()) << i;
    ASSERT_TRUE(warped->step().ok()) << i;
    maxTip = std::max(maxTip, (exact->needle().tipPosition() - warped->needle().tipPosition()).norm());
    maxShaft = std::max(maxShaft, (exact->needle().positions() - warped->needle().positions()).colwise().norm().maxCoeff());
  }
  for (int n = 0; n < exact->tissue().nodeCount(); ++n)
    maxDisplacement = std::max(maxDisplacement, (exact->tissue().positions().col(n) -
                                                 exactDesc.mesh.nodes[static_cast<size_t>(n)]).norm());
  const double finalTissue = (exact->tissue().positions() - warped->tissue().positions()).colwise().norm().maxCoeff();
  ASSERT_GT(exact->needle().tipPosition().x(), 0.075) << "the needle must have gone in about 80 mm";
  ASSERT_GT(maxDisplacement, 3e-3) << "the foam must have been deformed";
  // The needle stays within the 0.05 mm budget; the tissue lags more (measured 0.12 mm at 9.6 mm of
  // deformation), which is why warped is not the default: this bound guards against regressions.
  EXPECT_LT(maxTip, 0.05e-3);
  EXPECT_LT(maxShaft, 0.05e-3);
  EXPECT_LT(finalTissue, 0.2e-3);
  RecordProperty("max_tip_difference_mm", std::to_string(maxTip * 1e3));
  std::printf("max tip %.4f mm, max shaft node %.4f mm, final tissue %.4f mm, foam displacement %.2f mm\n",
              maxTip * 1e3, maxShaft * 1e3, finalTissue * 1e3, maxDisplacement * 1e3);
}
