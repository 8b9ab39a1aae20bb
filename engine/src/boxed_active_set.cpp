#include "needlesteer/engine/boxed_active_set.hpp"

#include <algorithm>
#include <cmath>

namespace needlesteer::engine::detail {

void BoxedActiveSet::prepare(const Eigen::MatrixXd& S, std::vector<BoxedRow> rows) {
  S_ = S;
  rows_ = std::move(rows);
  slide_.assign(rows_.size(), 0);
}

// λ on the free rows from S_FF λ_F = −d_F − S_F,X λ_X (X: the sliding rows, λ_X = ±b).
bool BoxedActiveSet::solveFree(const Eigen::VectorXd& d, Eigen::VectorXd& lambda) {
  const Eigen::Index n = S_.rows();
  std::vector<char> isFixed(static_cast<std::size_t>(n), 0);
  fixed_.clear();
  for (std::size_t k = 0; k < rows_.size(); ++k) {
    if (slide_[k] == 0) continue;
    const Eigen::Index i = rows_[k].row;
    lambda(i) = slide_[k] * rows_[k].bound;
    isFixed[static_cast<std::size_t>(i)] = 1;
    fixed_.push_back(i);
  }
  free_.clear();
  for (Eigen::Index i = 0; i < n; ++i)
    if (!isFixed[static_cast<std::size_t>(i)]) free_.push_back(i);
  if (free_.empty()) return true;
  sub_ = S_(free_, free_);
  rhs_ = -d(free_);
  if (!fixed_.empty()) {
    fixedForce_ = lambda(fixed_);
    rhs_.noalias() -= S_(free_, fixed_) * fixedForce_;
  }
  llt_.compute(sub_);
  if (llt_.info() != Eigen::Success) return false;
  const Eigen::VectorXd pivots = llt_.matrixLLT().diagonal();
  if (!(pivots.minCoeff() > 1e-7 * pivots.maxCoeff())) return false;
  rhs_ = llt_.solve(rhs_);
  lambda(free_) = rhs_;
  return lambda.allFinite();
}

bool BoxedActiveSet::solve(const Eigen::VectorXd& d, Eigen::VectorXd& lambda) {
  const Eigen::Index n = S_.rows();
  const bool warm = lambda.size() == n && lambda.allFinite();
  for (std::size_t k = 0; k < rows_.size(); ++k) {
    const double b = rows_[k].bound, l = warm ? lambda(rows_[k].row) : 0.0;
    // A slide is stored at exactly ±b; a force past b is a stick that a hysteresis kept, and stays one.
    const bool atBound = std::isfinite(b) && std::abs(std::abs(l) - b) <= 1e-12 * b;
    slide_[k] = b == 0.0 ? 1 : (atBound ? (l > 0 ? 1 : -1) : 0);
  }
  if (!warm) lambda.setZero(n);
  const double slipTolerance =
      std::max(hysteresisSlip_, 1e-12 * (d.size() > 0 ? d.cwiseAbs().maxCoeff() : 0.0) + 1e-300);
  const int limit = 4 * static_cast<int>(rows_.size()) + 8;
  for (iterations_ = 1; iterations_ <= limit; ++iterations_) {
    if (!solveFree(d, lambda)) return false;
    bool changed = false;
    for (std::size_t k = 0; k < rows_.size(); ++k) {
      const Eigen::Index i = rows_[k].row;
      const double b = rows_[k].bound;
      if (slide_[k] == 0) {
        if (std::abs(lambda(i)) > std::max(b * (1 + 1e-12), b + hysteresisForce_)) {  // more than the bound: slide
          slide_[k] = lambda(i) > 0 ? 1 : -1;
          changed = true;
        }
      } else if (b > 0.0) {
        const double slip = d(i) + S_.row(i).dot(lambda);  // δ_i
        if (slide_[k] * slip > slipTolerance) {  // the slip has turned against the force: stick
          slide_[k] = 0;
          changed = true;
        }
      }
    }
    if (!changed) return true;
  }
  return false;
}

}  // namespace needlesteer::engine::detail
