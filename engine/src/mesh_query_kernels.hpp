#pragma once
// The per-element tests of locatePoint and closestSurfacePoint, shared by the scans (mesh_queries.cpp)
// and the spatial indices (spatial_index.cpp) so that both compute the very same floating-point values.
#include <algorithm>
#include <array>

#include "needlesteer/engine/mesh_queries.hpp"

namespace needlesteer::engine::detail {

inline Eigen::AlignedBox3d tetBox(const std::array<int, 4>& t, const Eigen::Matrix3Xd& x) {
  Eigen::AlignedBox3d box;
  for (int n : t) box.extend(x.col(n));
  return box;
}

// How far outside its bounding box an element still accepts a point.
inline double tetBoxTolerance(const Eigen::AlignedBox3d& box) { return 1e-6 * box.diagonal().norm() + 1e-12; }

// False when the element's box rules p out; otherwise p's barycentric weights and the smallest of them.
inline bool tetWeights(const std::array<int, 4>& t, const Eigen::Matrix3Xd& x, const Vec3& p,
                       std::array<double, 4>& w, double& minW) {
  const Eigen::AlignedBox3d box = tetBox(t, x);
  if (box.exteriorDistance(p) > tetBoxTolerance(box)) return false;
  w = barycentric(p, x.col(t[0]), x.col(t[1]), x.col(t[2]), x.col(t[3]));
  minW = std::min(std::min(w[0], w[1]), std::min(w[2], w[3]));
  return true;
}

struct TriangleHit {
  std::array<double, 3> w;
  Vec3 q;
  double d;
};

inline TriangleHit triangleHit(const std::array<int, 3>& tri, const Eigen::Matrix3Xd& x, const Vec3& p) {
  const Vec3 a = x.col(tri[0]), b = x.col(tri[1]), c = x.col(tri[2]);
  const auto w = closestPointOnTriangle(p, a, b, c);
  const Vec3 q = w[0] * a + w[1] * b + w[2] * c;
  return {w, q, (p - q).norm()};
}

inline SurfacePoint surfacePoint(int t, const std::array<int, 3>& tri, const Eigen::Matrix3Xd& x,
                                 const TriangleHit& h) {
  const Vec3 a = x.col(tri[0]), b = x.col(tri[1]), c = x.col(tri[2]);
  return SurfacePoint{t, tri, h.w, h.q, (b - a).cross(c - a).normalized(), h.d};
}

}  // namespace needlesteer::engine::detail
