#include "needlesteer/engine/model_geometry.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "needlesteer/engine/mesh_queries.hpp"

namespace needlesteer::engine {

namespace {

std::string mm(double metres) {
  char s[32];
  std::snprintf(s, sizeof s, "%.2f", metres * 1e3);
  return s;
}

std::string mmPoint(const Vec3& p) {
  char s[96];
  std::snprintf(s, sizeof s, "(%.2f, %.2f, %.2f) mm", p.x() * 1e3, p.y() * 1e3, p.z() * 1e3);
  return s;
}

// The point's coordinates in the box's axes, relative to its centre.
Vec3 local(const OrientedBox& b, const Vec3& p) { return b.axes.transpose() * (p - b.centre); }

std::optional<int> faceAxis(const std::string& name, int& side) {
  static const std::array<const char*, 3> axes{"length", "width", "thickness"};
  for (int a = 0; a < 3; ++a)
    for (int s : {-1, 1}) {
      if (name == std::string(axes[static_cast<size_t>(a)]) + (s < 0 ? "-" : "+")) {
        side = s;
        return a;
      }
    }
  return std::nullopt;
}

// The nodes within `tol` of the box's four edges that run along its thickness, and how many the edge
// with the fewest has.
std::vector<int> cornerEdgeNodes(const TetMesh& mesh, const OrientedBox& box, double tol, int& fewest) {
  std::vector<int> out;
  std::array<int, 4> perEdge{};
  for (int i = 0; i < mesh.nodeCount(); ++i) {
    const Vec3 q = local(box, mesh.nodes[static_cast<size_t>(i)]);
    if (box.halfExtent[0] - std::abs(q[0]) <= tol && box.halfExtent[1] - std::abs(q[1]) <= tol) {
      out.push_back(i);
      ++perEdge[static_cast<size_t>((q[0] > 0 ? 1 : 0) + (q[1] > 0 ? 2 : 0))];
    }
  }
  fewest = *std::min_element(perEdge.begin(), perEdge.end());
  return out;
}

// Whether points span a plane (not all on one line): the supports of a foam with an equilibrium.
bool spansAPlane(const std::vector<Vec3>& points, double scale) {
  if (points.size() < 3) return false;
  const OrientedBox b = orientedBoundingBox(points);
  return b.halfExtent[1] > 1e-3 * scale;
}

}  // namespace

OrientedBox orientedBoundingBox(const std::vector<Vec3>& points) {
  OrientedBox b;
  if (points.empty()) return b;
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Mat3 cov = Mat3::Zero();
  for (const Vec3& p : points) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Mat3> eig(cov);
  // Eigenvalues ascending: the largest spread (length) is the last.
  Mat3 axes;
  for (int a = 0; a < 3; ++a) {
    Vec3 v = eig.eigenvectors().col(2 - a);
    Eigen::Index big = 0;
    v.cwiseAbs().maxCoeff(&big);
    if (v[big] < 0) v = -v;
    axes.col(a) = v;
  }
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);  // a right-handed frame
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vec3& p : points) {
    const Vec3 q = axes.transpose() * p;
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  b.axes = axes;
  b.centre = axes * (0.5 * (lo + hi));
  b.halfExtent = 0.5 * (hi - lo);
  return b;
}

const char* toString(SupportSelector::Kind kind) {
  switch (kind) {
    case SupportSelector::Kind::cornerEdges: return "corner_edges";
    case SupportSelector::Kind::faces: return "faces";
    case SupportSelector::Kind::nearPlane: return "near_plane";
    case SupportSelector::Kind::insideBox: return "inside_box";
    case SupportSelector::Kind::indices: return "indices";
  }
  return "?";
}

std::optional<SupportSelector::Kind> supportKindFromString(const std::string& name) {
  using Kind = SupportSelector::Kind;
  for (Kind k : {Kind::cornerEdges, Kind::faces, Kind::nearPlane, Kind::insideBox, Kind::indices})
    if (name == toString(k)) return k;
  return std::nullopt;
}

double medianEdgeLength(const TetMesh& mesh) { return edgeLengthQuantile(mesh, 0.5); }

double shortEdgeLength(const TetMesh& mesh) { return edgeLengthQuantile(mesh, 0.1); }

