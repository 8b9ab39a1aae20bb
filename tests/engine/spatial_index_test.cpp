// The spatial indices must answer exactly as the scans of mesh_queries.hpp: same element on a shared
// face, same triangle on a tie, the same bits in every weight and distance (the printed results of a
// run depend on them).
#include "needlesteer/engine/spatial_index.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>

#include "needlesteer/engine/tet_mesh.hpp"

namespace ne = needlesteer::engine;

// Counts every allocation of the program: refit() and the queries must make none.
namespace {
std::atomic<long> gAllocations{0};
}  // namespace

void* operator new(std::size_t n) {
  ++gAllocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

bool same(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

testing::AssertionResult sameEmbedding(const std::optional<ne::EmbeddedPoint>& a,
                                       const std::optional<ne::EmbeddedPoint>& b) {
  if (a.has_value() != b.has_value())
    return testing::AssertionFailure()
           << "index " << (a ? "found" : "did not find") << " a tet, the scan " << (b ? "did" : "did not");
  if (!a) return testing::AssertionSuccess();
  if (a->tet != b->tet || a->nodes != b->nodes)
    return testing::AssertionFailure() << "tet " << a->tet << " vs " << b->tet;
  for (size_t k = 0; k < 4; ++k)
    if (!same(a->weights[k], b->weights[k]))
      return testing::AssertionFailure()
             << "weight " << k << ": " << a->weights[k] << " vs " << b->weights[k];
  return testing::AssertionSuccess();
}

testing::AssertionResult sameSurfacePoint(const std::optional<ne::SurfacePoint>& a,
                                          const std::optional<ne::SurfacePoint>& b) {
  if (a.has_value() != b.has_value()) return testing::AssertionFailure() << "one of them found no triangle";
  if (!a) return testing::AssertionSuccess();
  if (a->triangle != b->triangle || a->nodes != b->nodes)
    return testing::AssertionFailure() << "triangle " << a->triangle << " vs " << b->triangle << " (distance "
                                       << a->distance << " vs " << b->distance << ")";
  bool ok = same(a->distance, b->distance);
  for (size_t k = 0; k < 3; ++k)
    ok = ok && same(a->weights[k], b->weights[k]) && same(a->point[int(k)], b->point[int(k)]) &&
         same(a->normal[int(k)], b->normal[int(k)]);
  if (!ok) return testing::AssertionFailure() << "same triangle " << a->triangle << ", different bits";
  return testing::AssertionSuccess();
}

const ne::Vec3 kSize(0.120, 0.060, 0.010);  // the paper's foam block

ne::TetMesh foam(const std::array<int, 3>& cells) { return ne::makeBoxTetMesh(kSize, cells); }

// Jittered nodes (a fifth of the smallest cell, some elements nearly flat) then bent and twisted, as
// the foam under the needle: boxes and topology no longer those of the grid.
Eigen::Matrix3Xd deformed(const ne::TetMesh& mesh, const std::array<int, 3>& cells, unsigned seed) {
  std::mt19937 rng(seed);
  const double h = std::min({kSize.x() / cells[0], kSize.y() / cells[1], kSize.z() / cells[2]});
  std::uniform_real_distribution<double> jitter(-0.2 * h, 0.2 * h);
  Eigen::Matrix3Xd x = mesh.restPositions();
  for (int n = 0; n < x.cols(); ++n) {
    const ne::Vec3 p = x.col(n) + ne::Vec3(jitter(rng), jitter(rng), jitter(rng));
    x.col(n) = Eigen::AngleAxisd(3.0 * p.x(), ne::Vec3::UnitZ()) * p + ne::Vec3(0, 0, 2.0 * p.x() * p.x());
  }
  return x;
}

// Points inside and around the mesh, its nodes, points on its faces and edges (shared by several
// elements, where the tie-break decides), and just off the faces within and beyond the tolerances.
std::vector<ne::Vec3> queryPoints(const std::vector<std::array<int, 4>>& tets, const Eigen::Matrix3Xd& x,
                                  unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<ne::Vec3> q;
  Eigen::AlignedBox3d box;
  for (int n = 0; n < x.cols(); ++n) box.extend(ne::Vec3(x.col(n)));
  const ne::Vec3 lo = box.min() - 0.2 * box.diagonal(), hi = box.max() + 0.2 * box.diagonal();
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 2000; ++i)
    q.emplace_back(lo.x() + u(rng) * (hi.x() - lo.x()), lo.y() + u(rng) * (hi.y() - lo.y()),
                   lo.z() + u(rng) * (hi.z() - lo.z()));
  for (int n = 0; n < x.cols(); ++n) q.emplace_back(x.col(n));
  std::uniform_int_distribution<size_t> pickTet(0, tets.size() - 1);
  std::uniform_int_distribution<int> pickFace(0, 3);
  const double offsets[] = {0.0, 1e-13, -1e-13, 1e-10, -1e-10, 1e-8, -1e-8, 1e-6, -1e-6, 1e-4};
  for (int i = 0; i < 600; ++i) {
    const auto& t = tets[pickTet(rng)];
    const auto& f = ne::kTetFaces[static_cast<size_t>(pickFace(rng))];
    const ne::Vec3 a = x.col(t[size_t(f[0])]), b = x.col(t[size_t(f[1])]), c = x.col(t[size_t(f[2])]);
    const ne::Vec3 n = (b - a).cross(c - a).normalized();
    double w1 = u(rng), w2 = u(rng);
    if (w1 + w2 > 1) w1 = 1 - w1, w2 = 1 - w2;
    const ne::Vec3 onFace = a + w1 * (b - a) + w2 * (c - a);
    const double scale = (b - a).norm();
    q.push_back(onFace + offsets[i % 10] * scale * n);
    q.push_back((a + b + c) / 3.0);
    q.push_back(0.5 * (a + b));
  }
  return q;
}

void expectSameLocations(const ne::TetLocator& index, const std::vector<std::array<int, 4>>& tets,
                         const Eigen::Matrix3Xd& x, const std::vector<ne::Vec3>& points) {
  int found = 0;
  for (double tol : {1e-9, 1e-6, 1e-3}) {
    for (size_t i = 0; i < points.size(); ++i) {
      const auto mine = index.locate(x, points[i], tol);
      ASSERT_TRUE(sameEmbedding(mine, ne::locatePoint(tets, x, points[i], tol)))
          << "tol " << tol << ", point " << i << " (" << points[i].transpose() << ")";
      found += mine.has_value();
    }
  }
  // Both inside and outside were asked.
  EXPECT_GT(found, 0);
  EXPECT_LT(found, static_cast<int>(3 * points.size()));
}

void expectSameClosest(const ne::SurfaceLocator& index, const std::vector<std::array<int, 3>>& triangles,
                       const Eigen::Matrix3Xd& x, const std::vector<ne::Vec3>& points) {
  for (size_t i = 0; i < points.size(); ++i)
    ASSERT_TRUE(
        sameSurfacePoint(index.closest(x, points[i]), ne::closestSurfacePoint(triangles, x, points[i])))
        << "point " << i << " (" << points[i].transpose() << ")";
}

}  // namespace

