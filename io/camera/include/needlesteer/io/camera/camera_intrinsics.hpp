#pragma once
// A camera's intrinsic calibration (pinhole + OpenCV's distortion model), its pose, and the projection
// of 3D points to pixels. Saved and loaded as OpenCV YAML with the keys of OpenCV's own calibration
// sample (image_width, image_height, camera_matrix, distortion_coefficients, avg_reprojection_error),
// so files written by that sample load here too.
#include <optional>
#include <string>
#include <vector>

#include "needlesteer/engine/result.hpp"
#include "needlesteer/engine/types.hpp"

namespace needlesteer::io {

using Vec2 = Eigen::Vector2d;

struct CameraIntrinsics {
  int width = 0, height = 0;       // [px]
  double fx = 0, fy = 0;           // focal lengths [px]
  double cx = 0, cy = 0;           // principal point [px]
  std::vector<double> distortion;  // OpenCV's order: k1, k2, p1, p2[, k3[, k4, k5, k6]]; empty: none
  std::optional<double> rms;       // RMS reprojection error of the calibration [px], when known
  engine::Status validate() const;
};

// WorldToCamera: a world point x maps to rotation · x + translation in the camera's frame (OpenCV's:
// x right, y down, z along the optical axis). World units are metres.
struct CameraPose {
  engine::Mat3 rotation = engine::Mat3::Identity();
  engine::Vec3 translation = engine::Vec3::Zero();
  engine::Vec3 toCamera(const engine::Vec3& world) const { return rotation * world + translation; }
};

// Pixels of world points, with the distortion (cv::projectPoints). Points at or behind the camera's
// plane (z ≤ 0 in its frame) have no pixel: std::nullopt.
std::vector<std::optional<Vec2>> projectPoints(const CameraIntrinsics& camera, const CameraPose& pose,
                                               const std::vector<engine::Vec3>& world);

// Errors name the file and the key.
engine::Status saveIntrinsics(const CameraIntrinsics& camera, const std::string& path);
engine::Result<CameraIntrinsics> loadIntrinsics(const std::string& path);

}  // namespace needlesteer::io
