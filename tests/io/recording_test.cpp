// Recordings (docs/recording-format.md): every kind of sample comes back equal, a recording of a real
// closed-loop run summarises to that run's own report, and samples from several threads keep their order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "needlesteer/engine/closed_loop.hpp"
#include "needlesteer/io/recording/recording_reader.hpp"
#include "needlesteer/io/recording/recording_writer.hpp"
#include "recording_test_support.hpp"
#include "temp_dir.hpp"

namespace needlesteer::io {
namespace {

using engine::Vec3;

engine::Pose makePose(double x, double y, double z, double angle) {
  engine::Pose p;
  p.position = {x, y, z};
  p.orientation = engine::Quat(Eigen::AngleAxisd(angle, Vec3(1, 2, 3).normalized()));
  return p;
}

void expectPoseEq(const engine::Pose& a, const engine::Pose& b) {
  EXPECT_EQ(a.position, b.position);
  EXPECT_NEAR(a.orientation.angularDistance(b.orientation), 0.0, 1e-12);
}

TEST(Recording, EverySampleKindRoundTrips) {
  test::TempDir dir("recording_round_trip");
  const std::string path = (dir / "session.nsrec").string();
  RecordingMetadata meta;
  meta.scenarioJson = R"({"name":"paper"})";
  meta.parametersJson = R"({"controller":{"eta":0.2}})";

  RobotCommandSample command{0.010, 3, makePose(0.01, 0.02, 0.03, 0.4), {}};
  command.delta << 1e-4, -2e-4, 3e-4, 1e-3, -2e-3, 3e-3;
  RobotCommandSample deltaOnly{0.020, 4, std::nullopt, command.delta * 2};
  RobotPoseSample pose{0.015, makePose(-0.5, 0.25, 1.0 / 3.0, -1.2), "plant"};
  ObservationSample observation{
      0.016, {{0, {0.001, 0.002, 0.003}}, {12, {0.06, 0.03, 0.005}}, {24, {1.0 / 7, 0, -1e-9}}}};
  ObservationSample noMarkers{0.017, {}};
  ControllerStateSample state;
  state.time = 0.018;
  state.command = 3;
  state.status = engine::ControllerStatus::stuck;
  state.c = 0.625;
  state.error = engine::Vec4(1e-3, -2e-3, 3e-3, 4e-4);
  engine::Jacobian4x6 j;
  for (int i = 0; i < 24; ++i) j(i / 6, i % 6) = 0.1 * i - 1.0 / 3.0;  // distinct, so a transpose shows
  state.jacobian = j;
  state.delta = command.delta;
  state.tipError = 4.2e-4;
  state.depth = 0.0375;
  ControllerStateSample bare = state;
  bare.time = 0.019;
  bare.error.reset();
  bare.jacobian.reset();
  bare.status = engine::ControllerStatus::failed;
  SimulationStateSample sim;
  sim.time = 0.0185;
  sim.command = 3;
  sim.needleNodes = Eigen::Matrix3Xd::Random(3, 21);
  sim.tissueDisplacements = Eigen::Matrix3Xd::Random(3, 700) * 1e-3;
  EventSample event{0.005, "state", "inserting"};
  EventSample fault{0.0195, "fault", "link lost: no pose for 120 ms"};
  EventSample status{0.0199, "status", "stopped"};
  VideoFrameSample jpegFrame{0.012, "top", 7, gradientFrame(96, 64), ""};
  VideoFrameSample fileFrame{0.013, "front", 8, {}, "front.avi"};
  {
    auto writer = RecordingWriter::create(path, meta);
    ASSERT_TRUE(writer) << writer.error();
    auto& w = **writer;
    w.add(event);
    w.add(command);
    w.add(jpegFrame);
    w.add(fileFrame);
    w.add(pose);
    w.add(observation);
    w.add(noMarkers);
    w.add(state);
    w.add(sim);
    w.add(bare);
    w.add(fault);
    w.add(status);
    w.add(deltaOnly);
    ASSERT_TRUE(w.close()) << w.status().error();
    EXPECT_EQ(w.dropped(), 0u);
  }
  auto reader = RecordingReader::open(path);
  ASSERT_TRUE(reader) << reader.error();
  EXPECT_EQ(reader->schemaVersion(), 1);
  EXPECT_EQ(reader->metadata().scenarioJson, meta.scenarioJson);
  EXPECT_EQ(reader->metadata().parametersJson, meta.parametersJson);
  EXPECT_NE(reader->metadata().softwareJson.find("\"needlesteer\""), std::string::npos);
  EXPECT_EQ(reader->metadata().startedUtc.size(), 24u);  // 2026-12-13T04:29:49.123Z
  EXPECT_GT(reader->metadata().startedUnixNs, 1'600'000'000'000'000'000LL);

  auto all = reader->samples();
  ASSERT_TRUE(all) << all.error();
  ASSERT_EQ(all->commands.size(), 2u);
  EXPECT_EQ(all->commands[0].time, command.time);
  EXPECT_EQ(all->commands[0].command, 3);
  ASSERT_TRUE(all->commands[0].target);
  expectPoseEq(*all->commands[0].target, *command.target);
  EXPECT_EQ(all->commands[0].delta, command.delta);
  EXPECT_FALSE(all->commands[1].target);
  EXPECT_EQ(all->commands[1].delta, deltaOnly.delta);
  ASSERT_EQ(all->poses.size(), 1u);
  expectPoseEq(all->poses[0].pose, pose.pose);
  EXPECT_EQ(all->poses[0].source, "plant");
  ASSERT_EQ(all->observations.size(), 2u);
  ASSERT_EQ(all->observations[0].markers.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(all->observations[0].markers[i].id, observation.markers[i].id);
    EXPECT_EQ(all->observations[0].markers[i].position, observation.markers[i].position);
  }
  EXPECT_TRUE(all->observations[1].markers.empty());
  ASSERT_EQ(all->controllerStates.size(), 2u);
  const auto& s0 = all->controllerStates[0];
  EXPECT_EQ(s0.status, engine::ControllerStatus::stuck);
  EXPECT_EQ(s0.c, 0.625);
  ASSERT_TRUE(s0.error && s0.jacobian);
  EXPECT_EQ(*s0.error, *state.error);
  EXPECT_EQ(*s0.jacobian, j);
  EXPECT_EQ(s0.delta, state.delta);
  EXPECT_EQ(s0.tipError, state.tipError);
  EXPECT_EQ(s0.depth, state.depth);
  EXPECT_FALSE(all->controllerStates[1].error || all->controllerStates[1].jacobian);
  EXPECT_EQ(all->controllerStates[1].status, engine::ControllerStatus::failed);
  ASSERT_EQ(all->simulationStates.size(), 1u);
  EXPECT_EQ(all->simulationStates[0].needleNodes, sim.needleNodes);
  EXPECT_EQ(all->simulationStates[0].tissueDisplacements, sim.tissueDisplacements);
  ASSERT_EQ(all->events.size(), 3u);
  EXPECT_EQ(all->events[1].kind, "fault");
  EXPECT_EQ(all->events[1].message, fault.message);
  ASSERT_EQ(all->frames.size(), 2u);
  EXPECT_EQ(all->frames[0].camera, "top");
  EXPECT_EQ(all->frames[0].frameIndex, 7);
  EXPECT_EQ(all->frames[1].videoPath, "front.avi");
  EXPECT_TRUE(all->frames[1].jpeg.empty());
  auto decoded = decodeImage(all->frames[0].jpeg);
  ASSERT_TRUE(decoded) << decoded.error();
  ASSERT_EQ(decoded->width, 96);
  ASSERT_EQ(decoded->height, 64);
  double diff = 0;
  for (std::size_t i = 0; i < decoded->bgr.size(); ++i)
    diff += std::abs(decoded->bgr[i] - jpegFrame.image.bgr[i]);
  EXPECT_LT(diff / decoded->bgr.size(), 3.0);  // JPEG at quality 90 of a smooth gradient

  // Time ranges are half-open; a snapshot is the latest of each kind at or before its time.
  auto early = reader->samples(0.0, 0.015);
  ASSERT_TRUE(early);
  EXPECT_EQ(early->commands.size(), 1u);
  EXPECT_EQ(early->frames.size(), 2u);
  EXPECT_TRUE(early->poses.empty());
  auto snap = reader->snapshot(0.0186);
  ASSERT_TRUE(snap) << snap.error();
  ASSERT_TRUE(snap->controllerState && snap->simulationState && snap->observation && snap->frame);
  EXPECT_EQ(snap->controllerState->time, 0.018);
  EXPECT_EQ(snap->observation->time, 0.017);
  EXPECT_EQ(snap->frame->camera, "front");
  EXPECT_EQ(snap->command->time, 0.010);
  auto before = reader->snapshot(0.001);
  ASSERT_TRUE(before);
  EXPECT_FALSE(before->command || before->controllerState || before->frame);

  // Only the kinds asked for are read: the controller states as in the full read, nothing else.
  auto states = reader->samples(-RecordingReader::kAll, RecordingReader::kAll, kControllerStates);
  ASSERT_TRUE(states) << states.error();
  ASSERT_EQ(states->controllerStates.size(), all->controllerStates.size());
  for (std::size_t i = 0; i < states->controllerStates.size(); ++i) {
    EXPECT_EQ(states->controllerStates[i].time, all->controllerStates[i].time);
    EXPECT_EQ(states->controllerStates[i].tipError, all->controllerStates[i].tipError);
  }
  EXPECT_TRUE(states->commands.empty() && states->poses.empty() && states->observations.empty() &&
              states->simulationStates.empty() && states->events.empty() && states->frames.empty());
  auto framesAndEvents = reader->samples(-RecordingReader::kAll, RecordingReader::kAll, kFrames | kEvents);
  ASSERT_TRUE(framesAndEvents);
  EXPECT_EQ(framesAndEvents->frames.size(), 2u);
  EXPECT_EQ(framesAndEvents->events.size(), 3u);
  EXPECT_TRUE(framesAndEvents->controllerStates.empty());

  auto summary = reader->summary();
  ASSERT_TRUE(summary) << summary.error();
  EXPECT_EQ(summary->commands, 2u);
  EXPECT_EQ(summary->frames, 2u);
  EXPECT_EQ(summary->observations, 2u);
  EXPECT_EQ(summary->events, 3u);
  EXPECT_EQ(summary->duration, 0.020);
  ASSERT_TRUE(summary->finalError);
  EXPECT_EQ(*summary->finalError, bare.tipError);
  EXPECT_EQ(summary->status, "stopped");

  auto files = reader->exportCsv((dir / "csv").string());
  ASSERT_TRUE(files) << files.error();
  EXPECT_EQ(files->size(), 7u);
  std::ifstream csv(dir / "csv" / "robot_commands.csv");
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  EXPECT_EQ(header.rfind("t_s,command,x_mm,y_mm,z_mm", 0), 0u);
  EXPECT_EQ(row.rfind("0.01,3,10,20,30,", 0), 0u) << row;  // metres written as millimetres
}

TEST(Recording, SamplesFromSeveralThreadsKeepEachThreadsOrder) {
  test::TempDir dir("recording_threads");
  const std::string path = (dir / "threads.nsrec").string();
  auto writer = RecordingWriter::create(path, {});
  ASSERT_TRUE(writer) << writer.error();
  constexpr int kThreads = 4, kEach = 500;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kEach; ++i)
        (*writer)->add(RobotCommandSample{(*writer)->now(), t * kEach + i, std::nullopt, {}});
    });
  }
  for (auto& t : threads) t.join();
  ASSERT_TRUE((*writer)->close());
  auto reader = RecordingReader::open(path);
  ASSERT_TRUE(reader) << reader.error();
  auto all = reader->samples();
  ASSERT_TRUE(all);
  ASSERT_EQ(all->commands.size(), static_cast<std::size_t>(kThreads * kEach));
  std::vector<int> last(kThreads, -1);
  for (const auto& c : all->commands) {
    const int t = c.command / kEach;
    EXPECT_GT(c.command, last[t]);
    last[t] = c.command;
    EXPECT_GE(c.time, 0.0);
  }
  EXPECT_EQ(sqliteText(path, "PRAGMA journal_mode"), "wal");
}

