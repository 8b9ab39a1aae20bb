#pragma once
// The needle: a chain of co-rotational Timoshenko beams (paper eq. 1, 3, 4, 11). Node i carries a
// position and a unit quaternion (its material frame, local x along the needle axis).
//
// DoF layout, 6 per node: [dx, dy, dz, θx, θy, θz]; θ is a rotation increment as a rotation vector in
// the world frame (q ← exp(θ) q). Forces and moments are in the world frame, conjugate to these DoFs.
#include <vector>

#include <Eigen/SparseCore>

#include "needlesteer/engine/needle_properties.hpp"
#include "needlesteer/engine/result.hpp"
#include "needlesteer/engine/timoshenko_beam.hpp"
#include "needlesteer/engine/types.hpp"

namespace needlesteer::engine {

enum class BeamTangent {
  // Bᵀ K B: the local stiffness rotated into the current element frame, the paper's stiffness warping
  // R K Rᵀ (eq. 11) with the current length and the log-map Jacobian. Symmetric.
  material,
  // material + geometric stiffness (forces and moments carried along by the rotating frames): the
  // derivative of addForce, so Newton converges quadratically. Not symmetric away from equilibrium.
  full,
};

// Plain copy of the nodal state, to roll back a failed step or replay one.
struct BeamState {
  Eigen::Matrix3Xd positions;
  std::vector<Quat> orientations;
};

class CorotationalBeamModel {
 public:
  static constexpr int dofsPerNode = 6;

  // A straight needle of props.length in props.beamCount equal beams, from basePosition along the
  // local x axis of baseOrientation; every node takes baseOrientation.
  static Result<CorotationalBeamModel> create(const NeedleProperties& props, const Vec3& basePosition,
                                              const Quat& baseOrientation);
  // The rest shape given by explicit node positions (props.length and props.beamCount are ignored).
  // Node frames are parallel-transported from baseOrientation along the node tangents, so node 0's
  // local x follows the first beam.
  static Result<CorotationalBeamModel> createFromPositions(const NeedleProperties& props,
                                                           const Eigen::Matrix3Xd& restPositions,
                                                           const Quat& baseOrientation);

  int nodeCount() const { return static_cast<int>(positions_.cols()); }
  int beamCount() const { return static_cast<int>(beams_.size()); }
  int dofCount() const { return dofsPerNode * nodeCount(); }
  const NeedleProperties& properties() const { return props_; }
  const TimoshenkoBeam& beam(int e) const { return beams_[static_cast<std::size_t>(e)].stiffness; }

  Vec3 position(int i) const { return positions_.col(i); }
  const Quat& orientation(int i) const { return orientations_[static_cast<std::size_t>(i)]; }
  const Eigen::Matrix3Xd& positions() const { return positions_; }
  Vec3 tipPosition() const { return positions_.col(nodeCount() - 1); }
  Vec3 tipDirection() const;  // unit local x of the last node

  // Adds the restoring internal forces and moments (eq. 4), f of size dofCount().
  void addForce(Eigen::Ref<VecX> f) const;
  // Adds the tangent stiffness −∂f/∂x (eq. 11) with rows/columns shifted by dofOffset.
  void addStiffness(std::vector<Eigen::Triplet<double>>& triplets, BeamTangent tangent = BeamTangent::full,
                    int dofOffset = 0) const;
  // Beam e's 12×12 part of it, on the DoFs of its nodes e and e + 1 (6e .. 6e + 11).
  Mat12 beamStiffness(int e, BeamTangent tangent = BeamTangent::full) const;
  // Elastic energy ½ Σ dᵀ K d of the natural deformations d.
  double strainEnergy() const;

  // x ← x + s Δx, q ← exp(s Δθ) q (renormalised); dx of size dofCount(), s the step length.
  void applyIncrement(const Eigen::Ref<const VecX>& dx, double scale = 1.0);

  BeamState saveState() const { return {positions_, orientations_}; }
  // Rejects a state of another size or with non-finite values, leaving the model unchanged.
  Status restoreState(const BeamState& state);

 private:
  struct Beam {
    TimoshenkoBeam stiffness;
    // Rest offsets of the nodal frames relative to the element frame: R_e0 = R_a0 Ca = R_b0 Cb.
    Quat offsetA;
    Quat offsetB;
  };
  struct Kinematics;

  CorotationalBeamModel(const NeedleProperties& props, Eigen::Matrix3Xd positions, std::vector<Quat> orientations,
                        std::vector<Beam> beams);
  Kinematics kinematics(int e) const;

  NeedleProperties props_;
  Eigen::Matrix3Xd positions_;
  std::vector<Quat> orientations_;
  std::vector<Beam> beams_;
};

}  // namespace needlesteer::engine
