#pragma once
// A symmetric positive definite band matrix and its Cholesky factor A = L Lᵀ, in place. The needle's
// system (eq. 11 and 13) is one: each beam couples the six DoFs of two consecutive nodes, so A_ij = 0
// when |i − j| > 11. Assembling into the band directly, factorising (n p² / 2 multiply-adds) and
// solving many right-hand sides at once, a row of all of them at a time, costs a fraction of a
// general sparse LDLᵀ with its triplets and its column-by-column solves.
#include <Eigen/Core>

#include "needlesteer/engine/result.hpp"

namespace needlesteer::engine {

class BandedCholesky {
 public:
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  // n × n with half-bandwidth p (A_ij = 0 for |i − j| > p), all zero.
  void reset(int n, int p);
  int size() const { return n_; }
  int bandwidth() const { return p_; }
  // A_ij += v for i ≥ j, i − j ≤ p (the lower triangle: the upper one is its mirror).
  void add(int i, int j, double v) { band_(i, i - j) += v; }
  // Replaces A by L. Fails on a pivot that is not positive (A not positive definite), naming its row.
  Status factorize();
  // x ← A⁻¹ x, one column or many (a row-major n × k block: each step reads a row of them all).
  void solveInPlace(Eigen::Ref<Eigen::VectorXd> x) const;
  void solveInPlace(RowMajor& x) const;

 private:
  double& l(int i, int j) { return band_(i, i - j); }
  double l(int i, int j) const { return band_(i, i - j); }

  int n_ = 0, p_ = 0;
  RowMajor band_;  // band_(i, d) = A_{i, i−d}, then L_{i, i−d}
};

}  // namespace needlesteer::engine
