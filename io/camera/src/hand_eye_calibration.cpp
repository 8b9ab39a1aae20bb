#include "needlesteer/io/camera/hand_eye_calibration.hpp"

#include <Eigen/SVD>
#include <cmath>

namespace needlesteer::io {

engine::Result<HandEyeResult> calibrateHandEye(const std::vector<engine::Vec3>& robot,
                                               const std::vector<engine::Vec3>& image) {
  if (robot.size() != image.size()) {
    return engine::makeError("hand-eye calibration: " + std::to_string(robot.size()) + " robot points but " +
                             std::to_string(image.size()) + " image points");
  }
  const int n = static_cast<int>(robot.size());
  if (n < 3) return engine::makeError("hand-eye calibration: needs at least 3 markers, got " + std::to_string(n));
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (int i = 0; i < n; ++i) {
    if (!robot[i].allFinite() || !image[i].allFinite()) {
      return engine::makeError("hand-eye calibration: marker " + std::to_string(i) + " is not finite");
    }
    src.col(i) = robot[i];
    dst.col(i) = image[i];
  }
  // A rotation is determined only by markers that span a plane: check both sets.
  for (const Eigen::Matrix3Xd* set : {&src, &dst}) {
    const Eigen::Matrix3Xd centred = set->colwise() - set->rowwise().mean();
    const Eigen::JacobiSVD<Eigen::Matrix3Xd> svd(centred);
    const auto s = svd.singularValues();
    if (!(s[0] > 0) || s[1] < 1e-6 * s[0]) {
      return engine::makeError(std::string("hand-eye calibration: the ") + (set == &src ? "robot" : "image") +
                               " markers are collinear or coincide: the rotation is undetermined");
    }
  }
  const Eigen::Matrix4d t = Eigen::umeyama(src, dst, false);
  HandEyeResult r;
  r.robotToImage.matrix() = t;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double e = (r.robotToImage * robot[i] - image[i]).norm();
    r.residuals.push_back(e);
    sum += e * e;
    if (e > r.max) {
      r.max = e;
      r.worst = i;
    }
  }
  r.rms = std::sqrt(sum / n);
  if (!r.robotToImage.matrix().allFinite()) return engine::makeError("hand-eye calibration: the solution is not finite");
  return r;
}

}  // namespace needlesteer::io
