#pragma once
// Augmented-reality drawing over a camera frame: 3D geometry in world coordinates (metres) projected
// through a calibrated camera (cv::projectPoints, with distortion) and drawn into the frame's pixels.
// The desired trajectory, the needle (polylines), the foam outline (a closed polyline) and stress-coloured
// points. Parts at or behind the camera's plane are not drawn.
#include <array>
#include <cstdint>
#include <vector>

#include "needlesteer/io/camera/camera_frame.hpp"
#include "needlesteer/io/camera/camera_intrinsics.hpp"

namespace needlesteer::io {

using Bgr = std::array<std::uint8_t, 3>;

struct OverlayStyle {
  Bgr trajectory{0, 200, 255};  // orange-yellow
  Bgr needle{255, 255, 255};
  Bgr outline{255, 160, 0};
  int thickness = 2;    // [px]
  int pointRadius = 3;  // [px]
};

struct ArView {
  CameraIntrinsics camera;
  CameraPose pose;  // WorldToCamera
};

// A polyline through the points, open or closed; returns how many of its points were in front of the
// camera (segments with an end behind it are left out).
int drawPolyline(CameraFrame& frame, const ArView& view, const std::vector<engine::Vec3>& points, Bgr colour,
                 int thickness, bool closed = false);
int drawTrajectory(CameraFrame& frame, const ArView& view, const std::vector<engine::Vec3>& points,
                   const OverlayStyle& style = {});
int drawNeedle(CameraFrame& frame, const ArView& view, const std::vector<engine::Vec3>& nodes,
               const OverlayStyle& style = {});
int drawOutline(CameraFrame& frame, const ArView& view, const std::vector<engine::Vec3>& outline,
                const OverlayStyle& style = {});
// Filled discs coloured by value on a blue → green → red scale from `low` to `high` (e.g. von Mises
// stress [Pa]); values outside are clamped. Returns how many were drawn.
int drawValuePoints(CameraFrame& frame, const ArView& view, const std::vector<engine::Vec3>& points,
                    const std::vector<double>& values, double low, double high,
                    const OverlayStyle& style = {});
// The colour drawValuePoints gives a value.
Bgr valueColour(double value, double low, double high);

}  // namespace needlesteer::io