double edgeLengthQuantile(const TetMesh& mesh, double q) {
  std::vector<double> lengths;
  lengths.reserve(mesh.tets.size() * 6);
  for (const auto& t : mesh.tets)
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        lengths.push_back((mesh.nodes[static_cast<size_t>(t[static_cast<size_t>(i)])] -
                           mesh.nodes[static_cast<size_t>(t[static_cast<size_t>(j)])])
                              .norm());
  if (lengths.empty()) return 0.0;
  auto mid = lengths.begin() + static_cast<std::ptrdiff_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(lengths.size() - 1));
  std::nth_element(lengths.begin(), mid, lengths.end());
  return *mid;
}

Result<std::vector<int>> selectSupports(const TetMesh& mesh, const SupportSelector& s) {
  using Kind = SupportSelector::Kind;
  const std::string what = std::string("supports ") + toString(s.kind);
  std::vector<int> out;
  if (s.kind == Kind::indices) {
    for (int i : s.indices) {
      if (i < 0 || i >= mesh.nodeCount()) {
        return makeError(what + ": node " + std::to_string(i) + " is not in the mesh (" +
                         std::to_string(mesh.nodeCount()) + " nodes)");
      }
      out.push_back(i);
    }
  } else {
    double tol = s.tolerance > 0 ? s.tolerance : 0.3 * shortEdgeLength(mesh);
    const OrientedBox box = orientedBoundingBox(mesh.nodes);
    if (s.kind == Kind::cornerEdges) {
      // An unstructured mesh rounds its edges: the automatic tolerance grows (by 1.25) until every corner
      // edge holds 3 nodes, up to a quarter of the foam's width. A structured box has them at once.
      int fewest = 0;
      out = cornerEdgeNodes(mesh, box, tol, fewest);
      while (s.tolerance <= 0 && fewest < 3 && tol * 1.25 <= 0.5 * box.halfExtent[1]) {
        tol *= 1.25;
        out = cornerEdgeNodes(mesh, box, tol, fewest);
      }
    }
    std::vector<std::pair<int, int>> faces;  // (axis, side)
    if (s.kind == Kind::faces) {
      if (s.faces.empty()) return makeError(what + ": no face named");
      for (const auto& f : s.faces) {
        int side = 0;
        auto a = faceAxis(f, side);
        if (!a) {
          return makeError(what + ": unknown face '" + f +
                           "' (length-, length+, width-, width+, thickness-, thickness+)");
        }
        faces.emplace_back(*a, side);
      }
    }
    const Vec3 n = s.normal.normalized();
    if (s.kind == Kind::nearPlane && !(s.normal.norm() > 0)) return makeError(what + ": the plane's normal is zero");
    for (int i = 0; i < mesh.nodeCount(); ++i) {
      const Vec3& p = mesh.nodes[static_cast<size_t>(i)];
      bool take = false;
      switch (s.kind) {
        case Kind::cornerEdges: break;  // above
        case Kind::faces: {
          const Vec3 q = local(box, p);
          for (const auto& [a, side] : faces) take = take || std::abs(side * box.halfExtent[a] - q[a]) <= tol;
          break;
        }
        case Kind::nearPlane: take = std::abs(n.dot(p - s.point)) <= tol; break;
        case Kind::insideBox: take = (p.array() >= s.boxMin.array()).all() && (p.array() <= s.boxMax.array()).all(); break;
        case Kind::indices: break;
      }
      if (take) out.push_back(i);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  if (out.empty()) return makeError(what + " selects no node of the mesh");
  return out;
}

Status ModelGeometry::validate() const {
  if (auto st = mesh.validate(); !st) return makeError("the mesh" + (source.empty() ? "" : " of " + source) + ": " + st.error());
  if (supports.empty()) return makeError("the foam has no supports: a free foam has no equilibrium (choose its supports)");
  std::vector<Vec3> fixed;
  for (int i : supports) {
    if (i < 0 || i >= mesh.nodeCount()) return makeError("support node " + std::to_string(i) + " is not in the mesh");
    fixed.push_back(mesh.nodes[static_cast<size_t>(i)]);
  }
  const double scale = orientedBoundingBox(mesh.nodes).halfExtent[0];
  if (!spansAPlane(fixed, scale)) {
    return makeError("the supports (" + std::to_string(supports.size()) +
                     " nodes) lie on one line: the foam could turn about it (choose supports that span a plane)");
  }
  if (markers.size() < 3) {
    return makeError("the model has " + std::to_string(markers.size()) +
                     " markers: the registration needs at least 3");
  }
  const Eigen::Matrix3Xd x = mesh.restPositions();
  const auto surface = mesh.surfaceTriangles();
  for (std::size_t k = 0; k < markers.size(); ++k) {
    if (locatePoint(mesh.tets, x, markers[k], 1e-9)) continue;
    const auto sp = closestSurfacePoint(surface, x, markers[k]);
    if (!sp || sp->distance > markerSnapDistance) {
      return makeError("marker M" + std::to_string(k) + " at " + mmPoint(markers[k]) + " is " +
                       (sp ? mm(sp->distance) : std::string("?")) + " mm from the mesh (at most " +
                       mm(markerSnapDistance) + " mm)");
    }
  }
  if (auto st = needle.validate(); !st) return makeError("the needle: " + st.error());
  const Vec3 tip = needleBase.position + needleBase.orientation * Vec3(needle.length, 0, 0);
  if (locatePoint(mesh.tets, x, tip, 0.0)) {
    return makeError("the needle's tip starts inside the foam, at " + mmPoint(tip) +
                     ": its start must be before the entry point");
  }
  return {};
}

Result<std::shared_ptr<const ModelGeometry>> makeModelGeometry(ModelGeometry g) {
  if (auto st = g.validate(); !st) return makeError(st.error());
  const Eigen::Matrix3Xd x = g.mesh.restPositions();
  const auto surface = g.mesh.surfaceTriangles();
  g.embeddedMarkers.clear();
  for (std::size_t k = 0; k < g.markers.size(); ++k) {
    std::optional<EmbeddedPoint> e = locatePoint(g.mesh.tets, x, g.markers[k], 1e-9);
    if (!e) {
      const auto sp = closestSurfacePoint(surface, x, g.markers[k]);
      if (sp) e = locatePoint(g.mesh.tets, x, sp->point, 1e-6);
    }
    if (!e) return makeError("marker M" + std::to_string(k) + " at " + mmPoint(g.markers[k]) + " cannot be embedded in the mesh");
    g.embeddedMarkers.push_back(*e);
  }
  return std::shared_ptr<const ModelGeometry>(std::make_shared<ModelGeometry>(std::move(g)));
}

SceneDescription geometryScene(const ModelGeometry& g) {
  SceneDescription d;
  d.mesh = g.mesh;
  d.fixedNodes = g.supports;
  d.needle.length = g.needle.length;
  d.needle.outerDiameter = g.needle.outerDiameter;
  d.needle.innerDiameter = g.needle.innerDiameter;
  d.needle.beamCount = g.needle.beamCount;
  d.needleBase = g.needleBase;
  d.markerPairing = SceneDescription::MarkerPairing::byName;
  d.markers = g.embeddedMarkers;
  int regions = 1;
  for (int r : d.mesh.regions) regions = std::max(regions, r + 1);
  d.materials.assign(static_cast<std::size_t>(regions), d.materials.front());
  return d;
}

Pose needleStartPose(const Vec3& entry, const Vec3& direction, double needleLength, double standOff) {
  const Vec3 d = direction.normalized();
  Pose p;
  p.orientation = Quat::FromTwoVectors(Vec3::UnitX(), d);
  p.position = entry - d * (needleLength + standOff);
  return p;
}

Result<Vec3> entryOnSurface(const TetMesh& mesh, const Vec3& first, const Vec3& direction, double maxWalk) {
  const Vec3 d = direction.normalized();
  const Eigen::Matrix3Xd x = mesh.restPositions();
  const double step = std::max(medianEdgeLength(mesh) / 10.0, 1e-6);
  if (!locatePoint(mesh.tets, x, first, 1e-9)) return first;
  // Inside: walk back to the first point outside, then bisect to the surface.
  double inside = 0.0, outside = -1.0;
  for (double s = step; s <= maxWalk + step; s += step) {
    if (!locatePoint(mesh.tets, x, first - s * d, 1e-9)) {
      outside = s;
      break;
    }
    inside = s;
  }
  if (outside < 0) return makeError("the path's start " + mmPoint(first) + " is deeper than " + mm(maxWalk) + " mm in the mesh");
  for (int k = 0; k < 40; ++k) {
    const double mid = 0.5 * (inside + outside);
    (locatePoint(mesh.tets, x, first - mid * d, 1e-9) ? inside : outside) = mid;
  }
  return Vec3(first - outside * d);
}

}  // namespace needlesteer::engine
