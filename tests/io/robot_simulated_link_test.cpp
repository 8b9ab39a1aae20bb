// The simulated RobotLink: the in-process robot behind the same interface, through the same wire.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "robot_test_support.hpp"
#include "needlesteer/io/devices/robot_simulated_link.hpp"

namespace needlesteer::io {
namespace {

using namespace std::chrono_literals;

TEST(SimulatedRobotLink, ReachesATargetThroughTheRobotLinkInterface) {
  RobotSimOptions robot;
  robot.maxSpeed = 0.010;  // the robot itself moves slower than the link allows (25 mm/s)
  RobotLinkConfig config;
  config.targetDevice = "NeedleBaseToRobot";  // custom names reach both ends
  auto sim = SimulatedRobotLink::create(robot, config);
  ASSERT_TRUE(sim) << sim.error();
  RobotLink& link = **sim;
  auto reach = [&](RobotState s) { return test::reachState(link, s); };
  ASSERT_TRUE(test::bringToInserting(link));
  engine::Pose target;
  target.position = {0, 0.003, 0};
  // Setpoints streamed until the robot is there (3 mm at its 10 mm/s: about 0.3 s; bounded at 3 s).
  ASSERT_TRUE(test::waitFor([&] {
    EXPECT_TRUE(link.sendTarget(target));
    return ((*sim)->robot().pose().position - target.position).norm() < 1e-6;
  }, 3000ms));
  ASSERT_TRUE(link.request(RobotAction::pause));
  ASSERT_TRUE(reach(RobotState::paused));
  ASSERT_TRUE(test::waitFor([&] { return (*sim)->robot().phase() == "PAUSED"; }, 1000ms));
  EXPECT_NEAR((*sim)->robot().pose().position.x(), 0, 1e-9);  // straight along y
  // The link's view of the pose, through the wire, is the robot's.
  ASSERT_TRUE(test::waitFor([&] {
    const auto pose = link.lastPose();
    return pose && std::abs(pose->position.y() - 0.003) < 1e-6;
  }, 1000ms));
  EXPECT_FALSE((*sim)->robot().receivedTargets().empty());
  ASSERT_TRUE(link.request(RobotAction::stop));
  ASSERT_TRUE(reach(RobotState::stopped));
}

}  // namespace
}  // namespace needlesteer::io
