#include "needlesteer/io/camera/camera_calibration.hpp"

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "camera_cv.hpp"

namespace needlesteer::io {

engine::Status ChessboardOptions::validate() const {
  if (columns < 2 || rows < 2) {
    return engine::makeError("the board needs at least 2 × 2 inner corners, got " + std::to_string(columns) +
                             "x" + std::to_string(rows));
  }
  if (!(std::isfinite(squareSize) && squareSize > 0)) return engine::makeError("the square size must be > 0");
  return {};
}

engine::Result<ChessboardCalibration> calibrateFromChessboards(const std::vector<std::string>& images,
                                                               const ChessboardOptions& options) {
  if (auto s = options.validate(); !s) return engine::makeError(s.error());
  const cv::Size board(options.columns, options.rows);
  std::vector<cv::Point3f> boardPoints;
  for (int r = 0; r < options.rows; ++r) {
    for (int c = 0; c < options.columns; ++c) {
      boardPoints.emplace_back(static_cast<float>(c * options.squareSize),
                               static_cast<float>(r * options.squareSize), 0.f);
    }
  }
  ChessboardCalibration out;
  std::vector<std::vector<cv::Point2f>> corners;
  cv::Size size;
  std::string sizeFrom;
  for (const auto& path : images) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
      return engine::makeError("cannot read image '" + path + "': no such file");
    cv::Mat grey = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (grey.empty())
      return engine::makeError("cannot read image '" + path + "': not an image OpenCV can decode");
    if (size.empty()) {
      size = grey.size();
      sizeFrom = path;
    } else if (grey.size() != size) {
      return engine::makeError("image '" + path + "' is " + std::to_string(grey.cols) + " × " +
                               std::to_string(grey.rows) + " px but '" + sizeFrom + "' is " +
                               std::to_string(size.width) + " × " + std::to_string(size.height) +
                               ": calibrate one camera at one resolution");
    }
    std::vector<cv::Point2f> found;
    const bool ok = cv::findChessboardCorners(
        grey, board, found,
        cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_FAST_CHECK | cv::CALIB_CB_NORMALIZE_IMAGE);
    if (!ok) {
      out.rejected.push_back(path + ": no " + std::to_string(options.columns) + "x" +
                             std::to_string(options.rows) + " board found");
      continue;
    }
    // The refinement of OpenCV's calibration sample: an 11 × 11 window, 30 iterations or 0.0001 px.
    cv::cornerSubPix(grey, found, cv::Size(11, 11), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.0001));
    corners.push_back(std::move(found));
    out.used.push_back(path);
  }
  if (corners.size() < 3) {
    return engine::makeError("calibration needs at least 3 images with the whole " +
                             std::to_string(options.columns) + "x" + std::to_string(options.rows) +
                             " board; found it in " + std::to_string(corners.size()) + " of " +
                             std::to_string(images.size()));
  }
  int flags = 0;
  cv::Mat k = cv::Mat::eye(3, 3, CV_64F);
  if (options.fixAspectRatio) flags |= cv::CALIB_FIX_ASPECT_RATIO;  // keeps fx / fy of the initial K: 1
  if (options.zeroTangent) flags |= cv::CALIB_ZERO_TANGENT_DIST;
  cv::Mat d;
  std::vector<cv::Mat> rvecs, tvecs;
  const std::vector<std::vector<cv::Point3f>> objects(corners.size(), boardPoints);
  double rms = 0;
  try {
    rms = cv::calibrateCamera(objects, corners, size, k, d, rvecs, tvecs, flags);
  } catch (const cv::Exception& e) {
    return engine::makeError(std::string("cv::calibrateCamera failed: ") + e.what());
  }
  CameraIntrinsics& cam = out.camera;
  cam.width = size.width;
  cam.height = size.height;
  cam.fx = k.at<double>(0, 0);
  cam.fy = k.at<double>(1, 1);
  cam.cx = k.at<double>(0, 2);
  cam.cy = k.at<double>(1, 2);
  for (int i = 0; i < static_cast<int>(d.total()); ++i) cam.distortion.push_back(d.at<double>(i));
  cam.rms = rms;
  if (auto s = cam.validate(); !s)
    return engine::makeError("the calibration gave an invalid camera: " + s.error());
  for (std::size_t v = 0; v < corners.size(); ++v) {
    std::vector<cv::Point2f> projected;
    cv::projectPoints(boardPoints, rvecs[v], tvecs[v], k, d, projected);
    double sum = 0;
    for (std::size_t i = 0; i < projected.size(); ++i) {
      const cv::Point2f e = projected[i] - corners[v][i];
      sum += e.dot(e);
    }
    out.viewErrors.push_back(std::sqrt(sum / static_cast<double>(projected.size())));
    out.views.push_back(detail::fromRvecTvec(rvecs[v], tvecs[v]));
  }
  return out;
}

}  // namespace needlesteer::io
