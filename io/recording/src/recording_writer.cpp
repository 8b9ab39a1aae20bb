#include "needlesteer/io/recording/recording_writer.hpp"

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "needlesteer/engine/version.hpp"
#include "needlesteer/engine/thread_role.hpp"
#include "needlesteer/io/common/library_versions.hpp"
#include "recording_sqlite.hpp"

namespace needlesteer::io {

using detail::Statement;

struct RecordingWriter::Statements {
  Statement command, pose, observation, marker, controller, simulation, event, frame;
  std::int64_t nextCommand = 0, nextPose = 0, nextObservation = 0, nextController = 0, nextSimulation = 0,
               nextEvent = 0, nextFrame = 0;
};

namespace {

std::string sqliteMessage(sqlite3* db) { return db ? sqlite3_errmsg(db) : "out of memory"; }

engine::Status exec(sqlite3* db, const std::string& sql, const std::string& path) {
  char* message = nullptr;
  if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    std::string m = message ? message : sqliteMessage(db);
    sqlite3_free(message);
    return engine::makeError("recording '" + path + "': " + m);
  }
  return {};
}

std::string isoUtc(std::chrono::system_clock::time_point t) {
  const std::time_t s = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&s, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%S", &tm);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(t.time_since_epoch()).count() % 1000;
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03dZ", buffer, static_cast<int>(ms));
  return out;
}

std::string softwareJson() {
  nlohmann::json j;
  j["needlesteer"] = std::string(engine::version());
  for (const auto& lib : libraryVersions()) j["libraries"][lib.name] = lib.version;
  return j.dump();
}

void bindPose(Statement& s, int first, const engine::Pose& p) {
  const engine::Quat q = p.orientation.normalized();
  s.bind(first, p.position.x());
  s.bind(first + 1, p.position.y());
  s.bind(first + 2, p.position.z());
  s.bind(first + 3, q.w());
  s.bind(first + 4, q.x());
  s.bind(first + 5, q.y());
  s.bind(first + 6, q.z());
}

void bindVec6(Statement& s, int first, const engine::Vec6& v) {
  for (int i = 0; i < 6; ++i) s.bind(first + i, v[i]);
}

// What a queued sample holds in memory (for the queue cap), about.
template <class Sample>
std::size_t sampleBytes(const Sample& sample) {
  return sizeof(Sample) +
         std::visit(
             [](const auto& v) -> std::size_t {
               using T = std::decay_t<decltype(v)>;
               if constexpr (std::is_same_v<T, RobotPoseSample>) {
                 return v.source.capacity();
               } else if constexpr (std::is_same_v<T, ObservationSample>) {
                 return v.markers.capacity() * sizeof(RecordedMarker);
               } else if constexpr (std::is_same_v<T, SimulationStateSample>) {
                 return static_cast<std::size_t>(v.needleNodes.size() + v.tissueDisplacements.size()) *
                        sizeof(double);
               } else if constexpr (std::is_same_v<T, EventSample>) {
                 return v.kind.capacity() + v.message.capacity();
               } else if constexpr (std::is_same_v<T, VideoFrameRecord>) {
                 return v.camera.capacity() + v.jpeg.capacity() + v.videoPath.capacity();
               } else {
                 return 0;
               }
             },
             sample);
}

}  // namespace

