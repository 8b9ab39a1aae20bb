#pragma once
// What a constraint sees when it writes its rows (paper eq. 10: H is built once per step from the
// positions at its start) and its free violations (from the free motion of eq. 16–17).
#include "needlesteer/engine/corotational_beam_model.hpp"
#include "needlesteer/engine/types.hpp"

namespace needlesteer::engine {

struct ConstraintContext {
  const Eigen::Matrix3Xd& tissue;        // tissue positions at the start of the step
  const Eigen::VectorXd& tissueFree;     // tissue free-motion increment (3N)
  const CorotationalBeamModel& needle;   // needle at the start of the step
  const Eigen::VectorXd& needleFree;     // needle free-motion increment (6 per node)

  Vec3 tissueFreePosition(int node) const { return tissue.col(node) + tissueFree.segment<3>(3 * node); }
  Vec3 needleFreePosition(int node) const { return needle.position(node) + needleFree.segment<3>(6 * node); }
};

}  // namespace needlesteer::engine
