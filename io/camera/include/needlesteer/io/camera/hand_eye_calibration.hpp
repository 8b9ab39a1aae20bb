#pragma once
// Hand–eye calibration from markers on the needle holder (issue 7): the rigid transform RobotToImage
// (robot coordinates → image, i.e. CT or tracker, coordinates) that best maps the markers' positions
// known in the robot's frame onto the same markers measured in the image, by Umeyama's least-squares
// method (Eigen::umeyama, rotation and translation, no scale), with the residual of every marker so
// that an outlier shows. It fails loudly, never returning an identity, on too few or collinear markers.
#include <Eigen/Geometry>
#include <vector>

#include "needlesteer/engine/result.hpp"
#include "needlesteer/engine/types.hpp"

namespace needlesteer::io {

struct HandEyeResult {
  Eigen::Isometry3d robotToImage = Eigen::Isometry3d::Identity();
  std::vector<double> residuals;  // |RobotToImage · robot_i − image_i| per marker [m]
  double rms = 0;                 // root mean square of the residuals [m]
  double max = 0;                 // [m]
  int worst = -1;                 // index of the largest residual
};

engine::Result<HandEyeResult> calibrateHandEye(const std::vector<engine::Vec3>& robotPoints,
                                               const std::vector<engine::Vec3>& imagePoints);

}  // namespace needlesteer::io
