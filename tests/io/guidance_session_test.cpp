// The live guidance session: the closed loop on its worker thread, its recording read back by the
// recording reader, the operator's controls and the robot link's faults.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <thread>

#include "robot_test_support.hpp"
#include "needlesteer/io/guidance/foam_registration.hpp"
#include "needlesteer/io/guidance/guidance_session.hpp"
#include "needlesteer/io/recording/recording_reader.hpp"
#include "needlesteer/io/devices/robot_igtl_link.hpp"
#include "needlesteer/io/devices/robot_sim_server.hpp"
#include "needlesteer/io/devices/robot_simulated_link.hpp"
#include "needlesteer/io/files/scenario_file.hpp"
#include "needlesteer/io/devices/tracker_receiver.hpp"

namespace needlesteer::io {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

fs::path tempFile(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("needlesteer-guidance-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::remove(dir / name);
  return dir / name;
}

engine::Scenario shortScenario(int commands) {
  engine::Scenario s = engine::paperScenario();
  s.maxCommands = commands;
  return s;
}

// The whole recording at `path` (fatal failure when it cannot be read).
void readRecording(const std::string& path, RecordingSamples& out) {
  auto reader = RecordingReader::open(path);
  ASSERT_TRUE(reader) << reader.error();
  auto all = reader->samples();
  ASSERT_TRUE(all) << all.error();
  out = std::move(*all);
}

// The real robot's poses the session read back, one per command it checked (source "robot").
std::vector<engine::Pose> robotPoses(const RecordingSamples& all) {
  std::vector<engine::Pose> seen;
  for (const auto& p : all.poses)
    if (p.source == "robot") seen.push_back(p.pose);
  return seen;
}

// Why a wait on a session ended: its state and reason, the link's state and the robot's phase.
std::string why(GuidanceSession& s, SimulatedRobotLink& robot) {
  const char* states[] = {"running", "paused", "finished"};
  return std::string("session ") + states[static_cast<int>(s.state())] + " (" + s.reason() + "), link " +
         std::string(robotStateName(robot.state())) + ", robot " + robot.robot().phase() + ", targets " +
         std::to_string(robot.robot().targetsReceived());
}

// The simulated robot, starting where the plant's needle base is (the robot frame is the plant's).
engine::Result<std::unique_ptr<SimulatedRobotLink>> robotAtTheNeedleBase(const engine::Scenario& scenario) {
  RobotSimOptions sim;
  sim.home = engine::sceneDescription(scenario.plant).needleBase;
  return SimulatedRobotLink::create(sim);
}

// Everything the session recorded is what the engine's report says happened, read back from the file.
TEST(GuidanceSession, RecordsEveryCommandAndTheFinalStateOfThePlant) {
  GuidanceOptions o;
  o.scenario = shortScenario(25);
  o.recordingPath = tempFile("run.nsrec").string();
  o.simulationStateEvery = 1;
  auto s = GuidanceSession::start(o);
  ASSERT_TRUE(s) << s.error();
  ASSERT_TRUE((*s)->wait(120s));
  const auto r = (*s)->result();
  ASSERT_TRUE(r && r->ok()) << (r ? r->error() : "no result");
  const engine::ClosedLoopReport& rep = r->value();
  EXPECT_EQ(rep.commands, 25);
  EXPECT_EQ(rep.status, "progressing");  // max_commands reached, not at the target yet

  auto reader = RecordingReader::open(o.recordingPath);
  ASSERT_TRUE(reader) << reader.error();
  auto sum = reader->summary();
  ASSERT_TRUE(sum) << sum.error();
  EXPECT_EQ(sum->commands, 25u);
  EXPECT_EQ(sum->controllerStates, 25u);
  EXPECT_EQ(sum->poses, rep.samples.size());
  EXPECT_EQ(sum->simulationStates, rep.samples.size());
  EXPECT_EQ(sum->status, "progressing");
  EXPECT_EQ(sum->dropped, 0u);
  // The scenario it ran is in the file.
  auto back = parseScenarioJson(reader->metadata().scenarioJson, "recording");
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(back->maxCommands, 25);
  // The last simulation state is the plant's needle at the end (the report's shaft, from the engine).
  auto all = reader->samples();
  ASSERT_TRUE(all) << all.error();
  const auto& last = all->simulationStates.back();
  ASSERT_EQ(last.needleNodes.cols(), static_cast<long>(rep.plantShaft.size()));
  for (std::size_t i = 0; i < rep.plantShaft.size(); ++i) {
    const engine::Vec3 node = last.needleNodes.col(static_cast<long>(i));
    const double apart = (node - rep.plantShaft[i]).norm();
    EXPECT_LT(apart, 1e-12) << "node " << i;
  }
  EXPECT_EQ(last.tissueDisplacements.cols(), static_cast<long>((*s)->restMesh().nodes.size()));
  // Each command's dX is the one the plant's samples report.
  ASSERT_EQ(all->commands.size(), rep.samples.size());
  for (std::size_t i = 0; i < rep.samples.size(); ++i) {
    const engine::Vec6 d = all->commands[i].delta - rep.samples[i].command6;
    const double apart = d.norm();
    EXPECT_EQ(apart, 0.0) << "command " << i;
  }
  ASSERT_TRUE(all->controllerStates.back().error.has_value());
  ASSERT_TRUE(all->controllerStates.back().jacobian.has_value());
}

// The views' frame: the plant's state, one stress per tetrahedron, bounded in rate.
TEST(GuidanceSession, PublishesFramesAndPlotPoints) {
  GuidanceOptions o;
  o.scenario = shortScenario(15);
  auto s = GuidanceSession::start(o);
  ASSERT_TRUE(s) << s.error();
  ASSERT_TRUE((*s)->wait(120s));
  auto f = (*s)->takeFrame();
  ASSERT_TRUE(f.has_value());
  const auto& mesh = (*s)->restMesh();
  EXPECT_EQ(f->vonMises.size(), mesh.tets.size());
  EXPECT_EQ(f->tissue.cols(), static_cast<long>(mesh.nodes.size()));
  EXPECT_FALSE(f->needle.empty());
  EXPECT_EQ(f->trajectory.size(), o.scenario.trajectory.size());
  for (double v : f->vonMises) EXPECT_TRUE(std::isfinite(v) && v >= 0);
  EXPECT_FALSE((*s)->takeFrame().has_value());  // taken: none newer
  EXPECT_EQ((*s)->takePlotPoints().size(), 15u);
  EXPECT_TRUE((*s)->takePlotPoints().empty());
}

// A session paused by stale tracking waits without computing; the operator's stop ends it.
TEST(GuidanceSession, StaleTrackingPausesAndStopEndsIt) {
  GuidanceOptions o;
  o.scenario = shortScenario(3000);
  std::atomic<int> polls{0};
  o.trackingFresh = [&] { return ++polls < 5; };  // stale from the fifth command on
  auto s = GuidanceSession::start(o);
  ASSERT_TRUE(s) << s.error();
  ASSERT_TRUE(test::waitFor([&] { return (*s)->state() == GuidanceState::paused; }, 60s));
  EXPECT_EQ((*s)->reason(), "tracking data stale");
  const int seen = polls;
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(polls.load(), seen);  // no command while paused
  (*s)->stop();
  ASSERT_TRUE((*s)->wait(30s));
  ASSERT_TRUE((*s)->result()->ok());
  EXPECT_EQ((*s)->result()->value().status, "cancelled");
  EXPECT_EQ((*s)->reason(), "stopped by the operator");
  EXPECT_LE((*s)->result()->value().commands, 5);
}

// With a robot: the commands go to it while it inserts, and the emergency stop stops it and the session.
TEST(GuidanceSession, EmergencyStopStopsTheRobotAndTheSession) {
  GuidanceOptions o;
  o.scenario = shortScenario(3000);
  auto robot = robotAtTheNeedleBase(o.scenario);
  ASSERT_TRUE(robot) << robot.error();
  RobotLink& link = **robot;
  ASSERT_TRUE(test::bringToInserting(link));
  o.robot = &link;
  auto s = GuidanceSession::start(o);
  ASSERT_TRUE(s) << s.error();
  ASSERT_TRUE(test::waitFor([&] { return (*robot)->robot().targetsReceived() >= 10; }, 60s)) << why(**s, **robot);
  (*s)->emergencyStop();
  ASSERT_TRUE(test::waitFor([&] { return (*robot)->robot().phase() == "EMERGENCY"; }, 2000ms));
  ASSERT_TRUE((*s)->wait(30s));
  EXPECT_EQ((*s)->result()->value().status, "cancelled");
  EXPECT_EQ((*s)->reason(), "emergency stop");
}

// A robot that faults (its link lost) stops the session. The fault, with its reason, is in the
// recording's events: the link's events are recorded while the session runs.
TEST(GuidanceSession, ARobotFaultStopsTheSession) {
  GuidanceOptions o;
  o.scenario = shortScenario(3000);
  o.recordingPath = tempFile("fault.nsrec").string();
  auto robot = robotAtTheNeedleBase(o.scenario);
  ASSERT_TRUE(robot) << robot.error();
  RobotLink& link = **robot;
  ASSERT_TRUE(test::bringToInserting(link));
  o.robot = &link;
  auto s = GuidanceSession::start(o);
  ASSERT_TRUE(s) << s.error();
  ASSERT_TRUE(test::waitFor([&] { return (*robot)->robot().targetsReceived() >= 5; }, 60s)) << why(**s, **robot);
  (*robot)->robot().dropClient();
  ASSERT_TRUE(test::reachState(link, RobotState::fault));
  ASSERT_TRUE((*s)->wait(30s));
  EXPECT_EQ((*s)->result()->value().status, "cancelled");
  // The session says why the robot left: its link's reason for the fault (the lost link).
  EXPECT_EQ((*s)->reason().rfind("the robot left the insertion (fault: link lost", 0), 0u) << (*s)->reason();
  RecordingSamples recorded;
  ASSERT_NO_FATAL_FAILURE(readRecording(o.recordingPath, recorded));
  const auto fault = std::find_if(recorded.events.begin(), recorded.events.end(), [](const EventSample& e) {
    return e.kind == "robot_state" && e.message.rfind("fault", 0) == 0;
  });
  ASSERT_NE(fault, recorded.events.end()) << recorded.events.size() << " events";
  EXPECT_NE(fault->message.find("link"), std::string::npos) << fault->message;  // why: the lost link
  std::printf("recorded: %s\n", fault->message.c_str());
}

}  // namespace
}  // namespace needlesteer::io

