#pragma once
// Intrinsic calibration from photographs of a chessboard: cv::findChessboardCorners, cornerSubPix
// refinement and cv::calibrateCamera, as OpenCV's calibration sample does.
#include <string>
#include <vector>

#include "needlesteer/io/camera/camera_intrinsics.hpp"

namespace needlesteer::io {

struct ChessboardOptions {
  int columns = 9;              // inner corners per row
  int rows = 6;                 // inner corners per column
  double squareSize = 0.025;    // [m]
  bool fixAspectRatio = false;  // fx = fy (cv::CALIB_FIX_ASPECT_RATIO)
  bool zeroTangent = false;     // p1 = p2 = 0 (cv::CALIB_ZERO_TANGENT_DIST)
  engine::Status validate() const;
};

struct ChessboardCalibration {
  CameraIntrinsics camera;            // camera.rms: over all corners of the images used [px]
  std::vector<std::string> used;      // images whose board was found
  std::vector<std::string> rejected;  // images without the whole board, with why
  std::vector<double> viewErrors;     // RMS per used image [px]
  std::vector<CameraPose> views;      // BoardToCamera per used image
};

// Needs at least 3 images with the whole board, all of one size. Errors name the file.
engine::Result<ChessboardCalibration> calibrateFromChessboards(const std::vector<std::string>& images,
                                                               const ChessboardOptions& options);

}  // namespace needlesteer::io
