#pragma once
// Shared by the phantom's files (phantom.cpp, phantom_check.cpp): the marker beads and their grid, which the
// geometry lays out and the check keeps apart.

namespace needlesteer::io::phantom_detail {

inline constexpr double kMarkerDiameter = 2.0;  // mm

// The paper's beads lie 10 mm (x) and 6 mm (y) in from the edges of its 120 × 60 mm top face.
inline double markerInsetX(double length) { return length / 12; }
inline double markerInsetY(double width) { return width / 10; }

// Bead k of n spread evenly from `inset` to `length − inset` (the middle when n = 1).
inline double gridPosition(double length, double inset, int k, int n) {
  if (n == 1) return length / 2;
  return inset + k * (length - 2 * inset) / (n - 1);
}

// The distance between neighbouring beads of n (1 when n = 1: any positive value serves the lookup).
inline double gridPitch(double length, double inset, int n) {
  return n == 1 ? 1.0 : (length - 2 * inset) / (n - 1);
}

}  // namespace needlesteer::io::phantom_detail
