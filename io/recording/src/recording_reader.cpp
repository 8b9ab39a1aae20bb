#include "needlesteer/io/recording/recording_reader.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <locale>
#include <tuple>

#include "recording_checks.hpp"
#include "recording_sqlite.hpp"

namespace needlesteer::io {

using detail::Statement;

namespace {

std::optional<engine::ControllerStatus> parseStatus(const std::string& s) {
  for (auto st : {engine::ControllerStatus::progressing, engine::ControllerStatus::reached,
                  engine::ControllerStatus::stuck, engine::ControllerStatus::failed}) {
    if (s == engine::toString(st)) return st;
  }
  return std::nullopt;
}

engine::Pose poseAt(const Statement& s, int first) {
  engine::Pose p;
  p.position = {s.real(first), s.real(first + 1), s.real(first + 2)};
  p.orientation = engine::Quat(s.real(first + 3), s.real(first + 4), s.real(first + 5), s.real(first + 6));
  return p;
}

engine::Vec6 vec6At(const Statement& s, int first) {
  engine::Vec6 v;
  for (int i = 0; i < 6; ++i) v[i] = s.real(first + i);
  return v;
}

// The rows of a table in [from, to), or the last one at or before `to` when latestOnly.
std::string rangeSql(const std::string& columns, const std::string& table, bool latestOnly) {
  return "SELECT " + columns + " FROM " + table +
         (latestOnly ? " WHERE t <= ?2 ORDER BY t DESC, seq DESC LIMIT 1"
                     : " WHERE t >= ?1 AND t < ?2 ORDER BY seq");
}

// Doubles as the shortest text that reads back to the same value (0.2, not 0.20000000000000001).
class ShortestDoubles : public std::num_put<char> {
 protected:
  iter_type do_put(iter_type out, std::ios_base&, char_type, double v) const override {
    char buffer[32];
    const auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
    return std::copy(buffer, r.ptr, out);
  }
};

std::string csvText(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

}  // namespace

RecordingReader::RecordingReader(std::string path, sqlite3* db) : path_(std::move(path)), db_(db) {}
RecordingReader::~RecordingReader() {
  if (db_) sqlite3_close(db_);
}
RecordingReader::RecordingReader(RecordingReader&& o) noexcept
    : path_(std::move(o.path_)),
      db_(o.db_),
      metadata_(std::move(o.metadata_)),
      schemaVersion_(o.schemaVersion_) {
  o.db_ = nullptr;
}
RecordingReader& RecordingReader::operator=(RecordingReader&& o) noexcept {
  std::swap(path_, o.path_);
  std::swap(db_, o.db_);
  std::swap(metadata_, o.metadata_);
  std::swap(schemaVersion_, o.schemaVersion_);
  return *this;
}

engine::Result<RecordingReader> RecordingReader::open(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    return engine::makeError("cannot open recording '" + path + "': no such file");
  if (!std::filesystem::is_regular_file(path, ec)) {
    return engine::makeError("cannot open recording '" + path + "': not a regular file");
  }
  if (std::filesystem::file_size(path, ec) == 0)
    return engine::makeError("cannot open recording '" + path + "': the file is empty");
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY | SQLITE_OPEN_FULLMUTEX, nullptr) !=
      SQLITE_OK) {
    const std::string m = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    return engine::makeError("cannot open recording '" + path + "': " + m);
  }
  sqlite3_busy_timeout(db, 2000);
  RecordingReader reader(path, db);
  if (auto s = reader.load(); !s) return engine::makeError(s.error());
  return reader;
}

