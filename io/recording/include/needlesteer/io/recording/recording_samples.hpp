#pragma once
// What a guidance session's recording holds (docs/recording-format.md): plain data in SI units. Every
// sample has `time`, the seconds since the recording started, on one monotonic clock
// (RecordingWriter::now()); the wall-clock time of that start is in the metadata.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "needlesteer/engine/inverse_controller.hpp"
#include "needlesteer/engine/robot_base_constraint.hpp"
#include "needlesteer/io/camera/camera_frame.hpp"

namespace needlesteer::io {

struct RecordingMetadata {
  std::string scenarioJson = "{}";    // the scenario or case the session ran (JSON)
  std::string parametersJson = "{}";  // controller, robot and plant settings (JSON)
  std::string softwareJson;           // the writer fills it when empty: NeedleSteer and library versions
  std::string startedUtc;             // the writer fills it: ISO 8601 UTC wall-clock time of time 0
  std::int64_t startedUnixNs = 0;     // the writer fills it: the same as nanoseconds since 1970
};

// A target end-effector pose sent to the robot, with the controller's increment dX. The target is
// optional: a source that gives only dX (engine::ClosedLoopSample) records no pose rather than a made-up one.
struct RobotCommandSample {
  double time = 0;
  int command = 0;  // command number, from 0
  std::optional<engine::Pose> target;
  engine::Vec6 delta = engine::Vec6::Zero();  // translation [m], rotation vector [rad]
};

// A pose that came back (from the robot, or the plant simulation).
struct RobotPoseSample {
  double time = 0;
  engine::Pose pose;
  std::string source = "robot";
};

struct RecordedMarker {
  int id = 0;
  engine::Vec3 position = engine::Vec3::Zero();  // [m]
};

// The marker positions of one tracker frame.
struct ObservationSample {
  double time = 0;
  std::vector<RecordedMarker> markers;
};

// The inverse controller after one command (engine::CommandReport). E and J are optional: a source
// that does not give them (engine::ClosedLoopSample) records none rather than zeros.
struct ControllerStateSample {
  double time = 0;
  int command = 0;
  engine::ControllerStatus status = engine::ControllerStatus::progressing;
  double c = 0;                                 // target parameter
  std::optional<engine::Vec4> error;            // E
  std::optional<engine::Jacobian4x6> jacobian;  // J
  engine::Vec6 delta = engine::Vec6::Zero();    // dX
  double tipError = 0;                          // distance from the tip to the trajectory [m]
  double depth = 0;                             // [m]
};

// The simulation's state: needle node positions and tissue node displacements [m], 3 × N each.
struct SimulationStateSample {
  double time = 0;
  int command = 0;
  Eigen::Matrix3Xd needleNodes;
  Eigen::Matrix3Xd tissueDisplacements;
};

// A state change, a fault or a note. Kind "status" sets the session's status (its message is the
// status: progressing, reached, stuck, stopped, fault ...).
struct EventSample {
  double time = 0;
  std::string kind;
  std::string message;
};

// One camera frame: its pixels (stored as JPEG) or, when `image` is empty, frame `frameIndex` of the
// video file `videoPath` that another writer fills.
struct VideoFrameSample {
  double time = 0;
  std::string camera;  // "top", "front" ...
  int frameIndex = 0;
  CameraFrame image;
  std::string videoPath;
};

// A stored frame as it comes back: the JPEG bytes (decodeJpeg() in recording_reader.hpp) or the path.
struct VideoFrameRecord {
  double time = 0;
  std::string camera;
  int frameIndex = 0;
  int width = 0, height = 0;
  std::vector<std::uint8_t> jpeg;
  std::string videoPath;
};

}  // namespace needlesteer::io
