#pragma once
// TetMesh: the linear tetrahedral mesh of the tissue (paper Section III-A), plain data.
// Convention: an element (a, b, c, d) is positively oriented, (b - a) x (c - a) . (d - a) > 0.
#include <array>
#include <vector>

#include "needlesteer/engine/result.hpp"
#include "needlesteer/engine/types.hpp"

namespace needlesteer::engine {

struct TetMesh {
  std::vector<Vec3> nodes;               // rest positions [m]
  std::vector<std::array<int, 4>> tets;  // node indices, positively oriented
  std::vector<int> regions;              // material region per tet; empty means every tet is region 0

  int nodeCount() const { return static_cast<int>(nodes.size()); }
  int tetCount() const { return static_cast<int>(tets.size()); }
  int region(int tet) const { return regions.empty() ? 0 : regions[static_cast<size_t>(tet)]; }
  // The rest positions as a 3 × nodeCount() matrix, the layout the systems and embeddings use.
  Eigen::Matrix3Xd restPositions() const;

  // Fails, naming the node or element, on: no element, non-finite coordinates, region list of the
  // wrong size or negative region, index out of range, repeated node, degenerate or inverted element.
  Status validate() const;

  // det[b - a, c - a, d - a] / 6: positive for a well-oriented element.
  double signedVolume(int tet) const;
  double totalVolume() const;

  // Faces that belong to exactly one element, wound so that their normal points out of the mesh.
  // Sorted by element then local face, so the order is deterministic.
  std::vector<std::array<int, 3>> surfaceTriangles() const;
};

// The four faces of a positively oriented element (local indices), each wound outward.
inline constexpr std::array<std::array<int, 3>, 4> kTetFaces{{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}};

// Structured box [origin, origin + size] of cells[0] x cells[1] x cells[2] hexahedra, each split into
// the 6 tetrahedra of the Freudenthal (Kuhn) split along its main diagonal. The split is translation
// invariant, so neighbouring cells share their face diagonals: the mesh is conforming.
// Node (i, j, k) has index i + (cells[0] + 1) * (j + (cells[1] + 1) * k).
// Sizes and counts are not checked here (validate() reports a degenerate result).
TetMesh makeBoxTetMesh(const Vec3& size, const std::array<int, 3>& cells, const Vec3& origin = Vec3::Zero());

}  // namespace needlesteer::engine
