// Safety properties of the OpenIGTLink robot link, against a hand-driven robot on 127.0.0.1 (every
// wait bounded): a robot that stops reading ends in fault (never 'stopped' without its STOP), an
// EMERGENCY needs its ACK, no start without a fresh pose inside the workspace, a frozen pose stream
// trips the watchdog, a late ACK cannot move the link on, and a full event queue keeps its state changes.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "robot_link_peer.hpp"
#include "needlesteer/io/devices/robot_sim_server.hpp"

namespace needlesteer::io {
namespace {

using namespace std::chrono_literals;

struct HandRobot : test::LinkPeer {
  using LinkPeer::LinkPeer;
  // A pose at x [mm]; stamped now unless a stamp is given.
  void pose(double xMm, double stamp = 0) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m(0, 3) = xMm;
    send(*encodeTransform({config.poseDevice, m, stamp > 0 ? stamp : igtlNow()}));
  }
  // The next CMD_<id> from the link (targets skipped), sending a pose at poseMm every few ms meanwhile
  // unless poseMm is NaN.
  std::optional<IgtlString> command(double poseMm, std::uint64_t* id = nullptr) {
    std::optional<IgtlString> got;
    test::waitFor([&] {
      for (auto& m : robot->receive(0.003)) {
        if (!got && m.header.type == "STRING" && m.header.deviceName.rfind("CMD_", 0) == 0) {
          if (auto s = decodeString(m)) {
            got = *s;
            if (id) *id = std::stoull(m.header.deviceName.substr(4));
          }
        }
      }
      if (!std::isnan(poseMm)) pose(poseMm);
      return got.has_value();
    }, 2000ms);
    return got;
  }
  void ack(const IgtlString& cmd, const std::string& text = "") {
    send(*encodeString({"ACK_" + cmd.deviceName.substr(4), text.empty() ? cmd.text : text, 3}));
  }
  // Answers the next command, which must be `expected`.
  void answer(const std::string& expected, double poseMm) {
    const auto c = command(poseMm);
    ASSERT_TRUE(c);
    ASSERT_EQ(c->text, expected);
    ack(*c);
  }
  void toInserting(double poseMm = 0.0) {
    pose(poseMm);
    ASSERT_TRUE(link->request(RobotAction::initialize));
    answer("START_UP", poseMm);
    ASSERT_TRUE(until([&] { return link->state() == RobotState::ready; }));
    pose(poseMm);
    ASSERT_TRUE(link->request(RobotAction::start));
    answer("START_INSERTION", poseMm);
    ASSERT_TRUE(until([&] { return link->state() == RobotState::inserting; }));
  }
  bool changedTo(RobotState s) const {
    for (const auto& e : events) {
      if (e.kind == RobotEventKind::stateChanged && e.state == s) return true;
    }
    return false;
  }
  // The text of the last change to fault (empty: none yet; the state flips just before its event).
  std::string faultText() const {
    for (auto it = events.rbegin(); it != events.rend(); ++it) {
      if (it->kind == RobotEventKind::stateChanged && it->state == RobotState::fault) return it->text;
    }
    return "";
  }
};

engine::Pose at(double x, double y, double z) {
  engine::Pose p;
  p.position = {x, y, z};
  return p;
}

// L1: the robot stops reading (its socket buffers fill up). The link's sends time out; STOP cannot be
// delivered, so the link must end in fault, never show 'stopped' for a robot that never got STOP.
TEST(RobotLinkSafety, ARobotThatStopsReadingEndsInFaultNeverInStopped) {
  RobotLinkConfig c;
  // A long watchdog (sends then time out after 0.5 s): the fault must come from the failed sends.
  c.watchdogTimeout = 1.0;
  HandRobot h(c);
  h.toInserting();
  // Flood targets (never read on the robot's side) until the link's worker is stuck in a send, with
  // fresh poses meanwhile so that the watchdog has no reason to act.
  bool stuck = false;
  std::uint64_t lastSent = 0;
  auto lastChange = std::chrono::steady_clock::now();
  const auto end = lastChange + 10s;
  while (!stuck && std::chrono::steady_clock::now() < end && h.link->state() == RobotState::inserting) {
    for (int i = 0; i < 2000; ++i) (void)h.link->sendTarget(at(0.001 * (i % 2), 0, 0));
    h.pose(0.0);
    std::this_thread::sleep_for(2ms);
    const auto sent = h.link->counters().targetsSent;
    if (sent != lastSent) {
      lastSent = sent;
      lastChange = std::chrono::steady_clock::now();
    } else {
      // No send for 150 ms: the worker is blocked in a send (which times out after 0.5 s). 10 ms was too short
      // on a loaded machine: a worker merely not scheduled for 10 ms looked stuck, STOP then still fitted in
      // the socket's buffer and the link (rightly) showed 'stopped' before its ACK timed out.
      stuck = std::chrono::steady_clock::now() - lastChange > 150ms;
    }
  }
  (void)h.link->request(RobotAction::stop);  // refused if the fault came first: either way no STOP gets there
  ASSERT_TRUE(h.until([&] { return !h.faultText().empty(); }, 3000ms)) << robotStateName(h.link->state());
  EXPECT_FALSE(h.changedTo(RobotState::stopped));
  EXPECT_EQ(h.faultText().find("watchdog"), std::string::npos) << h.faultText();
  std::printf("robot not reading: %llu targets sent, then fault: %s\n", static_cast<unsigned long long>(lastSent),
              h.faultText().c_str());
}

// L1: EMERGENCY is acknowledged like STOP; without the ACK the link faults.
TEST(RobotLinkSafety, AnUnansweredOrRefusedEmergencyStopIsAFault) {
  RobotLinkConfig c;
  c.ackTimeout = 0.2;
  {
    HandRobot h(c);
    ASSERT_TRUE(h.link->request(RobotAction::emergencyStop));
    const auto cmd = h.command(std::nan(""));
    ASSERT_TRUE(cmd);
    EXPECT_EQ(cmd->text, "EMERGENCY");
    ASSERT_TRUE(h.until([&] { return !h.faultText().empty(); }));
    EXPECT_TRUE(h.changedTo(RobotState::stopped));
    EXPECT_NE(h.faultText().find("for EMERGENCY within 200 ms"), std::string::npos) << h.faultText();
  }
  {
    HandRobot h(c);
    ASSERT_TRUE(h.link->request(RobotAction::emergencyStop));
    const auto cmd = h.command(std::nan(""));
    ASSERT_TRUE(cmd);
    h.ack(*cmd, "ERROR: brake failure");
    ASSERT_TRUE(h.until([&] { return !h.faultText().empty(); }));
    EXPECT_NE(h.faultText().find("refused EMERGENCY: ERROR: brake failure"), std::string::npos) << h.faultText();
  }
}

// L2: no pose since 'ready' began → no start; a lost link forgets the pose.
TEST(RobotLinkSafety, StartNeedsAPoseReceivedSinceReadyAndALostLinkForgetsThePose) {
  RobotLinkConfig c;
  c.watchdogTimeout = 1.0;  // room to answer without poses before the watchdog would act
  HandRobot h(c);
  h.pose(10.0);
  ASSERT_TRUE(h.until([&] { return h.link->lastPose().has_value(); }));
  EXPECT_NEAR(h.link->lastPose()->position.x(), 0.010, 1e-9);
  ASSERT_TRUE(h.link->request(RobotAction::initialize));
  h.answer("START_UP", std::nan(""));  // the ACK, and no pose after it
  ASSERT_TRUE(h.until([&] { return h.link->state() == RobotState::ready; }));
  ASSERT_TRUE(h.link->request(RobotAction::start));
  h.answer("START_INSERTION", std::nan(""));
  ASSERT_TRUE(h.until([&] { return !h.faultText().empty(); }));
  EXPECT_EQ(h.faultText(), "no robot pose to start from");
  EXPECT_FALSE(h.changedTo(RobotState::inserting));
  h.robot->close();
  ASSERT_TRUE(h.until([&] { return !h.link->lastPose().has_value(); }));
}

// L3: a robot standing outside the workspace is not started; nor when it moved out before the ACK.
TEST(RobotLinkSafety, ARobotOutsideTheWorkspaceIsNotStarted) {
  RobotLinkConfig c;
  c.limits.workspaceMax = {0.05, 0.05, 0.05};
  HandRobot h(c);
  h.pose(60.0);
  ASSERT_TRUE(h.link->request(RobotAction::initialize));
  h.answer("START_UP", 60.0);
  ASSERT_TRUE(h.until([&] { return h.link->state() == RobotState::ready; }));
  const auto refused = h.link->request(RobotAction::start);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().find("x = 60 mm is outside the workspace"), std::string::npos) << refused.error();
  // Inside when asked, outside when the ACK comes: a fault, and nothing sent.
  h.pose(40.0);
  ASSERT_TRUE(h.until([&] { return h.link->lastPose() && h.link->lastPose()->position.x() < 0.045; }));
  ASSERT_TRUE(h.link->request(RobotAction::start));
  const auto cmd = h.command(std::nan(""));
  ASSERT_TRUE(cmd);
  h.pose(60.0);
  h.ack(*cmd);
  ASSERT_TRUE(h.until([&] { return !h.faultText().empty(); }));
  EXPECT_NE(h.faultText().find("pose is outside the workspace"), std::string::npos) << h.faultText();
}

