#include "needlesteer/engine/timoshenko_beam.hpp"

#include <array>
#include <cmath>
#include <sstream>

namespace needlesteer::engine {

Result<TimoshenkoBeam> TimoshenkoBeam::create(const BeamSection& s, double length, int beamIndex) {
  if (!std::isfinite(length) || !(length > 0.0)) {
    std::ostringstream m;
    m << "beam " << beamIndex << " has length " << length << " m: a beam needs two distinct nodes";
    return makeError(m.str());
  }
  if (!(s.youngModulus > 0.0) || !(s.shearModulus > 0.0) || !(s.area > 0.0) ||
      !(s.secondMoment > 0.0) || !(s.polarMoment > 0.0) || !(s.shearArea > 0.0)) {
    std::ostringstream m;
    m << "beam " << beamIndex << " has a degenerate cross-section (E, G, A, I, J and κA must be > 0)";
    return makeError(m.str());
  }
  const double l = length;
  const double ei = s.youngModulus * s.secondMoment;
  const double phi = 12.0 * ei / (s.shearModulus * s.shearArea * l * l);
  const double ea = s.youngModulus * s.area / l;
  const double gj = s.shearModulus * s.polarMoment / l;
  const double a = 12.0 * ei / ((1.0 + phi) * l * l * l);
  const double b = 6.0 * ei / ((1.0 + phi) * l * l);
  const double c = (4.0 + phi) * ei / ((1.0 + phi) * l);
  const double d = (2.0 - phi) * ei / ((1.0 + phi) * l);

  Mat12 k = Mat12::Zero();
  auto set = [&k](int i, int j, double v) {
    k(i, j) = v;
    k(j, i) = v;
  };
  set(0, 0, ea), set(0, 6, -ea), set(6, 6, ea);  // axial
  set(3, 3, gj), set(3, 9, -gj), set(9, 9, gj);  // torsion
  // Bending in the x–y plane (v, θz): dv/dx = θz in the Euler–Bernoulli limit.
  set(1, 1, a), set(1, 5, b), set(1, 7, -a), set(1, 11, b);
  set(5, 5, c), set(5, 7, -b), set(5, 11, d);
  set(7, 7, a), set(7, 11, -b), set(11, 11, c);
  // Bending in the x–z plane (w, θy): dw/dx = −θy, hence the opposite coupling signs.
  set(2, 2, a), set(2, 4, -b), set(2, 8, -a), set(2, 10, -b);
  set(4, 4, c), set(4, 8, b), set(4, 10, d);
  set(8, 8, a), set(8, 10, b), set(10, 10, c);
  return TimoshenkoBeam(l, phi, k);
}

TimoshenkoBeam::TimoshenkoBeam(double length, double phi, const Mat12& k)
    : length_(length), phi_(phi), k_(k) {
  // With node 1 at the origin and node 2 on the chord, the only remaining local DoFs are u2x, θ1, θ2:
  // every 12-vector differs from such a configuration by a rigid motion, which K ignores.
  constexpr std::array<int, 7> pick{6, 3, 4, 5, 9, 10, 11};
  for (int i = 0; i < 7; ++i) {
    for (int j = 0; j < 7; ++j) kn_(i, j) = k_(pick[i], pick[j]);
  }
}

}  // namespace needlesteer::engine
