#include "needlesteer/engine/constraint_rows.hpp"

namespace needlesteer::engine {

int ConstraintRows::beginBlock(ConstraintLaw law, int rows, double friction) {
  const int first = this->rows();
  blocks_.push_back({law, first, rows, friction});
  deltaFree_.resize(static_cast<size_t>(first + rows), 0.0);
  return first;
}

void ConstraintRows::tissuePoint(int row, const Vec3& direction, const int* nodes, const double* weights, int count,
                                 double sign) {
  for (int k = 0; k < count; ++k)
    for (int c = 0; c < 3; ++c)
      if (direction[c] != 0.0 && weights[k] != 0.0) tissue(row, 3 * nodes[k] + c, sign * weights[k] * direction[c]);
}

void ConstraintRows::needleTranslation(int row, int node, const Vec3& direction, double scale) {
  for (int c = 0; c < 3; ++c)
    if (direction[c] != 0.0 && scale != 0.0) needle(row, 6 * node + c, scale * direction[c]);
}

Eigen::VectorXd ConstraintRows::deltaFreeVector() const {
  return Eigen::Map<const Eigen::VectorXd>(deltaFree_.data(), rows());
}

Eigen::SparseMatrix<double, Eigen::RowMajor> ConstraintRows::needleJacobian(int needleDofs) const {
  Eigen::SparseMatrix<double, Eigen::RowMajor> h(rows(), needleDofs);
  h.setFromTriplets(hn_.begin(), hn_.end());
  return h;
}

Eigen::SparseMatrix<double, Eigen::RowMajor> ConstraintRows::tissueJacobian(int tissueDofs) const {
  Eigen::SparseMatrix<double, Eigen::RowMajor> h(rows(), tissueDofs);
  h.setFromTriplets(hv_.begin(), hv_.end());
  return h;
}

void ConstraintRows::clear() {
  hn_.clear();
  hv_.clear();
  deltaFree_.clear();
  blocks_.clear();
}

}  // namespace needlesteer::engine