TEST(Recording, ExistingFileIsNotOverwrittenUnlessAsked) {
  test::TempDir dir("recording_exists");
  const std::string path = (dir / "a.nsrec").string();
  { std::ofstream(path) << "keep me"; }
  auto writer = RecordingWriter::create(path, {});
  ASSERT_FALSE(writer);
  EXPECT_NE(writer.error().find(path), std::string::npos);
  EXPECT_NE(writer.error().find("already exists"), std::string::npos);
  RecordingWriterOptions options;
  options.overwrite = true;
  auto again = RecordingWriter::create(path, {}, options);
  ASSERT_TRUE(again) << again.error();
  ASSERT_TRUE((*again)->close());
  EXPECT_TRUE(RecordingReader::open(path));
}

// A small real run: the paper's closed loop (controller and independent plant) for a few commands,
// each command recorded from the engine's report; the summary must be that report's.
TEST(Recording, ClosedLoopRunSummarisesToItsReport) {
  engine::Scenario scenario = engine::paperScenario();
  scenario.maxCommands = 20;
  auto run = engine::runClosedLoop(scenario);
  ASSERT_TRUE(run) << run.error();
  const engine::ClosedLoopReport& report = *run;
  ASSERT_FALSE(report.samples.empty());

  test::TempDir dir("recording_closed_loop");
  const std::string path = (dir / "run.nsrec").string();
  const double period = engine::InverseControllerSettings{}.period;
  {
    auto writer = RecordingWriter::create(path, {R"({"name":"paper","max_commands":20})", "{}", "", "", 0});
    ASSERT_TRUE(writer) << writer.error();
    for (const auto& s : report.samples) {
      const double t = (s.command + 1) * period;
      (*writer)->add(RobotCommandSample{t, s.command, std::nullopt, s.command6});
      ControllerStateSample state;
      state.time = t;
      state.command = s.command;
      state.status = s.status;
      state.delta = s.command6;
      state.tipError = s.tipError;
      state.depth = s.depth;
      (*writer)->add(state);
    }
    (*writer)->add(EventSample{report.samples.size() * period, "status", report.status});
    ASSERT_TRUE((*writer)->close());
  }
  auto reader = RecordingReader::open(path);
  ASSERT_TRUE(reader) << reader.error();
  auto summary = reader->summary();
  ASSERT_TRUE(summary) << summary.error();
  EXPECT_EQ(summary->commands, report.samples.size());
  EXPECT_EQ(static_cast<int>(summary->commands), report.commands);
  ASSERT_TRUE(summary->finalError && summary->finalDepth);
  EXPECT_EQ(*summary->finalError, report.samples.back().tipError);
  EXPECT_EQ(*summary->finalDepth, report.samples.back().depth);
  EXPECT_NEAR(*summary->finalDepth, report.finalDepth, 1e-12);
  EXPECT_EQ(summary->status, report.status);
  EXPECT_NEAR(summary->duration, report.samples.back().command * period + period, 1e-12);
  auto all = reader->samples();
  ASSERT_TRUE(all);
  double maxError = 0;
  for (const auto& s : all->controllerStates) {
    if (s.depth > 0) maxError = std::max(maxError, s.tipError);
  }
  EXPECT_LE(maxError, std::max(report.maxError, report.samples.front().tipError) + 1e-15);
}

TEST(Recording, CloseAndFlushFromSeveralThreadsAtOnce) {
  test::TempDir dir("recording_close");
  const std::string path = (dir / "close.nsrec").string();
  auto writer = RecordingWriter::create(path, {});
  ASSERT_TRUE(writer) << writer.error();
  auto& w = **writer;
  for (int i = 0; i < 200; ++i) w.add(EventSample{i * 1e-3, "note", "n"});
  std::vector<std::thread> threads;
  std::vector<int> ok(4, 0);
  for (int t = 0; t < 4; ++t)
    threads.emplace_back(
        [&, t] { ok[static_cast<std::size_t>(t)] = t % 2 ? bool(w.close()) : bool(w.flush()); });
  for (auto& t : threads) t.join();
  EXPECT_EQ(ok, std::vector<int>(4, 1));
  EXPECT_EQ(w.dropped(), 0u);
  EXPECT_EQ(sqliteText(path, "SELECT count(*) FROM events"), "200");
}

}  // namespace
}  // namespace needlesteer::io
