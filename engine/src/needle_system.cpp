#include "needlesteer/engine/needle_system.hpp"

namespace needlesteer::engine {

Status NeedleSystem::freeMotion(const Eigen::VectorXd& externalForce, Eigen::VectorXd& xFree) {
  constexpr int kNode = CorotationalBeamModel::dofsPerNode;
  a_.reset(dofCount(), 2 * kNode - 1);
  for (int e = 0; e < model_.beamCount(); ++e) {
    const Mat12 k = model_.beamStiffness(e, tangent_);
    const int base = kNode * e;
    for (int j = 0; j < 12; ++j)
      for (int i = j; i < 12; ++i) a_.add(base + i, base + j, 0.5 * (k(i, j) + k(j, i)));
  }
  for (int d = 0; d < kNode; ++d) a_.add(d, d, kn_);
  if (Status st = a_.factorize(); !st)
    return makeError("needle: the system matrix cannot be factorised (is the needle base regularised?): " + st.error());
  if (externalForce.size() == dofCount()) freeForce_ = externalForce;
  else freeForce_.setZero(dofCount());
  model_.addForce(freeForce_);
  xFree = freeForce_;
  a_.solveInPlace(xFree);
  if (!xFree.allFinite()) return makeError("needle: the free motion is not finite");
  return {};
}

void NeedleSystem::solve(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) const {
  work_ = b;
  a_.solveInPlace(work_);
  x = work_;
}

}  // namespace needlesteer::engine
