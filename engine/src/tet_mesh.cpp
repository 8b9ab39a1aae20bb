#include "needlesteer/engine/tet_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <tuple>

namespace needlesteer::engine {
namespace {

// |V| below this fraction of (longest edge)^3 is a degenerate element; a regular tetrahedron has 0.118.
constexpr double kDegenerateRelativeVolume = 1e-9;

std::string describeTet(int e, const std::array<int, 4>& t) {
  std::ostringstream s;
  s << "tetrahedron " << e << " (nodes " << t[0] << ", " << t[1] << ", " << t[2] << ", " << t[3] << ")";
  return s.str();
}

}  // namespace

Eigen::Matrix3Xd TetMesh::restPositions() const {
  Eigen::Matrix3Xd x(3, nodeCount());
  for (int i = 0; i < nodeCount(); ++i) x.col(i) = nodes[static_cast<size_t>(i)];
  return x;
}

double TetMesh::signedVolume(int tet) const {
  const auto& t = tets[static_cast<size_t>(tet)];
  const Vec3& a = nodes[static_cast<size_t>(t[0])];
  Mat3 dm;
  dm << nodes[static_cast<size_t>(t[1])] - a, nodes[static_cast<size_t>(t[2])] - a,
      nodes[static_cast<size_t>(t[3])] - a;
  return dm.determinant() / 6.0;
}

double TetMesh::totalVolume() const {
  double v = 0.0;
  for (int e = 0; e < tetCount(); ++e) v += signedVolume(e);
  return v;
}

Status TetMesh::validate() const {
  if (tets.empty()) return makeError("tetrahedral mesh has no element");
  for (size_t i = 0; i < nodes.size(); ++i) {
    if (!nodes[i].allFinite()) {
      std::ostringstream s;
      s << "node " << i << " has a non-finite coordinate (" << nodes[i].x() << ", " << nodes[i].y() << ", "
        << nodes[i].z() << ")";
      return makeError(s.str());
    }
  }
  if (!regions.empty() && regions.size() != tets.size()) {
    return makeError("tetrahedral mesh has " + std::to_string(regions.size()) + " region labels for " +
                     std::to_string(tets.size()) + " elements");
  }
  const int n = nodeCount();
  for (int e = 0; e < tetCount(); ++e) {
    const auto& t = tets[static_cast<size_t>(e)];
    if (region(e) < 0) return makeError(describeTet(e, t) + ": negative region " + std::to_string(region(e)));
    for (int a = 0; a < 4; ++a) {
      if (t[a] < 0 || t[a] >= n) {
        return makeError(describeTet(e, t) + ": node index " + std::to_string(t[a]) +
                         " is out of range [0, " + std::to_string(n) + ")");
      }
      for (int b = 0; b < a; ++b) {
        if (t[a] == t[b])
          return makeError(describeTet(e, t) + ": node " + std::to_string(t[a]) + " is repeated");
      }
    }
    double longest = 0.0;
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b < a; ++b) {
        longest =
            std::max(longest, (nodes[static_cast<size_t>(t[a])] - nodes[static_cast<size_t>(t[b])]).norm());
      }
    }
    const double v = signedVolume(e);
    std::ostringstream s;
    s << describeTet(e, t) << ": ";
    if (std::abs(v) <= kDegenerateRelativeVolume * longest * longest * longest) {
      s << "degenerate, volume " << v << " m^3 for a longest edge of " << longest << " m";
      return makeError(s.str());
    }
    if (v < 0.0) {
      s << "inverted, signed volume " << v << " m^3 (swap two nodes to orient it)";
      return makeError(s.str());
    }
  }
  return Status::success();
}

std::vector<std::array<int, 3>> TetMesh::surfaceTriangles() const {
  // (sorted face key, element, local face): a face seen once is on the boundary.
  using Entry = std::tuple<std::array<int, 3>, int, int>;
  std::vector<Entry> faces;
  faces.reserve(tets.size() * 4);
  for (int e = 0; e < tetCount(); ++e) {
    const auto& t = tets[static_cast<size_t>(e)];
    for (int f = 0; f < 4; ++f) {
      std::array<int, 3> key{t[kTetFaces[f][0]], t[kTetFaces[f][1]], t[kTetFaces[f][2]]};
      std::sort(key.begin(), key.end());
      faces.emplace_back(key, e, f);
    }
  }
  std::sort(faces.begin(), faces.end());
  std::vector<std::pair<int, int>> boundary;
  for (size_t i = 0; i < faces.size();) {
    size_t j = i + 1;
    while (j < faces.size() && std::get<0>(faces[j]) == std::get<0>(faces[i])) ++j;
    if (j == i + 1) boundary.emplace_back(std::get<1>(faces[i]), std::get<2>(faces[i]));
    i = j;
  }
  std::sort(boundary.begin(), boundary.end());
  std::vector<std::array<int, 3>> out;
  out.reserve(boundary.size());
  for (const auto& [e, f] : boundary) {
    const auto& t = tets[static_cast<size_t>(e)];
    out.push_back({t[kTetFaces[f][0]], t[kTetFaces[f][1]], t[kTetFaces[f][2]]});
  }
  return out;
}

TetMesh makeBoxTetMesh(const Vec3& size, const std::array<int, 3>& cells, const Vec3& origin) {
  TetMesh mesh;
  const int nx = std::max(cells[0], 0), ny = std::max(cells[1], 0), nz = std::max(cells[2], 0);
  const auto id = [&](int i, int j, int k) { return i + (nx + 1) * (j + (ny + 1) * k); };
  mesh.nodes.reserve(static_cast<size_t>((nx + 1) * (ny + 1) * (nz + 1)));
  for (int k = 0; k <= nz; ++k) {
    for (int j = 0; j <= ny; ++j) {
      for (int i = 0; i <= nx; ++i) {
        mesh.nodes.push_back(origin + Vec3(size.x() * i / std::max(nx, 1), size.y() * j / std::max(ny, 1),
                                           size.z() * k / std::max(nz, 1)));
      }
    }
  }
  // Freudenthal split: one tetrahedron per axis permutation p, along the path 0 -> e_p0 -> e_p0 + e_p1 -> 1.
  // An odd permutation gives a negative volume; swapping its last two nodes orients it.
  constexpr std::array<std::array<int, 3>, 6> kPerms{
      {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}}};
  mesh.tets.reserve(static_cast<size_t>(6 * nx * ny * nz));
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        for (int p = 0; p < 6; ++p) {
          std::array<int, 3> c{i, j, k};
          std::array<int, 4> t{};
          t[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[static_cast<size_t>(kPerms[p][s])];
            t[static_cast<size_t>(s + 1)] = id(c[0], c[1], c[2]);
          }
          if (p >= 3) std::swap(t[2], t[3]);
          mesh.tets.push_back(t);
        }
      }
    }
  }
  return mesh;
}

}  // namespace needlesteer::engine
