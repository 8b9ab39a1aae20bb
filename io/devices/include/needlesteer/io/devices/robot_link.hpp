#pragma once
// The robot, as the guidance sees it: one interface with a real implementation over OpenIGTLink
// (robot_igtl_link.hpp) and room for simulated and replayed ones (DESIGN.md). Every call returns at
// once: the network lives on the implementation's worker thread, and what it learns comes back as
// events, polled from the GUI's timer (as Slicer's OpenIGTLinkIF does). Poses are in the robot's
// frame, SI units (m); the wire carries millimetres.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "needlesteer/engine/result.hpp"
#include "needlesteer/engine/robot_base_constraint.hpp"
#include "needlesteer/io/devices/igtl_message.hpp"
#include "needlesteer/io/devices/robot_limits.hpp"
#include "needlesteer/io/devices/robot_state.hpp"

namespace needlesteer::io {

struct RobotLinkConfig {
  std::string host = "127.0.0.1";
  std::uint16_t port = 18944;  // OpenIGTLink's usual port
  // Device names (PLUS-style FromToTo for transforms): targets out, poses and status in.
  std::string targetDevice = "TargetToRobot";
  std::string poseDevice = "EndEffectorToRobot";
  std::string statusDevice = "RobotStatus";
  RobotLimits limits;
  double watchdogTimeout = 0.1;  // s without a pose while the robot may move → fault + stop
  double pollPeriod = 0.005;     // s: the longest the worker waits on the socket before checking again
  double ackTimeout = 1.0;       // s for an ACK_<id> to come back
  double connectTimeout = 2.0;   // s
  std::uint64_t maxBodySize = 16u << 20;
  // m: while inserting, a reported pose farther than this from the last sent setpoint → fault (the
  // robot does not follow). 0: not checked.
  double maxTrackingError = 0;
};
engine::Status validate(const RobotLinkConfig& config);

enum class RobotEventKind {
  stateChanged,  // state, text (why)
  pose,          // pose, time (receipt, steady clock)
  status,        // status (STATUS from the robot)
  acknowledged,  // action, text (the command name)
  targetSent,    // requested, pose (as sent), clamped
  rejected,      // text: a message from the robot that was skipped (bad CRC, bad content, ...)
  error,         // text: something failed (a refused command, a lost link, ...)
};

struct RobotEvent {
  RobotEventKind kind = RobotEventKind::error;
  double time = 0;  // steady-clock seconds
  RobotState state = RobotState::disconnected;
  std::string text;
  engine::Pose pose;
  engine::Pose requested;
  bool clamped = false;
  RobotAction action = RobotAction::connect;
  IgtlStatus status;
  // For a change to fault: from the last pose received to the moment the fault was detected [s].
  double detectionLatency = 0;
};

class RobotLink {
 public:
  virtual ~RobotLink() = default;
  // An action valid in the current state (allowedActions) is queued and returns success; any other is
  // refused at once with a message. Its outcome comes back as events.
  virtual engine::Status request(RobotAction action) = 0;
  // Queues a target setpoint: refused unless inserting, or outside the workspace; speed-limited when
  // it is sent (robot_limits.hpp).
  virtual engine::Status sendTarget(const engine::Pose& target) = 0;
  virtual RobotState state() const = 0;
  virtual std::optional<engine::Pose> lastPose() const = 0;
  // Everything that happened since the last call, oldest first; never blocks.
  virtual std::vector<RobotEvent> pollEvents() = 0;
  // Also hands each event to `tap` as it happens (for a recorder: the guidance session writes the
  // link's events into the incident record), on the thread that produced it and with the link's event
  // lock held: the tap must be short and must not call the link. pollEvents() still gets every event.
  // Empty: none. One tap at a time; setting one replaces the last.
  virtual void setEventTap(std::function<void(const RobotEvent&)> tap) = 0;
};

// A pose [m] as an OpenIGTLink matrix [mm], and back (the rotation re-orthonormalised: the wire has
// float32 precision).
Eigen::Matrix4d poseToMatrixMm(const engine::Pose& pose);
engine::Pose poseFromMatrixMm(const Eigen::Matrix4d& matrix);
// Whether such a matrix is a pose: its 3 × 3 block a rotation within float32 rounding (|RᵀR − I| < 1e-3,
// det > 0) and its translation finite. The robot link and the simulated robot refuse anything else.
bool isRotationMm(const Eigen::Matrix4d& matrix);

}  // namespace needlesteer::io
