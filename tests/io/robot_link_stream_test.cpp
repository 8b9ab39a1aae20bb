// The robot link against a hand-driven peer on 127.0.0.1 that sends what a real robot or 3D Slicer
// might: corrupted, header-version-2, oversized and garbage messages. The link must reject them
// without crashing, keep the stream in step where the framing allows, and close cleanly where not.
#include <gtest/gtest.h>

#include <chrono>

#include "robot_link_peer.hpp"

namespace needlesteer::io {
namespace {

using namespace std::chrono_literals;

struct Peer : test::LinkPeer {
  using LinkPeer::LinkPeer;
  std::vector<std::uint8_t> pose(double xMm, int version = 1) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m(0, 3) = xMm;
    // Stamped now, as a live controller does: only a pose whose timestamp advances feeds the watchdog.
    auto b = *encodeTransform({config.poseDevice, m, igtlNow()});
    if (version == 1) return b;
    const std::vector<std::uint8_t> content(b.begin() + 58, b.end());
    return test::handMessage(2, "TRANSFORM", config.poseDevice, test::version2Body(content, 5, {{"Status", "OK"}}));
  }
  int count(RobotEventKind k) const {
    int n = 0;
    for (const auto& e : events) n += e.kind == k;
    return n;
  }
};

TEST(RobotLinkStream, CorruptedAndVersion2MessagesAmongPosesKeepTheStreamInStep) {
  Peer p;
  p.send(p.pose(1.0));
  auto bad = p.pose(99.0);
  bad.back() ^= 0x40;  // body corrupted after the CRC was computed
  p.send(bad);
  // 3D Slicer's first message on connecting: a header-version-2 STATUS with metadata.
  const auto status = *encodeStatus({"Slicer", 1, 0, "", "hello", 0});
  p.send(test::handMessage(2, "STATUS", "Slicer",
                           test::version2Body({status.begin() + 58, status.end()}, 1, {{"Units", "mm"}})));
  p.send(p.pose(2.0, 2));  // a version-2 pose
  p.send(p.pose(3.0));
  ASSERT_TRUE(p.until([&] { return p.count(RobotEventKind::pose) == 3; }));
  std::vector<double> xs;
  for (const auto& e : p.events) {
    if (e.kind == RobotEventKind::pose) xs.push_back(e.pose.position.x() * 1e3);
  }
  EXPECT_EQ(xs, (std::vector<double>{1.0, 2.0, 3.0}));  // the corrupted 99 never arrived
  EXPECT_EQ(p.count(RobotEventKind::rejected), 1);
  EXPECT_EQ(p.count(RobotEventKind::status), 1);
  EXPECT_EQ(p.link->state(), RobotState::connected);
  EXPECT_EQ(p.link->counters().rejected, 1u);
}

TEST(RobotLinkStream, AWrongSizedPoseIsRejectedAndTheLinkCarriesOn) {
  Peer p;
  p.send(test::handMessage(1, "TRANSFORM", p.config.poseDevice, std::vector<std::uint8_t>(40, 0)));
  p.send(p.pose(4.0));
  ASSERT_TRUE(p.until([&] { return p.count(RobotEventKind::pose) == 1; }));
  ASSERT_EQ(p.count(RobotEventKind::rejected), 1);
  EXPECT_EQ(p.link->state(), RobotState::connected);
}

// A pose whose 3×3 block is not a rotation (all zeros, sheared, a reflection) would turn into some
// arbitrary orientation (the zero block reads as 180° about x): it is rejected, as are a STATUS too
// short to read and an acknowledgement without a command number. None of them counts as a pose.
TEST(RobotLinkStream, NonRotationsAndUnreadableStatusOrAcksAreRejectedAndReported) {
  Peer p;
  auto transform = [&](const Eigen::Matrix3d& r, double xMm) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = r;
    m(0, 3) = xMm;
    return *encodeTransform({p.config.poseDevice, m, igtlNow()});
  };
  Eigen::Matrix3d sheared = Eigen::Matrix3d::Identity();
  sheared(0, 1) = 0.25;
  p.send(transform(Eigen::Matrix3d::Zero(), 1.0));
  p.send(transform(sheared, 2.0));
  p.send(transform(Eigen::Vector3d(1, 1, -1).asDiagonal(), 3.0));  // orthonormal, but a mirror
  p.send(test::handMessage(1, "STATUS", p.config.statusDevice, std::vector<std::uint8_t>(20, 0)));
  p.send(*encodeString({"ACK_x", "START"}));
  p.send(p.pose(4.0));
  ASSERT_TRUE(p.until([&] { return p.count(RobotEventKind::pose) == 1; }));
  ASSERT_TRUE(p.until([&] { return p.count(RobotEventKind::rejected) == 5; }));
  EXPECT_EQ(p.link->counters().rejected, 5u);
  EXPECT_EQ(p.link->counters().poses, 1u);
  const auto last = p.link->lastPose();
  ASSERT_TRUE(last);
  EXPECT_NEAR(last->position.x(), 4e-3, 1e-9);
  EXPECT_NEAR(last->orientation.angularDistance(engine::Quat::Identity()), 0.0, 1e-9);
  EXPECT_EQ(p.link->state(), RobotState::connected);
}

