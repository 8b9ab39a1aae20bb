#include "needlesteer/io/camera/camera_pose.hpp"

#include <cmath>

#include "camera_cv.hpp"

namespace needlesteer::io {

engine::Result<CameraPoseEstimate> estimateCameraPose(const CameraIntrinsics& camera,
                                                      const std::vector<engine::Vec3>& world,
                                                      const std::vector<Vec2>& pixels) {
  if (auto s = camera.validate(); !s) return engine::makeError("camera pose: " + s.error());
  if (world.size() != pixels.size()) {
    return engine::makeError("camera pose: " + std::to_string(world.size()) + " world points but " +
                             std::to_string(pixels.size()) + " pixels");
  }
  if (world.size() < 4)
    return engine::makeError("camera pose: needs at least 4 correspondences, got " +
                             std::to_string(world.size()));
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (std::size_t i = 0; i < world.size(); ++i) {
    if (!world[i].allFinite() || !pixels[i].allFinite()) {
      return engine::makeError("camera pose: correspondence " + std::to_string(i) + " is not finite");
    }
    object.emplace_back(world[i].x(), world[i].y(), world[i].z());
    image.emplace_back(pixels[i].x(), pixels[i].y());
  }
  // Collinear world points leave the rotation about their line undetermined.
  Eigen::Matrix3Xd centred(3, static_cast<Eigen::Index>(world.size()));
  engine::Vec3 mean = engine::Vec3::Zero();
  for (const auto& p : world) mean += p;
  mean /= static_cast<double>(world.size());
  for (std::size_t i = 0; i < world.size(); ++i) centred.col(static_cast<Eigen::Index>(i)) = world[i] - mean;
  const Eigen::JacobiSVD<Eigen::Matrix3Xd> svd(centred);
  const auto sv = svd.singularValues();
  if (sv[0] <= 0 || sv[1] < 1e-9 * sv[0])
    return engine::makeError("camera pose: the world points are all on one line");

  const cv::Mat k = detail::cameraMatrix(camera), d = detail::distortion(camera);
  cv::Mat rvec, tvec;
  try {
    if (!cv::solvePnP(object, image, k, d, rvec, tvec, false, cv::SOLVEPNP_SQPNP)) {
      return engine::makeError("camera pose: cv::solvePnP found no pose");
    }
    cv::solvePnPRefineLM(object, image, k, d, rvec, tvec);
  } catch (const cv::Exception& e) {
    return engine::makeError(std::string("camera pose: cv::solvePnP failed: ") + e.what());
  }
  CameraPoseEstimate out;
  out.pose = detail::fromRvecTvec(rvec, tvec);
  const auto projected = projectPoints(camera, out.pose, world);
  double sum = 0;
  for (std::size_t i = 0; i < world.size(); ++i) {
    if (!projected[i])
      return engine::makeError("camera pose: world point " + std::to_string(i) +
                               " ends up behind the camera");
    const double e = (*projected[i] - pixels[i]).norm();
    out.residuals.push_back(e);
    sum += e * e;
    out.maxError = std::max(out.maxError, e);
  }
  out.rmsError = std::sqrt(sum / static_cast<double>(world.size()));
  return out;
}

}  // namespace needlesteer::io