namespace needlesteer::io {
namespace {

// A robot that is not where the insertion starts (a wrong registration, a robot left elsewhere) gets no
// target at all: the session stops, saying how far it is, instead of driving it there through the foam.
TEST(GuidanceSession, ARobotAwayFromTheStartGetsNoTarget) {
  GuidanceOptions o;
  o.scenario = shortScenario(3000);
  RobotSimOptions sim;
  sim.home = engine::sceneDescription(o.scenario.plant).needleBase;
  sim.home.position.y() += 0.010;  // 10 mm aside
  o.recordingPath = tempFile("away.nsrec").string();
  auto robot = SimulatedRobotLink::create(sim);
  ASSERT_TRUE(robot) << robot.error();
  RobotLink& link = **robot;
  ASSERT_TRUE(test::bringToInserting(link));
  ASSERT_TRUE(test::waitFor([&] { return link.lastPose().has_value(); }, 2000ms));
  o.robot = &link;
  auto s = GuidanceSession::start(o);
  ASSERT_TRUE(s) << s.error();
  ASSERT_TRUE((*s)->wait(30s));
  EXPECT_EQ((*s)->result()->value().status, "cancelled");
  const std::string why = (*s)->reason();
  EXPECT_EQ(why.rfind("the robot is 10.0", 0), 0u) << why;  // 10 mm, less the first command's move
  EXPECT_EQ((*robot)->robot().targetsReceived(), 0u);
  EXPECT_TRUE(test::reachState(link, RobotState::stopped));  // and it was stopped
  // The recording says the same: no target sent, and where the robot was when it was checked.
  RecordingSamples recorded;
  ASSERT_NO_FATAL_FAILURE(readRecording(o.recordingPath, recorded));
  EXPECT_TRUE(recorded.commands.empty());
  const std::vector<engine::Pose> fromRobot = robotPoses(recorded);
  ASSERT_FALSE(fromRobot.empty());
  EXPECT_NEAR(fromRobot.front().position.y(), sim.home.position.y(), 1e-6);  // 10 mm aside, as it was
}

// A robot paused from its own panel pauses the session (no command runs ahead of it).
TEST(GuidanceSession, ARobotPausedFromItsPanelPausesTheSession) {
  GuidanceOptions o;
  o.scenario = shortScenario(3000);
  auto robot = robotAtTheNeedleBase(o.scenario);
  ASSERT_TRUE(robot) << robot.error();
  RobotLink& link = **robot;
  ASSERT_TRUE(test::bringToInserting(link));
  o.robot = &link;
  auto s = GuidanceSession::start(o);
  ASSERT_TRUE(s) << s.error();
  ASSERT_TRUE(test::waitFor([&] { return (*robot)->robot().targetsReceived() >= 5; }, 60s)) << why(**s, **robot);
  ASSERT_TRUE(link.request(RobotAction::pause));
  ASSERT_TRUE(test::waitFor([&] { return (*s)->state() == GuidanceState::paused; }, 5s));
  EXPECT_EQ((*s)->reason(), "the robot was paused");
  (*s)->stop();
  ASSERT_TRUE((*s)->wait(30s));
  EXPECT_EQ((*s)->result()->value().status, "cancelled");
}

}  // namespace
}  // namespace needlesteer::io

