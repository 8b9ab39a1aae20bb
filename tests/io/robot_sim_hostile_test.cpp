// The simulated robot against a hostile client (issue 18): a command with control bytes, transforms that
// are not rotations, thousands of bad-CRC messages and an absurd velocity. Each was accepted (or
// miscounted) before.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

#include "igtl_test_support.hpp"
#include "robot_test_support.hpp"
#include "needlesteer/io/devices/igtl_channel.hpp"
#include "needlesteer/io/devices/igtl_message.hpp"
#include "needlesteer/io/devices/robot_sim_server.hpp"

namespace needlesteer::io {
namespace {

using namespace std::chrono_literals;

// A STRING body (OpenIGTLink: encoding, length, bytes), US-ASCII (MIBenum 3).
std::vector<std::uint8_t> stringBody(const std::string& text) {
  std::vector<std::uint8_t> body;
  test::putBe(body, 3, 2);
  test::putBe(body, text.size(), 2);
  for (char c : text) body.push_back(static_cast<std::uint8_t>(c));
  return body;
}

// The ACK texts the client has received so far.
std::vector<std::string> acks(IgtlChannel& ch) {
  std::vector<std::string> out;
  for (const IgtlMessage& m : ch.receive(0.002))
    if (m.header.type == "STRING" && m.header.deviceName.rfind("ACK_", 0) == 0)
      if (auto s = decodeString(m)) out.push_back(s->text);
  return out;
}

TEST(RobotSimHostile, ACommandWithAControlByteIsRefusedNotCutAtIt) {
  auto sim = RobotSimServer::start({});
  ASSERT_TRUE(sim) << sim.error();
  auto ch = IgtlChannel::connect("127.0.0.1", (*sim)->port(), 2.0);
  ASSERT_TRUE(ch) << ch.error();
  ASSERT_TRUE((*ch)->send(test::handMessage(1, "STRING", "CMD_1", stringBody(std::string("START_UP\0EMERGENCY", 18)))));
  std::vector<std::string> seen;
  ASSERT_TRUE(test::waitFor([&] {
    for (auto& a : acks(**ch)) seen.push_back(a);
    return !seen.empty();
  }, 3000ms));
  EXPECT_EQ(seen.front(), "ERROR: a command with control bytes is refused");
  EXPECT_EQ((*sim)->phase(), "IDLE");  // START_UP was executed before
  EXPECT_EQ((*sim)->rejectedMessages(), 1u);
  // The same command without the trailing bytes is executed.
  ASSERT_TRUE((*ch)->send(test::handMessage(1, "STRING", "CMD_2", stringBody("START_UP"))));
  ASSERT_TRUE(test::waitFor([&] { (void)(*ch)->receive(0.002); return (*sim)->phase() == "READY"; }, 3000ms));
}

TEST(RobotSimHostile, TargetsThatAreNotRotationsAreNeverFollowed) {
  auto sim = RobotSimServer::start({});
  ASSERT_TRUE(sim) << sim.error();
  auto ch = IgtlChannel::connect("127.0.0.1", (*sim)->port(), 2.0);
  ASSERT_TRUE(ch) << ch.error();
  Eigen::Matrix4d zero = Eigen::Matrix4d::Identity(), huge = Eigen::Matrix4d::Identity(),
                  mirror = Eigen::Matrix4d::Identity(), good = Eigen::Matrix4d::Identity();
  zero.topLeftCorner<3, 3>().setZero();
  huge.topLeftCorner<3, 3>() *= 1e30;
  mirror(2, 2) = -1;
  good(0, 3) = 1.0;
  for (const Eigen::Matrix4d& m : {zero, huge, mirror, good})
    ASSERT_TRUE((*ch)->send(*encodeTransform({"TargetToRobot", m, 1000.0})));
  ASSERT_TRUE(test::waitFor([&] { (void)(*ch)->receive(0.002); return (*sim)->targetsReceived() == 1; }, 3000ms));
  EXPECT_EQ((*sim)->rejectedMessages(), 3u);
  EXPECT_NEAR((*sim)->receivedTargets().back().pose.position.x(), 1e-3, 1e-12);
}

TEST(RobotSimHostile, EveryBadCrcMessageIsCounted) {
  auto sim = RobotSimServer::start({});
  ASSERT_TRUE(sim) << sim.error();
  auto ch = IgtlChannel::connect("127.0.0.1", (*sim)->port(), 2.0);
  ASSERT_TRUE(ch) << ch.error();
  std::vector<std::uint8_t> bad = test::handMessage(1, "STRING", "CMD_1", stringBody("STOP"));
  bad[50] ^= 0xff;  // the CRC (bytes 50–57)
  constexpr int n = 10000;
  for (int i = 0; i < n; ++i) {
    ASSERT_TRUE((*ch)->send(bad));
    if (i % 500 == 0) (void)(*ch)->receive(0);  // keep the sim's pose stream from filling our buffer
  }
  EXPECT_TRUE(test::waitFor([&] { (void)(*ch)->receive(0.002); return (*sim)->rejectedMessages() == n; }, 10000ms))
      << (*sim)->rejectedMessages();  // 200 before: the reasons kept, not the messages
  EXPECT_TRUE((*ch)->isOpen());
}

TEST(RobotSimHostile, AVelocityNoRobotHasIsRefused) {
  RobotSimOptions o;
  o.maxSpeed = 1e305;
  auto sim = RobotSimServer::start(o);
  ASSERT_FALSE(sim);
  EXPECT_EQ(sim.error(), "robot-sim: velocity must be in (0, 10000] mm/s");
}

}  // namespace
}  // namespace needlesteer::io
