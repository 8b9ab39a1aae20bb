// TissueSystem: the rest factorisation shared by the warped and pcg modes, and the preconditioned
// conjugate gradient of the pcg mode (paper §III-D-1: "a preconditioned conjugate gradient").
#include <string>

#include "needlesteer/engine/tissue_system.hpp"

namespace needlesteer::engine {

Status TissueSystem::factoriseRest() {
  // A₀ at rest: the stored rotations are replaced by the identity for the assembly only.
  const std::vector<Mat3> current = field_.rotations();
  if (Status st = field_.setRotations(std::vector<Mat3>(current.size(), Mat3::Identity())); !st) return st;
  Status st = assembleAndFactorise(restChol_);
  (void)field_.setRotations(current);
  if (!st) return st;
  restSlot_.clear();
  slots_ = 0;
  slotNode_.clear();
  slotUse_.clear();
  freeSlots_.clear();
  restActiveNodes_.clear();  // A₀ may have changed (regularisation, mode)
  gatheredActive_.clear();
  restFactorised_ = true;
  return {};
}

Status TissueSystem::assembleCurrent() {
  if (current_.nonZeros() == 0) current_ = a_;  // same pattern
  return assembleSystem(current_);
}

void TissueSystem::precondition(const Eigen::MatrixXd& r, Eigen::MatrixXd& z) const {
  Eigen::MatrixXd rest(r.rows(), r.cols());
  for (Eigen::Index c = 0; c < r.cols(); ++c) rest.col(c) = rotateToRest(r.col(c));
  restChol_.solve(rest, z);
  for (Eigen::Index c = 0; c < z.cols(); ++c) {
    Eigen::VectorXd v = z.col(c);
    rotateFromRest(v);
    z.col(c) = v;
  }
}

Status TissueSystem::solvePcg(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) {
  // One CG per column, advanced together so that the preconditioner runs on blocks.
  const Eigen::Index k = b.cols();
  x.setZero(b.rows(), k);
  Eigen::MatrixXd r = b, z, p, q;
  precondition(r, z);
  p = z;
  Eigen::VectorXd rz = (r.cwiseProduct(z)).colwise().sum().transpose();
  const Eigen::VectorXd bnorm = b.colwise().norm().transpose();
  constexpr int kMaxIterations = 500;
  for (pcgIterations_ = 0; pcgIterations_ < kMaxIterations; ++pcgIterations_) {
    bool done = true;
    for (Eigen::Index c = 0; c < k; ++c)
      if (r.col(c).norm() > pcgTolerance_ * std::max(bnorm[c], 1e-300)) done = false;
    if (done) return {};
    q = current_ * p;
    for (Eigen::Index c = 0; c < k; ++c) {
      const double pq = p.col(c).dot(q.col(c));
      if (pq <= 0.0 || !std::isfinite(pq)) {
        if (r.col(c).norm() <= pcgTolerance_ * std::max(bnorm[c], 1e-300)) continue;
        return makeError("tissue PCG: the tangent is not positive definite (column " + std::to_string(c) + ")");
      }
      const double alpha = rz[c] / pq;
      x.col(c) += alpha * p.col(c);
      r.col(c) -= alpha * q.col(c);
    }
    precondition(r, z);
    for (Eigen::Index c = 0; c < k; ++c) {
      const double next = r.col(c).dot(z.col(c));
      const double beta = rz[c] > 0.0 ? next / rz[c] : 0.0;
      rz[c] = next;
      p.col(c) = z.col(c) + beta * p.col(c);
    }
  }
  return makeError("tissue PCG: no convergence to " + std::to_string(pcgTolerance_) + " in " +
                   std::to_string(kMaxIterations) + " iterations");
}

}  // namespace needlesteer::engine
