#pragma once
// Material and geometry of the needle shaft (a hollow circular steel tube) and the cross-section
// properties the Timoshenko beams need. Defaults: the paper's 21 G, 12 cm Sterican needle, E = 200 GPa,
// ν = 0.3, 28 beams (Section IV-A).
#include "needlesteer/engine/result.hpp"

namespace needlesteer::engine {

// Everything a beam element needs about its cross-section, in SI units.
struct BeamSection {
  double youngModulus = 0.0;      // E [Pa]
  double shearModulus = 0.0;      // G [Pa]
  double area = 0.0;              // A [m²]
  double secondMoment = 0.0;      // I [m⁴], same about both transverse axes
  double polarMoment = 0.0;       // J = 2I [m⁴], torsion of a circular tube
  double shearCoefficient = 0.0;  // Cowper's κ
  double shearArea = 0.0;         // κA [m²]
};

struct NeedleProperties {
  double length = 0.120;            // [m]
  double outerDiameter = 0.8192e-3; // [m]
  double innerDiameter = 0.514e-3;  // [m], 0 for a solid rod
  double youngModulus = 200e9;      // [Pa]
  double poissonRatio = 0.3;
  int beamCount = 28;

  // Checks everything; the message names the bad parameter and its value.
  Status validate() const;
  // Checks the cross-section and material only (when the geometry comes from explicit node positions).
  Status validateSection() const;

  double area() const;
  double secondMoment() const;
  double polarMoment() const;
  double shearModulus() const;
  // Cowper (1966) for a hollow circle, m = inner/outer:
  // κ = 6(1+ν)(1+m²)² / ((7+6ν)(1+m²)² + (20+12ν)m²).
  double shearCoefficient() const;
  double shearArea() const;
  BeamSection section() const;
};

}  // namespace needlesteer::engine
