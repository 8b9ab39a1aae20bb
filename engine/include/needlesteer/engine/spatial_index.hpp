#pragma once
// Spatial indices for the mesh queries of mesh_queries.hpp on meshes of 10⁴–10⁵ elements: a bounding-box
// tree (BVH) over the elements, built once from the connectivity, its boxes refitted in place when the
// tissue deforms (O(N), no allocation), then queried in O(log N). The answers are those of locatePoint
// and closestSurfacePoint, bit for bit, ties included (tests/engine/spatial_index_test.cpp): the tree
// only discards elements that the scan's own tests would reject, and the survivors go through them.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "needlesteer/engine/mesh_queries.hpp"

namespace needlesteer::engine {

// A binary tree of axis-aligned boxes over items 0..n-1: the items sorted along the Morton curve of
// their centres, each node split where its octree cell splits (a linear BVH), so the tree follows the
// mesh's geometry and its depth stays near log2(n / leafSize). Its topology is fixed at construction,
// in the configuration given there; refit() recomputes the boxes for a new one.
class BoxTree {
 public:
  struct Box {
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  };
  struct Node {
    Box box;
    int first = 0;  // leaf: its items are order()[first, first + count); inner node: its right child
    int count = 0;  // 0 for an inner node, whose left child is the next node
  };
  // Bounds the traversal stacks: below kMaxDepth / 2 the octree splits, then halves of the item range.
  static constexpr int kMaxDepth = 96;

  BoxTree() = default;
  BoxTree(const std::vector<Vec3>& centres, int leafSize);

  // leafBox(first, count): the box of the items order()[first, first + count). Nothing is allocated.
  template <typename LeafBox>
  void refit(const LeafBox& leafBox) {
    for (size_t i = nodes_.size(); i-- > 0;) {  // children come after their parent
      Node& node = nodes_[i];
      if (node.count > 0) {
        node.box = leafBox(node.first, node.count);
      } else {
        const Box &l = nodes_[i + 1].box, &r = nodes_[static_cast<size_t>(node.first)].box;
        node.box = {l.lo.cwiseMin(r.lo), l.hi.cwiseMax(r.hi)};
      }
    }
  }

  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<int>& order() const { return order_; }
  int depth() const { return depth_; }

 private:
  int build(const std::vector<std::uint64_t>& keys, int first, int count, int leafSize, int level);

  std::vector<Node> nodes_;  // preorder
  std::vector<int> order_;
  int depth_ = 0;
};

// Point location in a tetrahedral mesh: locate() == locatePoint(tets(), x, p, tol) for the x of the
// last refit (or of the construction).
class TetLocator {
 public:
  TetLocator() = default;
  TetLocator(std::vector<std::array<int, 4>> tets, const Eigen::Matrix3Xd& x);

  // The configuration the next queries use: boxes recomputed in place, nothing allocated.
  void refit(const Eigen::Matrix3Xd& x);
  // x must be the configuration of the last refit.
  std::optional<EmbeddedPoint> locate(const Eigen::Matrix3Xd& x, const Vec3& p, double tol = 1e-9) const;

  const std::vector<std::array<int, 4>>& tets() const { return tets_; }
  const BoxTree& tree() const { return tree_; }

 private:
  std::vector<std::array<int, 4>> tets_;
  std::vector<std::array<int, 4>> leafTets_;  // tets_ in the tree's order: leaves read them in a row
  std::vector<int> leafNodes_;                // each leaf's nodes, once
  std::vector<int> leafNodeStart_;            // a leaf's nodes: [start[first], start[first + count])
  BoxTree tree_;
  bool finite_ = true;  // false: x holds a NaN or an infinity, the queries scan (NaN order matters there)
};

// Closest surface point: closest() == closestSurfacePoint(triangles(), x, p) for the x of the last refit.
class SurfaceLocator {
 public:
  SurfaceLocator() = default;
  SurfaceLocator(std::vector<std::array<int, 3>> triangles, const Eigen::Matrix3Xd& x);

  void refit(const Eigen::Matrix3Xd& x);
  std::optional<SurfacePoint> closest(const Eigen::Matrix3Xd& x, const Vec3& p) const;

  const std::vector<std::array<int, 3>>& triangles() const { return triangles_; }
  const BoxTree& tree() const { return tree_; }
  // Triangles so thin that their computed closest point may leave their box by more than its margin:
  // they are tried on every query, as the scan would.
  const std::vector<int>& thinTriangles() const { return thin_; }

 private:
  std::vector<std::array<int, 3>> triangles_;
  std::vector<std::array<int, 3>> leafTriangles_;
  std::vector<int> thin_;  // capacity: every triangle, reserved once
  BoxTree tree_;
  bool finite_ = true;
};

}  // namespace needlesteer::engine
