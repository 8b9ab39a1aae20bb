// The robot link's watchdog (io/devices/src/pose_watchdog.hpp): a silent robot faults once the pose is
// older than the timeout; a stall of the workstation itself (a gap between two checks longer than the
// poll period plus the stall threshold) gives the robot the resume grace to be heard first. The times
// are the link's defaults (100 ms watchdog, 5 ms poll) and the header's constants.
#include <gtest/gtest.h>

#include "pose_watchdog.hpp"

namespace needlesteer::io {
namespace {

constexpr double kTimeout = 0.100, kPoll = 0.005;
constexpr double kGrace = PoseWatchdog::kResumeGrace;

TEST(PoseWatchdog, ASilentRobotFaultsAtTheFirstCheckPastTheTimeout) {
  PoseWatchdog w(kTimeout, kPoll);
  const double t0 = 1000.0;  // the last pose
  double t = t0;
  for (; t - t0 <= kTimeout; t += kPoll) EXPECT_FALSE(w.check(t, t - t0, true)) << t - t0;
  const auto why = w.check(t, t - t0, true);
  ASSERT_TRUE(why);
  EXPECT_EQ(*why, "watchdog: no robot pose for 105 ms");
}

TEST(PoseWatchdog, AStalledWorkstationGivesTheRobotTheGraceThenFaultsAndSaysSo) {
  PoseWatchdog w(kTimeout, kPoll);
  const double t0 = 1000.0;
  EXPECT_FALSE(w.check(t0 + 0.005, 0.005, true));
  // The worker did not run for 150 ms: the pose is 155 ms old, but the robot has the grace.
  const double resumed = t0 + 0.155;
  EXPECT_FALSE(w.check(resumed, 0.155, true));
  EXPECT_NEAR(w.wait(resumed, 0.155), kPoll, 1e-12);  // waits on the socket, no busy loop
  EXPECT_FALSE(w.check(resumed + 0.010, 0.165, true));
  EXPECT_GT(w.wait(resumed + 0.010, 0.165), 0.0);
  // Still silent at the grace's end: the fault, with the stall in its reason.
  EXPECT_FALSE(w.check(resumed + kGrace - 0.001, 0.155 + kGrace - 0.001, true));
  const auto why = w.check(resumed + kGrace + 0.001, 0.155 + kGrace + 0.001, true);
  ASSERT_TRUE(why);
  EXPECT_EQ(*why, "watchdog: no robot pose for 176 ms (this workstation itself stalled 150 ms)");
}

TEST(PoseWatchdog, APoseWithinTheGraceEndsItWithoutAFault) {
  PoseWatchdog w(kTimeout, kPoll);
  EXPECT_FALSE(w.check(1000.005, 0.005, true));
  EXPECT_FALSE(w.check(1000.130, 0.130, true));  // a 125 ms stall
  EXPECT_FALSE(w.check(1000.131, 0.0005, true));  // the robot's pose came in after the stall
  // From then on the timeout counts again from that pose: silent for 101 ms is a fault, no stall named.
  double t = 1000.131;
  for (int i = 0; i < 19; ++i) {  // up to 95.5 ms
    t += kPoll;
    EXPECT_FALSE(w.check(t, t - 1000.1305, true));
  }
  t += kPoll;  // 100.5 ms
  const auto why = w.check(t, t - 1000.1305, true);
  ASSERT_TRUE(why);
  EXPECT_EQ(why->find("stalled"), std::string::npos) << *why;
}

TEST(PoseWatchdog, GapsWithinThePollPeriodAndTheThresholdAreNoStall) {
  PoseWatchdog w(kTimeout, kPoll);
  const double step = kPoll + PoseWatchdog::kStallThreshold - 1e-4;  // just under the stall gap
  double t = 1000.0;
  EXPECT_FALSE(w.check(t, 0, true));
  for (t += step; t - 1000.0 <= kTimeout; t += step) EXPECT_FALSE(w.check(t, t - 1000.0, true));
  EXPECT_TRUE(w.check(t, t - 1000.0, true));  // no grace: the fault as soon as the timeout passes
}

TEST(PoseWatchdog, ARobotThatMayNotMoveNeverFaults) {
  PoseWatchdog w(kTimeout, kPoll);
  EXPECT_FALSE(w.check(1000.0, 0, false));
  EXPECT_FALSE(w.check(1010.0, 10.0, false));
}

}  // namespace
}  // namespace needlesteer::io
