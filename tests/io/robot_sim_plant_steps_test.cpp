// The simulated robot's plant (io/devices/src/robot_sim_plant.hpp) moves its needle in increments of at most
// 0.1 mm, up to 10 a call: the server's plant thread samples the robot at times set by the machine's
// load, and the foam must not depend on them. Deterministic, no threads, no network.
#include <gtest/gtest.h>

#include "needlesteer/engine/paper_setup.hpp"
#include "robot_sim_plant.hpp"

namespace needlesteer::io {
namespace {

using engine::Vec3;

std::unique_ptr<RobotSimPlant> makePlant() {
  engine::ModelParameters model = engine::paperScenario().plant;
  model.holdMarkers = false;
  model.markerNoise = 0;
  model.stepLength = 1;  // these tests check the increments' kinematics: a full step per increment
  auto p = RobotSimPlant::create(model);
  EXPECT_TRUE(p) << p.error();
  return p ? std::move(p).value() : nullptr;
}

// The needle pushed 15 mm into the foam along its axis, sampled at 1 mm a call (a late sample) or at
// 0.1 mm a call: the same 150 steps.
TEST(RobotSimPlantSteps, CallsOfOneMillimetreTakeThePathOfCallsOfATenthOfAMillimetre) {
  auto coarse = makePlant();
  auto fine = makePlant();
  ASSERT_TRUE(coarse && fine);
  const engine::Pose base = coarse->needleBase();
  const auto at = [&](double depth) {
    engine::Pose p = base;
    p.position.x() += depth;
    return p;
  };
  RobotSimPlant::Output a, b;
  std::vector<Vec3> tips;  // the increments' before the last of each call, as they are taken
  for (int k = 1; k <= 15; ++k) {
    auto r = coarse->step(at(1e-3 * k), [&](const RobotSimPlant::Output& o) { tips.push_back(o.tip); });
    ASSERT_TRUE(r) << "call " << k << ": " << r.error();
    a = *r;
  }
  EXPECT_EQ(coarse->increments(), 150u);  // 15 mm / 0.1 mm
  EXPECT_EQ(tips.size(), 15u * 9u);
  for (int k = 1; k <= 150; ++k) {
    auto r = fine->step(at(0.015 * k / 150.0));
    ASSERT_TRUE(r) << "call " << k << ": " << r.error();
    b = *r;
  }
  EXPECT_EQ(fine->increments(), 150u);
  // The same 150 poses, the same deterministic steps: the same foam to rounding.
  EXPECT_LT((a.tip - b.tip).norm(), 1e-12);
  ASSERT_EQ(a.markers.size(), b.markers.size());
  for (std::size_t i = 0; i < a.markers.size(); ++i) EXPECT_LT((a.markers[i] - b.markers[i]).norm(), 1e-12) << i;
  // The needle went in: a straight needle pushed along its axis, the tip moved as its base.
  EXPECT_NEAR(a.tip.x() - base.position.x(), engine::paper::kNeedleLength + 0.015, 2e-4);
}

// A plant that fell behind catches up in 10 longer increments: 5 mm in one call.
TEST(RobotSimPlantSteps, ALateSampleIsCaughtUpInTenIncrements) {
  auto plant = makePlant();
  ASSERT_TRUE(plant);
  engine::Pose p = plant->needleBase();
  p.position.x() += 0.005;
  auto r = plant->step(p);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(plant->increments(), 10u);
  EXPECT_NEAR(r->tip.x() - plant->needleBase().position.x(), engine::paper::kNeedleLength + 0.005, 2e-4);
}

TEST(RobotSimPlantSteps, ARotationIsDividedIntoMilliradians) {
  auto plant = makePlant();
  ASSERT_TRUE(plant);
  engine::Pose turned = plant->needleBase();
  // 5 mrad about z, the tip still outside the foam (0.5 mm before its entry point): 5 increments.
  turned.orientation = Eigen::AngleAxisd(5e-3, Vec3::UnitZ()) * turned.orientation;
  auto r = plant->step(turned);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(plant->increments(), 5u);
  // A rigid 120 mm needle in the air turns about its base: its tip moves 120 mm × 5 mrad sideways.
  EXPECT_NEAR(r->tip.y() - plant->needleBase().position.y(), engine::paper::kNeedleLength * std::sin(5e-3), 1e-6);
}

TEST(RobotSimPlantSteps, ARobotThatJumpedFurtherThan20mmIsAFailedStepAndThePlantStaysPut) {
  auto plant = makePlant();
  ASSERT_TRUE(plant);
  engine::Pose jumped = plant->needleBase();
  jumped.position.y() += 0.0201;  // beyond 20 mm
  auto r = plant->step(jumped);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("the robot moved 20.1 mm"), std::string::npos) << r.error();
  EXPECT_EQ(plant->increments(), 0u);
  // 20 mm is still one step (10 increments), from where the plant stayed.
  jumped.position.y() -= 0.0001;
  auto ok = plant->step(jumped);
  ASSERT_TRUE(ok) << ok.error();
  EXPECT_EQ(plant->increments(), 10u);
  EXPECT_NEAR(ok->tip.y() - plant->needleBase().position.y(), 0.020, 1e-9);
}

}  // namespace
}  // namespace needlesteer::io