TEST(RobotLinkStream, AnOversizedMessageClosesTheConnectionCleanly) {
  RobotLinkConfig c;
  c.maxBodySize = 1 << 20;
  Peer p(c);
  p.send(p.pose(1.0));
  auto huge = test::handMessage(1, "IMAGE", "CT", {});
  const std::uint64_t size = 64ULL << 20;  // 64 MiB announced, never sent
  for (int i = 0; i < 8; ++i) huge[42 + i] = static_cast<std::uint8_t>((size >> (8 * (7 - i))) & 0xFF);
  p.send(huge);
  ASSERT_TRUE(p.until([&] { return p.link->state() == RobotState::disconnected; }));
  bool said = false;
  for (const auto& e : p.events) {
    said |= e.kind == RobotEventKind::stateChanged && e.text.find("exceeds the limit of 1048576") != std::string::npos;
  }
  EXPECT_TRUE(said);
  // The robot's end sees the connection closed.
  EXPECT_TRUE(test::waitFor([&] {
    (void)p.robot->receive(0.01);
    return !p.robot->isOpen();
  }, 2000ms));
  // And the link can connect again.
  ASSERT_TRUE(p.link->request(RobotAction::connect));
  auto again = p.listener->accept(2.0);
  ASSERT_TRUE(again);
  EXPECT_TRUE(p.until([&] { return p.link->state() == RobotState::connected; }));
}

TEST(RobotLinkStream, GarbageBytesWhileInsertingAreAFaultNotACrash) {
  RobotLinkConfig c;
  c.ackTimeout = 0.5;
  Peer p(c);
  p.send(p.pose(0.0));
  ASSERT_TRUE(p.link->request(RobotAction::initialize));
  // Act as the robot: answer START_UP, then START_INSERTION, streaming poses.
  auto answer = [&](const std::string& expected) {
    std::vector<IgtlMessage> got;
    EXPECT_TRUE(test::waitFor([&] {
      for (auto& m : p.robot->receive(0.005)) got.push_back(std::move(m));
      p.send(p.pose(0.0));
      return !got.empty();
    }, 2000ms));
    ASSERT_FALSE(got.empty());
    const auto cmd = decodeString(got[0]);
    ASSERT_TRUE(cmd);
    EXPECT_EQ(cmd->text, expected);
    p.send(*encodeString({"ACK_" + got[0].header.deviceName.substr(4), cmd->text, 3}));
  };
  answer("START_UP");
  ASSERT_TRUE(p.until([&] { return p.link->state() == RobotState::ready; }));
  ASSERT_TRUE(p.link->request(RobotAction::start));
  answer("START_INSERTION");
  ASSERT_TRUE(p.until([&] { return p.link->state() == RobotState::inserting; }));
  p.send(std::vector<std::uint8_t>(200, 0xAB));
  ASSERT_TRUE(p.until([&] { return p.link->state() == RobotState::fault; }));
  bool said = false;
  for (const auto& e : p.events) said |= e.kind == RobotEventKind::stateChanged && e.text.find("out of step") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(RobotLinkStream, ARefusedOrUnansweredCommandIsReportedOrFaults) {
  RobotLinkConfig c;
  c.ackTimeout = 0.2;
  Peer p(c);
  ASSERT_TRUE(p.link->request(RobotAction::initialize));
  std::vector<IgtlMessage> got;
  ASSERT_TRUE(test::waitFor([&] {
    for (auto& m : p.robot->receive(0.005)) got.push_back(std::move(m));
    return !got.empty();
  }, 2000ms));
  p.send(*encodeString({"ACK_" + got[0].header.deviceName.substr(4), "ERROR: not homed", 3}));
  ASSERT_TRUE(p.until([&] {
    for (const auto& e : p.events) {
      if (e.kind == RobotEventKind::error && e.text.find("refused START_UP: ERROR: not homed") != std::string::npos) return true;
    }
    return false;
  }));
  EXPECT_EQ(p.link->state(), RobotState::connected);
  ASSERT_TRUE(p.link->request(RobotAction::initialize));  // this time no answer at all
  ASSERT_TRUE(p.until([&] { return p.link->state() == RobotState::fault; }, 2000ms));
  const auto& last = p.events.back();
  EXPECT_NE(last.text.find("no ACK_2 for START_UP within 200 ms"), std::string::npos) << last.text;
}

}  // namespace
}  // namespace needlesteer::io
