#include "needlesteer/engine/tet_mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>

namespace ne = needlesteer::engine;

namespace {

ne::TetMesh unitTet() {
  ne::TetMesh m;
  m.nodes = {ne::Vec3(0, 0, 0), ne::Vec3(1, 0, 0), ne::Vec3(0, 1, 0), ne::Vec3(0, 0, 1)};
  m.tets = {{0, 1, 2, 3}};
  return m;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST(TetMesh, UnitTetVolumeIsOneSixth) {
  ne::TetMesh m = unitTet();
  EXPECT_TRUE(m.validate().ok());
  EXPECT_NEAR(m.signedVolume(0), 1.0 / 6.0, 1e-15);
  std::swap(m.tets[0][1], m.tets[0][2]);
  EXPECT_NEAR(m.signedVolume(0), -1.0 / 6.0, 1e-15);
}

TEST(TetMesh, PaperFoamBoxHas2592Tets) {
  // Paper Section IV: foam 120 x 60 x 10 mm, a 25 x 7 x 4-node grid, 2592 tetrahedra.
  const ne::Vec3 size(0.120, 0.060, 0.010);
  const ne::TetMesh m = ne::makeBoxTetMesh(size, {24, 6, 3}, ne::Vec3(-0.06, 0.01, 0.002));
  ASSERT_TRUE(m.validate().ok()) << m.validate().error();
  EXPECT_EQ(m.nodeCount(), 25 * 7 * 4);
  EXPECT_EQ(m.tetCount(), 2592);
  EXPECT_NEAR(m.totalVolume(), 0.120 * 0.060 * 0.010, 1e-12 * 7.2e-5);
  const double cellVolume = 0.005 * 0.010 * (0.010 / 3.0);
  for (int e = 0; e < m.tetCount(); ++e)
    ASSERT_NEAR(m.signedVolume(e), cellVolume / 6.0, 1e-12 * cellVolume) << "tet " << e;
}

TEST(TetMesh, BoxSurfaceIsClosedAndOutward) {
  const ne::Vec3 size(0.3, 0.2, 0.1);
  const std::array<int, 3> cells{5, 3, 2};
  const ne::TetMesh m = ne::makeBoxTetMesh(size, cells);
  const auto tris = m.surfaceTriangles();
  // Conforming split: each boundary quad gives exactly two triangles, interior faces pair up.
  EXPECT_EQ(tris.size(), static_cast<size_t>(4 * (5 * 3 + 3 * 2 + 5 * 2)));
  double area = 0.0, divergenceVolume = 0.0;
  std::map<std::pair<int, int>, int> directedEdges;
  for (const auto& t : tris) {
    const ne::Vec3 &a = m.nodes[t[0]], &b = m.nodes[t[1]], &c = m.nodes[t[2]];
    const ne::Vec3 n2 = (b - a).cross(c - a);  // twice the area times the unit normal
    area += 0.5 * n2.norm();
    divergenceVolume += (a + b + c).dot(n2) / 18.0;  // V = 1/3 sum (centroid . n) A
    for (int k = 0; k < 3; ++k) ++directedEdges[{t[k], t[(k + 1) % 3]}];
  }
  EXPECT_NEAR(area, 2 * (0.3 * 0.2 + 0.2 * 0.1 + 0.3 * 0.1), 1e-14);
  EXPECT_NEAR(divergenceVolume, 0.3 * 0.2 * 0.1, 1e-15);
  // Closed, consistently wound surface: every directed edge once, and its reverse once.
  for (const auto& [edge, count] : directedEdges) {
    EXPECT_EQ(count, 1);
    EXPECT_EQ(directedEdges.count({edge.second, edge.first}), 1u);
  }
}

TEST(TetMesh, ValidateNamesTheBadElementOrNode) {
  {
    ne::TetMesh m = ne::makeBoxTetMesh(ne::Vec3(1, 1, 1), {2, 2, 2});
    m.tets[7][2] = 999;
    const auto s = m.validate();
    ASSERT_FALSE(s.ok());
    EXPECT_TRUE(contains(s.error(), "tetrahedron 7")) << s.error();
    EXPECT_TRUE(contains(s.error(), "999")) << s.error();
    EXPECT_TRUE(contains(s.error(), "out of range")) << s.error();
  }
  {
    ne::TetMesh m = ne::makeBoxTetMesh(ne::Vec3(1, 1, 1), {2, 2, 2});
    m.tets[3][3] = m.tets[3][1];
    const auto s = m.validate();
    ASSERT_FALSE(s.ok());
    EXPECT_TRUE(contains(s.error(), "tetrahedron 3")) << s.error();
    EXPECT_TRUE(contains(s.error(), "repeated")) << s.error();
  }
  {
    ne::TetMesh m = unitTet();
    m.nodes.push_back(ne::Vec3(1, 1, 1e-12));
    m.tets.push_back({0, 1, 4, 2});  // four nearly coplanar nodes
    const auto s = m.validate();
    ASSERT_FALSE(s.ok());
    EXPECT_TRUE(contains(s.error(), "tetrahedron 1 (nodes 0, 1, 4, 2)")) << s.error();
    EXPECT_TRUE(contains(s.error(), "degenerate")) << s.error();
  }
  {
    ne::TetMesh m = ne::makeBoxTetMesh(ne::Vec3(1, 1, 1), {2, 2, 2});
    std::swap(m.tets[11][0], m.tets[11][1]);
    const auto s = m.validate();
    ASSERT_FALSE(s.ok());
    EXPECT_TRUE(contains(s.error(), "tetrahedron 11")) << s.error();
    EXPECT_TRUE(contains(s.error(), "inverted")) << s.error();
  }
  {
    ne::TetMesh m = unitTet();
    m.nodes[2].y() = std::numeric_limits<double>::quiet_NaN();
    const auto s = m.validate();
    ASSERT_FALSE(s.ok());
    EXPECT_TRUE(contains(s.error(), "node 2")) << s.error();
  }
  {
    ne::TetMesh m = unitTet();
    m.regions = {0, 1};
    EXPECT_FALSE(m.validate().ok());
    m.regions = {-1};
    EXPECT_FALSE(m.validate().ok());
    m.regions = {3};
    EXPECT_TRUE(m.validate().ok());
  }
  EXPECT_FALSE(ne::TetMesh{}.validate().ok());
  EXPECT_FALSE(ne::makeBoxTetMesh(ne::Vec3(1, 0, 1), {2, 2, 2}).validate().ok());  // flat box
}
