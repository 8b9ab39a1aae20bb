#include "needlesteer/engine/robot_base_constraint.hpp"

namespace needlesteer::engine {

int RobotBaseConstraint::define(ConstraintRows& rows, const ConstraintContext& ctx) const {
  const int first = rows.beginBlock(ConstraintLaw::Bilateral, 6);
  for (int r = 0; r < 6; ++r) rows.needle(first + r, r, 1.0);
  const auto d = violation(ctx, target_);
  for (int r = 0; r < 6; ++r) rows.setDeltaFree(first + r, d[r]);
  return first;
}

Eigen::Matrix<double, 6, 1> RobotBaseConstraint::violation(const ConstraintContext& ctx, const Pose& pose) const {
  Eigen::Matrix<double, 6, 1> d;
  d.head<3>() = ctx.needleFreePosition(0) - pose.position;
  // Rotation rows: the free rotation increment minus the increment that brings the base frame onto
  // the end effector's, both world rotation vectors (q ← exp(θ) q).
  const Eigen::AngleAxisd needed(pose.orientation * ctx.needle.orientation(0).conjugate());
  d.tail<3>() = ctx.needleFree.segment<3>(3) - needed.angle() * needed.axis();
  return d;
}

}  // namespace needlesteer::engine