TEST(SpatialIndex, TetLocatorAnswersAsTheScanOnTheFoam) {
  const std::array<int, 3> cells{12, 6, 3};
  const ne::TetMesh mesh = foam(cells);
  const Eigen::Matrix3Xd x = mesh.restPositions();
  const ne::TetLocator index(mesh.tets, x);
  expectSameLocations(index, mesh.tets, x, queryPoints(mesh.tets, x, 1));
}

TEST(SpatialIndex, TetLocatorAnswersAsTheScanOnADeformedFoamAndAfterRefit) {
  const std::array<int, 3> cells{12, 6, 3};
  const ne::TetMesh mesh = foam(cells);
  const Eigen::Matrix3Xd rest = mesh.restPositions(), x = deformed(mesh, cells, 7);
  // Built in the deformed configuration, and built at rest then refitted to it (the loop's case).
  const ne::TetLocator built(mesh.tets, x);
  expectSameLocations(built, mesh.tets, x, queryPoints(mesh.tets, x, 2));
  ne::TetLocator refitted(mesh.tets, rest);
  refitted.refit(x);
  expectSameLocations(refitted, mesh.tets, x, queryPoints(mesh.tets, x, 3));
  refitted.refit(rest);
  expectSameLocations(refitted, mesh.tets, rest, queryPoints(mesh.tets, rest, 4));
}

TEST(SpatialIndex, SurfaceLocatorAnswersAsTheScanOnTheFoamDeformedAndRefitted) {
  const std::array<int, 3> cells{12, 6, 3};
  const ne::TetMesh mesh = foam(cells);
  const auto surface = mesh.surfaceTriangles();
  const Eigen::Matrix3Xd rest = mesh.restPositions(), x = deformed(mesh, cells, 11);
  ne::SurfaceLocator index(surface, rest);
  auto points = queryPoints(mesh.tets, rest, 5);
  // Ties between opposite faces: the centre and the mid-planes of the block.
  points.push_back(0.5 * kSize);
  for (double s : {-1.0, 0.25, 0.5, 2.0})
    points.emplace_back(s * kSize.x(), 0.5 * kSize.y(), 0.5 * kSize.z());
  expectSameClosest(index, surface, rest, points);
  index.refit(x);
  expectSameClosest(index, surface, x, queryPoints(mesh.tets, x, 6));
}

