#pragma once
// Numeric types shared by the engine. Units are SI throughout (m, N, Pa, s, rad).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace needlesteer::engine {

using Scalar = double;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;
using Mat12 = Eigen::Matrix<double, 12, 12>;
using Vec12 = Eigen::Matrix<double, 12, 1>;

// [v]×: the cross-product matrix, [v]× u = v × u.
inline Mat3 skew(const Vec3& v) {
  Mat3 s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

}  // namespace needlesteer::engine
