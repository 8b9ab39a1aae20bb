#pragma once
// A calibrated camera's pose from 2D–3D correspondences (markers seen in the image, known in the
// world): cv::solvePnP (SQPnP, refined by Levenberg–Marquardt), with the reprojection error.
#include <vector>

#include "needlesteer/io/camera/camera_intrinsics.hpp"

namespace needlesteer::io {

struct CameraPoseEstimate {
  CameraPose pose;                // WorldToCamera
  double rmsError = 0;            // reprojection [px]
  double maxError = 0;            // [px]
  std::vector<double> residuals;  // per point [px]
};

// world[i] ↔ pixels[i]; at least 4 points, not all on one line. Errors say which input is wrong.
engine::Result<CameraPoseEstimate> estimateCameraPose(const CameraIntrinsics& camera,
                                                      const std::vector<engine::Vec3>& world,
                                                      const std::vector<Vec2>& pixels);

}  // namespace needlesteer::io