engine::Result<std::unique_ptr<RecordingWriter>> RecordingWriter::create(const std::string& path,
                                                                         RecordingMetadata metadata,
                                                                         RecordingWriterOptions options) {
  namespace fs = std::filesystem;
  if (options.commitInterval <= std::chrono::milliseconds(0) ||
      options.commitInterval > std::chrono::milliseconds(100)) {
    return engine::makeError("recording '" + path + "': the commit interval must be in (0, 100] ms");
  }
  if (options.maxQueueBytes == 0)
    return engine::makeError("recording '" + path + "': the queue cap (maxQueueBytes) must be positive");
  std::error_code ec;
  if (fs::exists(path, ec)) {
    if (!options.overwrite) return engine::makeError("recording '" + path + "' already exists");
    fs::remove(path, ec);
  }
  // A -wal / -shm left without its file (or by the file just removed) would replay into the new file.
  for (const char* suffix : {"-wal", "-shm"}) {
    fs::remove(path + suffix, ec);
    if (fs::exists(path + suffix, ec))
      return engine::makeError("cannot create recording '" + path + "': cannot remove the stale '" + path +
                               suffix + "'");
  }
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string m = sqliteMessage(db);
    sqlite3_close(db);
    return engine::makeError("cannot create recording '" + path + "': " + m);
  }
  auto fail = [&](const std::string& m) {
    sqlite3_close(db);
    return engine::makeError(m);
  };
  {
    Statement wal(db, "PRAGMA journal_mode=WAL");
    if (!wal.ok() || wal.step() != SQLITE_ROW || wal.text(0) != "wal") {
      return fail("cannot create recording '" + path + "': the file system does not allow SQLite's WAL mode");
    }
  }
  if (auto s = exec(db, "PRAGMA synchronous=NORMAL", path); !s) return fail(s.error());
  sqlite3_busy_timeout(db, 2000);

  const auto wallStart = std::chrono::system_clock::now();
  const auto start = std::chrono::steady_clock::now();
  metadata.startedUtc = isoUtc(wallStart);
  metadata.startedUnixNs =
      std::chrono::duration_cast<std::chrono::nanoseconds>(wallStart.time_since_epoch()).count();
  if (metadata.softwareJson.empty()) metadata.softwareJson = softwareJson();

  if (auto s = exec(db, std::string("BEGIN;") + detail::kRecordingSchemaSql, path); !s)
    return fail(s.error());
  {
    Statement info(db, "INSERT INTO schema_info (key, value) VALUES (?1, ?2)");
    const std::pair<std::string, std::string> rows[] = {
        {"format", detail::kRecordingFormat},
        {"schema_version", std::to_string(detail::kRecordingSchemaVersion)}};
    for (const auto& [k, v] : rows) {
      info.reset();
      info.bind(1, k);
      info.bind(2, v);
      if (info.step() != SQLITE_DONE)
        return fail("cannot create recording '" + path + "': " + sqliteMessage(db));
    }
    Statement session(
        db,
        "INSERT INTO session (id, started_utc, started_unix_ns, clock, scenario_json, parameters_json, "
        "software_json) VALUES (1, ?1, ?2, 'steady_clock', ?3, ?4, ?5)");
    session.bind(1, metadata.startedUtc);
    session.bind(2, metadata.startedUnixNs);
    session.bind(3, metadata.scenarioJson);
    session.bind(4, metadata.parametersJson);
    session.bind(5, metadata.softwareJson);
    if (session.step() != SQLITE_DONE)
      return fail("cannot create recording '" + path + "': " + sqliteMessage(db));
  }
  if (auto s = exec(db, "PRAGMA user_version=" + std::to_string(detail::kRecordingSchemaVersion) + ";COMMIT",
                    path);
      !s) {
    return fail(s.error());
  }
  std::unique_ptr<RecordingWriter> writer(new RecordingWriter(path, db, std::move(metadata), options, start));
  const Statements& st = *writer->statements_;
  for (const Statement* s : {&st.command, &st.pose, &st.observation, &st.marker, &st.controller,
                             &st.simulation, &st.event, &st.frame}) {
    if (!s->ok()) return engine::makeError("cannot create recording '" + path + "': " + sqliteMessage(db));
  }
  writer->running_ = true;  // no other thread has the writer yet
  writer->thread_ = std::thread([w = writer.get()] { w->run(); });
  return writer;
}

RecordingWriter::RecordingWriter(std::string path, sqlite3* db, RecordingMetadata metadata,
                                 RecordingWriterOptions options, std::chrono::steady_clock::time_point start)
    : path_(std::move(path)), db_(db), metadata_(std::move(metadata)), options_(options), start_(start) {
  auto s = std::make_unique<Statements>();
  s->command = Statement(
      db, "INSERT INTO robot_commands VALUES (?1,?2,?3,?4,?5,?6,?7,?8,?9,?10,?11,?12,?13,?14,?15,?16)");
  s->pose = Statement(db, "INSERT INTO robot_poses VALUES (?1,?2,?3,?4,?5,?6,?7,?8,?9,?10)");
  s->observation = Statement(db, "INSERT INTO observations VALUES (?1,?2,?3)");
  s->marker = Statement(db, "INSERT INTO observation_markers VALUES (?1,?2,?3,?4,?5)");
  s->controller = Statement(
      db, "INSERT INTO controller_states VALUES (?1,?2,?3,?4,?5,?6,?7,?8,?9,?10,?11,?12,?13,?14,?15)");
  s->simulation = Statement(db, "INSERT INTO simulation_states VALUES (?1,?2,?3,'f64le',?4,?5,?6,?7)");
  s->event = Statement(db, "INSERT INTO events VALUES (?1,?2,?3,?4)");
  s->frame = Statement(db, "INSERT INTO video_frames VALUES (?1,?2,?3,?4,?5,?6,?7,?8)");
  statements_ = std::move(s);
}

