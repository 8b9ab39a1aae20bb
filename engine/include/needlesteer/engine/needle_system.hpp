#pragma once
// The needle's linear system of one damped Newton step (paper eq. 11, 13, 16): A_n = M_n + R K Rᵀ,
// M_n = k_n on the base node's six DoFs (the base is held by the robot through H_χ), solved directly.
// Each beam couples two consecutive nodes, so A_n is a band matrix of half-bandwidth 11: it is
// assembled into the band and factorised there (banded_cholesky.hpp).
#include "needlesteer/engine/banded_cholesky.hpp"
#include "needlesteer/engine/corotational_beam_model.hpp"

namespace needlesteer::engine {

class NeedleSystem {
 public:
  explicit NeedleSystem(CorotationalBeamModel model) : model_(std::move(model)) {}

  CorotationalBeamModel& model() { return model_; }
  const CorotationalBeamModel& model() const { return model_; }
  int dofCount() const { return model_.dofCount(); }
  void setRegularisation(double kn) { kn_ = kn; }
  double regularisation() const { return kn_; }

  // x_free = A_n⁻¹ (f_e + f_ext) (eq. 16 with λ = 0).
  Status freeMotion(const Eigen::VectorXd& externalForce, Eigen::VectorXd& xFree);
  // f_e + f_ext of the last free motion: the out-of-balance force before the constraints' forces.
  const Eigen::VectorXd& freeForce() const { return freeForce_; }
  // The tangent of the free motion: material (R K Rᵀ, the paper's eq. 11) or full (with the geometric
  // stiffness, symmetrised: the consistent tangent at equilibrium).
  void setTangent(BeamTangent tangent) { tangent_ = tangent; }
  // X = A_n⁻¹ B with the factorisation of the last free motion.
  void solve(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) const;

 private:
  CorotationalBeamModel model_;
  double kn_ = 1.0;
  BeamTangent tangent_ = BeamTangent::material;
  Eigen::VectorXd freeForce_;
  BandedCholesky a_;
  mutable BandedCholesky::RowMajor work_;  // solve()'s right-hand sides, row-major
};

}  // namespace needlesteer::engine