// Any triangles, thin and degenerate ones included (collinear, a repeated vertex): the weights of those
// may leave the triangle or be NaN, and the scan's order decides. Triangle 0 degenerate in one of them.
TEST(SpatialIndex, SurfaceLocatorAnswersAsTheScanOnThinAndDegenerateTriangles) {
  for (unsigned seed : {1u, 2u, 3u}) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0), small(-0.05, 0.05);
    const int n = 600;
    Eigen::Matrix3Xd x(3, 3 * n);
    std::vector<std::array<int, 3>> triangles;
    for (int t = 0; t < n; ++t) {
      const ne::Vec3 a(u(rng), u(rng), u(rng));
      const ne::Vec3 b = a + ne::Vec3(small(rng), small(rng), small(rng));
      ne::Vec3 c = a + ne::Vec3(small(rng), small(rng), small(rng));
      const int kind = (t + static_cast<int>(seed)) % 10;
      if (kind == 0) c = a + 0.3 * (b - a);                                             // collinear
      if (kind == 1) c = a + 0.5 * (b - a) + 1e-9 * ne::Vec3(0, 0, 1);                  // thin
      if (kind == 2) c = b;                                                             // repeated vertex
      if (kind == 3) c = a + 0.5 * (b - a) + 1e-3 * (b - a).cross(c - a).normalized();  // just above thin
      x.col(3 * t) = a;
      x.col(3 * t + 1) = b;
      x.col(3 * t + 2) = c;
      triangles.push_back({3 * t, 3 * t + 1, 3 * t + 2});
    }
    const ne::SurfaceLocator index(triangles, x);
    EXPECT_FALSE(index.thinTriangles().empty());
    std::vector<ne::Vec3> points;
    for (int i = 0; i < 3000; ++i) points.emplace_back(2 * u(rng) - 0.5, 2 * u(rng) - 0.5, 2 * u(rng) - 0.5);
    for (int i = 0; i < x.cols(); ++i) points.emplace_back(x.col(i));
    points.emplace_back(1e6, -1e6, 3e5);  // far away: the distances' rounding, not the boxes, decides
    expectSameClosest(index, triangles, x, points);
  }
}

TEST(SpatialIndex, NonFinitePositionsOrPointsGiveTheScansAnswer) {
  const ne::TetMesh mesh = foam({6, 3, 2});
  const auto surface = mesh.surfaceTriangles();
  Eigen::Matrix3Xd x = mesh.restPositions();
  ne::TetLocator tets(mesh.tets, x);
  ne::SurfaceLocator tris(surface, x);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const ne::Vec3 inside = 0.37 * kSize, bad(nan, 0.01, 0.005);
  EXPECT_TRUE(sameEmbedding(tets.locate(x, bad), ne::locatePoint(mesh.tets, x, bad)));
  EXPECT_TRUE(sameSurfacePoint(tris.closest(x, bad), ne::closestSurfacePoint(surface, x, bad)));
  x(1, surface[0][0]) = nan;  // triangle 0 has a NaN distance: the scan keeps it
  x(0, mesh.tets[5][2]) = std::numeric_limits<double>::infinity();
  tets.refit(x);
  tris.refit(x);
  for (const ne::Vec3& p : {inside, ne::Vec3(x.col(mesh.tets[5][0])), ne::Vec3(-0.01, 0.02, 0.003)}) {
    EXPECT_TRUE(sameEmbedding(tets.locate(x, p), ne::locatePoint(mesh.tets, x, p)));
    EXPECT_TRUE(sameSurfacePoint(tris.closest(x, p), ne::closestSurfacePoint(surface, x, p)));
  }
  // Built on such positions, then refitted to finite ones: a working index.
  const ne::TetLocator late(mesh.tets, x);
  ne::TetLocator refitted = late;
  refitted.refit(mesh.restPositions());
  EXPECT_TRUE(sameEmbedding(refitted.locate(mesh.restPositions(), inside),
                            ne::locatePoint(mesh.tets, mesh.restPositions(), inside)));
}

TEST(SpatialIndex, EmptyMeshFindsNothing) {
  const Eigen::Matrix3Xd x = Eigen::Matrix3Xd::Zero(3, 4);
  EXPECT_FALSE(ne::TetLocator({}, x).locate(x, ne::Vec3::Zero()));
  EXPECT_FALSE(ne::SurfaceLocator({}, x).closest(x, ne::Vec3::Zero()));
}

// 20 736 elements: a shallow tree, and refit and the queries allocate nothing.
TEST(SpatialIndex, TreeIsShallowAndRefitAndQueriesDoNotAllocate) {
  const std::array<int, 3> cells{48, 12, 6};
  const ne::TetMesh mesh = foam(cells);
  const auto surface = mesh.surfaceTriangles();
  const Eigen::Matrix3Xd rest = mesh.restPositions(), x = deformed(mesh, cells, 3);
  ne::TetLocator tets(mesh.tets, rest);
  ne::SurfaceLocator tris(surface, rest);
  EXPECT_LE(tets.tree().depth(), 2 * std::log2(mesh.tetCount()));
  EXPECT_LE(tris.tree().depth(), 2 * std::log2(surface.size()));
  const auto points = queryPoints(mesh.tets, x, 9);
  const long before = gAllocations.load();
  tets.refit(x);
  tris.refit(x);
  int found = 0;
  for (const ne::Vec3& p : points) {
    found += tets.locate(x, p, 1e-6).has_value();
    found += tris.closest(x, p).has_value();
  }
  EXPECT_EQ(gAllocations.load(), before);
  EXPECT_GT(found, 0);
}
