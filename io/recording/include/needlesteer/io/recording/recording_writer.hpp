#pragma once
// RecordingWriter: records a guidance session into an SQLite file (docs/recording-format.md),
// crash-safely. Any thread may add samples: they go to a queue, and one writer thread inserts them in
// the order they were added and starts a commit every `commitInterval` (50 ms by default), measured
// from the start of the previous commit, so no sample stays uncommitted for much more than that while
// the disk keeps up. The file is in WAL mode with synchronous=NORMAL: a process killed at any moment
// leaves a file that opens and holds every sample up to its last commit, in order, with no gap.
//
// Video frames are JPEG-encoded in add() on the caller's thread (a few ms for 640 x 480): it keeps the
// writer thread's cycle to SQL alone, so video never delays the commit of robot samples, and a queued
// frame takes ~10x less memory than its pixels. Call add(VideoFrameSample) from a camera thread, not
// the control loop. The queue is capped at `maxQueueBytes`: when the disk stalls, video frames are
// dropped first (queued ones too), then the sample being added; drops are counted in dropped() and
// written to the file as "dropped" events once it keeps up again.
#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "needlesteer/engine/result.hpp"
#include "needlesteer/io/recording/recording_samples.hpp"

struct sqlite3;

namespace needlesteer::io {

struct RecordingWriterOptions {
  std::chrono::milliseconds commitInterval{50};
  bool overwrite = false;  // replace an existing file (otherwise that is an error)
  // Cap on the queued samples' memory: about 2 s of two 1080p JPEG camera streams at 30 fps.
  std::size_t maxQueueBytes = 32u << 20;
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

  // Queue one sample (thread-safe). After close() or a write error, when the queue is full, or for a
  // frame that cannot be encoded (its pixels do not match its size, JPEG refuses it), samples are
  // dropped and counted.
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
  // Samples not recorded: added after close() or an error, over the queue cap, frames that could not
  // be encoded, and those of a batch rolled back on a write error.
  std::size_t dropped() const;

 private:
  // Frames are queued already encoded (VideoFrameRecord holds the JPEG bytes).
  using Sample = std::variant<RobotCommandSample, RobotPoseSample, ObservationSample, ControllerStateSample,
                              SimulationStateSample, EventSample, VideoFrameRecord>;
  struct Statements;

  RecordingWriter(std::string path, sqlite3* db, RecordingMetadata metadata, RecordingWriterOptions options,
                  std::chrono::steady_clock::time_point start);
  void push(Sample sample);
  void drop(std::size_t n, const std::string& why);  // with mutex_ held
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
  std::condition_variable closedCv_;
  std::deque<Sample> queue_;
  std::size_t queueBytes_ = 0, queuedFrames_ = 0;
  std::uint64_t queued_ = 0, committed_ = 0;  // samples queued and done with (written or dropped) so far
  // running_: the writer thread was started; closing_: a close() is under way (it owns thread_ then).
  bool running_ = false, stop_ = false, closing_ = false, closed_ = false, flushRequested_ = false;
  std::size_t dropped_ = 0, droppedReported_ = 0;  // reported: written to the file as events
  std::vector<std::string> dropReasons_;           // distinct reasons since the last report, a few
  std::string error_;
  std::thread thread_;
};

}  // namespace needlesteer::io
