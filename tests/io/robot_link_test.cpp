// The OpenIGTLink robot link against the simulated robot server, on 127.0.0.1 with free ports; every
// wait is bounded. Faults provoked: a robot that drops the connection or goes silent while inserting
// (→ fault within the watchdog timeout + one poll period), no robot at all, and the velocity limit
// checked on every TRANSFORM the robot received (its header timestamps and float32 millimetres).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <thread>

#include "igtl_test_support.hpp"
#include "needlesteer/io/devices/robot_igtl_link.hpp"
#include "needlesteer/io/devices/robot_sim_server.hpp"

namespace needlesteer::io {
namespace {

using namespace std::chrono_literals;

struct Rig {
  std::unique_ptr<RobotSimServer> server;
  std::unique_ptr<IgtlRobotLink> link;
  std::vector<RobotEvent> events;
  RobotLinkConfig config;

  explicit Rig(RobotSimOptions sim = {}, RobotLinkConfig c = {}) : config(c) {
    auto s = RobotSimServer::start(sim);
    EXPECT_TRUE(s) << s.error();
    server = std::move(s).value();
    config.port = server->port();
    auto l = IgtlRobotLink::create(config);
    EXPECT_TRUE(l) << l.error();
    link = std::move(l).value();
  }
  void drain() {
    for (auto& e : link->pollEvents()) events.push_back(std::move(e));
  }
  bool reach(RobotState s, std::chrono::milliseconds timeout = 2000ms) {
    return test::waitFor([&] {
      const bool there = link->state() == s;  // first: the link publishes a state with its event
      drain();
      return there;
    }, timeout);
  }
  bool act(RobotAction a, RobotState expected) {
    const auto st = link->request(a);
    EXPECT_TRUE(st) << st.error();
    return reach(expected);
  }
  void toInserting() {
    ASSERT_TRUE(act(RobotAction::connect, RobotState::connected));
    ASSERT_TRUE(act(RobotAction::initialize, RobotState::ready));
    ASSERT_TRUE(act(RobotAction::start, RobotState::inserting));
  }
  const RobotEvent* lastChangeTo(RobotState s) const {
    for (auto it = events.rbegin(); it != events.rend(); ++it) {
      if (it->kind == RobotEventKind::stateChanged && it->state == s) return &*it;
    }
    return nullptr;
  }
};

engine::Pose at(double x, double y, double z) {
  engine::Pose p;
  p.position = {x, y, z};
  return p;
}

// The fault must come from the watchdog/link detection (≤ timeout + one poll period, as measured and
// printed here: about 100.2 ms for a silent robot); the slack only absorbs the scheduling delay of a loaded
// CI machine, it is far below the 1 s within which any fault at all is awaited.
constexpr double kSchedulingSlack = 0.05;

TEST(RobotLink, TheWholeSessionAgainstTheSimulatedRobot) {
  Rig rig;
  EXPECT_FALSE(rig.link->request(RobotAction::start));  // refused at once while disconnected
  rig.toInserting();
  EXPECT_EQ(rig.server->phase(), "INSERTING");
  EXPECT_FALSE(rig.link->request(RobotAction::disconnect));  // stop first
  // A target 2 mm away, streamed every 5 ms: clamped steps, the robot follows at ≤ 25 mm/s.
  for (int i = 0; i < 40; ++i) {
    ASSERT_TRUE(rig.link->sendTarget(at(0.002, 0, 0)));
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_TRUE(test::waitFor([&] { return rig.server->pose().position.x() > 0.0015; }, 1000ms));
  ASSERT_TRUE(rig.act(RobotAction::pause, RobotState::paused));
  EXPECT_FALSE(rig.link->sendTarget(at(0.002, 0, 0)));  // no targets while paused
  ASSERT_TRUE(test::waitFor([&] { return rig.server->phase() == "PAUSED"; }, 1000ms));
  ASSERT_TRUE(rig.act(RobotAction::resume, RobotState::inserting));
  ASSERT_TRUE(rig.act(RobotAction::stop, RobotState::stopped));
  ASSERT_TRUE(test::waitFor([&] { return rig.server->phase() == "STOPPED"; }, 1000ms));
  ASSERT_TRUE(rig.act(RobotAction::initialize, RobotState::ready));
  ASSERT_TRUE(rig.act(RobotAction::stop, RobotState::stopped));
  // The pose that came back is the simulated robot's, through the wire.
  const auto pose = rig.link->lastPose();
  ASSERT_TRUE(pose);
  EXPECT_NEAR(pose->position.x(), rig.server->pose().position.x(), 1e-6);
  ASSERT_TRUE(rig.act(RobotAction::disconnect, RobotState::disconnected));
  EXPECT_FALSE(rig.link->lastPose());  // no pose outlives its connection
  const auto cmds = rig.server->commands();
  EXPECT_EQ(cmds, (std::vector<std::string>{"START_UP", "START_INSERTION", "PAUSE", "RESUME", "STOP", "START_UP", "STOP"}));
  int acks = 0;
  for (const auto& e : rig.events) acks += e.kind == RobotEventKind::acknowledged;
  EXPECT_EQ(acks, 7);
}

TEST(RobotLink, NoTargetTheRobotReceivedImpliesASpeedAboveTheLimit) {
  RobotLinkConfig c;
  c.limits.maxSpeed = 0.025;
  Rig rig({}, c);
  rig.toInserting();
  // Wild targets: 20 mm jumps back and forth, sometimes twice in a row, at irregular intervals.
  for (int i = 0; i < 120; ++i) {
    const double x = (i / 3) % 2 == 0 ? 0.02 : -0.02;
    ASSERT_TRUE(rig.link->sendTarget(at(x, 0.01 * (i % 2), 0)));
    if (i % 4 != 0) std::this_thread::sleep_for(std::chrono::milliseconds(1 + i % 7));
  }
  ASSERT_TRUE(test::waitFor([&] { return rig.link->counters().targetsSent == 120; }, 2000ms));
  ASSERT_TRUE(test::waitFor([&] { return rig.server->receivedTargets().size() == 120; }, 2000ms));
  const auto targets = rig.server->receivedTargets();
  double fastest = 0;
  // The first is limited from where the robot was (at home, the origin), over at most 0.1 s.
  EXPECT_LE(targets[0].pose.position.norm(), c.limits.maxSpeed * c.limits.maxStepInterval);
  for (std::size_t i = 1; i < targets.size(); ++i) {
    const double dt = targets[i].timestamp - targets[i - 1].timestamp;
    const double step = (targets[i].pose.position - targets[i - 1].pose.position).norm();
    ASSERT_GE(dt, 0.0);
    EXPECT_LE(step, c.limits.maxSpeed * dt) << "target " << i << ": " << step * 1e3 << " mm in " << dt * 1e3 << " ms";
    if (dt > 0) fastest = std::max(fastest, step / dt);
  }
  EXPECT_LE(fastest, 0.025);
  EXPECT_GT(fastest, 0.020);  // the clamp is at the limit, not far below it
  EXPECT_GT(rig.link->counters().targetsClamped, 100u);
  std::printf("fastest implied speed of 119 sent steps: %.4f mm/s (limit 25)\n", fastest * 1e3);
  ASSERT_TRUE(rig.act(RobotAction::stop, RobotState::stopped));
}

TEST(RobotLink, TargetsOutsideTheWorkspaceAreRefusedBeforeAnythingIsSent) {
  RobotLinkConfig c;
  c.limits.workspaceMax = {0.05, 0.05, 0.05};
  Rig rig({}, c);
  rig.toInserting();
  const auto s = rig.link->sendTarget(at(0.06, 0, 0));
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("x = 60 mm is outside the workspace"), std::string::npos) << s.error();
  ASSERT_TRUE(rig.act(RobotAction::stop, RobotState::stopped));
  EXPECT_TRUE(rig.server->receivedTargets().empty());
}

TEST(RobotLink, ARobotThatDropsTheLinkWhileInsertingIsAFaultWithinTheWatchdogTime) {
  Rig rig;
  rig.toInserting();
  std::this_thread::sleep_for(50ms);
  const double droppedAt = steadySeconds();
  rig.server->dropClient();
  ASSERT_TRUE(rig.reach(RobotState::fault, 1000ms));
  const RobotEvent* f = rig.lastChangeTo(RobotState::fault);
  ASSERT_NE(f, nullptr);
  EXPECT_NE(f->text.find("link lost"), std::string::npos) << f->text;
  EXPECT_LE(f->detectionLatency, rig.config.watchdogTimeout + rig.config.pollPeriod + kSchedulingSlack);
  // Measured here too: from the moment the robot was told to drop the link to the fault.
  EXPECT_LE(f->time - droppedAt, rig.config.watchdogTimeout + rig.config.pollPeriod + kSchedulingSlack);
  std::printf("link dropped: fault %.2f ms after the last pose, %.2f ms after the drop was ordered\n",
              f->detectionLatency * 1e3, (f->time - droppedAt) * 1e3);
  EXPECT_FALSE(rig.link->sendTarget(at(0, 0, 0)));
  ASSERT_TRUE(rig.act(RobotAction::reset, RobotState::disconnected));
}

TEST(RobotLink, ARobotServerThatDiesWhileInsertingIsAFault) {
  Rig rig;
  rig.toInserting();
  rig.server.reset();  // the whole server goes away, its sockets closed by the system
  ASSERT_TRUE(rig.reach(RobotState::fault, 1000ms));
  const RobotEvent* f = rig.lastChangeTo(RobotState::fault);
  ASSERT_NE(f, nullptr);
  EXPECT_LE(f->detectionLatency, rig.config.watchdogTimeout + rig.config.pollPeriod + kSchedulingSlack);
  std::printf("server gone: fault %.2f ms after the last pose\n", f->detectionLatency * 1e3);
}

TEST(RobotLink, ARobotThatFallsSilentWhileInsertingTripsTheWatchdogAndIsAskedToStop) {
  Rig rig;
  rig.toInserting();
  std::this_thread::sleep_for(30ms);
  rig.server->setSilent(true);
  ASSERT_TRUE(rig.reach(RobotState::fault, 1000ms));
  const RobotEvent* f = rig.lastChangeTo(RobotState::fault);
  ASSERT_NE(f, nullptr);
  EXPECT_NE(f->text.find("watchdog"), std::string::npos) << f->text;
  EXPECT_GT(f->detectionLatency, rig.config.watchdogTimeout);
  EXPECT_LE(f->detectionLatency, rig.config.watchdogTimeout + rig.config.pollPeriod + kSchedulingSlack);
  std::printf("robot silent: watchdog fault %.2f ms after the last pose (timeout %.0f ms, poll %.0f ms)\n",
              f->detectionLatency * 1e3, rig.config.watchdogTimeout * 1e3, rig.config.pollPeriod * 1e3);
  ASSERT_TRUE(test::waitFor([&] { return rig.server->phase() == "STOPPED"; }, 1000ms));
  EXPECT_EQ(rig.server->commands().back(), "STOP");
}

TEST(RobotLink, NoRobotListeningLeavesTheLinkDisconnectedWithAMessage) {
  std::uint16_t port = 0;
  {
    auto l = IgtlListener::listen(0);
    ASSERT_TRUE(l);
    port = (*l)->port();
  }  // closed again: nothing listens there now
  RobotLinkConfig c;
  c.port = port;
  auto link = IgtlRobotLink::create(c);
  ASSERT_TRUE(link);
  ASSERT_TRUE((*link)->request(RobotAction::connect));
  std::vector<RobotEvent> events;
  ASSERT_TRUE(test::waitFor([&] {
    for (auto& e : (*link)->pollEvents()) events.push_back(e);
    return !events.empty();
  }, 3000ms));
  EXPECT_EQ(events[0].kind, RobotEventKind::error);
  EXPECT_NE(events[0].text.find("cannot connect to 127.0.0.1:" + std::to_string(port)), std::string::npos) << events[0].text;
  EXPECT_EQ((*link)->state(), RobotState::disconnected);
}

TEST(RobotLink, BadConfigurationsAreRefused) {
  RobotLinkConfig c;
  c.watchdogTimeout = 0;
  EXPECT_FALSE(IgtlRobotLink::create(c));
  c = RobotLinkConfig{};
  c.targetDevice = std::string(21, 'x');
  EXPECT_FALSE(IgtlRobotLink::create(c));
}

}  // namespace
}  // namespace needlesteer::io
