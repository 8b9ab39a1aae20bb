#pragma once
// Sparse Cholesky factorisation A = Pᵀ L Lᵀ P of the tissue's system matrix, with SuiteSparse CHOLMOD.
// The symbolic analysis is done once for a sparsity pattern; each step refactorises numerically.
// Besides plain solves it offers the half solve Y = L⁻¹ P B, so that a compliance H A⁻¹ Hᵀ is YᵀY
// and never needs a dense A⁻¹ (paper eq. 19).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>

#include "needlesteer/engine/result.hpp"

namespace needlesteer::engine {

class SparseCholesky {
 public:
  SparseCholesky();
  ~SparseCholesky();
  SparseCholesky(SparseCholesky&&) noexcept;
  SparseCholesky& operator=(SparseCholesky&&) noexcept;
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  // Symbolic analysis (fill-reducing ordering) of A's pattern; A is symmetric, compressed, and only
  // its lower triangle is read.
  Status analyze(const Eigen::SparseMatrix<double>& A);
  // Numeric factorisation of a matrix with the analysed pattern. Fails, naming the column, when A is
  // not positive definite.
  Status factorize(const Eigen::SparseMatrix<double>& A);
  bool factorized() const;
  // The last factorize() failed because A is not positive definite (not for another reason).
  bool notPositiveDefinite() const;
  int size() const;

  // x = A⁻¹ b (b may have several columns).
  void solve(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) const;
  // y = L⁻¹ P b.
  void solveHalf(const Eigen::MatrixXd& b, Eigen::MatrixXd& y) const;
  // x = Pᵀ L⁻ᵀ y: the other half, so that solve = halfBack(solveHalf).
  void solveHalfBack(const Eigen::MatrixXd& y, Eigen::MatrixXd& x) const;
  // Number of non-zeros in L, for reports.
  long factorNonZeros() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace needlesteer::engine
