#include "needlesteer/engine/banded_cholesky.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace needlesteer::engine {

void BandedCholesky::reset(int n, int p) {
  n_ = std::max(n, 0);
  p_ = std::clamp(p, 0, std::max(n_ - 1, 0));
  band_.setZero(n_, p_ + 1);
}

Status BandedCholesky::factorize() {
  // Row by row: L_ij = (A_ij − Σ_{k<j} L_ik L_jk) / L_jj, L_ii = √(A_ii − Σ_{k<i} L_ik²), k within
  // the band of row i (k ≥ i − p, which also keeps j − k ≤ p).
  for (int i = 0; i < n_; ++i) {
    const int first = std::max(0, i - p_);
    for (int j = first; j <= i; ++j) {
      double s = l(i, j);
      for (int k = first; k < j; ++k) s -= l(i, k) * l(j, k);
      if (j < i) {
        l(i, j) = s / l(j, j);
      } else {
        if (!(s > 0.0))
          return makeError("banded Cholesky: the matrix is not positive definite (pivot " + std::to_string(s) +
                           " at row " + std::to_string(i) + ")");
        l(i, i) = std::sqrt(s);
      }
    }
  }
  return {};
}

void BandedCholesky::solveInPlace(Eigen::Ref<Eigen::VectorXd> x) const {
  for (int i = 0; i < n_; ++i) {  // L y = b
    double s = x[i];
    for (int k = std::max(0, i - p_); k < i; ++k) s -= l(i, k) * x[k];
    x[i] = s / l(i, i);
  }
  for (int i = n_ - 1; i >= 0; --i) {  // Lᵀ x = y
    double s = x[i];
    for (int k = i + 1; k <= std::min(n_ - 1, i + p_); ++k) s -= l(k, i) * x[k];
    x[i] = s / l(i, i);
  }
}

void BandedCholesky::solveInPlace(RowMajor& x) const {
  // Plain loops over contiguous rows: the compiler vectorises them, and 2 n p short row updates
  // through Eigen expressions cost more in setting up than in arithmetic.
  const Eigen::Index m = x.cols();
  double* data = x.data();
  for (int i = 0; i < n_; ++i) {
    double* xi = data + i * m;
    for (int k = std::max(0, i - p_); k < i; ++k) {
      const double c = l(i, k);
      const double* xk = data + k * m;
      for (Eigen::Index j = 0; j < m; ++j) xi[j] -= c * xk[j];
    }
    const double inv = 1.0 / l(i, i);
    for (Eigen::Index j = 0; j < m; ++j) xi[j] *= inv;
  }
  for (int i = n_ - 1; i >= 0; --i) {
    double* xi = data + i * m;
    for (int k = i + 1; k <= std::min(n_ - 1, i + p_); ++k) {
      const double c = l(k, i);
      const double* xk = data + k * m;
      for (Eigen::Index j = 0; j < m; ++j) xi[j] -= c * xk[j];
    }
    const double inv = 1.0 / l(i, i);
    for (Eigen::Index j = 0; j < m; ++j) xi[j] *= inv;
  }
}

}  // namespace needlesteer::engine