RecordingWriter::~RecordingWriter() {
  (void)close();
  statements_.reset();
  if (db_) sqlite3_close(db_);  // only when create() failed after construction
}

double RecordingWriter::now() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void RecordingWriter::drop(std::size_t n, const std::string& why) {
  if (n == 0) return;
  dropped_ += n;
  if (dropReasons_.size() < 4 &&
      std::find(dropReasons_.begin(), dropReasons_.end(), why) == dropReasons_.end())
    dropReasons_.push_back(why);
}

void RecordingWriter::push(Sample sample) {
  const std::size_t bytes = sampleBytes(sample);
  const bool frame = std::holds_alternative<VideoFrameRecord>(sample);
  std::lock_guard lock(mutex_);
  if (closing_ || closed_ || stop_ || !error_.empty() || !running_) {
    drop(1, "added after the recording was closed or failed");
    return;
  }
  const std::size_t cap = options_.maxQueueBytes;
  if (queueBytes_ + bytes > cap && !frame && queuedFrames_ > 0) {
    // The disk is behind: make room by dropping queued video frames, oldest first, one pass.
    std::deque<Sample> kept;
    std::size_t n = 0;
    for (auto& s : queue_) {
      if (queueBytes_ + bytes > cap && std::holds_alternative<VideoFrameRecord>(s)) {
        queueBytes_ -= sampleBytes(s);
        --queuedFrames_;
        ++n;
      } else {
        kept.push_back(std::move(s));
      }
    }
    queue_.swap(kept);
    drop(n, "the recording queue was full (the disk is behind): video frames dropped first");
    committed_ += n;  // done with, for flush()
    written_.notify_all();
  }
  if (queueBytes_ + bytes > cap) {
    drop(1, frame ? "the recording queue was full (the disk is behind): video frames dropped first"
                  : "the recording queue was full (the disk is behind)");
    return;
  }
  queue_.push_back(std::move(sample));
  queueBytes_ += bytes;
  if (frame) ++queuedFrames_;
  ++queued_;
}

void RecordingWriter::add(RobotCommandSample sample) { push(std::move(sample)); }
void RecordingWriter::add(RobotPoseSample sample) { push(std::move(sample)); }
void RecordingWriter::add(ObservationSample sample) { push(std::move(sample)); }
void RecordingWriter::add(ControllerStateSample sample) { push(std::move(sample)); }
void RecordingWriter::add(SimulationStateSample sample) { push(std::move(sample)); }
void RecordingWriter::add(EventSample sample) { push(std::move(sample)); }

void RecordingWriter::add(VideoFrameSample sample) {
  VideoFrameRecord r;
  r.time = sample.time;
  r.camera = std::move(sample.camera);
  r.frameIndex = sample.frameIndex;
  r.width = sample.image.width;
  r.height = sample.image.height;
  r.videoPath = std::move(sample.videoPath);
  if (!sample.image.empty()) {
    // Encoded here, on the caller's thread (see the header); a frame that cannot be is dropped, with why.
    const std::string which = "frame " + std::to_string(r.frameIndex) + " of camera '" + r.camera + "'";
    std::string why;
    const std::size_t expected = static_cast<std::size_t>(r.width) * static_cast<std::size_t>(r.height) * 3;
    if (sample.image.bgr.size() != expected) {
      why = which + ": " + std::to_string(sample.image.bgr.size()) + " bytes of pixels for " +
            std::to_string(r.width) + " x " + std::to_string(r.height) + " (" + std::to_string(expected) +
            " expected)";
    } else {
      try {
        r.jpeg = encodeJpeg(sample.image);
        if (r.jpeg.empty()) why = which + ": JPEG encoding gave no bytes";
      } catch (const std::exception& e) {
        why = which + ": cannot encode it as JPEG: " + e.what();
      }
    }
    if (!why.empty()) {
      std::lock_guard lock(mutex_);
      drop(1, why);
      return;
    }
  }
  push(std::move(r));
}