engine::Status RecordingReader::load() {
  const std::string name = "recording '" + path_ + "'";
  Statement info(db_, "SELECT key, value FROM schema_info");
  if (!info.ok()) {
    const int code = sqlite3_extended_errcode(db_) & 0xff;
    if (code == SQLITE_NOTADB) return engine::makeError("cannot open " + name + ": not an SQLite file");
    if (code == SQLITE_CORRUPT)
      return engine::makeError("cannot open " + name + ": the file is damaged (" + sqlite3_errmsg(db_) + ")");
    const std::string m = sqlite3_errmsg(db_);
    if (m.find("no such table") != std::string::npos) {
      return engine::makeError("cannot open " + name +
                               ": an SQLite file, but not a NeedleSteer recording (no schema_info table)");
    }
    return engine::makeError("cannot open " + name + ": " + m);
  }
  std::string format, version;
  int rc;
  while ((rc = info.step()) == SQLITE_ROW) {
    if (info.text(0) == "format") format = info.text(1);
    if (info.text(0) == "schema_version") version = info.text(1);
  }
  if (rc != SQLITE_DONE) {
    const bool damaged = (sqlite3_extended_errcode(db_) & 0xff) == SQLITE_CORRUPT;
    return engine::makeError("cannot open " + name + ": " + (damaged ? "the file is damaged (" : "(") +
                             sqlite3_errmsg(db_) + ")");
  }
  if (format != detail::kRecordingFormat) {
    return engine::makeError("cannot open " + name + ": not a NeedleSteer recording (format '" + format +
                             "')");
  }
  // An integer, written as one ("1.5" read as 1 before).
  const bool digits = !version.empty() && version.size() <= 9 &&
                      std::all_of(version.begin(), version.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (!digits) return engine::makeError("cannot open " + name + ": bad schema version '" + version + "'");
  schemaVersion_ = std::stoi(version);
  if (schemaVersion_ < 1 || schemaVersion_ > detail::kRecordingSchemaVersion) {
    return engine::makeError("cannot open " + name + ": schema version " + version +
                             ", this NeedleSteer reads 1 to " +
                             std::to_string(detail::kRecordingSchemaVersion));
  }
  if (engine::Status st = detail::checkRecording(db_, name); !st) return st;
  Statement session(
      db_, "SELECT started_utc, started_unix_ns, scenario_json, parameters_json, software_json FROM session");
  if (!session.ok() || session.step() != SQLITE_ROW) {
    return engine::makeError("cannot open " + name + ": no session metadata (" + sqlite3_errmsg(db_) + ")");
  }
  metadata_.startedUtc = session.text(0);
  metadata_.startedUnixNs = session.integer(1);
  metadata_.scenarioJson = session.text(2);
  metadata_.parametersJson = session.text(3);
  metadata_.softwareJson = session.text(4);
  return {};
}

engine::Status RecordingReader::fill(RecordingSamples& out, double from, double to, int latestOnly,
                                     unsigned kinds) const {
  const bool latest = latestOnly != 0;
  const std::string name = "recording '" + path_ + "'";
  auto failed = [&](const char* table) {
    return engine::makeError("cannot read " + std::string(table) + " of " + name + ": " +
                             sqlite3_errmsg(db_));
  };
  // One table's rows in the range, if its kind was asked for.
  auto query = [&](unsigned kind, const std::string& sql, const char* table, auto&& row) -> engine::Status {
    if (!(kinds & kind)) return {};
    Statement s(db_, sql.c_str());
    if (!s.ok()) return failed(table);
    if (!latest) s.bind(1, from);
    s.bind(2, to);
    int rc;
    while ((rc = s.step()) == SQLITE_ROW) {
      if (auto st = row(s); !st) return st;
    }
    if (rc != SQLITE_DONE) return failed(table);
    return {};
  };
  engine::Status s =
      query(kCommands,
            rangeSql("t, command, x, y, z, qw, qx, qy, qz, dx, dy, dz, rx, ry, rz", "robot_commands", latest),
            "robot_commands", [&](const Statement& r) {
              RobotCommandSample c;
              c.time = r.real(0);
              c.command = static_cast<int>(r.integer(1));
              if (!r.isNull(2)) c.target = poseAt(r, 2);
              c.delta = vec6At(r, 9);
              out.commands.push_back(c);
              return engine::Status{};
            });
  if (!s) return s;
  s = query(kPoses, rangeSql("t, source, x, y, z, qw, qx, qy, qz", "robot_poses", latest), "robot_poses",
            [&](const Statement& r) {
              out.poses.push_back({r.real(0), poseAt(r, 2), r.text(1)});
              return engine::Status{};
            });
  if (!s) return s;
  Statement markers(db_, "SELECT marker, x, y, z FROM observation_markers WHERE seq = ?1 ORDER BY marker");
  if (!markers.ok()) return failed("observation_markers");
  s = query(kObservations, rangeSql("t, seq, markers", "observations", latest), "observations",
            [&](const Statement& r) -> engine::Status {
              ObservationSample o;
              o.time = r.real(0);
              markers.reset();
              markers.bind(1, r.integer(1));
              while (markers.step() == SQLITE_ROW) {
                o.markers.push_back({static_cast<int>(markers.integer(0)),
                                     {markers.real(1), markers.real(2), markers.real(3)}});
              }
              if (static_cast<std::int64_t>(o.markers.size()) != r.integer(2)) {
                return engine::makeError(name + ": observation " + std::to_string(r.integer(1)) + " lists " +
                                         std::to_string(r.integer(2)) + " markers but holds " +
                                         std::to_string(o.markers.size()));
              }
              out.observations.push_back(std::move(o));
              return {};
            });
  if (!s) return s;
  s = query(kControllerStates, rangeSql("t, command, status, c, e, j, dx, dy, dz, rx, ry, rz, tip_error, depth, seq",
                     "controller_states", latest),
            "controller_states", [&](const Statement& r) -> engine::Status {
              ControllerStateSample c;
              c.time = r.real(0);
              c.command = static_cast<int>(r.integer(1));
              const auto status = parseStatus(r.text(2));
              const std::string where = name + ": controller state " + std::to_string(r.integer(14));
              if (!status) return engine::makeError(where + ": unknown status '" + r.text(2) + "'");
              c.status = *status;
              c.c = r.real(3);
              if (!r.isNull(4)) {
                engine::Vec4 e;
                if (!detail::fromBlob(r.blob(4), r.bytes(4), e.data(), 4))
                  return engine::makeError(where + ": E is not 4 doubles");
                c.error = e;
              }
              if (!r.isNull(5)) {
                Eigen::Matrix<double, 4, 6, Eigen::RowMajor> j;
                if (!detail::fromBlob(r.blob(5), r.bytes(5), j.data(), 24))
                  return engine::makeError(where + ": J is not 24 doubles");
                c.jacobian = engine::Jacobian4x6(j);
              }
              c.delta = vec6At(r, 6);
              c.tipError = r.real(12);
              c.depth = r.real(13);
              out.controllerStates.push_back(c);
              return {};
            });
  if (!s) return s;
  s = query(
      kSimulationStates,
      rangeSql("t, command, needle_nodes, needle, tissue_nodes, tissue, seq, encoding", "simulation_states", latest),
      "simulation_states", [&](const Statement& r) -> engine::Status {
        SimulationStateSample m;
        const std::string where = name + ": simulation state " + std::to_string(r.integer(6));
        if (r.text(7) != "f64le") return engine::makeError(where + ": unknown encoding '" + r.text(7) + "'");
        m.time = r.real(0);
        m.command = static_cast<int>(r.integer(1));
        // Counts come from the file: check them against the BLOBs (3 doubles, 24 bytes, a node)
        // before allocating, so a damaged row gives an error rather than a huge allocation.
        for (const auto& [count, blob, what] : {std::tuple{2, 3, "needle"}, std::tuple{4, 5, "tissue"}}) {
          if (r.integer(count) < 0 || r.bytes(blob) % 24 != 0 || r.integer(count) != r.bytes(blob) / 24) {
            return engine::makeError(where + ": damaged file: " + std::to_string(r.integer(count)) + " " +
                                     what + " nodes but " + std::to_string(r.bytes(blob)) +
                                     " bytes of positions (24 a node)");
          }
        }
        m.needleNodes.resize(3, r.integer(2));
        m.tissueDisplacements.resize(3, r.integer(4));
        if (!detail::fromBlob(r.blob(3), r.bytes(3), m.needleNodes.data(),
                              static_cast<std::size_t>(m.needleNodes.size())) ||
            !detail::fromBlob(r.blob(5), r.bytes(5), m.tissueDisplacements.data(),
                              static_cast<std::size_t>(m.tissueDisplacements.size()))) {
          return engine::makeError(where + ": a BLOB does not match its node count");
        }
        out.simulationStates.push_back(std::move(m));
        return {};
      });
  if (!s) return s;
  if (!latest) {
    s = query(kEvents, rangeSql("t, kind, message", "events", false), "events", [&](const Statement& r) {
      out.events.push_back({r.real(0), r.text(1), r.text(2)});
      return engine::Status{};
    });
    if (!s) return s;
  }
  return query(kFrames, rangeSql("t, camera, frame_index, width, height, jpeg, video_path", "video_frames", latest),
               "video_frames", [&](const Statement& r) {
                 VideoFrameRecord f;
                 f.time = r.real(0);
                 f.camera = r.text(1);
                 f.frameIndex = static_cast<int>(r.integer(2));
                 f.width = static_cast<int>(r.integer(3));
                 f.height = static_cast<int>(r.integer(4));
                 if (!r.isNull(5) && r.bytes(5) > 0) {
                   const auto* p = static_cast<const std::uint8_t*>(r.blob(5));
                   f.jpeg.assign(p, p + r.bytes(5));
                 }
                 f.videoPath = r.text(6);
                 out.frames.push_back(std::move(f));
                 return engine::Status{};
               });
}

engine::Result<RecordingSamples> RecordingReader::samples(double from, double to, unsigned kinds) const {
  RecordingSamples out;
  if (auto s = fill(out, from, to, 0, kinds); !s) return engine::makeError(s.error());
  return out;
}

engine::Result<RecordingSnapshot> RecordingReader::snapshot(double time) const {
  RecordingSamples latest;
  if (auto s = fill(latest, -kAll, time, 1); !s) return engine::makeError(s.error());
  RecordingSnapshot snap;
  snap.time = time;
  auto first = [](auto& v) { return v.empty() ? std::nullopt : std::make_optional(std::move(v.front())); };
  snap.command = first(latest.commands);
  snap.pose = first(latest.poses);
  snap.observation = first(latest.observations);
  snap.controllerState = first(latest.controllerStates);
  snap.simulationState = first(latest.simulationStates);
  snap.frame = first(latest.frames);
  return snap;
}

namespace {

// min/max of t over every table with a time, on one condition.
engine::Result<std::optional<double>> extremeTime(sqlite3* db, const std::string& path, const char* aggregate,
                                                  const char* condition, double time) {
  std::string sql = std::string("SELECT ") + aggregate + "(t) FROM (";
  const char* tables[] = {"robot_commands",    "robot_poses", "observations", "controller_states",
                          "simulation_states", "events",      "video_frames"};
  for (std::size_t i = 0; i < std::size(tables); ++i) {
    sql +=
        std::string(i ? " UNION ALL " : "") + "SELECT t FROM " + tables[i] + " WHERE t " + condition + " ?1";
  }
  sql += ")";
  Statement s(db, sql.c_str());
  if (!s.ok()) return engine::makeError("cannot read recording '" + path + "': " + sqlite3_errmsg(db));
  s.bind(1, time);
  if (s.step() != SQLITE_ROW)
    return engine::makeError("cannot read recording '" + path + "': " + sqlite3_errmsg(db));
  if (s.isNull(0)) return std::optional<double>{};
  return std::optional<double>(s.real(0));
}

}  // namespace

engine::Result<std::optional<double>> RecordingReader::firstTimeFrom(double time) const {
  return extremeTime(db_, path_, "min", ">=", time);
}

engine::Result<std::optional<double>> RecordingReader::lastTimeBefore(double time) const {
  return extremeTime(db_, path_, "max", "<", time);
}

engine::Result<RecordingSummary> RecordingReader::summary() const {
  RecordingSummary sum;
  sum.schemaVersion = schemaVersion_;
  sum.startedUtc = metadata_.startedUtc;
  const std::pair<const char*, std::size_t*> tables[] = {{"robot_commands", &sum.commands},
                                                         {"robot_poses", &sum.poses},
                                                         {"observations", &sum.observations},
                                                         {"controller_states", &sum.controllerStates},
                                                         {"simulation_states", &sum.simulationStates},
                                                         {"events", &sum.events},
                                                         {"video_frames", &sum.frames}};
  for (const auto& [table, count] : tables) {
    Statement s(db_, (std::string("SELECT count(*), max(t) FROM ") + table).c_str());
    if (!s.ok() || s.step() != SQLITE_ROW) {
      return engine::makeError("cannot read " + std::string(table) + " of recording '" + path_ +
                               "': " + sqlite3_errmsg(db_));
    }
    *count = static_cast<std::size_t>(s.integer(0));
    if (!s.isNull(1)) sum.duration = std::max(sum.duration, s.real(1));
  }
  auto snap = snapshot(kAll);
  if (!snap) return engine::makeError(snap.error());
  if (snap->controllerState) {
    sum.finalError = snap->controllerState->tipError;
    sum.finalDepth = snap->controllerState->depth;
    sum.status = engine::toString(snap->controllerState->status);
  }
  Statement status(db_, "SELECT message FROM events WHERE kind = 'status' ORDER BY t DESC, seq DESC LIMIT 1");
  if (!status.ok())
    return engine::makeError("cannot read events of recording '" + path_ + "': " + sqlite3_errmsg(db_));
  if (status.step() == SQLITE_ROW) sum.status = status.text(0);
  // A "dropped" event's message starts with the count (SQLite's CAST reads that leading integer).
  Statement dropped(db_,
                    "SELECT coalesce(sum(CAST(message AS INTEGER)), 0) FROM events WHERE kind = 'dropped'");
  if (!dropped.ok() || dropped.step() != SQLITE_ROW)
    return engine::makeError("cannot read events of recording '" + path_ + "': " + sqlite3_errmsg(db_));
  sum.dropped = static_cast<std::size_t>(std::max<std::int64_t>(0, dropped.integer(0)));
  return sum;
}

engine::Result<std::vector<std::string>> RecordingReader::exportCsv(const std::string& folder) const {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (!fs::is_directory(folder, ec))
    return engine::makeError("cannot export to '" + folder + "': not a folder it can create");
  auto all = samples();
  if (!all) return engine::makeError(all.error());
  std::vector<std::string> written;
  engine::Status error;
  auto file = [&](const std::string& name, const std::string& header, auto&& rows) {
    const std::string path = (fs::path(folder) / name).string();
    std::ofstream out(path);
    out.imbue(std::locale(std::locale::classic(), new ShortestDoubles));
    out << header << '\n';
    rows(out);
    out.close();
    if (!out && error) error = engine::makeError("cannot write '" + path + "'");
    written.push_back(path);
  };
  constexpr double mm = 1e3;
  auto pose = [&](std::ostream& o, const engine::Pose& p) {
    const engine::Quat q = p.orientation;
    o << ',' << p.position.x() * mm << ',' << p.position.y() * mm << ',' << p.position.z() * mm << ','
      << q.w() << ',' << q.x() << ',' << q.y() << ',' << q.z();
  };
  auto delta = [&](std::ostream& o, const engine::Vec6& d) {
    for (int i = 0; i < 6; ++i) o << ',' << (i < 3 ? d[i] * mm : d[i]);
  };
  const RecordingSamples& r = *all;
  file("robot_commands.csv", "t_s,command,x_mm,y_mm,z_mm,qw,qx,qy,qz,dx_mm,dy_mm,dz_mm,rx_rad,ry_rad,rz_rad",
       [&](std::ostream& o) {
         for (const auto& c : r.commands) {
           o << c.time << ',' << c.command;
           if (c.target) {
             pose(o, *c.target);
           } else {
             o << ",,,,,,,";
           }
           delta(o, c.delta);
           o << '\n';
         }
       });
  file("robot_poses.csv", "t_s,source,x_mm,y_mm,z_mm,qw,qx,qy,qz", [&](std::ostream& o) {
    for (const auto& p : r.poses) {
      o << p.time << ',' << csvText(p.source);
      pose(o, p.pose);
      o << '\n';
    }
  });
  file("observations.csv", "t_s,observation,marker,x_mm,y_mm,z_mm", [&](std::ostream& o) {
    for (std::size_t i = 0; i < r.observations.size(); ++i) {
      for (const auto& m : r.observations[i].markers) {
        o << r.observations[i].time << ',' << i << ',' << m.id << ',' << m.position.x() * mm << ','
          << m.position.y() * mm << ',' << m.position.z() * mm << '\n';
      }
    }
  });
  std::string header = "t_s,command,status,c,e_x_mm,e_y_mm,e_z_mm,e_angle_mm";
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 6; ++j) header += ",j" + std::to_string(i) + std::to_string(j);
  }
  header += ",dx_mm,dy_mm,dz_mm,rx_rad,ry_rad,rz_rad,tip_error_mm,depth_mm";
  file("controller_states.csv", header, [&](std::ostream& o) {
    for (const auto& c : r.controllerStates) {
      o << c.time << ',' << c.command << ',' << engine::toString(c.status) << ',' << c.c;
      for (int i = 0; i < 4; ++i) {
        o << ',';
        if (c.error) o << (*c.error)[i] * mm;
      }
      for (int i = 0; i < 24; ++i) {
        o << ',';
        if (c.jacobian) o << (*c.jacobian)(i / 6, i % 6);  // SI: rows in m, columns per m or per rad
      }
      delta(o, c.delta);
      o << ',' << c.tipError * mm << ',' << c.depth * mm << '\n';
    }
  });
  file("simulation_states.csv",
       "t_s,command,needle_nodes,tissue_nodes,needle_tip_x_mm,needle_tip_y_mm,needle_tip_z_mm",
       [&](std::ostream& o) {
         for (const auto& s : r.simulationStates) {
           o << s.time << ',' << s.command << ',' << s.needleNodes.cols() << ','
             << s.tissueDisplacements.cols();
           for (int i = 0; i < 3; ++i) {
             o << ',';
             if (s.needleNodes.cols() > 0) o << s.needleNodes(i, s.needleNodes.cols() - 1) * mm;
           }
           o << '\n';
         }
       });
  file("events.csv", "t_s,kind,message", [&](std::ostream& o) {
    for (const auto& e : r.events) o << e.time << ',' << csvText(e.kind) << ',' << csvText(e.message) << '\n';
  });
  file("video_frames.csv", "t_s,camera,frame_index,width,height,jpeg_bytes,video_path", [&](std::ostream& o) {
    for (const auto& f : r.frames) {
      o << f.time << ',' << csvText(f.camera) << ',' << f.frameIndex << ',' << f.width << ',' << f.height
        << ',' << f.jpeg.size() << ',' << csvText(f.videoPath) << '\n';
    }
  });
  if (!error) return engine::makeError(error.error());
  return written;
}

}  // namespace needlesteer::io
