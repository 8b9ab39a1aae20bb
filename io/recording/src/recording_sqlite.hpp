#pragma once
// The SQL schema of recordings (docs/recording-format.md) and the small SQLite helpers the writer and
// the reader share.
#include <sqlite3.h>

#include <Eigen/Core>
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace needlesteer::io::detail {

inline constexpr int kRecordingSchemaVersion = 1;
inline constexpr const char* kRecordingFormat = "needlesteer-recording";

// Version 1. seq numbers each table's rows from 0 in the order the samples were added; t is seconds
// since the start (session.started_unix_ns) on the monotonic clock. Lengths in m, angles in rad.
inline constexpr const char* kRecordingSchemaSql = R"sql(
CREATE TABLE schema_info (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE session (id INTEGER PRIMARY KEY CHECK (id = 1), started_utc TEXT NOT NULL,
  started_unix_ns INTEGER NOT NULL, clock TEXT NOT NULL, scenario_json TEXT NOT NULL,
  parameters_json TEXT NOT NULL, software_json TEXT NOT NULL);
CREATE TABLE robot_commands (seq INTEGER PRIMARY KEY, t REAL NOT NULL, command INTEGER NOT NULL,
  x REAL, y REAL, z REAL, qw REAL, qx REAL, qy REAL, qz REAL, dx REAL NOT NULL, dy REAL NOT NULL, dz REAL NOT NULL, rx REAL NOT NULL, ry REAL NOT NULL,
  rz REAL NOT NULL);
CREATE TABLE robot_poses (seq INTEGER PRIMARY KEY, t REAL NOT NULL, source TEXT NOT NULL,
  x REAL NOT NULL, y REAL NOT NULL, z REAL NOT NULL, qw REAL NOT NULL, qx REAL NOT NULL, qy REAL NOT NULL,
  qz REAL NOT NULL);
CREATE TABLE observations (seq INTEGER PRIMARY KEY, t REAL NOT NULL, markers INTEGER NOT NULL);
CREATE TABLE observation_markers (seq INTEGER NOT NULL REFERENCES observations (seq), marker INTEGER NOT NULL,
  x REAL NOT NULL, y REAL NOT NULL, z REAL NOT NULL, PRIMARY KEY (seq, marker));
CREATE TABLE controller_states (seq INTEGER PRIMARY KEY, t REAL NOT NULL, command INTEGER NOT NULL,
  status TEXT NOT NULL, c REAL NOT NULL, e BLOB, j BLOB, dx REAL NOT NULL, dy REAL NOT NULL, dz REAL NOT NULL,
  rx REAL NOT NULL, ry REAL NOT NULL, rz REAL NOT NULL, tip_error REAL NOT NULL, depth REAL NOT NULL);
CREATE TABLE simulation_states (seq INTEGER PRIMARY KEY, t REAL NOT NULL, command INTEGER NOT NULL,
  encoding TEXT NOT NULL, needle_nodes INTEGER NOT NULL, needle BLOB, tissue_nodes INTEGER NOT NULL, tissue BLOB);
CREATE TABLE events (seq INTEGER PRIMARY KEY, t REAL NOT NULL, kind TEXT NOT NULL, message TEXT NOT NULL);
CREATE TABLE video_frames (seq INTEGER PRIMARY KEY, t REAL NOT NULL, camera TEXT NOT NULL,
  frame_index INTEGER NOT NULL, width INTEGER NOT NULL, height INTEGER NOT NULL, jpeg BLOB, video_path TEXT);
CREATE INDEX robot_commands_t ON robot_commands (t);
CREATE INDEX robot_poses_t ON robot_poses (t);
CREATE INDEX observations_t ON observations (t);
CREATE INDEX controller_states_t ON controller_states (t);
CREATE INDEX simulation_states_t ON simulation_states (t);
CREATE INDEX events_t ON events (t);
CREATE INDEX video_frames_t ON video_frames (t);
)sql";

// Arrays of doubles are stored as little-endian IEEE 754 float64 ("f64le"), in the order given.
static_assert(std::endian::native == std::endian::little, "recording BLOBs are written in native order");

inline std::vector<std::uint8_t> toBlob(const double* data, std::size_t n) {
  std::vector<std::uint8_t> out(n * sizeof(double));
  if (n) std::memcpy(out.data(), data, out.size());
  return out;
}

// false when the BLOB does not hold exactly n doubles.
inline bool fromBlob(const void* blob, int bytes, double* out, std::size_t n) {
  if (bytes < 0 || static_cast<std::size_t>(bytes) != n * sizeof(double)) return false;
  if (n) std::memcpy(out, blob, static_cast<std::size_t>(bytes));
  return true;
}

// A prepared statement, finalized at the end of its scope.
class Statement {
 public:
  Statement() = default;
  Statement(sqlite3* db, const char* sql) { rc_ = sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr); }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  Statement(Statement&& o) noexcept : stmt_(o.stmt_), rc_(o.rc_) { o.stmt_ = nullptr; }
  Statement& operator=(Statement&& o) noexcept {
    std::swap(stmt_, o.stmt_);
    std::swap(rc_, o.rc_);
    return *this;
  }
  bool ok() const { return rc_ == SQLITE_OK && stmt_; }
  sqlite3_stmt* get() const { return stmt_; }
  void reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
  void bind(int i, double v) { sqlite3_bind_double(stmt_, i, v); }
  void bind(int i, std::int64_t v) { sqlite3_bind_int64(stmt_, i, v); }
  void bind(int i, int v) { sqlite3_bind_int(stmt_, i, v); }
  void bind(int i, const std::string& v) {
    sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  }
  void bindBlob(int i, const std::vector<std::uint8_t>& v) {
    sqlite3_bind_blob(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  }
  void bindNull(int i) { sqlite3_bind_null(stmt_, i); }
  int step() { return sqlite3_step(stmt_); }
  double real(int c) const { return sqlite3_column_double(stmt_, c); }
  std::int64_t integer(int c) const { return sqlite3_column_int64(stmt_, c); }
  std::string text(int c) const {
    const auto* p = sqlite3_column_text(stmt_, c);
    return p ? std::string(reinterpret_cast<const char*>(p),
                           static_cast<std::size_t>(sqlite3_column_bytes(stmt_, c)))
             : std::string();
  }
  bool isNull(int c) const { return sqlite3_column_type(stmt_, c) == SQLITE_NULL; }
  const void* blob(int c) const { return sqlite3_column_blob(stmt_, c); }
  int bytes(int c) const { return sqlite3_column_bytes(stmt_, c); }

 private:
  sqlite3_stmt* stmt_ = nullptr;
  int rc_ = SQLITE_ERROR;
};

}  // namespace needlesteer::io::detail