void RecordingWriter::run() {
  engine::setThreadRole(engine::ThreadRole::background, "ns-recorder");
  std::unique_lock lock(mutex_);
  // Commits start every interval from the start of the previous one, not from its end, so a slow
  // batch does not push every later commit back.
  auto nextCommit = std::chrono::steady_clock::now() + options_.commitInterval;
  std::deque<Sample> batch;
  for (;;) {
    wake_.wait_until(lock, nextCommit, [&] { return stop_ || flushRequested_; });
    nextCommit = std::chrono::steady_clock::now() + options_.commitInterval;
    flushRequested_ = false;
    const bool failed = !error_.empty();
    const bool unreported = !failed && dropped_ > droppedReported_;
    if (!queue_.empty() || unreported) {
      batch.swap(queue_);
      queueBytes_ = 0;
      queuedFrames_ = 0;
      const std::size_t n = batch.size();  // the samples queued by add()
      engine::Status s;
      try {
        if (unreported) {
          std::string why;
          for (const auto& r : dropReasons_) why += (why.empty() ? "" : "; ") + r;
          dropReasons_.clear();
          // The message starts with the count: RecordingReader::summary() adds these up.
          batch.push_back(EventSample{
              now(), "dropped", std::to_string(dropped_ - droppedReported_) + " samples dropped: " + why});
          droppedReported_ = dropped_;
        }
        lock.unlock();
        if (!failed) s = writeBatch(batch);
      } catch (const std::exception& e) {
        s = engine::makeError("cannot write to recording '" + path_ + "': " + e.what());
      } catch (...) {
        s = engine::makeError("cannot write to recording '" + path_ + "': unknown exception");
      }
      // An exception may leave the transaction open: its rows are not committed, so roll it back.
      if (!s && sqlite3_get_autocommit(db_) == 0) (void)exec(db_, "ROLLBACK", path_);
      batch.clear();
      if (!lock.owns_lock()) lock.lock();
      if (!s && error_.empty()) error_ = s.error();
      if (failed || !s) dropped_ += n;  // not written, or rolled back
      committed_ += n;
    }
    written_.notify_all();
    // Samples dropped while the last batch was being written (the lock released) are reported by
    // one more pass before the end: closing must not lose their "dropped" event.
    const bool dropsUnreported = error_.empty() && dropped_ > droppedReported_;
    if (stop_ && queue_.empty() && !dropsUnreported) return;
  }
}

