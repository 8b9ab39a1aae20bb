#pragma once
// The checks a recording passes before it is read (RecordingReader::open; docs/recording-format.md,
// "Checked on open"): a damaged or altered file is refused with what is wrong, never replayed.
#include <sqlite3.h>

#include <string>

#include "needlesteer/engine/result.hpp"

namespace needlesteer::io::detail {

// Version 1 files: SQLite's integrity check; the tables of kRecordingSchemaSql with their columns as declared
// (so seq is each table's primary key and cannot repeat); every value of the type its column declares
// (text in a BLOB column, a BLOB in a REAL one are refused), every REAL finite and every t in
// [0, kMaxRecordingTime]. `name` starts each message.
engine::Status checkRecording(sqlite3* db, const std::string& name);

inline constexpr double kMaxRecordingTime = 1e7;  // s: 115 days, far beyond any session

}  // namespace needlesteer::io::detail
