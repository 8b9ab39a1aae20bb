#include "recording_checks.hpp"

#include <algorithm>
#include <map>
#include <vector>

#include "recording_sqlite.hpp"

namespace needlesteer::io::detail {

namespace {

struct Column {
  std::string name, type;
  bool notNull = false;
  int pk = 0;
  bool operator==(const Column&) const = default;
};

// The columns of `table` as SQLite reads its declaration (name, declared type, NOT NULL, primary key).
std::vector<Column> columnsOf(sqlite3* db, const std::string& table) {
  std::vector<Column> out;
  Statement info(db, ("PRAGMA table_info(" + table + ")").c_str());
  if (!info.ok()) return out;
  while (info.step() == SQLITE_ROW)
    out.push_back({info.text(1), info.text(2), info.integer(3) != 0, static_cast<int>(info.integer(5))});
  return out;
}

// The tables of kRecordingSchemaSql and their columns, read from an in-memory database made with it.
std::map<std::string, std::vector<Column>> expectedTables() {
  std::map<std::string, std::vector<Column>> out;
  sqlite3* mem = nullptr;
  if (sqlite3_open(":memory:", &mem) == SQLITE_OK && sqlite3_exec(mem, kRecordingSchemaSql, nullptr, nullptr, nullptr) == SQLITE_OK) {
    std::vector<std::string> tables;
    {
      Statement s(mem, "SELECT name FROM sqlite_master WHERE type = 'table'");
      while (s.ok() && s.step() == SQLITE_ROW) tables.push_back(s.text(0));
    }
    for (const std::string& t : tables) out[t] = columnsOf(mem, t);
  }
  sqlite3_close(mem);
  return out;
}

std::string oneText(sqlite3* db, const std::string& sql, bool& ok) {
  Statement s(db, sql.c_str());
  ok = s.ok() && s.step() == SQLITE_ROW;
  return ok ? s.text(0) : std::string();
}



}  // namespace

engine::Status checkRecording(sqlite3* db, const std::string& name) {
  const auto damaged = [&](const std::string& why) {
    return engine::makeError("cannot open " + name + ": the file is damaged (" + why + ")");
  };
  bool ok = false;
  const std::string integrity = oneText(db, "PRAGMA integrity_check(1)", ok);
  if (!ok) return damaged(std::string("integrity check failed: ") + sqlite3_errmsg(db));
  if (integrity != "ok") return damaged("integrity check: " + integrity);

  // The tables, column by column (indexes are the writer's business: a file without them reads the same;
  // extra tables are ignored). A seq that is not its table's primary key could repeat.
  const std::map<std::string, std::vector<Column>> expected = expectedTables();
  if (expected.empty()) return engine::makeError("cannot open " + name + ": the recording schema cannot be built");
  for (const auto& [table, columns] : expected) {
    const std::vector<Column> found = columnsOf(db, table);
    if (found.empty())
      return engine::makeError("cannot open " + name + ": not a recording of this schema (no table '" + table + "')");
    if (found != columns) {
      std::string diff;
      for (std::size_t i = 0; i < std::max(found.size(), columns.size()) && diff.empty(); ++i) {
        if (i >= found.size()) diff = "column '" + columns[i].name + "' missing";
        else if (i >= columns.size()) diff = "extra column '" + found[i].name + "'";
        else if (!(found[i] == columns[i]))
          diff = "column '" + found[i].name + "' declared " + found[i].type + (found[i].notNull ? " NOT NULL" : "") +
                 (found[i].pk ? " PRIMARY KEY" : "") + ", expected '" + columns[i].name + "' " + columns[i].type +
                 (columns[i].notNull ? " NOT NULL" : "") + (columns[i].pk ? " PRIMARY KEY" : "");
      }
      return engine::makeError("cannot open " + name + ": not a recording of this schema (table '" + table + "': " + diff + ")");
    }
  }

  // Every value of its column's declared type; REALs finite; t within the session's range.
  for (const auto& [table, columns] : expected) {
    std::string condition;
    for (const Column& c : columns) {
      std::string allowed;
      if (c.type == "REAL") allowed = "(typeof(" + c.name + ") IN ('real', 'integer') AND abs(" + c.name +
                                      ") <= 1.7976931348623157e308)";
      else if (c.type == "INTEGER") allowed = "typeof(" + c.name + ") = 'integer'";
      else if (c.type == "TEXT") allowed = "typeof(" + c.name + ") = 'text'";
      else if (c.type == "BLOB") allowed = "typeof(" + c.name + ") = 'blob'";
      else continue;
      if (c.name == "t") allowed += " AND t >= 0 AND t <= " + std::to_string(kMaxRecordingTime);
      if (!c.notNull && c.name != "seq") allowed = "(" + c.name + " IS NULL OR " + allowed + ")";
      condition += (condition.empty() ? "" : " AND ") + allowed;
    }
    if (condition.empty()) continue;
    Statement bad(db, ("SELECT count(*) FROM " + table + " WHERE NOT (" + condition + ")").c_str());
    if (!bad.ok() || bad.step() != SQLITE_ROW) return damaged(sqlite3_errmsg(db));
    if (const auto n = bad.integer(0); n > 0) {
      Statement first(db, ("SELECT seq FROM " + table + " WHERE NOT (" + condition + ") LIMIT 1").c_str());
      const std::string at = first.ok() && first.step() == SQLITE_ROW ? ", the first at seq " + first.text(0) : "";
      return damaged("table " + table + ": " + std::to_string(n) +
                     " rows with a value of the wrong type, not finite, or a time outside [0, 1e7] s" + at);
    }
  }
  return {};
}

}  // namespace needlesteer::io::detail
