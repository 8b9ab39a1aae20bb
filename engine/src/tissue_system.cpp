#include "needlesteer/engine/tissue_system.hpp"

#include <string>

namespace needlesteer::engine {

Result<TissueSystem> TissueSystem::create(CorotationalTetraForceField field, std::vector<int> fixedNodes) {
  std::vector<char> fixed(static_cast<size_t>(field.nodeCount()), 0);
  for (int n : fixedNodes) {
    if (n < 0 || n >= field.nodeCount())
      return makeError("fixed node " + std::to_string(n) + " is out of range [0, " +
                       std::to_string(field.nodeCount()) + ")");
    fixed[static_cast<size_t>(n)] = 1;
  }
  return TissueSystem(std::move(field), std::move(fixed));
}

TissueSystem::TissueSystem(CorotationalTetraForceField field, std::vector<char> fixed)
    : field_(std::move(field)), fixed_(std::move(fixed)) {
  const int n = field_.nodeCount();
  x_.resize(3, n);
  for (int i = 0; i < n; ++i) x_.col(i) = field_.restMesh().nodes[static_cast<size_t>(i)];
  regularisation_ = Eigen::VectorXd::Zero(dofCount());
  a_ = field_.stiffnessPattern();
  a_.makeCompressed();
  diagonalIndex_.assign(static_cast<size_t>(dofCount()), -1);
  for (int col = 0; col < a_.outerSize(); ++col) {
    for (int k = a_.outerIndexPtr()[col]; k < a_.outerIndexPtr()[col + 1]; ++k) {
      const int row = a_.innerIndexPtr()[k];
      if (row == col) diagonalIndex_[static_cast<size_t>(col)] = k;
      else if (fixed_[static_cast<size_t>(row / 3)] || fixed_[static_cast<size_t>(col / 3)]) fixedEntries_.push_back(k);
    }
  }
}

void TissueSystem::setRegularisation(const std::vector<int>& nodes, double kv) {
  regularisation_.setZero();
  for (int n : nodes) regularisation_.segment<3>(3 * n).setConstant(kv);
}

Status TissueSystem::freeMotion(const Eigen::VectorXd& externalForce, Eigen::VectorXd& xFree) {
  field_.updateRotations(x_);
  if (Status st = field_.assembleInto(a_); !st) return st;
  double* values = a_.valuePtr();
  for (int d = 0; d < dofCount(); ++d) values[diagonalIndex_[static_cast<size_t>(d)]] += regularisation_[d];
  // Dirichlet nodes: identity rows and columns, zero right-hand side (their increment is zero).
  for (int k : fixedEntries_) values[k] = 0.0;
  for (int node = 0; node < nodeCount(); ++node)
    if (fixed_[static_cast<size_t>(node)])
      for (int c = 0; c < 3; ++c) values[diagonalIndex_[static_cast<size_t>(3 * node + c)]] = 1.0;
  if (!analysed_) {
    if (Status st = chol_.analyze(a_); !st) return st;
    analysed_ = true;
  }
  if (Status st = chol_.factorize(a_); !st) return makeError("tissue: " + st.error());

  Eigen::VectorXd b = externalForce.size() == dofCount() ? externalForce : Eigen::VectorXd::Zero(dofCount());
  field_.addForce(x_, b);
  for (int node = 0; node < nodeCount(); ++node)
    if (fixed_[static_cast<size_t>(node)]) b.segment<3>(3 * node).setZero();
  Eigen::MatrixXd x;
  chol_.solve(b, x);
  xFree = x.col(0);
  return {};
}

void TissueSystem::halfSolve(const Eigen::MatrixXd& hvTransposed, Eigen::MatrixXd& y) const {
  // A fixed node has no compliance: a constraint touching it must not see the identity put on its rows.
  Eigen::MatrixXd h = hvTransposed;
  for (int node = 0; node < nodeCount(); ++node)
    if (fixed_[static_cast<size_t>(node)]) h.middleRows<3>(3 * node).setZero();
  chol_.solveHalf(h, y);
}

void TissueSystem::applyIncrement(const Eigen::VectorXd& dx) {
  for (int node = 0; node < nodeCount(); ++node)
    if (!fixed_[static_cast<size_t>(node)]) x_.col(node) += dx.segment<3>(3 * node);
}

}  // namespace needlesteer::engine
