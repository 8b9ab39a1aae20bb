#include "needlesteer/engine/mesh_queries.hpp"

#include <limits>

#include "mesh_query_kernels.hpp"

namespace needlesteer::engine {

Vec3 EmbeddedPoint::position(const Eigen::Matrix3Xd& x) const {
  Vec3 p = Vec3::Zero();
  for (int k = 0; k < 4; ++k) p += weights[static_cast<size_t>(k)] * x.col(nodes[static_cast<size_t>(k)]);
  return p;
}

Vec3 SurfacePoint::position(const Eigen::Matrix3Xd& x) const {
  Vec3 p = Vec3::Zero();
  for (int k = 0; k < 3; ++k) p += weights[static_cast<size_t>(k)] * x.col(nodes[static_cast<size_t>(k)]);
  return p;
}

std::array<double, 4> barycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  Mat3 m;
  m << b - a, c - a, d - a;
  const Vec3 l = m.inverse() * (p - a);
  return {1.0 - l.sum(), l.x(), l.y(), l.z()};
}

std::optional<EmbeddedPoint> locatePoint(const std::vector<std::array<int, 4>>& tets, const Eigen::Matrix3Xd& x,
                                         const Vec3& p, double tol) {
  std::optional<EmbeddedPoint> best;
  double bestMin = -std::numeric_limits<double>::infinity();
  for (size_t e = 0; e < tets.size(); ++e) {
    const auto& t = tets[e];
    std::array<double, 4> w;
    double minW;
    if (!detail::tetWeights(t, x, p, w, minW)) continue;
    // On a shared face several elements qualify: keep the one p is most inside.
    if (minW >= -tol && minW > bestMin) {
      bestMin = minW;
      best = EmbeddedPoint{static_cast<int>(e), t, w};
    }
  }
  return best;
}

std::array<double, 3> closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return {1 - v, v, 0};
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return {1 - w, 0, w};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - w, w};
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return {1 - v - w, v, w};
}

std::optional<SurfacePoint> closestSurfacePoint(const std::vector<std::array<int, 3>>& triangles,
                                                const Eigen::Matrix3Xd& x, const Vec3& p) {
  std::optional<SurfacePoint> best;
  for (size_t t = 0; t < triangles.size(); ++t) {
    const detail::TriangleHit h = detail::triangleHit(triangles[t], x, p);
    if (!best || h.d < best->distance) best = detail::surfacePoint(static_cast<int>(t), triangles[t], x, h);
  }
  return best;
}

}  // namespace needlesteer::engine