// L5: a controller that re-sends its last pose with the same timestamp is not alive.
TEST(RobotLinkSafety, AFrozenPoseStreamTripsTheWatchdog) {
  HandRobot h;
  h.toInserting();
  const double frozen = igtlNow();
  ASSERT_TRUE(h.until([&] {
    h.pose(0.0, frozen);
    return !h.faultText().empty();
  }, 2000ms));
  EXPECT_NE(h.faultText().find("watchdog"), std::string::npos) << h.faultText();
}

// Opt-in: a robot that does not follow its setpoints (it stays at 0 while they move on) faults.
TEST(RobotLinkSafety, ARobotThatDoesNotFollowItsSetpointsFaultsWhenTrackingIsChecked) {
  RobotLinkConfig c;
  c.maxTrackingError = 0.001;  // 1 mm
  HandRobot h(c);
  h.toInserting();
  ASSERT_TRUE(h.until([&] {
    (void)h.link->sendTarget(at(0.003, 0, 0));  // refused once the fault is there
    (void)h.robot->receive(0);
    h.pose(0.0);
    return !h.faultText().empty();
  }, 2000ms));
  EXPECT_NE(h.faultText().find("the robot does not follow"), std::string::npos) << h.faultText();
  // Speed-limited setpoints: more than one had to go out before the last was over 1 mm away.
  EXPECT_GT(h.link->counters().targetsSent, 1u);
}

