#pragma once
// RecordingReader: opens a recording (docs/recording-format.md) read-only, also one whose writer was
// killed (it holds everything up to the writer's last commit). Samples come back by time range
// (half-open [from, to), in recording order) or as the latest of each kind at a time (seek), and the
// whole recording exports to CSV.
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "needlesteer/engine/result.hpp"
#include "needlesteer/io/recording/recording_samples.hpp"

struct sqlite3;

namespace needlesteer::io {

struct RecordingSummary {
  int schemaVersion = 0;
  std::string startedUtc;
  double duration = 0;  // [s]: the time of the last sample of any kind
  std::size_t commands = 0, poses = 0, observations = 0, controllerStates = 0, simulationStates = 0,
              events = 0, frames = 0;
  std::optional<double> finalError;  // tipError of the last controller state [m]
  std::optional<double> finalDepth;  // [m]
  // The message of the last "status" event, or else the status of the last controller state, or else
  // "empty" when the recording holds neither.
  std::string status = "empty";
  // Samples the writer could not record (its "dropped" events: queue full, bad frames).
  std::size_t dropped = 0;
};

// Everything recorded in a time range.
struct RecordingSamples {
  std::vector<RobotCommandSample> commands;
  std::vector<RobotPoseSample> poses;
  std::vector<ObservationSample> observations;
  std::vector<ControllerStateSample> controllerStates;
  std::vector<SimulationStateSample> simulationStates;
  std::vector<EventSample> events;
  std::vector<VideoFrameRecord> frames;
};

// The latest sample of each kind at or before a time.
struct RecordingSnapshot {
  double time = 0;
  std::optional<RobotCommandSample> command;
  std::optional<RobotPoseSample> pose;
  std::optional<ObservationSample> observation;
  std::optional<ControllerStateSample> controllerState;
  std::optional<SimulationStateSample> simulationState;
  std::optional<VideoFrameRecord> frame;  // of any camera
};

// Which tables samples() reads (a bitmask): a caller that needs only some of them, such as the Replay
// plot (controller states), does not read the others' rows (video frames' JPEG above all).
enum SampleKinds : unsigned {
  kCommands = 1u << 0,
  kPoses = 1u << 1,
  kObservations = 1u << 2,
  kControllerStates = 1u << 3,
  kSimulationStates = 1u << 4,
  kEvents = 1u << 5,
  kFrames = 1u << 6,
  kAllKinds = (1u << 7) - 1,
};

class RecordingReader {
 public:
  // Errors name the file: missing, not an SQLite file, not a NeedleSteer recording, a newer schema,
  // or damaged.
  static engine::Result<RecordingReader> open(const std::string& path);
  ~RecordingReader();
  RecordingReader(RecordingReader&&) noexcept;
  RecordingReader& operator=(RecordingReader&&) noexcept;

  const std::string& path() const { return path_; }
  const RecordingMetadata& metadata() const { return metadata_; }
  int schemaVersion() const { return schemaVersion_; }

  engine::Result<RecordingSummary> summary() const;
  static constexpr double kAll = std::numeric_limits<double>::infinity();
  engine::Result<RecordingSamples> samples(double from = -kAll, double to = kAll, unsigned kinds = kAllKinds) const;
  engine::Result<RecordingSnapshot> snapshot(double time) const;
  // The time of the first sample of any kind at or after `time` / the last one before it, if any.
  engine::Result<std::optional<double>> firstTimeFrom(double time) const;
  engine::Result<std::optional<double>> lastTimeBefore(double time) const;

  // One CSV file per table in `folder` (created when missing): lengths in mm, angles in rad, time in s.
  // Returns the files written.
  engine::Result<std::vector<std::string>> exportCsv(const std::string& folder) const;

 private:
  RecordingReader(std::string path, sqlite3* db);
  engine::Status load();
  engine::Status fill(RecordingSamples& out, double from, double to, int latestOnly, unsigned kinds = kAllKinds) const;

  std::string path_;
  sqlite3* db_ = nullptr;
  RecordingMetadata metadata_;
  int schemaVersion_ = 0;
};

}  // namespace needlesteer::io
