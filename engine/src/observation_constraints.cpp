#include "needlesteer/engine/observation_constraints.hpp"

#include <algorithm>
#include <limits>

namespace needlesteer::engine {

void ObservationConstraints::bind(const Eigen::Matrix3Xd& tissue, double maxDistance) {
  binding_.assign(points_.size(), -1);
  for (size_t i = 0; i < points_.size(); ++i) {
    const Vec3 p = points_[i].position(tissue);
    double best = maxDistance;
    for (size_t j = 0; j < observations_.size(); ++j) {
      const double d = (observations_[j] - p).norm();
      if (d < best) {
        best = d;
        binding_[i] = static_cast<int>(j);
      }
    }
  }
}

void ObservationConstraints::bindByName() {
  binding_.assign(points_.size(), -1);
  for (size_t i = 0; i < points_.size() && i < observations_.size(); ++i)
    if (observations_[i].allFinite()) binding_[i] = static_cast<int>(i);
}

void ObservationConstraints::define(ConstraintRows& rows, const Eigen::Matrix3Xd& tissue,
                                    const Eigen::VectorXd& tissueFree) const {
  for (size_t i = 0; i < points_.size() && i < binding_.size(); ++i) {
    if (binding_[i] < 0) continue;
    const EmbeddedPoint& p = points_[i];
    const int first = rows.beginBlock(ConstraintLaw::Bilateral, 3);
    Vec3 free = Vec3::Zero();
    for (int k = 0; k < 4; ++k) {
      const int n = p.nodes[static_cast<size_t>(k)];
      free += p.weights[static_cast<size_t>(k)] * (tissue.col(n) + tissueFree.segment<3>(3 * n));
    }
    const Vec3 d = free - observations_[static_cast<size_t>(binding_[i])];
    for (int c = 0; c < 3; ++c) {
      rows.tissuePoint(first + c, Vec3::Unit(c), p.nodes.data(), p.weights.data(), 4, 1.0);
      rows.setDeltaFree(first + c, d[c]);
    }
  }
}

std::vector<int> ObservationConstraints::carrierNodes() const {
  std::vector<int> nodes;
  for (const auto& p : points_) nodes.insert(nodes.end(), p.nodes.begin(), p.nodes.end());
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  return nodes;
}

}  // namespace needlesteer::engine
