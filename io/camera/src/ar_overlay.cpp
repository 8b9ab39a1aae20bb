#include "needlesteer/io/camera/ar_overlay.hpp"

#include <algorithm>
#include <cmath>

#include "camera_cv.hpp"

namespace needlesteer::io {

namespace {

cv::Scalar scalar(Bgr c) {
  return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])};
}

// Sub-pixel drawing: cv::line with 4 fractional bits keeps the line where the projection puts it.
constexpr int kShift = 4;
cv::Point fixedPoint(const Vec2& p) {
  return {static_cast<int>(std::lround(p.x() * (1 << kShift))),
          static_cast<int>(std::lround(p.y() * (1 << kShift)))};
}

bool drawable(const std::optional<Vec2>& p) {
  // Far outside the frame a projection can overflow OpenCV's fixed-point coordinates.
  return p && std::abs(p->x()) < 1e6 && std::abs(p->y()) < 1e6;
}

}  // namespace

int drawPolyline(CameraFrame& frame, const ArView& view, const std::vector<engine::Vec3>& points, Bgr colour,
                 int thickness, bool closed) {
  if (frame.empty() || points.empty()) return 0;
  const auto px = projectPoints(view.camera, view.pose, points);
  cv::Mat m = detail::asMat(frame);
  const std::size_t n = px.size();
  const std::size_t segments = closed ? n : n - 1;
  for (std::size_t i = 0; i < segments && n > 1; ++i) {
    const auto& a = px[i];
    const auto& b = px[(i + 1) % n];
    if (drawable(a) && drawable(b)) {
      cv::line(m, fixedPoint(*a), fixedPoint(*b), scalar(colour), std::max(1, thickness), cv::LINE_AA,
               kShift);
    }
  }
  if (n == 1 && drawable(px[0]))
    cv::circle(m, fixedPoint(*px[0]), std::max(1, thickness) << kShift, scalar(colour), -1, cv::LINE_AA,
               kShift);
  return static_cast<int>(std::count_if(px.begin(), px.end(), [](const auto& p) { return p.has_value(); }));
}

int drawTrajectory(CameraFrame& frame, const ArView& view, const std::vector<engine::Vec3>& points,
                   const OverlayStyle& style) {
  return drawPolyline(frame, view, points, style.trajectory, style.thickness);
}

int drawNeedle(CameraFrame& frame, const ArView& view, const std::vector<engine::Vec3>& nodes,
               const OverlayStyle& style) {
  return drawPolyline(frame, view, nodes, style.needle, style.thickness);
}

int drawOutline(CameraFrame& frame, const ArView& view, const std::vector<engine::Vec3>& outline,
                const OverlayStyle& style) {
  return drawPolyline(frame, view, outline, style.outline, style.thickness, true);
}

Bgr valueColour(double value, double low, double high) {
  double t = high > low ? (value - low) / (high - low) : 0.0;
  if (!std::isfinite(t)) t = 0.0;
  t = std::clamp(t, 0.0, 1.0);
  // Blue (low) → green (middle) → red (high).
  const auto byte = [](double x) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(x, 0.0, 1.0) * 255.0));
  };
  if (t < 0.5) return {byte(1.0 - 2.0 * t), byte(2.0 * t), 0};
  return {0, byte(2.0 - 2.0 * t), byte(2.0 * t - 1.0)};
}

int drawValuePoints(CameraFrame& frame, const ArView& view, const std::vector<engine::Vec3>& points,
                    const std::vector<double>& values, double low, double high, const OverlayStyle& style) {
  if (frame.empty()) return 0;
  const auto px = projectPoints(view.camera, view.pose, points);
  cv::Mat m = detail::asMat(frame);
  int drawn = 0;
  for (std::size_t i = 0; i < px.size(); ++i) {
    if (!drawable(px[i])) continue;
    const double v = i < values.size() ? values[i] : low;
    cv::circle(m, fixedPoint(*px[i]), std::max(0, style.pointRadius) << kShift,
               scalar(valueColour(v, low, high)), -1, cv::LINE_8, kShift);
    ++drawn;
  }
  return drawn;
}

}  // namespace needlesteer::io
