#pragma once
// Conversions between the io layer's plain camera types and OpenCV's, inside io/src only (OpenCV stays
// out of the public headers).
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "needlesteer/io/camera/camera_frame.hpp"
#include "needlesteer/io/camera/camera_intrinsics.hpp"

namespace needlesteer::io::detail {

// A view of the frame's pixels (no copy): drawing into it draws into the frame.
inline cv::Mat asMat(CameraFrame& f) { return cv::Mat(f.height, f.width, CV_8UC3, f.bgr.data()); }
inline cv::Mat asMat(const CameraFrame& f) {
  return cv::Mat(f.height, f.width, CV_8UC3, const_cast<std::uint8_t*>(f.bgr.data()));  // read-only use
}

// A copy of an 8-bit image (grey, BGR or BGRA) as a BGR frame.
inline CameraFrame fromMat(const cv::Mat& m) {
  cv::Mat bgr;
  if (m.channels() == 1) {
    cv::cvtColor(m, bgr, cv::COLOR_GRAY2BGR);
  } else if (m.channels() == 4) {
    cv::cvtColor(m, bgr, cv::COLOR_BGRA2BGR);
  } else {
    bgr = m;
  }
  if (bgr.depth() != CV_8U) bgr.convertTo(bgr, CV_8U);
  CameraFrame f(bgr.cols, bgr.rows);
  cv::Mat dst = asMat(f);
  bgr.copyTo(dst);
  return f;
}

inline cv::Mat cameraMatrix(const CameraIntrinsics& c) {
  return (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
}
inline cv::Mat distortion(const CameraIntrinsics& c) {
  cv::Mat d(static_cast<int>(c.distortion.size()), 1, CV_64F);
  for (std::size_t i = 0; i < c.distortion.size(); ++i) d.at<double>(static_cast<int>(i)) = c.distortion[i];
  return d;
}

// Rodrigues vector and translation of a pose, and back.
inline void toRvecTvec(const CameraPose& p, cv::Mat& rvec, cv::Mat& tvec) {
  cv::Mat r(3, 3, CV_64F);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r.at<double>(i, j) = p.rotation(i, j);
  }
  cv::Rodrigues(r, rvec);
  tvec = (cv::Mat_<double>(3, 1) << p.translation.x(), p.translation.y(), p.translation.z());
}
inline CameraPose fromRvecTvec(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat r;
  cv::Rodrigues(rvec, r);
  CameraPose p;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) p.rotation(i, j) = r.at<double>(i, j);
    p.translation[i] = tvec.at<double>(i);
  }
  return p;
}

}  // namespace needlesteer::io::detail
