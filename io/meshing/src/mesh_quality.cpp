// Element quality, the structured box mesh and the hand-over of markers and trajectory to the engine.
#include <algorithm>
#include <cmath>
#include <limits>

#include "needlesteer/io/meshing/meshing.hpp"

namespace needlesteer::io {

using engine::Vec3;

MeshQuality meshQuality(const engine::TetMesh& mesh) {
  MeshQuality q;
  q.nodes = mesh.nodeCount();
  q.tets = mesh.tetCount();
  q.dihedralHistogram.assign(18, 0);
  q.radiusEdgeHistogram.assign(9, 0);
  if (mesh.tets.empty()) return q;
  q.minDihedralDeg = q.minRadiusEdge = q.minVolume = std::numeric_limits<double>::max();
  q.maxDihedralDeg = q.maxRadiusEdge = q.maxVolume = 0.0;
  constexpr std::array<std::array<int, 4>, 6> kEdges{
      {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2}, {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}}};
  double sumRadiusEdge = 0.0;
  for (int t = 0; t < mesh.tetCount(); ++t) {
    const auto& e = mesh.tets[static_cast<std::size_t>(t)];
    std::array<Vec3, 4> p;
    for (int i = 0; i < 4; ++i) p[static_cast<std::size_t>(i)] = mesh.nodes[static_cast<std::size_t>(e[static_cast<std::size_t>(i)])];
    double shortest = std::numeric_limits<double>::max();
    for (const auto& ed : kEdges) {
      const Vec3 edge = p[ed[1]] - p[ed[0]];
      shortest = std::min(shortest, edge.norm());
      const Vec3 axis = edge.normalized();
      Vec3 u = p[ed[2]] - p[ed[0]];
      Vec3 w = p[ed[3]] - p[ed[0]];
      u -= axis * axis.dot(u);
      w -= axis * axis.dot(w);
      const double c = std::clamp(u.dot(w) / (u.norm() * w.norm()), -1.0, 1.0);
      const double deg = std::acos(c) * 180.0 / M_PI;
      q.minDihedralDeg = std::min(q.minDihedralDeg, deg);
      q.maxDihedralDeg = std::max(q.maxDihedralDeg, deg);
      ++q.dihedralHistogram[static_cast<std::size_t>(std::clamp(int(deg / 10.0), 0, 17))];
    }
    const Vec3 a = p[1] - p[0], b = p[2] - p[0], c = p[3] - p[0];
    const double det = a.dot(b.cross(c));
    const double volume = det / 6.0;
    const double radius =
        (a.squaredNorm() * b.cross(c) + b.squaredNorm() * c.cross(a) + c.squaredNorm() * a.cross(b)).norm() /
        (2.0 * std::abs(det));
    const double re = radius / shortest;
    q.minRadiusEdge = std::min(q.minRadiusEdge, re);
    q.maxRadiusEdge = std::max(q.maxRadiusEdge, re);
    sumRadiusEdge += re;
    ++q.radiusEdgeHistogram[static_cast<std::size_t>(std::clamp(int((re - 0.5) / 0.25), 0, 8))];
    q.minVolume = std::min(q.minVolume, volume);
    q.maxVolume = std::max(q.maxVolume, volume);
    q.totalVolume += volume;
  }
  q.meanRadiusEdge = sumRadiusEdge / q.tets;
  return q;
}

engine::Result<engine::TetMesh> boxTetMesh(const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                                           const std::array<int, 3>& cells) {
  for (int a = 0; a < 3; ++a) {
    if (!(hi[static_cast<std::size_t>(a)] > lo[static_cast<std::size_t>(a)]) || cells[static_cast<std::size_t>(a)] < 1) {
      return engine::makeError("cannot build the box mesh: its bounds must be increasing and every cell count ≥ 1");
    }
  }
  engine::TetMesh mesh = engine::makeBoxTetMesh(
      Vec3(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) * kMmToM, cells, Vec3(lo[0], lo[1], lo[2]) * kMmToM);
  mesh.regions.assign(mesh.tets.size(), kLabelFoam);
  if (auto st = mesh.validate(); !st) return engine::makeError("the box mesh is invalid: " + st.error());
  return mesh;
}

MeshHandOver bindToMesh(const engine::TetMesh& mesh, const std::vector<std::array<double, 3>>& markersMm,
                        const std::vector<std::array<double, 3>>& centerlineMm) {
  MeshHandOver h;
  const Eigen::Matrix3Xd x = mesh.restPositions();
  const auto surface = mesh.surfaceTriangles();
  for (const auto& m : markersMm) {
    if (auto sp = engine::closestSurfacePoint(surface, x, Vec3(m[0], m[1], m[2]) * kMmToM)) h.markers.push_back(*sp);
  }
  for (const auto& c : centerlineMm) {
    const Vec3 p = Vec3(c[0], c[1], c[2]) * kMmToM;
    // A point on the surface (the entry) may miss by rounding: accept 0.1 % of an element outside it.
    if (auto e = engine::locatePoint(mesh.tets, x, p, 1e-9)) {
      h.trajectory.push_back(*e);
    } else if (auto e2 = engine::locatePoint(mesh.tets, x, p, 1e-3)) {
      h.trajectory.push_back(*e2);
    } else if (auto sp = engine::closestSurfacePoint(surface, x, p); sp && sp->distance <= kSurfaceSnapMm * kMmToM) {
      if (auto e3 = engine::locatePoint(mesh.tets, x, sp->point, 1e-6)) {
        h.trajectory.push_back(*e3);
        ++h.trajectorySnapped;
      } else {
        ++h.trajectoryOutside;
      }
    } else {
      ++h.trajectoryOutside;
    }
  }
  return h;
}

}  // namespace needlesteer::io
