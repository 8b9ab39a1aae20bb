#include "needlesteer/io/devices/robot_limits.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace needlesteer::io {

engine::Status validate(const RobotLimits& l) {
  if (!(l.maxSpeed > 0) || !std::isfinite(l.maxSpeed)) return engine::makeError("robot limits: max speed must be > 0");
  if (!(l.maxAngularSpeed > 0) || !std::isfinite(l.maxAngularSpeed)) {
    return engine::makeError("robot limits: max angular speed must be > 0");
  }
  if (!(l.maxStepInterval > 0) || !std::isfinite(l.maxStepInterval)) {
    return engine::makeError("robot limits: max step interval must be finite and > 0");
  }
  if (!(l.safetyFactor > 0 && l.safetyFactor <= 1)) return engine::makeError("robot limits: safety factor must be in (0, 1]");
  if (!l.workspaceMin.allFinite() || !l.workspaceMax.allFinite() || (l.workspaceMin.array() >= l.workspaceMax.array()).any()) {
    return engine::makeError("robot limits: the workspace box needs finite min < max on every axis");
  }
  return {};
}

engine::Status checkWorkspace(const RobotLimits& l, const engine::Pose& t) {
  if (!t.position.allFinite() || !t.orientation.coeffs().allFinite()) {
    return engine::makeError("target pose refused: not finite");
  }
  if (std::abs(t.orientation.norm() - 1.0) > 1e-6) return engine::makeError("target pose refused: orientation is not a unit quaternion");
  static const char* kAxis = "xyz";
  for (int i = 0; i < 3; ++i) {
    if (t.position[i] < l.workspaceMin[i] || t.position[i] > l.workspaceMax[i]) {
      std::ostringstream s;
      s << "target pose refused: " << kAxis[i] << " = " << t.position[i] * 1e3 << " mm is outside the workspace ["
        << l.workspaceMin[i] * 1e3 << ", " << l.workspaceMax[i] * 1e3 << "] mm";
      return engine::makeError(s.str());
    }
  }
  return {};
}

LimitedTarget limitStep(const RobotLimits& l, const engine::Pose& previous, const engine::Pose& target, double dt) {
  const double interval = std::clamp(dt, 0.0, l.maxStepInterval);
  LimitedTarget out{target, false};
  const double maxStep = l.maxSpeed * l.safetyFactor * interval;
  const engine::Vec3 d = target.position - previous.position;
  const double dist = d.norm();
  if (dist > maxStep) {
    out.pose.position = previous.position + d * (maxStep / dist);
    out.clamped = true;
  }
  const double angle = previous.orientation.angularDistance(target.orientation);
  const double maxAngle = l.maxAngularSpeed * l.safetyFactor * interval;
  if (angle > maxAngle) {
    out.pose.orientation = previous.orientation.slerp(maxAngle / angle, target.orientation).normalized();
    out.clamped = true;
  }
  return out;
}

}  // namespace needlesteer::io