// A late ACK of START (the user stopped and re-initialised meanwhile) must not start the insertion.
TEST(RobotLinkSafety, ALateAckOfStartDoesNotMoveTheLinkOn) {
  HandRobot h;
  h.pose(0.0);
  ASSERT_TRUE(h.link->request(RobotAction::initialize));
  h.answer("START_UP", 0.0);
  ASSERT_TRUE(h.until([&] { return h.link->state() == RobotState::ready; }));
  ASSERT_TRUE(h.link->request(RobotAction::start));
  const auto start = h.command(0.0);
  ASSERT_TRUE(start);
  ASSERT_EQ(start->text, "START_INSERTION");
  ASSERT_TRUE(h.link->request(RobotAction::stop));
  h.answer("STOP", 0.0);
  ASSERT_TRUE(h.until([&] { return h.link->state() == RobotState::stopped; }));
  ASSERT_TRUE(h.link->request(RobotAction::initialize));
  h.answer("START_UP", 0.0);
  ASSERT_TRUE(h.until([&] { return h.link->state() == RobotState::ready; }));
  h.ack(*start);  // the late one
  // A STATUS after it: once its event is here, the ACK before it has been handled.
  h.send(*encodeStatus({h.config.statusDevice, 1, 0, "READY", "", igtlNow()}));
  ASSERT_TRUE(h.until([&] {
    for (const auto& e : h.events) {
      if (e.kind == RobotEventKind::status) return true;
    }
    return false;
  }));
  EXPECT_EQ(h.link->state(), RobotState::ready);
  EXPECT_FALSE(h.changedTo(RobotState::inserting));
}

