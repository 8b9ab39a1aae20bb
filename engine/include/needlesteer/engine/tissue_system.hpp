#pragma once
// The tissue's linear system of one damped Newton step (paper eq. 11, 14, 17):
// A_v = M_v + R K Rᵀ, with the Dirichlet nodes eliminated, factorised by CHOLMOD.
#include <Eigen/SparseCore>
#include <vector>

#include "needlesteer/engine/corotational_tetra_force_field.hpp"
#include "needlesteer/engine/result.hpp"
#include "needlesteer/engine/sparse_cholesky.hpp"

namespace needlesteer::engine {

class TissueSystem {
 public:
  static Result<TissueSystem> create(CorotationalTetraForceField field, std::vector<int> fixedNodes);

  int nodeCount() const { return field_.nodeCount(); }
  int dofCount() const { return field_.dofCount(); }
  const CorotationalTetraForceField& field() const { return field_; }
  const Eigen::Matrix3Xd& positions() const { return x_; }
  void setPositions(const Eigen::Matrix3Xd& x) { x_ = x; }
  std::vector<Mat3> rotations() const { return field_.rotations(); }
  Status setRotations(const std::vector<Mat3>& r) { return field_.setRotations(r); }
  bool isFixed(int node) const { return fixed_[static_cast<size_t>(node)] != 0; }
  // The regularisation M_v of eq. 11: k_v on the DoFs of the given nodes (0 elsewhere).
  void setRegularisation(const std::vector<int>& nodes, double kv);

  // Free motion (eq. 17 with λ = 0): rotations, A_v, its factorisation, x_free = A_v⁻¹ (f_e + f_ext).
  Status freeMotion(const Eigen::VectorXd& externalForce, Eigen::VectorXd& xFree);
  // Y = L⁻¹ P H_vᵀ, so that H_v A_v⁻¹ H_vᵀ = YᵀY (eq. 19) and A_v⁻¹ H_vᵀ λ = halfBack(Y λ).
  void halfSolve(const Eigen::MatrixXd& hvTransposed, Eigen::MatrixXd& y) const;
  void halfBack(const Eigen::MatrixXd& y, Eigen::MatrixXd& x) const { chol_.solveHalfBack(y, x); }
  void solve(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) const { chol_.solve(b, x); }
  // x ← x + dx (fixed nodes never move).
  void applyIncrement(const Eigen::VectorXd& dx);
  long factorNonZeros() const { return chol_.factorNonZeros(); }

 private:
  TissueSystem(CorotationalTetraForceField field, std::vector<char> fixed);

  CorotationalTetraForceField field_;
  Eigen::Matrix3Xd x_;
  std::vector<char> fixed_;
  Eigen::VectorXd regularisation_;
  Eigen::SparseMatrix<double> a_;
  std::vector<int> diagonalIndex_;   // index in a_.valuePtr() of each diagonal entry
  std::vector<int> fixedEntries_;    // off-diagonal entries on a fixed row or column
  SparseCholesky chol_;
  bool analysed_ = false;
};

}  // namespace needlesteer::engine
