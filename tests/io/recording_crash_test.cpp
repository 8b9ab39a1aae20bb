// Crashed and damaged recordings: a writer killed with SIGKILL leaves a consistent file holding a gap-free
// prefix of what it was given, a stale WAL is not replayed, and bad files give errors naming them.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <thread>

#include "needlesteer/io/recording/recording_reader.hpp"
#include "needlesteer/io/recording/recording_writer.hpp"
#include "recording_test_support.hpp"
#include "temp_dir.hpp"

namespace needlesteer::io {
namespace {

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

}  // namespace
}  // namespace needlesteer::io
