#include "needlesteer/engine/spatial_index.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "mesh_query_kernels.hpp"

namespace needlesteer::engine {

namespace {

using Box = BoxTree::Box;

// Covers the rounding of lo - margin and hi + margin, and of the scans' own arithmetic, at the
// coordinates of box b: far below any element.
double roundingMargin(const Box& b) {
  return 1e-12 * (1.0 + b.lo.cwiseAbs().cwiseMax(b.hi.cwiseAbs()).maxCoeff());
}

// False when x holds a NaN or an infinity (or its sum overflows): the queries then scan. One vectorised pass.
bool finiteSum(const Eigen::Matrix3Xd& x) { return std::isfinite(x.sum()); }

bool contains(const Box& b, const Vec3& p) {
  return p.x() >= b.lo.x() && p.x() <= b.hi.x() && p.y() >= b.lo.y() && p.y() <= b.hi.y() &&
         p.z() >= b.lo.z() && p.z() <= b.hi.z();
}

double distance(const Box& b, const Vec3& p) {
  double s = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double d = std::max({b.lo[k] - p[k], p[k] - b.hi[k], 0.0});
    s += d * d;
  }
  return std::sqrt(s);
}

template <size_t N>
Vec3 centre(const std::array<int, N>& element, const Eigen::Matrix3Xd& x) {
  Vec3 c = Vec3::Zero();
  for (int n : element) c += x.col(n);
  c /= double(N);
  return c.allFinite() ? c : Vec3::Zero();  // keeps the split's ordering strict
}

template <size_t N>
std::vector<Vec3> centres(const std::vector<std::array<int, N>>& elements, const Eigen::Matrix3Xd& x) {
  std::vector<Vec3> c;
  c.reserve(elements.size());
  for (const auto& e : elements) c.push_back(centre(e, x));
  return c;
}

template <size_t N>
std::vector<std::array<int, N>> inTreeOrder(const std::vector<std::array<int, N>>& elements,
                                            const BoxTree& tree) {
  std::vector<std::array<int, N>> out;
  out.reserve(elements.size());
  for (int e : tree.order()) out.push_back(elements[static_cast<size_t>(e)]);
  return out;
}

Box widened(const Box& b, double margin) {
  const Vec3 m = Vec3::Constant(margin);
  return {b.lo - m, b.hi + m};
}

// A subtree is skipped only when its box is farther than the best distance by more than this fraction,
// which covers the rounding of the distances (the absolute part is in the boxes' margin).
constexpr double kRelativeSlack = 1e-8;
// Below this (2 area / longest edge²)², closestPointOnTriangle's weights may stray from the triangle by
// more than the box margin (their error grows like its inverse): such triangles are always tried.
constexpr double kThinTriangle = 1e-4;
constexpr int kTetLeafSize = 8;
constexpr int kTriangleLeafSize = 8;

// The bits of v spread to every third bit (21 bits in, 63 out): a coordinate of a Morton code.
std::uint64_t spreadBits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

}  // namespace

