// The simulated robot's plant (io/src/robot_sim_plant.hpp) moves its needle in increments of at most
// 0.1 mm whatever distance it is asked to cover in one call: the server's plant thread samples the
// robot at times set by the machine's load, and the foam must not depend on them. Deterministic, no
// threads, no network.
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
  auto p = RobotSimPlant::create(model);
  EXPECT_TRUE(p) << p.error();
  return p ? std::move(p).value() : nullptr;
}

TEST(RobotSimPlantSteps, OneCallOver15mmTakesThePathOf150CallsOfATenthOfAMillimetre) {
  auto once = makePlant();
  auto fine = makePlant();
  ASSERT_TRUE(once && fine);
  const engine::Pose base = once->needleBase();
  engine::Pose end = base;
  end.position.x() += 0.015;  // 15 mm along the needle's axis, into the foam
  auto a = once->step(end);
  ASSERT_TRUE(a) << a.error();
  EXPECT_EQ(once->increments(), 150u);  // 15 mm / 0.1 mm

  RobotSimPlant::Output b;
  for (int k = 1; k <= 150; ++k) {
    engine::Pose p = base;
    p.position.x() += 0.015 * k / 150.0;
    auto r = fine->step(p);
    ASSERT_TRUE(r) << "call " << k << ": " << r.error();
    b = *r;
  }
  EXPECT_EQ(fine->increments(), 150u);
  // The same 150 poses, the same deterministic steps: the same foam to rounding.
  EXPECT_LT((a->tip - b.tip).norm(), 1e-12);
  ASSERT_EQ(a->markers.size(), b.markers.size());
  for (std::size_t i = 0; i < a->markers.size(); ++i) EXPECT_LT((a->markers[i] - b.markers[i]).norm(), 1e-12) << i;
  // The needle went in: a straight needle pushed along its axis, the tip moved as its base.
  EXPECT_NEAR(a->tip.x() - base.position.x(), engine::paper::kNeedleLength + 0.015, 2e-4);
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
  jumped.position.y() += 0.0201;  // 201 increments
  auto r = plant->step(jumped);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("the robot moved 20.1 mm"), std::string::npos) << r.error();
  EXPECT_EQ(plant->increments(), 0u);
  // 20 mm is still one step (200 increments), from where the plant stayed.
  jumped.position.y() -= 0.0001;
  auto ok = plant->step(jumped);
  ASSERT_TRUE(ok) << ok.error();
  EXPECT_EQ(plant->increments(), 200u);
  EXPECT_NEAR(ok->tip.y() - plant->needleBase().position.y(), 0.020, 1e-9);
}

}  // namespace
}  // namespace needlesteer::io