engine::Status RecordingWriter::writeBatch(std::deque<Sample>& batch) {
  Statements& st = *statements_;
  if (auto s = exec(db_, "BEGIN", path_); !s) return s;
  auto done = [&](Statement& s) {
    const int rc = s.step();
    s.reset();
    return rc == SQLITE_DONE;
  };
  bool ok = true;
  for (auto& sample : batch) {
    ok = std::visit(
        [&](auto& v) -> bool {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, RobotCommandSample>) {
            st.command.bind(1, st.nextCommand);
            st.command.bind(2, v.time);
            st.command.bind(3, v.command);
            if (v.target) {
              bindPose(st.command, 4, *v.target);
            } else {
              for (int i = 4; i < 11; ++i) st.command.bindNull(i);
            }
            bindVec6(st.command, 11, v.delta);
            if (!done(st.command)) return false;
            ++st.nextCommand;
          } else if constexpr (std::is_same_v<T, RobotPoseSample>) {
            st.pose.bind(1, st.nextPose);
            st.pose.bind(2, v.time);
            st.pose.bind(3, v.source);
            bindPose(st.pose, 4, v.pose);
            if (!done(st.pose)) return false;
            ++st.nextPose;
          } else if constexpr (std::is_same_v<T, ObservationSample>) {
            st.observation.bind(1, st.nextObservation);
            st.observation.bind(2, v.time);
            st.observation.bind(3, static_cast<int>(v.markers.size()));
            if (!done(st.observation)) return false;
            for (const auto& m : v.markers) {
              st.marker.bind(1, st.nextObservation);
              st.marker.bind(2, m.id);
              for (int i = 0; i < 3; ++i) st.marker.bind(3 + i, m.position[i]);
              if (!done(st.marker)) return false;
            }
            ++st.nextObservation;
          } else if constexpr (std::is_same_v<T, ControllerStateSample>) {
            Statement& s = st.controller;
            s.bind(1, st.nextController);
            s.bind(2, v.time);
            s.bind(3, v.command);
            s.bind(4, std::string(engine::toString(v.status)));
            s.bind(5, v.c);
            if (v.error) {
              s.bindBlob(6, detail::toBlob(v.error->data(), 4));
            } else {
              s.bindNull(6);
            }
            if (v.jacobian) {
              const Eigen::Matrix<double, 4, 6, Eigen::RowMajor> j = *v.jacobian;
              s.bindBlob(7, detail::toBlob(j.data(), 24));
            } else {
              s.bindNull(7);
            }
            bindVec6(s, 8, v.delta);
            s.bind(14, v.tipError);
            s.bind(15, v.depth);
            if (!done(s)) return false;
            ++st.nextController;
          } else if constexpr (std::is_same_v<T, SimulationStateSample>) {
            Statement& s = st.simulation;
            s.bind(1, st.nextSimulation);
            s.bind(2, v.time);
            s.bind(3, v.command);
            s.bind(4, static_cast<std::int64_t>(v.needleNodes.cols()));
            s.bindBlob(5,
                       detail::toBlob(v.needleNodes.data(), static_cast<std::size_t>(v.needleNodes.size())));
            s.bind(6, static_cast<std::int64_t>(v.tissueDisplacements.cols()));
            s.bindBlob(7, detail::toBlob(v.tissueDisplacements.data(),
                                         static_cast<std::size_t>(v.tissueDisplacements.size())));
            if (!done(s)) return false;
            ++st.nextSimulation;
          } else if constexpr (std::is_same_v<T, EventSample>) {
            st.event.bind(1, st.nextEvent);
            st.event.bind(2, v.time);
            st.event.bind(3, v.kind);
            st.event.bind(4, v.message);
            if (!done(st.event)) return false;
            ++st.nextEvent;
          } else if constexpr (std::is_same_v<T, VideoFrameRecord>) {
            Statement& s = st.frame;
            s.bind(1, st.nextFrame);
            s.bind(2, v.time);
            s.bind(3, v.camera);
            s.bind(4, v.frameIndex);
            s.bind(5, v.width);
            s.bind(6, v.height);
            if (!v.jpeg.empty()) {
              s.bindBlob(7, v.jpeg);
            } else {
              s.bindNull(7);
            }
            if (v.videoPath.empty()) {
              s.bindNull(8);
            } else {
              s.bind(8, v.videoPath);
            }
            if (!done(s)) return false;
            ++st.nextFrame;
          }
          return true;
        },
        sample);
    if (!ok) break;
  }
  if (!ok) {
    const std::string m = sqliteMessage(db_);
    (void)exec(db_, "ROLLBACK", path_);
    return engine::makeError("cannot write to recording '" + path_ + "': " + m);
  }
  if (auto s = exec(db_, "COMMIT", path_); !s) {
    if (sqlite3_get_autocommit(db_) == 0) (void)exec(db_, "ROLLBACK", path_);
    return s;
  }
  return {};
}

engine::Status RecordingWriter::flush() {
  std::unique_lock lock(mutex_);
  if (running_ && !closed_) {
    // During a close() the writer thread still writes everything queued before it stops.
    const std::uint64_t target = queued_;
    flushRequested_ = true;
    wake_.notify_all();
    written_.wait(lock, [&] { return committed_ >= target || closed_; });
  }
  return error_.empty() ? engine::Status{} : engine::Status(engine::makeError(error_));
}

engine::Status RecordingWriter::close() {
  {
    std::unique_lock lock(mutex_);
    if (closing_ || closed_) {
      // Another close() owns thread_ and db_: wait for it to finish.
      closedCv_.wait(lock, [&] { return closed_; });
      return error_.empty() ? engine::Status{} : engine::Status(engine::makeError(error_));
    }
    closing_ = true;
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  statements_.reset();
  std::lock_guard lock(mutex_);
  if (db_) {
    // Fold the WAL into the file so that a closed recording is one self-contained file.
    (void)exec(db_, "PRAGMA wal_checkpoint(TRUNCATE)", path_);
    if (sqlite3_close(db_) != SQLITE_OK && error_.empty()) error_ = "cannot close recording '" + path_ + "'";
    db_ = nullptr;
  }
  closed_ = true;
  closedCv_.notify_all();
  written_.notify_all();
  return error_.empty() ? engine::Status{} : engine::Status(engine::makeError(error_));
}

engine::Status RecordingWriter::status() const {
  std::lock_guard lock(mutex_);
  return error_.empty() ? engine::Status{} : engine::Status(engine::makeError(error_));
}

std::size_t RecordingWriter::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

}  // namespace needlesteer::io
