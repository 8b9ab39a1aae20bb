// Recordings (docs/recording-format.md): every kind of sample comes back equal, a recording of a real
// closed-loop run summarises to that run's own report, a writer killed with SIGKILL leaves a
// consistent file holding a gap-free prefix of what it was given, and bad files give errors naming them.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "needlesteer/engine/closed_loop.hpp"
#include "needlesteer/io/recording_reader.hpp"
#include "needlesteer/io/recording_writer.hpp"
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

CameraFrame gradientFrame(int w, int h) {
  CameraFrame f(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      auto* p = f.pixel(x, y);
      p[0] = static_cast<std::uint8_t>(2 * x);
      p[1] = static_cast<std::uint8_t>(2 * y);
      p[2] = 128;
    }
  }
  return f;
}

// One raw SQLite query on a file, independent of RecordingReader.
std::string sqliteText(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  std::string out = "<error>";
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(db, 1000);
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr) == SQLITE_OK && sqlite3_step(s) == SQLITE_ROW) {
      const auto* t = sqlite3_column_text(s, 0);
      out = t ? reinterpret_cast<const char*>(t) : "NULL";
    }
    sqlite3_finalize(s);
  }
  sqlite3_close(db);
  return out;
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

// The child of the SIGKILL test (run only by it, through --gtest_also_run_disabled_tests): records a
// command and a controller state per counter value until it is killed (or 60 s pass, so that it never
// outlives a parent that failed to kill it).
TEST(RecordingKill, DISABLED_ChildRecordsUntilKilled) {
  const char* path = std::getenv("NEEDLESTEER_RECORDING_CHILD_PATH");
  if (!path) GTEST_SKIP() << "run by RecordingKill.SigkillLeavesEveryCommittedSample";
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  auto writer = RecordingWriter::create(path, {});
  ASSERT_TRUE(writer) << writer.error();
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  for (int i = 0; std::chrono::steady_clock::now() < end; ++i) {
    (*writer)->add(RobotCommandSample{(*writer)->now(), i, std::nullopt, engine::Vec6::Constant(i)});
    ControllerStateSample state;
    state.time = (*writer)->now();
    state.command = i;
    (*writer)->add(state);
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

TEST(RecordingKill, SigkillLeavesEveryCommittedSample) {
  test::TempDir dir("recording_sigkill");
  const std::string path = (dir / "killed.nsrec").string();
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    setenv("NEEDLESTEER_RECORDING_CHILD_PATH", path.c_str(), 1);
    execl("/proc/self/exe", "recording_child",
          "--gtest_filter=RecordingKill.DISABLED_ChildRecordsUntilKilled", "--gtest_also_run_disabled_tests",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait (bounded) until the child has committed at least kRows commands, as a reader sees them.
  constexpr long kRows = 300;
  long seen = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < deadline) {
    // Read only once the child's file is in WAL mode (its -wal file exists): a reader that holds the
    // database while the writer switches to WAL makes that switch fail.
    const std::string n = std::filesystem::exists(path + "-wal") ? sqliteText(path, "SELECT count(*) FROM robot_commands") : "<error>";
    if (n != "<error>") seen = std::stol(n);
    if (seen >= kRows) break;
    int status = 0;
    if (waitpid(child, &status, WNOHANG) == child)
      FAIL() << "the recording child ended by itself, status " << status;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_GE(seen, kRows) << "the child did not commit " << kRows << " commands within 30 s";
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "status " << status;

  EXPECT_EQ(sqliteText(path, "PRAGMA integrity_check"), "ok");
  const long rows = std::stol(sqliteText(path, "SELECT count(*) FROM robot_commands"));
  std::cout << "killed after " << rows << " committed commands (a reader had seen " << seen << ")\n";
  EXPECT_GE(rows, seen);  // everything a reader saw committed is still there
  // Gap-free from 0: seq 0 … rows − 1, each holding its own counter value.
  EXPECT_EQ(sqliteText(path, "SELECT min(seq) FROM robot_commands"), "0");
  EXPECT_EQ(sqliteText(path, "SELECT max(seq) FROM robot_commands"), std::to_string(rows - 1));
  EXPECT_EQ(
      sqliteText(path, "SELECT count(*) FROM robot_commands WHERE command != seq OR dx != seq OR rz != seq"),
      "0");
  // Commands and states were added alternately and commits take a prefix of that order.
  const long states = std::stol(sqliteText(path, "SELECT count(*) FROM controller_states"));
  EXPECT_TRUE(states == rows || states == rows - 1) << states << " states for " << rows << " commands";
  EXPECT_EQ(sqliteText(path, "SELECT count(*) FROM controller_states WHERE command != seq"), "0");

  auto reader = RecordingReader::open(path);
  ASSERT_TRUE(reader) << reader.error();
  auto summary = reader->summary();
  ASSERT_TRUE(summary) << summary.error();
  EXPECT_EQ(static_cast<long>(summary->commands), rows);
  auto all = reader->samples();
  ASSERT_TRUE(all) << all.error();
  for (std::size_t i = 1; i < all->commands.size(); ++i)
    EXPECT_LE(all->commands[i - 1].time, all->commands[i].time);
}

TEST(Recording, BadFilesGiveErrorsNamingThem) {
  test::TempDir dir("recording_bad");
  auto expectError = [](const std::string& path, const std::string& why) {
    auto r = RecordingReader::open(path);
    ASSERT_FALSE(r) << path;
    EXPECT_NE(r.error().find(path), std::string::npos) << r.error();
    EXPECT_NE(r.error().find(why), std::string::npos) << r.error();
  };
  expectError((dir / "missing.nsrec").string(), "no such file");
  const std::string text = (dir / "notes.nsrec").string();
  { std::ofstream(text) << std::string(5000, 'x'); }
  expectError(text, "not an SQLite file");
  const std::string empty = (dir / "empty.nsrec").string();
  { std::ofstream{empty}; }
  expectError(empty, "the file is empty");
  // A valid SQLite file that another program wrote, without the recording tables.
  const std::string other = (dir / "other.sqlite").string();
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(other.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(
      sqlite3_exec(db, "CREATE TABLE t (a INTEGER); INSERT INTO t VALUES (1);", nullptr, nullptr, nullptr),
      SQLITE_OK);
  sqlite3_close(db);
  expectError(other, "not a NeedleSteer recording");
  // A real recording whose pages after the first were overwritten.
  const std::string damaged = (dir / "damaged.nsrec").string();
  {
    auto writer = RecordingWriter::create(damaged, {});
    ASSERT_TRUE(writer);
    for (int i = 0; i < 2000; ++i)
      (*writer)->add(EventSample{i * 1e-3, "note", std::string(100, 'a' + i % 26)});
    ASSERT_TRUE((*writer)->close());
  }
  {
    std::fstream f(damaged, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(4096);
    const std::string junk(64 * 1024, '\x5a');
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  auto r = RecordingReader::open(damaged);
  std::string message = r ? std::string() : r.error();
  if (r) {
    auto s = r->summary();
    if (s) {
      auto all = r->samples();
      message = all ? std::string() : all.error();
    } else {
      message = s.error();
    }
  }
  ASSERT_FALSE(message.empty()) << "a damaged recording read without an error";
  EXPECT_NE(message.find(damaged), std::string::npos) << message;
}

// Random pixels: JPEG cannot compress them much, so each frame is large.
CameraFrame noiseFrame(int w, int h, unsigned seed) {
  CameraFrame f(w, h);
  for (auto& b : f.bgr) {
    seed = seed * 1664525u + 1013904223u;  // LCG (Numerical Recipes)
    b = static_cast<std::uint8_t>(seed >> 24);
  }
  return f;
}

std::size_t droppedEventSum(const RecordingSamples& all) {
  std::size_t sum = 0;
  for (const auto& e : all.events)
    if (e.kind == "dropped") sum += static_cast<std::size_t>(std::stoul(e.message));
  return sum;
}

TEST(Recording, FullQueueDropsVideoFramesAndCountsThem) {
  test::TempDir dir("recording_cap");
  const std::string path = (dir / "cap.nsrec").string();
  const CameraFrame big = noiseFrame(320, 320, 1);
  RecordingWriterOptions options;
  options.maxQueueBytes = 64 * 1024;
  // The premise, from OpenCV: one such frame as JPEG is over the cap, so none can ever be queued.
  ASSERT_GT(encodeJpeg(big).size(), options.maxQueueBytes);
  SimulationStateSample huge;  // 3 x 3000 doubles = 72 KB, also over the cap
  huge.needleNodes = Eigen::Matrix3Xd::Random(3, 3000);
  std::size_t dropped = 0;
  {
    auto writer = RecordingWriter::create(path, {}, options);
    ASSERT_TRUE(writer) << writer.error();
    auto& w = **writer;
    for (int i = 0; i < 40; ++i) {
      w.add(EventSample{i * 1e-3, "note", std::to_string(i)});
      w.add(VideoFrameSample{i * 1e-3, "top", i, big, ""});
    }
    w.add(huge);
    ASSERT_TRUE(w.close()) << w.status().error();
    dropped = w.dropped();
  }
  EXPECT_EQ(dropped, 41u);
  auto reader = RecordingReader::open(path);
  ASSERT_TRUE(reader) << reader.error();
  auto all = reader->samples();
  ASSERT_TRUE(all) << all.error();
  EXPECT_TRUE(all->frames.empty());
  EXPECT_TRUE(all->simulationStates.empty());
  std::vector<std::string> notes;
  for (const auto& e : all->events) {
    if (e.kind == "note") notes.push_back(e.message);
    if (e.kind == "dropped") {
      EXPECT_NE(e.message.find("queue was full"), std::string::npos) << e.message;
    }
  }
  ASSERT_EQ(notes.size(), 40u);
  for (int i = 0; i < 40; ++i) EXPECT_EQ(notes[static_cast<std::size_t>(i)], std::to_string(i));
  EXPECT_EQ(droppedEventSum(*all), 41u);
  auto summary = reader->summary();
  ASSERT_TRUE(summary) << summary.error();
  EXPECT_EQ(summary->dropped, 41u);
}

// A sample dropped while the writer thread writes a batch (its lock released), then the close: the
// last "dropped" event must still be written. Each run queues 3000 events, waits until the writer has
// taken them (commits every millisecond), drops a sample over the cap while they are written, closes.
TEST(Recording, ADropDuringTheLastWriteIsReportedWhenClosing) {
  test::TempDir dir("recording_drop_close");
  RecordingWriterOptions options;
  options.maxQueueBytes = 4 << 20;  // 3000 events fit (about 0.4 KB each)
  options.commitInterval = std::chrono::milliseconds(1);
  SimulationStateSample huge;  // 3 x 200000 doubles = 4.8 MB, over the cap
  huge.needleNodes = Eigen::Matrix3Xd::Random(3, 200000);
  for (int run = 0; run < 10; ++run) {
    const std::string path = (dir / ("run" + std::to_string(run) + ".nsrec")).string();
    std::size_t dropped = 0;
    {
      auto writer = RecordingWriter::create(path, {}, options);
      ASSERT_TRUE(writer) << writer.error();
      auto& w = **writer;
      for (int i = 0; i < 3000; ++i) w.add(EventSample{i * 1e-3, "note", "n"});
      std::this_thread::sleep_for(std::chrono::milliseconds(3));
      w.add(huge);
      ASSERT_TRUE(w.close()) << w.status().error();
      dropped = w.dropped();
    }
    ASSERT_EQ(dropped, 1u);
    auto reader = RecordingReader::open(path);
    ASSERT_TRUE(reader) << reader.error();
    auto all = reader->samples();
    ASSERT_TRUE(all) << all.error();
    ASSERT_EQ(all->events.size(), 3001u) << "run " << run;
    ASSERT_EQ(droppedEventSum(*all), 1u) << "run " << run;
  }
}

TEST(Recording, FullQueueMakesRoomByDroppingQueuedFrames) {
  test::TempDir dir("recording_evict");
  const std::string path = (dir / "evict.nsrec").string();
  RecordingWriterOptions options;
  options.maxQueueBytes = 1 << 20;
  options.commitInterval = std::chrono::milliseconds(100);
  std::vector<CameraFrame> frames;
  std::size_t frameBytes = 0;
  for (unsigned i = 0; i < 10; ++i) {
    frames.push_back(noiseFrame(160, 120, i + 1));
    frameBytes += encodeJpeg(frames.back()).size();
  }
  SimulationStateSample sim;  // 3 x 40000 doubles = 960 KB: alone under the cap, with the frames over it
  sim.needleNodes = Eigen::Matrix3Xd::Random(3, 40000);
  ASSERT_LT(frameBytes, options.maxQueueBytes);
  ASSERT_GT(frameBytes + 960000u, options.maxQueueBytes);
  std::size_t dropped = 0;
  {
    auto writer = RecordingWriter::create(path, {}, options);
    ASSERT_TRUE(writer) << writer.error();
    for (int i = 0; i < 10; ++i)
      (*writer)->add(VideoFrameSample{i * 1e-3, "top", i, frames[static_cast<std::size_t>(i)], ""});
    (*writer)->add(sim);
    ASSERT_TRUE((*writer)->close()) << (*writer)->status().error();
    dropped = (*writer)->dropped();
  }
  // Whether the writer had taken the frames yet or not, the simulation state is kept: queued frames,
  // never it, make room. Every frame is either in the file or counted.
  auto reader = RecordingReader::open(path);
  ASSERT_TRUE(reader) << reader.error();
  auto all = reader->samples();
  ASSERT_TRUE(all) << all.error();
  ASSERT_EQ(all->simulationStates.size(), 1u);
  EXPECT_EQ(all->simulationStates[0].needleNodes, sim.needleNodes);
  EXPECT_EQ(all->frames.size() + dropped, 10u);
  EXPECT_EQ(droppedEventSum(*all), dropped);
  for (std::size_t i = 1; i < all->frames.size(); ++i)
    EXPECT_LT(all->frames[i - 1].frameIndex, all->frames[i].frameIndex);
  std::cout << "[          ] " << dropped << " of 10 queued frames dropped to make room\n";
}

TEST(Recording, BlockedDatabaseGivesAnErrorAndCountsTheRolledBackBatch) {
  test::TempDir dir("recording_blocked");
  const std::string path = (dir / "blocked.nsrec").string();
  auto writer = RecordingWriter::create(path, {});
  ASSERT_TRUE(writer) << writer.error();
  auto& w = **writer;
  // Another connection holds the write lock: the writer's inserts fail (SQLITE_BUSY after its timeout).
  sqlite3* blocker = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &blocker), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(blocker, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr), SQLITE_OK);
  for (int i = 0; i < 10; ++i) w.add(EventSample{i * 1e-3, "note", "n"});
  const auto flushed = w.flush();
  EXPECT_FALSE(flushed);
  if (!flushed) {
    EXPECT_NE(flushed.error().find(path), std::string::npos) << flushed.error();
  }
  EXPECT_EQ(w.dropped(), 10u);  // the rolled-back batch
  w.add(EventSample{0.02, "note", "after the error"});
  EXPECT_EQ(w.dropped(), 11u);
  sqlite3_exec(blocker, "ROLLBACK", nullptr, nullptr, nullptr);
  sqlite3_close(blocker);
  EXPECT_FALSE(w.close());
  EXPECT_EQ(sqliteText(path, "SELECT count(*) FROM events"), "0");
}

TEST(Recording, FramesThatCannotBeEncodedAreDroppedWithTheirReason) {
  test::TempDir dir("recording_badframe");
  const std::string path = (dir / "badframe.nsrec").string();
  CameraFrame mismatched;  // says 10 x 10 but has no pixels
  mismatched.width = 10;
  mismatched.height = 10;
  const CameraFrame tooWide(70000, 1);  // over JPEG's 65535 pixels a side (ITU-T T.81); OpenCV throws
  {
    auto writer = RecordingWriter::create(path, {});
    ASSERT_TRUE(writer) << writer.error();
    auto& w = **writer;
    w.add(VideoFrameSample{0.001, "top", 5, mismatched, ""});
    w.add(VideoFrameSample{0.002, "wide", 7, tooWide, ""});
    w.add(VideoFrameSample{0.003, "top", 8, gradientFrame(32, 24), ""});
    ASSERT_TRUE(w.close()) << w.status().error();
    EXPECT_EQ(w.dropped(), 2u);
  }
  auto reader = RecordingReader::open(path);
  ASSERT_TRUE(reader) << reader.error();
  auto all = reader->samples();
  ASSERT_TRUE(all) << all.error();
  ASSERT_EQ(all->frames.size(), 1u);
  EXPECT_EQ(all->frames[0].frameIndex, 8);
  std::string messages;
  for (const auto& e : all->events)
    if (e.kind == "dropped") messages += e.message + "\n";
  EXPECT_EQ(droppedEventSum(*all), 2u);
  EXPECT_NE(messages.find("frame 5 of camera 'top': 0 bytes of pixels for 10 x 10"), std::string::npos)
      << messages;
  EXPECT_NE(messages.find("frame 7 of camera 'wide'"), std::string::npos) << messages;
  std::cout << "[          ] " << messages;
}

TEST(Recording, StaleWalBesideAMissingFileIsNotReplayed) {
  test::TempDir dir("recording_stale");
  const std::string first = (dir / "first.nsrec").string();
  const std::string second = (dir / "second.nsrec").string();
  auto writer = RecordingWriter::create(first, {});
  ASSERT_TRUE(writer) << writer.error();
  for (int i = 0; i < 50; ++i) (*writer)->add(EventSample{i * 1e-3, "note", "stale"});
  ASSERT_TRUE((*writer)->flush());
  // A crashed recording's WAL and SHM, left beside a file name that no longer has its main file.
  std::filesystem::copy_file(first + "-wal", second + "-wal");
  std::filesystem::copy_file(first + "-shm", second + "-shm");
  ASSERT_TRUE((*writer)->close());
  {
    auto fresh = RecordingWriter::create(second, {});
    ASSERT_TRUE(fresh) << fresh.error();
    (*fresh)->add(EventSample{0.5, "note", "fresh"});
    ASSERT_TRUE((*fresh)->close());
  }
  EXPECT_EQ(sqliteText(second, "SELECT count(*) FROM events"), "1");
  EXPECT_EQ(sqliteText(second, "SELECT message FROM events"), "fresh");
  EXPECT_EQ(sqliteText(second, "PRAGMA integrity_check"), "ok");
}

TEST(Recording, NodeCountsThatDoNotMatchTheirBlobAreADamagedFile) {
  test::TempDir dir("recording_nodes");
  const std::string path = (dir / "nodes.nsrec").string();
  {
    auto writer = RecordingWriter::create(path, {});
    ASSERT_TRUE(writer) << writer.error();
    SimulationStateSample sim;
    sim.needleNodes = Eigen::Matrix3Xd::Random(3, 4);
    (*writer)->add(sim);
    ASSERT_TRUE((*writer)->close());
  }
  for (const char* count : {"4000000000000", "-1", "5"}) {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
    const std::string sql = std::string("UPDATE simulation_states SET needle_nodes = ") + count;
    ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
    auto reader = RecordingReader::open(path);
    ASSERT_TRUE(reader) << reader.error();
    auto all = reader->samples();
    ASSERT_FALSE(all) << count;
    EXPECT_NE(all.error().find(path), std::string::npos) << all.error();
    std::string expected = "damaged file: ";
    expected += count;
    expected += " needle nodes but 96 bytes";
    EXPECT_NE(all.error().find(expected), std::string::npos) << all.error();
  }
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
