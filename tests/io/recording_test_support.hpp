#pragma once
// Shared by the recording tests (recording_*test.cpp): a gradient camera frame and a raw SQLite query.
// In needlesteer::io, like the tests, so that their code calls these unqualified.
#include <sqlite3.h>

#include <cstdint>
#include <string>

#include "needlesteer/io/camera/camera_frame.hpp"

namespace needlesteer::io {

inline CameraFrame gradientFrame(int w, int h) {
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
inline std::string sqliteText(const std::string& path, const std::string& sql) {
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

}  // namespace needlesteer::io
