#pragma once
// H_Ω (paper §III-C-4): 3-DoF bilateral constraints pulling model surface points m̄ onto the observed
// marker positions m. Each model point is bound to its closest observation (one ICP pairing per step).
#include <vector>

#include "needlesteer/engine/constraint_rows.hpp"
#include "needlesteer/engine/mesh_queries.hpp"

namespace needlesteer::engine {

class ObservationConstraints {
 public:
  explicit ObservationConstraints(std::vector<EmbeddedPoint> modelPoints) : points_(std::move(modelPoints)) {}

  const std::vector<EmbeddedPoint>& modelPoints() const { return points_; }
  // Observed marker positions [m]; an empty set disables the constraints.
  void setObservations(std::vector<Vec3> observations) { observations_ = std::move(observations); }
  const std::vector<Vec3>& observations() const { return observations_; }
  // Binds each model point to the closest observation, farther than maxDistance means unbound.
  void bind(const Eigen::Matrix3Xd& tissue, double maxDistance);
  // Binds model point i to observation i (the observations are named, in the model points' order: the
  // plant's and the tracker's markers M0, M1, …); a missing or non-finite observation leaves it unbound.
  // No radius: markers closer together than the foam's displacement are never mixed up.
  void bindByName();
  const std::vector<int>& binding() const { return binding_; }
  // One bilateral 3-row block per bound model point.
  void define(ConstraintRows& rows, const Eigen::Matrix3Xd& tissue, const Eigen::VectorXd& tissueFree) const;
  // Nodes of the elements that carry a model point (for the regularisation M_v of eq. 11).
  std::vector<int> carrierNodes() const;

 private:
  std::vector<EmbeddedPoint> points_;
  std::vector<Vec3> observations_;
  std::vector<int> binding_;  // per model point: index of its observation, or -1
};

}  // namespace needlesteer::engine
