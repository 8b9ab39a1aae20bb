#pragma once
// H_χ (paper §III-C-1): a 6-DoF bilateral constraint holding the needle's base node at the robot's
// end-effector pose X (position and orientation; the needle's axis is the end effector's local x).
#include "needlesteer/engine/constraint_context.hpp"
#include "needlesteer/engine/constraint_rows.hpp"

namespace needlesteer::engine {

struct Pose {
  Vec3 position = Vec3::Zero();
  Quat orientation = Quat::Identity();
};

class RobotBaseConstraint {
 public:
  void setTarget(const Pose& pose) { target_ = pose; }
  const Pose& target() const { return target_; }
  // Writes 6 rows; returns the first.
  int define(ConstraintRows& rows, const ConstraintContext& ctx) const;
  // The free violations of the 6 rows for another target pose, with H unchanged: what the inverse loop
  // changes for each perturbation δX_i (Algorithm 1, line 9).
  Eigen::Matrix<double, 6, 1> violation(const ConstraintContext& ctx, const Pose& pose) const;

 private:
  Pose target_;
};

}  // namespace needlesteer::engine
