#include "needlesteer/io/camera/camera_intrinsics.hpp"

#include <cmath>
#include <filesystem>
#include <opencv2/core/persistence.hpp>

#include "camera_cv.hpp"

namespace needlesteer::io {

engine::Status CameraIntrinsics::validate() const {
  auto bad = [](const std::string& m) { return engine::Status(engine::makeError(m)); };
  if (width <= 0 || height <= 0)
    return bad("image size must be positive, got " + std::to_string(width) + " × " + std::to_string(height));
  if (!(std::isfinite(fx) && fx > 0) || !(std::isfinite(fy) && fy > 0))
    return bad("focal lengths fx, fy must be finite and > 0");
  if (!std::isfinite(cx) || !std::isfinite(cy)) return bad("principal point cx, cy must be finite");
  const std::size_t n = distortion.size();
  if (n != 0 && n != 4 && n != 5 && n != 8 && n != 12 && n != 14) {
    return bad("distortion must have 0, 4, 5, 8, 12 or 14 coefficients, got " + std::to_string(n));
  }
  for (double d : distortion) {
    if (!std::isfinite(d)) return bad("distortion coefficients must be finite");
  }
  return {};
}

std::vector<std::optional<Vec2>> projectPoints(const CameraIntrinsics& camera, const CameraPose& pose,
                                               const std::vector<engine::Vec3>& world) {
  std::vector<std::optional<Vec2>> out(world.size());
  std::vector<cv::Point3d> front;
  std::vector<std::size_t> index;
  for (std::size_t i = 0; i < world.size(); ++i) {
    const engine::Vec3 c = pose.toCamera(world[i]);
    if (c.z() > 0 && c.allFinite()) {
      front.emplace_back(c.x(), c.y(), c.z());
      index.push_back(i);
    }
  }
  if (front.empty()) return out;
  // The points are already in the camera frame: project with the identity pose.
  std::vector<cv::Point2d> pixels;
  cv::projectPoints(front, cv::Mat::zeros(3, 1, CV_64F), cv::Mat::zeros(3, 1, CV_64F),
                    detail::cameraMatrix(camera), detail::distortion(camera), pixels);
  for (std::size_t k = 0; k < index.size(); ++k) out[index[k]] = Vec2(pixels[k].x, pixels[k].y);
  return out;
}

engine::Status saveIntrinsics(const CameraIntrinsics& camera, const std::string& path) {
  if (auto s = camera.validate(); !s)
    return engine::makeError("cannot save camera '" + path + "': " + s.error());
  try {
    cv::FileStorage fs(path, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened())
      return engine::makeError("cannot write camera calibration '" + path + "': cannot create the file");
    fs << "image_width" << camera.width << "image_height" << camera.height;
    fs << "camera_matrix" << detail::cameraMatrix(camera);
    fs << "distortion_coefficients" << detail::distortion(camera);
    if (camera.rms) fs << "avg_reprojection_error" << *camera.rms;
    fs.release();
  } catch (const cv::Exception& e) {
    return engine::makeError("cannot write camera calibration '" + path + "': " + e.what());
  }
  return {};
}

engine::Result<CameraIntrinsics> loadIntrinsics(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return engine::makeError("cannot read camera calibration '" + path + "': no such file");
  }
  const std::string where = "camera calibration '" + path + "'";
  CameraIntrinsics c;
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ);
    if (!fs.isOpened()) return engine::makeError("cannot read " + where + ": not an OpenCV YAML/XML file");
    if (fs["image_width"].empty() || fs["image_height"].empty()) {
      return engine::makeError(where + ": no image_width / image_height");
    }
    fs["image_width"] >> c.width;
    fs["image_height"] >> c.height;
    cv::Mat k, d;
    if (!fs["camera_matrix"].isMap())
      return engine::makeError(where + ": camera_matrix must be a 3 × 3 !!opencv-matrix");
    fs["camera_matrix"] >> k;
    if (k.rows != 3 || k.cols != 3)
      return engine::makeError(where + ": camera_matrix must be a 3 × 3 matrix");
    k.convertTo(k, CV_64F);
    c.fx = k.at<double>(0, 0);
    c.fy = k.at<double>(1, 1);
    c.cx = k.at<double>(0, 2);
    c.cy = k.at<double>(1, 2);
    if (!fs["distortion_coefficients"].empty() && !fs["distortion_coefficients"].isMap()) {
      return engine::makeError(where + ": distortion_coefficients must be an !!opencv-matrix");
    }
    fs["distortion_coefficients"] >> d;
    if (!d.empty()) {
      if (d.rows != 1 && d.cols != 1)
        return engine::makeError(where + ": distortion_coefficients must be a vector");
      d.convertTo(d, CV_64F);
      d = d.reshape(1, static_cast<int>(d.total()));
      for (int i = 0; i < d.rows; ++i) c.distortion.push_back(d.at<double>(i));
    }
    if (!fs["avg_reprojection_error"].empty()) {
      double rms = 0;
      fs["avg_reprojection_error"] >> rms;
      c.rms = rms;
    }
  } catch (const cv::Exception& e) {
    return engine::makeError("cannot read " + where + ": " + e.what());
  }
  if (auto s = c.validate(); !s) return engine::makeError(where + ": " + s.error());
  return c;
}

}  // namespace needlesteer::io