// Nobody polls while far more than the queue holds arrives: the state changes are all still there.
TEST(RobotLinkSafety, AFullEventQueueKeepsItsStateChanges) {
  HandRobot h;
  h.pose(0.0);
  ASSERT_TRUE(h.link->request(RobotAction::initialize));
  h.answer("START_UP", 0.0);
  // Waited for on the state alone: pollEvents is not called from here on.
  ASSERT_TRUE(test::waitFor([&] { return h.link->state() == RobotState::ready; }, 2000ms));
  for (int i = 0; i < 30000; ++i) h.pose(0.0);
  ASSERT_TRUE(test::waitFor([&] { return h.link->counters().poses >= 30000; }, 5000ms));
  h.send(std::vector<std::uint8_t>(200, 0xAB));  // out of step → fault
  ASSERT_TRUE(test::waitFor([&] { return h.link->state() == RobotState::fault; }, 2000ms));
  int ready = 0, fault = 0;
  std::size_t polled = 0;
  auto count = [&] {
    const auto events = h.link->pollEvents();
    if (polled == 0) {
      EXPECT_LE(events.size(), 20000u);
    }
    polled += events.size();
    for (const auto& e : events) {
      ready += e.kind == RobotEventKind::stateChanged && e.state == RobotState::ready;
      fault += e.kind == RobotEventKind::stateChanged && e.state == RobotState::fault;
    }
    return fault > 0;
  };
  ASSERT_TRUE(test::waitFor(count, 2000ms));  // the fault's event follows its state by moments
  EXPECT_EQ(ready, 1);
  EXPECT_EQ(fault, 1);
}

TEST(RobotLinkSafety, NonFiniteTimesAndHugeBodiesAreRefused) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  RobotLinkConfig c;
  c.limits.maxStepInterval = inf;
  EXPECT_FALSE(validate(c));
  c = {};
  c.limits.maxStepInterval = nan;
  EXPECT_FALSE(validate(c));
  c = {};
  c.watchdogTimeout = inf;
  EXPECT_FALSE(validate(c));
  c = {};
  c.ackTimeout = inf;
  EXPECT_FALSE(validate(c));
  c = {};
  c.ackTimeout = nan;
  EXPECT_FALSE(validate(c));
  c = {};
  c.maxTrackingError = nan;
  EXPECT_FALSE(validate(c));
  c = {};
  c.maxBodySize = (1ULL << 30) + 1;
  EXPECT_FALSE(validate(c));
  c = {};
  c.maxBodySize = 1ULL << 30;
  EXPECT_TRUE(validate(c));
}

// The simulated robot keeps the latest targets only, and counts them all.
TEST(RobotLinkSafety, TheSimulatedRobotKeepsTheLatestTargetsOnly) {
  auto sim = RobotSimServer::start({});
  ASSERT_TRUE(sim);
  auto ch = IgtlChannel::connect("127.0.0.1", (*sim)->port(), 2.0);
  ASSERT_TRUE(ch);
  const std::size_t n = RobotSimServer::kKeptTargets + 5;
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m(0, 3) = static_cast<double>(i % 100) * 0.01;
    ASSERT_TRUE((*ch)->send(*encodeTransform({"TargetToRobot", m, 1000.0 + static_cast<double>(i)})));
    if (i % 1000 == 0) (void)(*ch)->receive(0);  // keep the sim's pose stream from filling our buffer
  }
  ASSERT_TRUE(test::waitFor([&] {
    (void)(*ch)->receive(0.002);
    return (*sim)->targetsReceived() == n;
  }, 5000ms));
  const auto kept = (*sim)->receivedTargets();
  ASSERT_EQ(kept.size(), RobotSimServer::kKeptTargets);
  EXPECT_DOUBLE_EQ(kept.front().timestamp, 1005.0);
  EXPECT_DOUBLE_EQ(kept.back().timestamp, 1000.0 + static_cast<double>(n - 1));
}

}  // namespace
}  // namespace needlesteer::io
