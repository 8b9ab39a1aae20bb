// The simulated robot coupled to a plant simulation (issue 7), with several clients: the robot link
// controls it while a TrackerReceiver, connected beside it, reads the plant's markers (POINT). On
// 127.0.0.1 with free ports; every wait is bounded and counts plant steps or poses, never time.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <thread>

#include "igtl_test_support.hpp"
#include "needlesteer/engine/paper_scene.hpp"
#include "needlesteer/engine/paper_setup.hpp"
#include "needlesteer/io/devices/robot_igtl_link.hpp"
#include "needlesteer/io/devices/robot_sim_server.hpp"
#include "needlesteer/io/devices/tracker_receiver.hpp"

namespace needlesteer::io {
namespace {

using namespace std::chrono_literals;
using engine::Vec3;

// The paper's 25 markers at rest (§V, Fig. 7): a 5 × 5 grid on the top face z = 10 mm of the
// 120 × 60 mm foam, each at the centre of its cell of the grid: x = 12, 36, ... 108 mm,
// y = 6, 18, ... 54 mm, row by row (M0 = (12, 6, 10) mm, M4 = (108, 6, 10) mm, M5 = (12, 18, 10) mm).
std::vector<Vec3> paperRestMarkers() {
  const Vec3 size = engine::paper::kFoamSize;
  std::vector<Vec3> m;
  for (int row = 0; row < 5; ++row)
    for (int col = 0; col < 5; ++col) m.push_back({(col + 0.5) * size.x() / 5, (row + 0.5) * size.y() / 5, size.z()});
  return m;
}

std::string markerName(std::size_t i) {
  std::string name("M");  // appended: GCC 12 warns falsely (-Wrestrict) on "M" + std::to_string(i)
  return name += std::to_string(i);
}

bool reach(RobotLink& link, RobotState s) {
  return test::waitFor([&] {
    (void)link.pollEvents();
    return link.state() == s;
  }, 3000ms);
}

std::unique_ptr<IgtlRobotLink> connectLink(std::uint16_t port) {
  RobotLinkConfig c;
  c.port = port;
  auto l = IgtlRobotLink::create(c);
  EXPECT_TRUE(l) << l.error();
  if (!l) return nullptr;
  EXPECT_TRUE((*l)->request(RobotAction::connect));
  EXPECT_TRUE(reach(**l, RobotState::connected));
  return std::move(l).value();
}

void startInserting(RobotLink& link) {
  ASSERT_TRUE(link.request(RobotAction::initialize));
  ASSERT_TRUE(reach(link, RobotState::ready));
  ASSERT_TRUE(link.request(RobotAction::start));
  ASSERT_TRUE(reach(link, RobotState::inserting));
}

// Waits (bounded) for n more successful plant steps: the quasi-static plant settles at a pose.
bool settle(const RobotSimServer& sim, std::uint64_t n) {
  const std::uint64_t from = sim.plantSteps();
  return test::waitFor([&] { return sim.plantSteps() >= from + n; }, 10000ms);
}

// Streams setpoints (the link clamps them to 25 mm/s) until the robot stands at the target.
bool moveTo(RobotLink& link, const RobotSimServer& sim, const engine::Pose& target) {
  return test::waitFor([&] {
    EXPECT_TRUE(link.sendTarget(target));
    (void)link.pollEvents();
    return (sim.pose().position - target.position).norm() < 1e-7;
  }, 5000ms);
}

// The reply to a command sent on a raw client: the text of its ACK_<id>, empty if none came.
std::string command(IgtlChannel& ch, int id, const std::string& text) {
  const std::string cmd = "CMD_" + std::to_string(id);
  auto b = encodeString({cmd, text, 3}, igtlNow());
  if (!b || !ch.send(*b)) return {};
  std::string reply;
  (void)test::waitFor([&] {
    for (const IgtlMessage& m : ch.receive(0.01)) {
      if (m.header.type == "STRING" && m.header.deviceName == "ACK_" + std::to_string(id)) {
        if (auto s = decodeString(m)) reply = s->text;
      }
    }
    return !reply.empty();
  }, 2000ms);
  return reply;
}

TEST(RobotSimPlant, ATrackerBesideTheRobotLinkReceivesThePaperPlantsMarkersAtRest) {
  RobotSimOptions o;
  o.plant = engine::paperScenario().plant;
  Eigen::Isometry3d trackerFromRobot = Eigen::Isometry3d::Identity();
  trackerFromRobot.linear() = Eigen::AngleAxisd(0.7, Vec3(0.2, 1, 0.4).normalized()).toRotationMatrix();
  trackerFromRobot.translation() = Vec3(0.25, -0.1, 0.4);
  o.trackerFromRobot = trackerFromRobot;
  auto sim = RobotSimServer::start(o);
  ASSERT_TRUE(sim) << sim.error();
  ASSERT_TRUE((*sim)->hasPlant());
  auto link = connectLink((*sim)->port());
  ASSERT_TRUE(link);
  TrackerConfig tc;
  tc.port = (*sim)->port();
  auto tracker = TrackerReceiver::start(tc);
  ASSERT_TRUE(tracker) << tracker.error();
  // The markers and the tip come in two POINT messages (docs/robot-protocol.md): wait for both.
  ASSERT_TRUE(test::waitFor([&] { return (*tracker)->marker("M24") && (*tracker)->marker("NeedleTip"); }, 5000ms));
  ASSERT_TRUE(test::waitFor([&] { return (*sim)->clientCount() == 2; }, 2000ms));
  const auto rest = paperRestMarkers();
  ASSERT_EQ((*sim)->plantMarkers().size(), rest.size());
  for (std::size_t i = 0; i < rest.size(); ++i) {
    const auto m = (*tracker)->marker(markerName(i));
    ASSERT_TRUE(m) << markerName(i);
    // float32 millimetres on the wire: 1e-5 mm at these sizes; the foam stands at rest.
    EXPECT_LT((m->position - trackerFromRobot * rest[i]).norm(), 1e-7) << markerName(i);
  }
  EXPECT_FALSE((*tracker)->marker("M25"));
  // The robot starts at the plant's needle base: the needle (120 mm) along +x, its tip 0.5 mm before
  // the entry point (0, 30, 5) mm of the foam (paper_scene.hpp).
  const engine::PaperSceneOptions paper;
  const Vec3 base = paper.entryPoint - Vec3(engine::paper::kNeedleLength + paper.tipGap, 0, 0);
  ASSERT_TRUE(test::waitFor([&] { return link->lastPose().has_value(); }, 2000ms));
  EXPECT_LT((link->lastPose()->position - base).norm(), 1e-7);
  const auto tip = (*tracker)->marker("NeedleTip");
  ASSERT_TRUE(tip);
  EXPECT_LT((tip->position - trackerFromRobot * (paper.entryPoint - Vec3(paper.tipGap, 0, 0))).norm(), 1e-6);
  EXPECT_EQ((*sim)->plantFailures(), 0u);
  ASSERT_TRUE(link->request(RobotAction::disconnect));
  EXPECT_TRUE(reach(*link, RobotState::disconnected));
}

// The robot pushes the needle 15 mm into the foam along its axis, then 3 mm sideways (+y): the
// inserted needle drags the foam with it. Markers free (markers.hold false), as on the real foam.
TEST(RobotSimPlant, TheRobotDrivesThePlantNeedleAndTheFoamsMarkersFollowNearTheNeedle) {
  RobotSimOptions o;
  o.plant = engine::paperScenario().plant;
  o.plant->holdMarkers = false;
  auto sim = RobotSimServer::start(o);
  ASSERT_TRUE(sim) << sim.error();
  RobotSimServer& s = **sim;
  auto link = connectLink(s.port());
  ASSERT_TRUE(link);
  TrackerConfig tc;
  tc.port = s.port();
  auto tracker = TrackerReceiver::start(tc);
  ASSERT_TRUE(tracker) << tracker.error();
  ASSERT_TRUE(test::waitFor([&] { return (*tracker)->marker("M24") && (*tracker)->marker("NeedleTip"); }, 5000ms));
  const engine::Pose home = s.pose();
  const Vec3 tip0 = (*tracker)->marker("NeedleTip")->position;
  std::vector<Vec3> before;
  for (std::size_t i = 0; i < 25; ++i) before.push_back((*tracker)->marker(markerName(i))->position);
  startInserting(*link);

  engine::Pose in = home;
  in.position.x() += 0.015;
  ASSERT_TRUE(moveTo(*link, s, in));
  ASSERT_TRUE(settle(s, 30));
  EXPECT_EQ(link->state(), RobotState::inserting);
  // A straight needle pushed along its axis: its tip moves as its base, 15 mm, into the foam.
  ASSERT_TRUE(test::waitFor([&] {
    const auto t = (*tracker)->marker("NeedleTip");
    return t && t->position.x() > tip0.x() + 0.010;
  }, 3000ms));
  const Vec3 tipIn = *s.plantTip();
  EXPECT_NEAR(tipIn.x() - tip0.x(), 0.015, 2e-4);
  EXPECT_NEAR(tipIn.x() - s.pose().position.x(), engine::paper::kNeedleLength, 2e-4);
  // Sideways it stays on the axis within a fraction of the needle's 0.8 mm diameter: the tetrahedra
  // of the box mesh are not mirror-symmetric about y = 30 mm, and how far that lets the tip drift
  // depends on the increments the plant took (0.01 mm at 0.1 mm each; 0.16 mm was seen with 0.25 to
  // 0.5 mm steps on a loaded machine).
  std::printf("tip in: y %.4f z %.4f mm off the base's axis\n", (tipIn.y() - home.position.y()) * 1e3, (tipIn.z() - home.position.z()) * 1e3);
  EXPECT_NEAR(tipIn.y(), home.position.y(), 0.3e-3);

  engine::Pose side = in;
  side.position.y() += 0.003;
  ASSERT_TRUE(moveTo(*link, s, side));
  ASSERT_TRUE(settle(s, 50));
  // The tracker's copy is the plant's (through the wire, float32 mm).
  std::vector<Vec3> after;
  ASSERT_TRUE(test::waitFor([&] {
    const auto plant = s.plantMarkers();
    after.clear();
    for (std::size_t i = 0; i < 25; ++i) after.push_back((*tracker)->marker(markerName(i))->position);
    for (std::size_t i = 0; i < 25; ++i)
      if ((after[i] - plant[i]).norm() > 1e-6) return false;
    return true;
  }, 3000ms));
  const Vec3 tipSide = *s.plantTip();
  // The tip is dragged sideways, less than the base: the needle bends in the foam that holds it.
  EXPECT_GT(tipSide.y() - tipIn.y(), 1e-4);
  EXPECT_LT(tipSide.y() - tipIn.y(), 0.003);
  // M10 (12, 30, 10) mm lies 5 mm above the inserted needle (x 0..14.5 mm at y = 30, z = 5 mm): it
  // is dragged along +y, measurably. The far column x = 108 mm (M4, M9, ... M24), 94 mm beyond the
  // tip and next to the fixed far corners, moves much less.
  const Vec3 near = after[10] - before[10];
  std::printf("M10 moved %.4f mm (y %.4f mm); tip %.3f mm sideways for 3 mm of the base\n", near.norm() * 1e3,
              near.y() * 1e3, (tipSide.y() - tipIn.y()) * 1e3);
  EXPECT_GT(near.norm(), 5e-5);
  EXPECT_GT(near.y(), 5e-5);
  for (std::size_t i = 4; i < 25; i += 5) {
    const double far = (after[i] - before[i]).norm();
    std::printf("%s moved %.4f mm\n", markerName(i).c_str(), far * 1e3);
    EXPECT_LT(far, 0.25 * near.norm()) << markerName(i);
  }
  EXPECT_EQ(s.plantFailures(), 0u);
  ASSERT_TRUE(link->request(RobotAction::stop));
  ASSERT_TRUE(reach(*link, RobotState::stopped));
}

TEST(RobotSimPlant, OnlyTheControllingClientMovesTheRobotAndAnotherTakesOverWhenItLeaves) {
  RobotSimOptions o;
  o.home.position = {0.01, 0.02, 0.03};
  auto sim = RobotSimServer::start(o);
  ASSERT_TRUE(sim) << sim.error();
  RobotSimServer& s = **sim;
  auto link = connectLink(s.port());
  ASSERT_TRUE(link);
  auto second = connectLink(s.port());  // connected beside it, commanding nothing yet
  ASSERT_TRUE(second);
  auto raw = IgtlChannel::connect("127.0.0.1", s.port(), 2.0);
  ASSERT_TRUE(raw) << raw.error();
  ASSERT_TRUE(test::waitFor([&] { return s.clientCount() == 3; }, 2000ms));
  EXPECT_FALSE(s.controlled());
  startInserting(*link);  // the first to command holds control
  EXPECT_TRUE(s.controlled());

  // Another client's command is refused with an error text (docs/robot-protocol.md) ...
  const std::string reply = command(**raw, 1, "START_UP");
  EXPECT_EQ(reply.rfind("ERROR: ", 0), 0u) << reply;
  EXPECT_NE(reply.find("another client controls the robot"), std::string::npos) << reply;
  EXPECT_EQ(s.phase(), "INSERTING");
  EXPECT_EQ(s.refusedCommands(), 1u);
  // ... and its target, 10 mm away while the robot inserts, does not move it.
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 1>(0, 3) = (o.home.position + Vec3(0.01, 0, 0)) * 1e3;
  ASSERT_TRUE((*raw)->send(*encodeTransform({"TargetToRobot", m, igtlNow()})));
  ASSERT_TRUE(test::waitFor([&] { return s.ignoredTargets() == 1; }, 2000ms));
  const std::uint64_t poses = s.posesSent();
  ASSERT_TRUE(test::waitFor([&] {
    (void)(*raw)->receive(0.005);  // keeps reading its streams
    return s.posesSent() > poses + 30;  // 10 robot ticks and more
  }, 3000ms));
  EXPECT_EQ((s.pose().position - o.home.position).norm(), 0.0);
  EXPECT_EQ(s.targetsReceived(), 0u);
  EXPECT_EQ(link->state(), RobotState::inserting);

  // The controller leaves: the robot holds still (IDLE) and the next client to command takes over.
  ASSERT_TRUE(link->request(RobotAction::stop));
  ASSERT_TRUE(reach(*link, RobotState::stopped));
  ASSERT_TRUE(link->request(RobotAction::disconnect));
  ASSERT_TRUE(reach(*link, RobotState::disconnected));
  ASSERT_TRUE(test::waitFor([&] {
    (void)(*raw)->receive(0.005);
    return !s.controlled();
  }, 2000ms));
  EXPECT_EQ(s.phase(), "IDLE");
  startInserting(*second);
  engine::Pose target;
  target.position = o.home.position + Vec3(0, 0.002, 0);
  ASSERT_TRUE(moveTo(*second, s, target));
  EXPECT_EQ(command(**raw, 2, "PAUSE").rfind("ERROR: ", 0), 0u);  // still refused: `second` controls
  EXPECT_EQ(s.phase(), "INSERTING");
  // Stopping is never refused, from any client.
  EXPECT_EQ(command(**raw, 3, "STOP"), "STOP");
  EXPECT_EQ(s.phase(), "STOPPED");
}

// markers.noise σ: each streamed coordinate is the marker's position plus N(0, σ²). With the foam
// held at its markers (markers.hold) the clean positions are the rest ones, so
// the deviations are the noise: over 10 frames × 25 markers × 3 coordinates (750 samples) their mean
// is within 4 standard errors of 0 and their standard deviation within 15% of σ (its standard error
// is σ/√1500 ≈ 2.6%).
TEST(RobotSimPlant, MarkerNoiseHasTheScenariosSigma) {
  RobotSimOptions o;
  o.plant = engine::paperScenario().plant;
  o.plant->holdMarkers = true;
  const double sigma = 0.5e-3;
  o.plant->markerNoise = sigma;
  o.plant->markerSeed = 7;
  auto sim = RobotSimServer::start(o);
  ASSERT_TRUE(sim) << sim.error();
  const auto rest = paperRestMarkers();
  std::vector<double> d;
  for (int frame = 0; frame < 10; ++frame) {
    ASSERT_TRUE(settle(**sim, 1));
    const auto m = (*sim)->plantMarkers();
    ASSERT_EQ(m.size(), rest.size());
    for (std::size_t i = 0; i < m.size(); ++i)
      for (int k = 0; k < 3; ++k) d.push_back(m[i][k] - rest[i][k]);
  }
  double mean = 0, var = 0;
  for (double v : d) mean += v / static_cast<double>(d.size());
  for (double v : d) var += (v - mean) * (v - mean) / static_cast<double>(d.size() - 1);
  const double n = static_cast<double>(d.size());
  EXPECT_LT(std::abs(mean), 4 * sigma / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(var), sigma, 0.15 * sigma);
  std::printf("marker noise: %zu samples, mean %.4f mm, sd %.4f mm (sigma %.4f mm)\n", d.size(), mean * 1e3,
              std::sqrt(var) * 1e3, sigma * 1e3);
}

// A robot far faster than the plant can follow (5 m/s, 10 Hz): one tick moves the needle 100 mm
// sideways, a step the engine refuses as a divergence and rolls back. After maxPlantFailures such
// steps in a row the robot reports FAULT (not OK) and stands still; only stopping is acknowledged.
TEST(RobotSimPlant, APlantThatCannotFollowFaultsTheRobotAndStopsIt) {
  RobotSimOptions o;
  o.plant = engine::paperScenario().plant;
  o.maxSpeed = 5.0;
  o.rate = 10;
  o.maxPlantFailures = 5;
  auto sim = RobotSimServer::start(o);
  ASSERT_TRUE(sim) << sim.error();
  RobotSimServer& s = **sim;
  auto raw = IgtlChannel::connect("127.0.0.1", s.port(), 2.0);
  ASSERT_TRUE(raw) << raw.error();
  ASSERT_EQ(command(**raw, 1, "START_UP"), "START_UP");
  ASSERT_EQ(command(**raw, 2, "START_INSERTION"), "START_INSERTION");
  const engine::Pose home = s.pose();
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 1>(0, 3) = (home.position + Vec3(0, 0.1, 0)) * 1e3;
  ASSERT_TRUE((*raw)->send(*encodeTransform({"TargetToRobot", m, igtlNow()})));
  std::optional<IgtlStatus> fault;
  ASSERT_TRUE(test::waitFor([&] {
    for (const IgtlMessage& msg : (*raw)->receive(0.01)) {
      if (msg.header.type != "STATUS") continue;
      auto st = decodeStatus(msg);
      if (st && st->errorName == "FAULT") fault = *st;
    }
    return fault.has_value();
  }, 10000ms));
  EXPECT_NE(fault->code, static_cast<std::uint16_t>(IgtlStatusCode::ok));
  EXPECT_NE(fault->text.find("plant simulation failed 5 steps in a row"), std::string::npos) << fault->text;
  EXPECT_GE(s.plantFailures(), 5u);
  EXPECT_EQ(s.phase(), "FAULT");
  std::printf("plant fault: %s\n", fault->text.c_str());
  // Latched: the robot does not move any more, and only stopping is acknowledged.
  const engine::Pose stopped = s.pose();
  m.block<3, 1>(0, 3) = home.position * 1e3;
  ASSERT_TRUE((*raw)->send(*encodeTransform({"TargetToRobot", m, igtlNow()})));
  EXPECT_EQ(command(**raw, 3, "START_UP").rfind("ERROR: START_UP is not valid while FAULT", 0), 0u);
  EXPECT_EQ(command(**raw, 4, "STOP"), "STOP");
  EXPECT_EQ(s.phase(), "FAULT");
  EXPECT_EQ((s.pose().position - stopped.position).norm(), 0.0);
}

TEST(RobotSimPlant, ConnectionsBeyondTheLimitAreClosedWithAStatusSayingWhy) {
  RobotSimOptions o;
  o.maxClients = 2;
  auto sim = RobotSimServer::start(o);
  ASSERT_TRUE(sim) << sim.error();
  auto a = IgtlChannel::connect("127.0.0.1", (*sim)->port(), 2.0);
  auto b = IgtlChannel::connect("127.0.0.1", (*sim)->port(), 2.0);
  ASSERT_TRUE(a && b);
  ASSERT_TRUE(test::waitFor([&] { return (*sim)->clientCount() == 2; }, 2000ms));
  auto c = IgtlChannel::connect("127.0.0.1", (*sim)->port(), 2.0);
  ASSERT_TRUE(c);
  std::optional<IgtlStatus> status;
  ASSERT_TRUE(test::waitFor([&] {
    for (const IgtlMessage& m : (*c)->receive(0.01)) {
      if (m.header.type == "STATUS") status = decodeStatus(m).value();
    }
    return !(*c)->isOpen();
  }, 2000ms));
  ASSERT_TRUE(status);
  EXPECT_NE(status->code, static_cast<std::uint16_t>(IgtlStatusCode::ok));
  EXPECT_EQ(status->errorName, "TOO_MANY_CLIENTS");
  EXPECT_EQ((*sim)->refusedConnections(), 1u);
  EXPECT_EQ((*sim)->clientCount(), 2u);
  EXPECT_TRUE((*a)->isOpen());
}

TEST(RobotSimPlant, APlantThatCannotBeBuiltIsAnErrorAtStart) {
  RobotSimOptions o;
  o.plant = engine::paperScenario().plant;
  o.plant->tissueE = -5;
  auto sim = RobotSimServer::start(o);
  ASSERT_FALSE(sim);
  EXPECT_NE(sim.error().find("robot-sim plant"), std::string::npos) << sim.error();
  o.plant = engine::paperScenario().plant;
  o.markerDevice = "AMarkerDeviceNameOver20";
  EXPECT_FALSE(RobotSimServer::start(o));
}

}  // namespace
}  // namespace needlesteer::io
