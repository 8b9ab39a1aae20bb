#pragma once
// Geometric queries on the deformed tissue mesh: which tetrahedron holds a point (with its barycentric
// coordinates, paper §III-C-3 and §IV: s = Nᵀ p_v), and the closest point of the surface (§III-C-2, 4).
#include <array>
#include <optional>
#include <vector>

#include "needlesteer/engine/types.hpp"

namespace needlesteer::engine {

struct TetMesh;

// A point carried by a tetrahedron: x = Σ w_i x_{nodes_i}.
struct EmbeddedPoint {
  int tet = -1;
  std::array<int, 4> nodes{};
  std::array<double, 4> weights{};
  Vec3 position(const Eigen::Matrix3Xd& x) const;
};

// A point of a surface triangle: x = Σ w_i x_{nodes_i}, with the triangle's outward unit normal.
struct SurfacePoint {
  int triangle = -1;
  std::array<int, 3> nodes{};
  std::array<double, 3> weights{};
  Vec3 point;
  Vec3 normal;
  double distance = 0.0;
  Vec3 position(const Eigen::Matrix3Xd& x) const;
};

// Barycentric coordinates of p in the tetrahedron (a, b, c, d).
std::array<double, 4> barycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

// The tetrahedron of `tets` holding p in the configuration x (tolerance on the coordinates: tol),
// or none when p lies outside the mesh.
std::optional<EmbeddedPoint> locatePoint(const std::vector<std::array<int, 4>>& tets, const Eigen::Matrix3Xd& x,
                                         const Vec3& p, double tol = 1e-9);

// The closest point to p on the surface triangles in the configuration x.
std::optional<SurfacePoint> closestSurfacePoint(const std::vector<std::array<int, 3>>& triangles,
                                                const Eigen::Matrix3Xd& x, const Vec3& p);

// Closest point of triangle (a, b, c) to p, as barycentric weights (Ericson, Real-Time Collision Detection §5.1.5).
std::array<double, 3> closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace needlesteer::engine
