// Workspace refusal and speed clamping of robot targets, against closed-form steps.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "needlesteer/io/devices/robot_limits.hpp"

namespace needlesteer::io {
namespace {

engine::Pose at(double x, double y, double z) {
  engine::Pose p;
  p.position = {x, y, z};
  return p;
}

TEST(RobotLimits, ATargetOutsideTheWorkspaceIsRefusedWithItsAxisAndBounds) {
  RobotLimits l;
  l.workspaceMin = {-0.1, -0.1, 0.0};
  l.workspaceMax = {0.1, 0.1, 0.2};
  EXPECT_TRUE(checkWorkspace(l, at(0.05, -0.05, 0.1)));
  const auto s = checkWorkspace(l, at(0.0, 0.0, -0.001));
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error(), "target pose refused: z = -1 mm is outside the workspace [0, 200] mm");
  EXPECT_FALSE(checkWorkspace(l, at(std::nan(""), 0, 0.1)));
  engine::Pose notUnit = at(0, 0, 0.1);
  notUnit.orientation.coeffs() *= 2;
  EXPECT_FALSE(checkWorkspace(l, notUnit));
}

TEST(RobotLimits, AFarTargetIsClampedToSpeedTimesIntervalAlongTheLine) {
  RobotLimits l;  // 25 mm/s, safety factor 0.995
  const auto r = limitStep(l, at(0, 0, 0), at(0.006, 0.008, 0), 0.010);  // 10 mm away, 10 ms later
  EXPECT_TRUE(r.clamped);
  const double step = 0.025 * 0.995 * 0.010;  // 0.24875 mm
  EXPECT_NEAR(r.pose.position.norm(), step, 1e-15);
  EXPECT_NEAR(r.pose.position.x() / r.pose.position.y(), 0.75, 1e-12);  // on the line to the target
  const auto near = limitStep(l, at(0, 0, 0), at(0.0002, 0, 0), 0.010);
  EXPECT_FALSE(near.clamped);
  EXPECT_EQ(near.pose.position, engine::Vec3(0.0002, 0, 0));
}

TEST(RobotLimits, TheIntervalCreditedIsCappedAndRotationIsClampedToo) {
  RobotLimits l;
  const auto r = limitStep(l, at(0, 0, 0), at(0.1, 0, 0), 5.0);  // after a 5 s pause
  EXPECT_NEAR(r.pose.position.x(), 0.025 * 0.995 * 0.1, 1e-15);
  engine::Pose turned = at(0, 0, 0);
  turned.orientation = engine::Quat(Eigen::AngleAxisd(M_PI / 2, engine::Vec3::UnitZ()));
  const auto q = limitStep(l, at(0, 0, 0), turned, 0.1);
  EXPECT_TRUE(q.clamped);
  const Eigen::AngleAxisd aa(q.pose.orientation);
  EXPECT_NEAR(aa.angle(), 0.5 * 0.995 * 0.1, 1e-12);
  EXPECT_NEAR(aa.axis().z(), 1.0, 1e-12);
}

TEST(RobotLimits, NonsenseLimitsAreRejected) {
  RobotLimits l;
  EXPECT_TRUE(validate(l));
  l.maxSpeed = 0;
  EXPECT_FALSE(validate(l));
  l = RobotLimits{};
  l.workspaceMin.x() = 1.0;
  EXPECT_FALSE(validate(l));
}

}  // namespace
}  // namespace needlesteer::io