BoxTree::BoxTree(const std::vector<Vec3>& centres, int leafSize) {
  const int n = static_cast<int>(centres.size());
  if (n == 0) return;
  // Items along the Z-order (Morton) curve of their centres, one scale on all axes.
  Vec3 lo = centres[0], hi = lo;
  for (const Vec3& c : centres) {
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  const double extent = (hi - lo).maxCoeff();
  const double scale = extent > 0 ? double((1 << 21) - 1) / extent : 0.0;
  std::vector<std::pair<std::uint64_t, int>> keys;
  keys.reserve(centres.size());
  for (int i = 0; i < n; ++i) {
    const Vec3 q = (centres[static_cast<size_t>(i)] - lo) * scale;
    keys.emplace_back(spreadBits(std::uint64_t(q.x())) | spreadBits(std::uint64_t(q.y())) << 1 |
                          spreadBits(std::uint64_t(q.z())) << 2,
                      i);
  }
  std::sort(keys.begin(), keys.end());
  std::vector<std::uint64_t> sorted;
  sorted.reserve(centres.size());
  order_.reserve(centres.size());
  for (const auto& k : keys) {
    sorted.push_back(k.first);
    order_.push_back(k.second);
  }
  nodes_.reserve(centres.size());
  build(sorted, 0, n, std::max(leafSize, 1), 1);
}

int BoxTree::build(const std::vector<std::uint64_t>& keys, int first, int count, int leafSize, int level) {
  depth_ = std::max(depth_, level);
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  if (count <= leafSize) {
    nodes_[static_cast<size_t>(index)].first = first;
    nodes_[static_cast<size_t>(index)].count = count;
    return index;
  }
  // Split where the highest bit that differs in the range flips (an octree cell's halves), or in the
  // middle when all keys are equal or the tree is already deep.
  int half = count / 2;
  const std::uint64_t a = keys[static_cast<size_t>(first)], b = keys[static_cast<size_t>(first + count - 1)];
  if (a != b && level < kMaxDepth / 2) {
    const std::uint64_t bit = std::uint64_t(1) << (63 - std::countl_zero(a ^ b));
    const auto begin = keys.begin() + first;
    half = static_cast<int>(
        std::partition_point(begin, begin + count, [&](std::uint64_t k) { return !(k & bit); }) - begin);
  }
  build(keys, first, half, leafSize, level + 1);
  const int right = build(keys, first + half, count - half, leafSize, level + 1);
  nodes_[static_cast<size_t>(index)].first = right;
  return index;
}

TetLocator::TetLocator(std::vector<std::array<int, 4>> tets, const Eigen::Matrix3Xd& x)
    : tets_(std::move(tets)), tree_(centres(tets_, x), kTetLeafSize) {
  leafTets_ = inTreeOrder(tets_, tree_);
  // Each leaf's nodes once: neighbouring elements share most of theirs, refit reads fewer columns.
  leafNodeStart_.assign(tets_.size() + 1, 0);
  leafNodes_.reserve(4 * tets_.size());
  for (const BoxTree::Node& node : tree_.nodes()) {
    if (node.count == 0) continue;
    leafNodeStart_[static_cast<size_t>(node.first)] = static_cast<int>(leafNodes_.size());
    const size_t start = leafNodes_.size();
    for (int k = node.first; k < node.first + node.count; ++k)
      for (int n : leafTets_[static_cast<size_t>(k)]) leafNodes_.push_back(n);
    std::sort(leafNodes_.begin() + static_cast<std::ptrdiff_t>(start), leafNodes_.end());
    leafNodes_.erase(std::unique(leafNodes_.begin() + static_cast<std::ptrdiff_t>(start), leafNodes_.end()),
                     leafNodes_.end());
  }
  leafNodeStart_.back() = static_cast<int>(leafNodes_.size());
  refit(x);
}

void TetLocator::refit(const Eigen::Matrix3Xd& x) {
  finite_ = finiteSum(x);
  if (!finite_) return;
  tree_.refit([&](int first, int count) {
    const int* n = leafNodes_.data() + leafNodeStart_[static_cast<size_t>(first)];
    const int* end = leafNodes_.data() + leafNodeStart_[static_cast<size_t>(first + count)];
    Box b{x.col(*n), x.col(*n)};
    for (; n != end; ++n) {
      b.lo = b.lo.cwiseMin(x.col(*n));
      b.hi = b.hi.cwiseMax(x.col(*n));
    }
    // Twice the largest tolerance of locatePoint's box test (tetBoxTolerance) in this leaf: the L1
    // diagonal of the leaf bounds the elements' diagonals.
    return widened(b, 2.0 * (1e-6 * (b.hi - b.lo).sum() + 1e-12) + roundingMargin(b));
  });
}

std::optional<EmbeddedPoint> TetLocator::locate(const Eigen::Matrix3Xd& x, const Vec3& p, double tol) const {
  if (!finite_ || !p.allFinite()) return locatePoint(tets_, x, p, tol);
  std::optional<EmbeddedPoint> best;
  double bestMin = -std::numeric_limits<double>::infinity();
  const auto& nodes = tree_.nodes();
  const auto& order = tree_.order();
  std::array<int, BoxTree::kMaxDepth + 2> stack{};
  int top = 0;
  if (!nodes.empty()) stack[top++] = 0;
  while (top > 0) {
    const int i = stack[--top];
    const BoxTree::Node& node = nodes[static_cast<size_t>(i)];
    if (!contains(node.box, p)) continue;
    if (node.count == 0) {
      stack[top++] = node.first;
      stack[top++] = i + 1;
      continue;
    }
    for (int k = 0; k < node.count; ++k) {
      const int e = order[static_cast<size_t>(node.first + k)];
      const auto& t = leafTets_[static_cast<size_t>(node.first + k)];
      std::array<double, 4> w;
      double minW;
      if (!detail::tetWeights(t, x, p, w, minW)) continue;
      // The scan keeps the first element, in index order, with the largest smallest weight.
      if (minW >= -tol && (minW > bestMin || (best && minW == bestMin && e < best->tet))) {
        bestMin = minW;
        best = EmbeddedPoint{e, t, w};
      }
    }
  }
  return best;
}

SurfaceLocator::SurfaceLocator(std::vector<std::array<int, 3>> triangles, const Eigen::Matrix3Xd& x)
    : triangles_(std::move(triangles)), tree_(centres(triangles_, x), kTriangleLeafSize) {
  leafTriangles_ = inTreeOrder(triangles_, tree_);
  thin_.reserve(triangles_.size());
  refit(x);
}

void SurfaceLocator::refit(const Eigen::Matrix3Xd& x) {
  finite_ = finiteSum(x);
  if (!finite_) return;
  thin_.clear();
  const auto& order = tree_.order();
  tree_.refit([&](int first, int count) {
    Box box{x.col(leafTriangles_[static_cast<size_t>(first)][0]),
            x.col(leafTriangles_[static_cast<size_t>(first)][0])};
    for (int k = first; k < first + count; ++k) {
      const auto& tri = leafTriangles_[static_cast<size_t>(k)];
      const Vec3 a = x.col(tri[0]), b = x.col(tri[1]), c = x.col(tri[2]);
      box.lo = box.lo.cwiseMin(a).cwiseMin(b).cwiseMin(c);
      box.hi = box.hi.cwiseMax(a).cwiseMax(b).cwiseMax(c);
      const Vec3 ab = b - a, ac = c - a;
      const double longest = std::max({ab.squaredNorm(), ac.squaredNorm(), (c - b).squaredNorm()});
      if (!(ab.cross(ac).squaredNorm() >= kThinTriangle * longest * longest))
        thin_.push_back(order[static_cast<size_t>(k)]);
    }
    // The computed closest point of a triangle that is not thin leaves it by about
    // eps · (distance + size) / shape: within this margin plus kRelativeSlack of the distance.
    return widened(box, 1e-6 * (box.hi - box.lo).sum() + roundingMargin(box));
  });
}

std::optional<SurfacePoint> SurfaceLocator::closest(const Eigen::Matrix3Xd& x, const Vec3& p) const {
  if (!finite_ || !p.allFinite() || triangles_.empty()) return closestSurfacePoint(triangles_, x, p);
  // The scan keeps the first triangle strictly closer than those before it: the closest one of
  // smallest index, or triangle 0 when its distance is NaN (nothing compares below a NaN).
  int bestT = 0;
  detail::TriangleHit best = detail::triangleHit(triangles_[0], x, p);
  if (std::isnan(best.d)) return detail::surfacePoint(0, triangles_[0], x, best);
  auto consider = [&](int t, const std::array<int, 3>& tri) {
    const detail::TriangleHit h = detail::triangleHit(tri, x, p);
    if (h.d < best.d || (h.d == best.d && t < bestT)) {
      best = h;
      bestT = t;
    }
  };
  for (int t : thin_) consider(t, triangles_[static_cast<size_t>(t)]);
  auto prune = [&](double bound) { return bound * (1.0 - kRelativeSlack) > best.d; };

  const auto& nodes = tree_.nodes();
  const auto& order = tree_.order();
  struct Entry {
    int node;
    double bound;
  };
  std::array<Entry, BoxTree::kMaxDepth + 2> stack{};
  int top = 0;
  stack[top++] = {0, distance(nodes[0].box, p)};
  while (top > 0) {
    const Entry entry = stack[--top];
    if (prune(entry.bound)) continue;
    const BoxTree::Node& node = nodes[static_cast<size_t>(entry.node)];
    if (node.count > 0) {
      for (int k = node.first; k < node.first + node.count; ++k)
        consider(order[static_cast<size_t>(k)], leafTriangles_[static_cast<size_t>(k)]);
      continue;
    }
    Entry farther{entry.node + 1, distance(nodes[static_cast<size_t>(entry.node + 1)].box, p)};
    Entry nearer{node.first, distance(nodes[static_cast<size_t>(node.first)].box, p)};
    if (farther.bound < nearer.bound) std::swap(farther, nearer);
    if (!prune(farther.bound)) stack[top++] = farther;
    if (!prune(nearer.bound)) stack[top++] = nearer;  // on top: visited first
  }
  return detail::surfacePoint(bestT, triangles_[static_cast<size_t>(bestT)], x, best);
}

}  // namespace needlesteer::engine