namespace needlesteer::io {
namespace {

// A failure inside the loop (here the tracking check throwing, as a broken tracker driver might) ends the
// session with an error, and the robot that was following is stopped.
TEST(GuidanceSession, AnErrorInsideTheLoopStopsTheRobot) {
  GuidanceOptions o;
  o.scenario = shortScenario(3000);
  auto robot = robotAtTheNeedleBase(o.scenario);
  ASSERT_TRUE(robot) << robot.error();
  RobotLink& link = **robot;
  ASSERT_TRUE(test::bringToInserting(link));
  o.robot = &link;
  std::atomic<int> polls{0};
  o.trackingFresh = [&]() -> bool {
    if (++polls == 10) throw std::runtime_error("tracker driver failed");
    return true;
  };
  auto s = GuidanceSession::start(o);
  ASSERT_TRUE(s) << s.error();
  ASSERT_TRUE((*s)->wait(60s));
  ASSERT_TRUE((*s)->result().has_value());
  ASSERT_FALSE((*s)->result()->ok()) << why(**s, **robot);
  EXPECT_NE((*s)->result()->error().find("tracker driver failed"), std::string::npos) << (*s)->result()->error();
  EXPECT_TRUE(test::reachState(link, RobotState::stopped));
  EXPECT_EQ((*robot)->robot().phase(), "STOPPED");
}

}  // namespace
}  // namespace needlesteer::io

