// The tracker receiver against a hand-driven tracker server on 127.0.0.1 (POINT, PLUS-style
// TRANSFORM and TDATA names, a version-2 message), its stale-data flag, and an end-to-end hand–eye
// calibration from the simulated robot's holder markers.
#include <gtest/gtest.h>

#include <chrono>

#include "igtl_test_support.hpp"
#include "needlesteer/io/camera/hand_eye_calibration.hpp"
#include "needlesteer/io/devices/robot_link.hpp"
#include "needlesteer/io/devices/robot_sim_server.hpp"
#include "needlesteer/io/devices/tracker_receiver.hpp"

namespace needlesteer::io {
namespace {

using namespace std::chrono_literals;

TEST(TransformName, SplitsPlusStyleNames) {
  const auto a = parseTransformName("Marker3ToTracker");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->from, "Marker3");
  EXPECT_EQ(a->to, "Tracker");
  const auto b = parseTransformName("ToolToReference");
  ASSERT_TRUE(b);
  EXPECT_EQ(b->from, "Tool");
  EXPECT_EQ(b->to, "Reference");
  const auto c = parseTransformName("StylusTipToTracker");
  ASSERT_TRUE(c);
  EXPECT_EQ(c->from, "StylusTip");
  EXPECT_FALSE(parseTransformName("Tracker"));
  EXPECT_FALSE(parseTransformName("ToTracker"));
  EXPECT_FALSE(parseTransformName("Markertotracker"));
}

Eigen::Matrix4d translation(double x, double y, double z) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topRightCorner<3, 1>() = Eigen::Vector3d(x, y, z);
  return m;
}

TEST(TrackerReceiver, ReadsPointTransformAndTdataAndFlagsStaleData) {
  auto listener = std::move(IgtlListener::listen(0)).value();
  TrackerConfig c;
  c.port = listener->port();
  c.staleAfter = 0.05;
  auto tracker = std::move(TrackerReceiver::start(c)).value();
  EXPECT_TRUE(tracker->health().stale);  // nothing yet
  auto server = listener->accept(2.0);
  ASSERT_TRUE(server);
  IgtlPoints pts;
  pts.deviceName = "Markers";
  pts.points.push_back({"M1", "", {255, 0, 0, 255}, {10, 20, 30}, 1, ""});
  ASSERT_TRUE(server->send(*encodePoints(pts)));
  ASSERT_TRUE(server->send(*encodeTransform({"Marker3ToTracker", translation(-5, 0, 2.5), 0})));
  ASSERT_TRUE(server->send(*encodeTransform({"NeedleToReference", translation(1, 1, 1), 0})));  // another frame
  IgtlTrackingData td;
  td.deviceName = "Tracker";
  td.items.push_back({"Marker4ToTracker", 3, translation(0, -7, 0)});
  ASSERT_TRUE(server->send(*encodeTrackingData(td)));
  // A version-2 POINT (as OpenIGTLink 3 sends) in the same stream.
  pts.points[0] = {"M5", "", {0, 0, 255, 255}, {1, 2, 3}, 1, ""};
  const auto v1 = *encodePoints(pts);
  ASSERT_TRUE(server->send(test::handMessage(2, "POINT", "Markers", test::version2Body({v1.begin() + 58, v1.end()}, 9, {}))));
  ASSERT_TRUE(test::waitFor([&] { return tracker->latest().size() == 4; }, 2000ms));
  EXPECT_EQ(tracker->marker("M1")->position, Eigen::Vector3d(0.010, 0.020, 0.030));
  EXPECT_EQ(tracker->marker("Marker3")->position, Eigen::Vector3d(-0.005, 0, 0.0025));
  EXPECT_EQ(tracker->marker("Marker4")->position, Eigen::Vector3d(0, -0.007, 0));
  EXPECT_EQ(tracker->marker("M5")->position, Eigen::Vector3d(0.001, 0.002, 0.003));
  EXPECT_FALSE(tracker->marker("Needle"));
  const auto h = tracker->health();
  EXPECT_TRUE(h.connected);
  EXPECT_EQ(h.messages, 5u);
  EXPECT_EQ(h.ignored, 1u);
  EXPECT_EQ(h.rejected, 0u);
  // No more data: stale after 50 ms; fresh data clears it.
  ASSERT_TRUE(test::waitFor([&] { return tracker->health().stale; }, 1000ms));
  EXPECT_EQ(tracker->staleMarkers().size(), 4u);
  ASSERT_TRUE(server->send(*encodeTransform({"Marker3ToTracker", translation(-6, 0, 2.5), 0})));
  ASSERT_TRUE(test::waitFor([&] { return !tracker->health().stale; }, 1000ms));
  EXPECT_EQ(tracker->staleMarkers().size(), 3u);
  // A corrupted message is counted, not fatal.
  auto bad = *encodeTransform({"Marker3ToTracker", translation(99, 0, 0), 0});
  bad.back() ^= 1;
  ASSERT_TRUE(server->send(bad));
  ASSERT_TRUE(test::waitFor([&] { return tracker->health().rejected == 1; }, 1000ms));
  EXPECT_NEAR(tracker->marker("Marker3")->position.x(), -0.006, 1e-12);
  server.reset();  // the tracker goes away
  ASSERT_TRUE(test::waitFor([&] { return !tracker->health().connected; }, 1000ms));
  EXPECT_NE(tracker->health().lastError.find("link lost"), std::string::npos);
}

TEST(TrackerReceiver, HandEyeCalibrationFromTheSimulatedRobotsHolderMarkers) {
  RobotSimOptions sim;
  sim.home.position = {0.02, -0.01, 0.15};
  sim.home.orientation = engine::Quat(Eigen::AngleAxisd(0.4, engine::Vec3::UnitY()));
  sim.holderMarkers = {{0.03, 0, 0}, {0, 0.03, 0}, {0, 0, 0.03}, {-0.02, -0.02, 0.01}};
  Eigen::Isometry3d trackerFromRobot = Eigen::Isometry3d::Identity();
  trackerFromRobot.linear() = Eigen::AngleAxisd(-1.2, engine::Vec3(1, 1, 0).normalized()).toRotationMatrix();
  trackerFromRobot.translation() = engine::Vec3(0.3, 0.1, -0.2);
  sim.trackerFromRobot = trackerFromRobot;
  auto robot = std::move(RobotSimServer::start(sim)).value();
  TrackerConfig c;
  c.port = robot->port();
  auto tracker = std::move(TrackerReceiver::start(c)).value();
  ASSERT_TRUE(test::waitFor([&] { return tracker->latest().size() == 4; }, 2000ms));
  // The markers in the robot's frame: its pose (known to the robot) applied to the holder offsets.
  const Eigen::Isometry3d robotFromEffector = Eigen::Translation3d(sim.home.position) * sim.home.orientation;
  std::vector<engine::Vec3> inRobot, inTracker;
  for (std::size_t i = 0; i < sim.holderMarkers.size(); ++i) {
    inRobot.push_back(robotFromEffector * sim.holderMarkers[i]);
    inTracker.push_back(tracker->marker("HolderMarker" + std::to_string(i + 1))->position);
  }
  const auto r = calibrateHandEye(inRobot, inTracker);
  ASSERT_TRUE(r) << r.error();
  // The wire carries float32 millimetres: recovered to that precision.
  EXPECT_LT((r->robotToImage.translation() - trackerFromRobot.translation()).norm(), 1e-7);
  EXPECT_LT((r->robotToImage.linear() - trackerFromRobot.linear()).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(r->max, 1e-7);
}

}  // namespace
}  // namespace needlesteer::io
