#include "needlesteer/io/devices/robot_link.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "needlesteer/io/devices/igtl_stream_parser.hpp"

namespace needlesteer::io {

engine::Status validate(const RobotLinkConfig& c) {
  if (auto s = validate(c.limits); !s) return s;
  if (!(c.watchdogTimeout > 0) || !std::isfinite(c.watchdogTimeout)) {
    return engine::makeError("robot link: watchdog timeout must be finite and > 0");
  }
  if (!(c.pollPeriod > 0) || c.pollPeriod > c.watchdogTimeout) {
    return engine::makeError("robot link: poll period must be > 0 and at most the watchdog timeout");
  }
  if (!(c.ackTimeout > 0) || !(c.connectTimeout > 0) || !std::isfinite(c.ackTimeout) || !std::isfinite(c.connectTimeout)) {
    return engine::makeError("robot link: ACK and connect timeouts must be finite and > 0");
  }
  if (!(c.maxTrackingError >= 0) || !std::isfinite(c.maxTrackingError)) {
    return engine::makeError("robot link: max tracking error must be finite and >= 0 (0: not checked)");
  }
  if (c.maxBodySize == 0 || c.maxBodySize > kIgtlMaxBodySizeCap) {
    return engine::makeError("robot link: max body size must be 1 byte to 1 GiB");
  }
  for (const std::string* name : {&c.targetDevice, &c.poseDevice, &c.statusDevice}) {
    if (name->empty() || name->size() > kIgtlDeviceNameSize) {
      return engine::makeError("robot link: device name '" + *name + "' must have 1 to 20 characters");
    }
  }
  if (c.port == 0) return engine::makeError("robot link: port must be 1 to 65535");
  return {};
}

Eigen::Matrix4d poseToMatrixMm(const engine::Pose& pose) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = pose.orientation.normalized().toRotationMatrix();
  m.topRightCorner<3, 1>() = pose.position * 1e3;
  return m;
}

bool isRotationMm(const Eigen::Matrix4d& matrix) {
  const Eigen::Matrix3d r = matrix.topLeftCorner<3, 3>();
  const double offOrthonormal = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  return offOrthonormal < 1e-3 && r.determinant() > 0 && matrix.topRightCorner<3, 1>().allFinite();
}

engine::Pose poseFromMatrixMm(const Eigen::Matrix4d& matrix) {
  engine::Pose p;
  p.position = matrix.topRightCorner<3, 1>() * 1e-3;
  const Eigen::Matrix3d r = matrix.topLeftCorner<3, 3>();
  p.orientation = engine::Quat(r).normalized();
  return p;
}

}  // namespace needlesteer::io
