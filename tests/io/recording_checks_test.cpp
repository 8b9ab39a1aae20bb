// Recordings checked on open (io/recording/src/recording_checks.cpp; issue 18): each damage below was read
// without a word before (replay exited 0), and is now refused with what is wrong.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <fstream>
#include <random>

#include "needlesteer/io/recording/recording_reader.hpp"
#include "needlesteer/io/recording/recording_writer.hpp"
#include "recording_test_support.hpp"
#include "temp_dir.hpp"

namespace needlesteer::io {
namespace {

// A recording from the writer: 2000 events (several pages of table and index) and one simulation state.
std::string writeRecording(const test::TempDir& dir, const std::string& name) {
  const std::string path = (dir / name).string();
  auto writer = RecordingWriter::create(path, {});
  EXPECT_TRUE(writer) << writer.error();
  for (int i = 0; i < 2000; ++i) (*writer)->add(EventSample{i * 1e-3, "note", std::string(100, 'a' + i % 26)});
  SimulationStateSample sim;
  sim.needleNodes = Eigen::Matrix3Xd::Random(3, 4);
  (*writer)->add(sim);
  EXPECT_TRUE((*writer)->close());
  return path;
}

void exec(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "") << ": " << sql;
  sqlite3_close(db);
}

void expectRefused(const std::string& path, const std::string& expected) {
  auto r = RecordingReader::open(path);
  ASSERT_FALSE(r) << "opened: " << path;
  EXPECT_NE(r.error().find(path), std::string::npos) << r.error();
  EXPECT_NE(r.error().find(expected), std::string::npos) << r.error();
}

TEST(RecordingChecks, TheWritersFileOpens) {
  test::TempDir dir("recording_checks_ok");
  const std::string path = writeRecording(dir, "ok.nsrec");
  auto r = RecordingReader::open(path);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(sqliteText(path, "PRAGMA integrity_check"), "ok");
}

TEST(RecordingChecks, AnIndexPageOfRandomBytesIsADamagedFile) {
  test::TempDir dir("recording_checks_index");
  const std::string path = writeRecording(dir, "index.nsrec");
  const long page = std::stol(sqliteText(path, "PRAGMA page_size"));
  const long root = std::stol(sqliteText(path, "SELECT rootpage FROM sqlite_master WHERE name = 'events_t'"));
  {
    std::mt19937 random(18);
    std::string junk(static_cast<std::size_t>(page), '\0');
    for (char& c : junk) c = static_cast<char>(random() & 0xff);
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp((root - 1) * page);
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  EXPECT_NE(sqliteText(path, "PRAGMA integrity_check"), "ok");  // SQLite's own verdict on the file
  expectRefused(path, "the file is damaged (integrity check");
}

TEST(RecordingChecks, TimesThatAreNotFiniteOrBeyondASessionAreRefused) {
  test::TempDir dir("recording_checks_t");
  for (const char* t : {"9e999", "-9e999", "1e300", "-0.5"}) {
    const std::string path = writeRecording(dir, std::string("t") + t + ".nsrec");
    exec(path, std::string("UPDATE events SET t = ") + t + " WHERE seq = 7");
    expectRefused(path, "table events: 1 rows with a value of the wrong type, not finite, or a time outside [0, 1e7] s, the first at seq 7");
  }
}

TEST(RecordingChecks, TextInABlobColumnIsRefused) {
  test::TempDir dir("recording_checks_blob");
  const std::string path = writeRecording(dir, "blob.nsrec");
  exec(path, "UPDATE simulation_states SET needle = 'not floats'");
  expectRefused(path, "table simulation_states: 1 rows with a value of the wrong type");
}

TEST(RecordingChecks, ASchemaVersionThatIsNotAnIntegerIsRefused) {
  test::TempDir dir("recording_checks_version");
  const std::string path = writeRecording(dir, "version.nsrec");
  exec(path, "UPDATE schema_info SET value = '1.5' WHERE key = 'schema_version'");
  expectRefused(path, "bad schema version '1.5'");
}

TEST(RecordingChecks, ATableWhoseSeqCanRepeatIsNotThisSchema) {
  test::TempDir dir("recording_checks_seq");
  const std::string path = writeRecording(dir, "seq.nsrec");
  exec(path,
       "CREATE TABLE e2 (seq INTEGER, t REAL NOT NULL, kind TEXT NOT NULL, message TEXT NOT NULL);"
       "INSERT INTO e2 SELECT * FROM events; INSERT INTO e2 SELECT * FROM events WHERE seq = 3;"
       "DROP TABLE events; ALTER TABLE e2 RENAME TO events;");
  EXPECT_EQ(sqliteText(path, "SELECT count(*) FROM events WHERE seq = 3"), "2");
  expectRefused(path, "not a recording of this schema (table 'events': column 'seq' declared INTEGER, expected 'seq' INTEGER PRIMARY KEY)");
}

}  // namespace
}  // namespace needlesteer::io
