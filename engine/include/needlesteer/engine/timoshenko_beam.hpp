#pragma once
// Local stiffness of one straight Timoshenko beam element (paper eq. 1), in closed form
// (Przemieniecki, "Theory of Matrix Structural Analysis", 1968): the element lies along its local x
// axis from node 1 (origin) to node 2 (x = L). Local DoFs: [u1, θ1, u2, θ2], 3 + 3 per node.
#include "needlesteer/engine/needle_properties.hpp"
#include "needlesteer/engine/result.hpp"
#include "needlesteer/engine/types.hpp"

namespace needlesteer::engine {

// Natural (deformational) coordinates of a co-rotated element: [elongation, θ1 (3), θ2 (3)], the
// nodal rotations measured in the element frame. 7 values for the 6 deformation modes: the common
// twist of both nodes is absorbed by the element frame.
using Mat7 = Eigen::Matrix<double, 7, 7>;
using Vec7 = Eigen::Matrix<double, 7, 1>;

class TimoshenkoBeam {
 public:
  // beamIndex only serves the error message.
  static Result<TimoshenkoBeam> create(const BeamSection& section, double length, int beamIndex);

  double length() const { return length_; }
  // Φ = 12EI / (G κA L²): the ratio of shear to bending flexibility; 0 gives Euler–Bernoulli.
  double shearParameter() const { return phi_; }
  const Mat12& localStiffness() const { return k_; }
  // The rows/columns of the local stiffness for [u2x, θ1, θ2] (node 1 clamped at the origin).
  const Mat7& naturalStiffness() const { return kn_; }

 private:
  TimoshenkoBeam(double length, double phi, const Mat12& k);

  double length_;
  double phi_;
  Mat12 k_;
  Mat7 kn_;
};

}  // namespace needlesteer::engine