namespace needlesteer::io {
namespace {

// Fig. 11 across the network: no plant simulated by the session. The controller registers on the
// markers that a tracker reads from the simulated robot's own plant (another simulation, in the robot's
// process side), and the robot pushes that plant's needle. The plant's tip must follow the paper's curve
// y = 30 mm + 10 mm (x / 80 mm)². Its foam is held at its markers (markers.hold, with the controller's
// J taken with held markers to match) so that the curve barely deforms and can be checked at rest; the
// default free foam is dragged sideways, 10.6 mm off that curve at most (closed_loop_test.cpp measures
// the error in the deformed foam).
// The tracker sees the foam in its own frame (trackerFromRobot; the plant's frame is the robot's and
// the model's): the foam is registered to it first (io::registerFoam), and the robot ← tracker
// transform is the one a hand–eye calibration would find, the simulated tracker's own.
void realFoamThroughTheNetwork(const Eigen::Isometry3d& trackerFromRobot) {
  GuidanceOptions o;
  o.scenario = engine::paperScenario();
  o.scenario.maxCommands = 1500;
  o.scenario.plant.holdMarkers = true;
  o.scenario.jacobianMarkers = engine::JacobianMarkers::held;
  RobotSimOptions sim;
  sim.plant = o.scenario.plant;  // starts at its needle base; its frame is the model's
  sim.trackerFromRobot = trackerFromRobot;
  auto robot = SimulatedRobotLink::create(sim);
  ASSERT_TRUE(robot) << robot.error();
  RobotLink& link = **robot;
  TrackerConfig tc;
  tc.port = (*robot)->robot().port();
  // This test is about following, not staleness (StaleTrackingPausesAndStopEndsIt): on a machine
  // loaded by other tests one simulated plant step can outlast the default 0.2 s.
  tc.staleAfter = 1.0;
  auto tracker = TrackerReceiver::start(tc);
  ASSERT_TRUE(tracker) << tracker.error();
  std::shared_ptr<const TrackerReceiver> t = std::move(tracker).value();
  const std::size_t count = engine::sceneDescription(o.scenario.controller).markers.size();
  const MarkerSource inTracker = tissueMarkerSource(t, count);
  std::optional<std::vector<engine::Vec3>> atRest;
  ASSERT_TRUE(test::waitFor([&] { return (atRest = inTracker()).has_value(); }, 5000ms));
  auto registration = registerFoam(*atRest, restMarkers(o.scenario.controller));
  ASSERT_TRUE(registration) << registration.error();
  // The fit is the tracker's frame undone, to the wire's float32 millimetres.
  EXPECT_TRUE((registration->modelFromTracker * trackerFromRobot).isApprox(Eigen::Isometry3d::Identity(), 1e-5));
  o.externalMarkers = markersInModel(inTracker, registration->modelFromTracker);
  o.robotFromModel = robotFromModel(trackerFromRobot.inverse(), registration->modelFromTracker);
  ASSERT_TRUE(test::bringToInserting(link));
  o.robot = &link;
  auto s = GuidanceSession::start(o);
  ASSERT_TRUE(s) << s.error();
  // The tip, seen in the plant, checked against the curve while it goes (about 10 s of real time).
  double worst = 0, deepest = 0;
  ASSERT_TRUE(test::waitFor([&] {
    if (const auto tip = (*robot)->robot().plantTip(); tip && tip->x() > 0.002) {
      const double x = tip->x() * 1e3, y = tip->y() * 1e3;
      worst = std::max(worst, std::abs(y - (30.0 + 10.0 * (x / 80.0) * (x / 80.0))));
      deepest = std::max(deepest, x);
    }
    return (*s)->state() == GuidanceState::finished;
  }, 120s)) << "state " << static_cast<int>((*s)->state()) << ": " << (*s)->reason() << "; plant failures "
             << (*robot)->robot().plantFailures() << " (" << (*robot)->robot().plantError() << "), tracking age "
             << t->health().age << " s";
  // The plant may still be catching up with the robot's last poses on a loaded machine: until its tip
  // stands still (bounded), it is checked the same way.
  engine::Vec3 last = engine::Vec3::Constant(1e9);  // far from any tip
  for (int i = 0; i < 100; ++i) {
    const auto tip = (*robot)->robot().plantTip();
    if (!tip) break;
    worst = std::max(worst, std::abs(tip->y() * 1e3 - (30.0 + 10.0 * (tip->x() / 0.080) * (tip->x() / 0.080))));
    deepest = std::max(deepest, tip->x() * 1e3);
    if ((*tip - last).norm() < 1e-7) break;
    last = *tip;
    std::this_thread::sleep_for(50ms);
  }
  const auto& r = (*s)->result();
  ASSERT_TRUE(r && r->ok()) << (r ? r->error() : "no result");
  std::printf("real-foam loop: %s after %d commands, plant tip to %.1f mm, off the curve by %.3f mm at most "
              "(%s)\n", r->value().status.c_str(), r->value().commands, deepest, worst, (*s)->reason().c_str());
  EXPECT_EQ(r->value().status, "reached") << (*s)->reason();
  EXPECT_LT(r->value().commands, o.scenario.maxCommands);  // it ends when it reaches
  EXPECT_GT(deepest, 75.0);
  EXPECT_LT(worst, 1.2);  // the paper's maximum tip error
  EXPECT_EQ((*robot)->robot().plantFailures(), 0u);
}

TEST(GuidanceSession, ARealFoamSeenByTheTrackerIsFollowedThroughTheNetwork) {
  realFoamThroughTheNetwork(Eigen::Isometry3d::Identity());
}

// The same with a tracker a metre away, turned by 2.1 rad: the registration and the hand–eye
// transform must put markers and poses back in the model's and the robot's frames.
TEST(GuidanceSession, ARealFoamInTheTrackersOwnFrameIsRegisteredAndFollowed) {
  Eigen::Isometry3d trackerFromRobot = Eigen::Isometry3d::Identity();
  trackerFromRobot.linear() = Eigen::AngleAxisd(2.1, engine::Vec3(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  trackerFromRobot.translation() = engine::Vec3(0.412, -0.275, 1.130);
  realFoamThroughTheNetwork(trackerFromRobot);
}

}  // namespace
}  // namespace needlesteer::io

namespace needlesteer::io {
namespace {

// μ_n = 1 in the plant and the controller: the controller ends stuck. Its last command is recorded
// but not sent: the robot gets one target per executed command, none from the stuck controller.
TEST(GuidanceSession, AStuckControllerSendsTheRobotNothingMore) {
  GuidanceOptions o;
  o.scenario = shortScenario(3000);
  ASSERT_TRUE(engine::applyOverride(o.scenario, "mu_n", "1").ok());
  auto robot = robotAtTheNeedleBase(o.scenario);
  ASSERT_TRUE(robot) << robot.error();
  RobotLink& link = **robot;
  ASSERT_TRUE(test::bringToInserting(link));
  o.robot = &link;
  auto s = GuidanceSession::start(o);
  ASSERT_TRUE(s) << s.error();
  ASSERT_TRUE((*s)->wait(60s));
  const engine::ClosedLoopReport& rep = (*s)->result()->value();
  ASSERT_EQ(rep.status, "stuck") << rep.message;
  const auto executed = static_cast<std::uint64_t>(rep.commands);
  ASSERT_GT(executed, 0u);
  // The targets travel over the loopback socket: wait until the executed ones are in, then make sure
  // no further one follows.
  EXPECT_TRUE(test::waitFor([&] { return (*robot)->robot().targetsReceived() >= executed; }, 2000ms));
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ((*robot)->robot().targetsReceived(), executed);
}

// Paused, the robot is moved 2 mm aside (its pendant, a restart elsewhere). On resume it is checked
// at the commanded pose again, as at the start, instead of being sent the next target from there.
TEST(GuidanceSession, ARobotMovedDuringAPauseGetsNoFurtherTarget) {
  GuidanceOptions o;
  o.scenario = shortScenario(3000);
  auto robot = robotAtTheNeedleBase(o.scenario);
  ASSERT_TRUE(robot) << robot.error();
  RobotLink& link = **robot;
  ASSERT_TRUE(test::bringToInserting(link));
  o.robot = &link;
  auto s = GuidanceSession::start(o);
  ASSERT_TRUE(s) << s.error();
  ASSERT_TRUE(test::waitFor([&] { return (*robot)->robot().targetsReceived() >= 5; }, 60s)) << why(**s, **robot);
  (*s)->pause();
  ASSERT_TRUE(test::waitFor([&] { return (*s)->state() == GuidanceState::paused; }, 5s));
  std::this_thread::sleep_for(200ms);  // a command under way when the pause came is sent still
  const std::optional<engine::Pose> at = link.lastPose();
  ASSERT_TRUE(at);
  engine::Pose aside = *at;
  aside.position.y() += 0.002;
  ASSERT_TRUE(link.sendTarget(aside));
  const bool moved = test::waitFor([&] {
    const auto p = link.lastPose();
    return p && (p->position - aside.position).norm() < 1e-4;
  }, 3000ms);
  ASSERT_TRUE(moved) << "the robot is " << (link.lastPose()->position - aside.position).norm() * 1e3
                     << " mm from where it was sent, state " << robotStateName(link.state());
  const auto before = (*robot)->robot().targetsReceived();
  (*s)->resume();
  ASSERT_TRUE((*s)->wait(10s));
  EXPECT_EQ((*s)->result()->value().status, "cancelled");
  const std::string why = (*s)->reason();
  EXPECT_EQ(why.rfind("the robot is ", 0), 0u) << why;  // "... 2.0x mm and 0.0x° from the insertion's pose"
  EXPECT_NE(why.find("not following"), std::string::npos) << why;
  EXPECT_EQ((*robot)->robot().targetsReceived(), before);
}

// With a robot, the recording holds where the real robot was: one pose of source `robot` per command
// it was sent, each within the lag limit of the target that followed it; and the targets it was sent.
TEST(GuidanceSession, TheRecordingHoldsTheRealRobotsPoses) {
  GuidanceOptions o;
  o.scenario = shortScenario(40);
  o.recordingPath = tempFile("robot.nsrec").string();
  auto robot = robotAtTheNeedleBase(o.scenario);
  ASSERT_TRUE(robot) << robot.error();
  RobotLink& link = **robot;
  ASSERT_TRUE(test::bringToInserting(link));
  o.robot = &link;
  auto s = GuidanceSession::start(o);
  ASSERT_TRUE(s) << s.error();
  ASSERT_TRUE((*s)->wait(60s));
  ASSERT_TRUE((*s)->result()->ok());
  EXPECT_TRUE(test::waitFor([&] { return (*robot)->robot().targetsReceived() >= 40; }, 2000ms));
  const auto targets = (*robot)->robot().receivedTargets();
  RecordingSamples recorded;
  ASSERT_NO_FATAL_FAILURE(readRecording(o.recordingPath, recorded));
  const std::vector<engine::Pose> seen = robotPoses(recorded);
  ASSERT_EQ(seen.size(), 40u);
  ASSERT_EQ(targets.size(), seen.size());
  for (std::size_t i = 0; i < seen.size(); ++i)
    EXPECT_LT((seen[i].position - targets[i].pose.position).norm(), o.maxLag) << "command " << i;
  // robot_commands: one per target the link accepted. The link limits the speed of what it puts on
  // the wire, so the robot read each a little behind (measured: up to 0.12 mm), within the start
  // tolerance.
  ASSERT_EQ(recorded.commands.size(), targets.size());
  for (std::size_t i = 0; i < targets.size(); ++i) {
    ASSERT_TRUE(recorded.commands[i].target);
    EXPECT_LT((recorded.commands[i].target->position - targets[i].pose.position).norm(), o.startTolerance)
        << "command " << i;
    EXPECT_EQ(recorded.commands[i].command, static_cast<int>(i));
  }
  // The end of the session stops the robot; the robot's answer is in the record.
  EXPECT_TRUE(std::any_of(recorded.events.begin(), recorded.events.end(), [](const EventSample& e) {
    return e.kind == "robot_state" && e.message.rfind("stopped", 0) == 0;
  })) << "no robot_state 'stopped' among " << recorded.events.size() << " events";
}

// A robot that does not follow the rotations: its orientation falls behind while its position keeps
// up. The session stops on the angle, as it does on a position lag.
TEST(GuidanceSession, ARobotThatDoesNotTurnStopsTheSession) {
  GuidanceOptions o;
  o.scenario = shortScenario(600);
  o.maxLagAngle = 0.002;  // 0.11°: a few commands' rotation
  RobotSimOptions sim;
  sim.home = engine::sceneDescription(o.scenario.plant).needleBase;
  sim.maxAngularSpeed = 1e-6;  // rad/s: it practically does not turn
  auto robot = SimulatedRobotLink::create(sim);
  ASSERT_TRUE(robot) << robot.error();
  RobotLink& link = **robot;
  ASSERT_TRUE(test::bringToInserting(link));
  o.robot = &link;
  auto s = GuidanceSession::start(o);
  ASSERT_TRUE(s) << s.error();
  ASSERT_TRUE((*s)->wait(60s));
  EXPECT_EQ((*s)->result()->value().status, "cancelled");
  const std::string why = (*s)->reason();
  EXPECT_EQ(why.rfind("the robot is turned ", 0), 0u) << why;
  EXPECT_LT((*s)->result()->value().commands, 600);
}

}  // namespace
}  // namespace needlesteer::io

namespace needlesteer::io {
namespace {

// The real foam with a robot half as fast as the controller's velocity limit. The controller waits
// for the robot before each command (GuidanceOptions::followTolerance), so the robot is paced, not
// left behind: at every command after the first, the robot's pose the session read back (the
// recording's "robot" poses) is within the tolerance of the previous target. Without the wait the
// lag grows by 12.5 mm/s until the 5 mm lag check stops the session. The foam here is one whose
// markers stay at rest (the tracker's view of a foam held at its markers).
TEST(GuidanceSession, ARealFoamSessionWaitsForASlowRobot) {
  GuidanceOptions o;
  o.scenario = shortScenario(200);
  o.scenario.jacobianMarkers = engine::JacobianMarkers::held;
  o.recordingPath = tempFile("slow-robot.nsrec").string();
  const std::vector<engine::Vec3> rest = restMarkers(o.scenario.controller);
  o.externalMarkers = [rest] { return std::optional<std::vector<engine::Vec3>>(rest); };
  RobotSimOptions sim;
  sim.home = engine::sceneDescription(o.scenario.plant).needleBase;
  sim.maxSpeed = 0.5 * o.scenario.maxSpeed;
  auto robot = SimulatedRobotLink::create(sim);
  ASSERT_TRUE(robot) << robot.error();
  RobotLink& link = **robot;
  ASSERT_TRUE(test::bringToInserting(link));
  o.robot = &link;
  auto s = GuidanceSession::start(o);
  ASSERT_TRUE(s) << s.error();
  ASSERT_TRUE((*s)->wait(60s));
  const auto& r = (*s)->result();
  ASSERT_TRUE(r && r->ok()) << (r ? r->error() : "no result");
  EXPECT_EQ(r->value().status, "progressing") << (*s)->reason();  // max_commands: neither stopped nor cancelled
  EXPECT_EQ(r->value().commands, 200);
  RecordingSamples recorded;
  ASSERT_NO_FATAL_FAILURE(readRecording(o.recordingPath, recorded));
  const std::vector<engine::Pose> seen = robotPoses(recorded);
  ASSERT_EQ(seen.size(), 200u) << why(**s, **robot);
  ASSERT_EQ(recorded.commands.size(), 200u);  // re-sent targets are not recorded again
  double worst = 0;
  for (std::size_t i = 1; i < seen.size(); ++i) {
    ASSERT_TRUE(recorded.commands[i - 1].target);
    worst = std::max(worst, (seen[i].position - recorded.commands[i - 1].target->position).norm());
  }
  const double moved = (seen.back().position - seen.front().position).norm();
  std::printf("slow robot: %d commands, the robot %.2f mm from its last target at most, %.1f mm from its start\n",
              r->value().commands, worst * 1e3, moved * 1e3);
  EXPECT_LE(worst, o.followTolerance + 1e-6);  // + the wire's float32 millimetres
  EXPECT_GT(moved, 0.020);  // it really moved: 200 commands of up to 0.27 mm
}

}  // namespace
}  // namespace needlesteer::io
