#pragma once
// RecordingWriter: records a guidance session into an SQLite file (docs/recording-format.md),
// crash-safely. Any thread may add samples: they go to a queue, and one writer thread inserts them in
// the order they were added and commits a transaction every `commitInterval` (50 ms by default, so no
// sample stays uncommitted for much more than that while the disk keeps up). The file is in WAL mode
// with synchronous=NORMAL: a process killed at any moment leaves a file that opens and holds every
// sample up to its last commit, in order, with no gap.
#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <variant>

#include "needlesteer/engine/result.hpp"
#include "needlesteer/io/recording_samples.hpp"

struct sqlite3;

namespace needlesteer::io {

struct RecordingWriterOptions {
  std::chrono::milliseconds commitInterval{50};
  bool overwrite = false;  // replace an existing file (otherwise that is an error)
};

class RecordingWriter {
 public:
  // Creates the file and its tables and writes the metadata (filling the writer's fields of it).
  static engine::Result<std::unique_ptr<RecordingWriter>> create(const std::string& path,
                                                                 RecordingMetadata metadata,
                                                                 RecordingWriterOptions options = {});
  ~RecordingWriter();  // close()
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  // Seconds since the recording started, on the monotonic clock all samples use.
  double now() const;
  const RecordingMetadata& metadata() const { return metadata_; }
  const std::string& path() const { return path_; }

  // Queue one sample (thread-safe). After close() or a write error, samples are dropped and counted.
  void add(RobotCommandSample sample);
  void add(RobotPoseSample sample);
  void add(ObservationSample sample);
  void add(ControllerStateSample sample);
  void add(SimulationStateSample sample);
  void add(EventSample sample);
  void add(VideoFrameSample sample);

  // Writes everything queued and commits now; returns the first write error, if any.
  engine::Status flush();
  // flush(), stop the writer thread, checkpoint the WAL into the file and close it. Idempotent.
  engine::Status close();
  // The first write error so far (the writer stops writing after it).
  engine::Status status() const;
  std::size_t dropped() const;

 private:
  using Sample = std::variant<RobotCommandSample, RobotPoseSample, ObservationSample, ControllerStateSample,
                              SimulationStateSample, EventSample, VideoFrameSample>;
  struct Statements;

  RecordingWriter(std::string path, sqlite3* db, RecordingMetadata metadata, RecordingWriterOptions options,
                  std::chrono::steady_clock::time_point start);
  void push(Sample sample);
  void run();
  engine::Status writeBatch(std::deque<Sample>& batch);

  std::string path_;
  sqlite3* db_;
  RecordingMetadata metadata_;
  RecordingWriterOptions options_;
  std::chrono::steady_clock::time_point start_;
  std::unique_ptr<Statements> statements_;

  mutable std::mutex mutex_;
  std::condition_variable wake_, written_;
  std::deque<Sample> queue_;
  std::uint64_t queued_ = 0, committed_ = 0;  // samples queued and written so far
  bool stop_ = false, closed_ = false, flushRequested_ = false;
  std::size_t dropped_ = 0;
  std::string error_;
  std::thread thread_;
};

}  // namespace needlesteer::io
