#pragma once
// What the robot link enforces before a target pose leaves this computer (SI units):
//  - the workspace, an axis-aligned box in the robot's frame: a target outside it (or not finite)
//    is REFUSED, nothing is sent. A target outside the box means a wrong plan or registration;
//    moving to the nearest boundary point instead would insert the needle somewhere unplanned.
//  - the speed limits: a target farther from the last sent one than max speed × the time since then
//    is CLAMPED onto the straight line (and the rotation onto the slerp) towards it, so that the
//    stream of sent setpoints never implies a speed above the limit. The controller streams
//    setpoints (about 100 per second); a clamped one is followed by the next, as in the paper's
//    closed loop, which also limits the robot's speed.
#include <string>

#include "needlesteer/engine/result.hpp"
#include "needlesteer/engine/robot_base_constraint.hpp"

namespace needlesteer::io {

struct RobotLimits {
  double maxSpeed = 0.025;        // m/s (25 mm/s, issue 7)
  double maxAngularSpeed = 0.5;   // rad/s
  // The longest interval the clamp credits: after a pause the first setpoint moves at most this long.
  double maxStepInterval = 0.1;   // s
  engine::Vec3 workspaceMin{-0.25, -0.25, -0.25};  // m, robot frame
  engine::Vec3 workspaceMax{0.25, 0.25, 0.25};
  // Setpoints go out at this fraction of the limits, so that the float32 rounding of the wire (and of
  // the header's timestamp) never makes a sent setpoint read as faster than the limit.
  double safetyFactor = 0.995;
};

engine::Status validate(const RobotLimits& limits);
// Refuses a pose outside the workspace or with a non-finite or non-unit orientation, saying which.
engine::Status checkWorkspace(const RobotLimits& limits, const engine::Pose& target);

struct LimitedTarget {
  engine::Pose pose;
  bool clamped = false;
};
// The setpoint to send `dt` seconds after `previous` was sent, on the way to `target`.
LimitedTarget limitStep(const RobotLimits& limits, const engine::Pose& previous, const engine::Pose& target, double dt);

}  // namespace needlesteer::io
