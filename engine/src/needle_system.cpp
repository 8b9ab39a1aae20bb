#include "needlesteer/engine/needle_system.hpp"

namespace needlesteer::engine {

Status NeedleSystem::freeMotion(const Eigen::VectorXd& externalForce, Eigen::VectorXd& xFree) {
  triplets_.clear();
  model_.addStiffness(triplets_, BeamTangent::material);
  for (int d = 0; d < 6; ++d) triplets_.emplace_back(d, d, kn_);
  a_.resize(dofCount(), dofCount());
  a_.setFromTriplets(triplets_.begin(), triplets_.end());
  if (!analysed_) {
    ldlt_.analyzePattern(a_);
    analysed_ = true;
  }
  ldlt_.factorize(a_);
  if (ldlt_.info() != Eigen::Success)
    return makeError("needle: the system matrix cannot be factorised (is the needle base regularised?)");
  Eigen::VectorXd b = externalForce.size() == dofCount() ? externalForce : Eigen::VectorXd::Zero(dofCount());
  model_.addForce(b);
  xFree = ldlt_.solve(b);
  if (!xFree.allFinite()) return makeError("needle: the free motion is not finite");
  return {};
}

}  // namespace needlesteer::engine
