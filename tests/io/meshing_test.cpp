// Meshing: CGAL tetrahedra of a labelled box (volume, count, angles), the paper's 2592-element box mesh of the
// segmented phantom, the element quality of the Kuhn split (dihedral angles 45/60/90°, radius-edge √3/2),
// the VTK surface, and markers and trajectory handed over to the engine.
#include "needlesteer/io/meshing/meshing.hpp"

#include "temp_dir.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>

#include "needlesteer/io/imaging/phantom.hpp"
#include "needlesteer/io/meshing/tet_mesh_file.hpp"

using namespace needlesteer;
using namespace needlesteer::io;
namespace fs = std::filesystem;

namespace {

// 50 × 30 × 20 voxels of 1 mm; a 40 × 20 × 10 mm box of foam with a 6 × 6 × 4 mm obstacle in its middle.
LabelImage boxImage() {
  LabelImage im;
  im.size = {50, 30, 20};
  im.origin = {10.0, -5.0, 3.0};
  im.labels.assign(50 * 30 * 20, kLabelAir);
  for (int k = 5; k < 15; ++k)
    for (int j = 5; j < 25; ++j)
      for (int i = 5; i < 45; ++i) {
        const bool ob = i >= 22 && i < 28 && j >= 12 && j < 18 && k >= 8 && k < 12;
        im.labels[static_cast<std::size_t>(i + 50 * (j + 30 * k))] = ob ? kLabelObstacle : kLabelFoam;
      }
  return im;
}

}  // namespace

TEST(MeshCgal, LabelledBoxGivesAValidMeshOfItsVolume) {
  const LabelImage im = boxImage();
  TetMeshingOptions o;
  o.targetTets = 3000;
  const auto t0 = std::chrono::steady_clock::now();
  auto r = meshLabelImage(im, o);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(r.ok()) << r.error();
  const auto& m = r->mesh;
  ASSERT_TRUE(m.validate().ok()) << m.validate().error();
  const double box = 40e-3 * 20e-3 * 10e-3;
  EXPECT_NEAR(m.totalVolume(), box, 0.03 * box);
  EXPECT_GT(m.tetCount(), o.targetTets / 2);
  EXPECT_LT(m.tetCount(), o.targetTets * 2);
  const auto& q = r->quality;
  EXPECT_GT(q.minDihedralDeg, 5.0);
  EXPECT_EQ(q.tets, m.tetCount());
  EXPECT_NEAR(q.totalVolume, m.totalVolume(), 1e-12);
  // Inside the box, in metres, in LPS: the box spans x 15…55, y 0…20, z 8…18 mm.
  for (const auto& x : m.nodes) {
    EXPECT_GT(x[0], 14.4e-3);
    EXPECT_LT(x[0], 55.6e-3);
    EXPECT_GT(x[1], -0.6e-3);
    EXPECT_LT(x[2], 18.6e-3);
  }
  double obstacle = 0.0;
  for (int t = 0; t < m.tetCount(); ++t) {
    ASSERT_TRUE(m.region(t) == kLabelFoam || m.region(t) == kLabelObstacle);
    if (m.region(t) == kLabelObstacle) obstacle += m.signedVolume(t);
  }
  EXPECT_NEAR(obstacle, 6e-3 * 6e-3 * 4e-3, 0.25 * 6e-3 * 6e-3 * 4e-3);
  std::cout << "[ CGAL: " << m.tetCount() << " tets (target " << o.targetTets << ", " << r->passes
            << " passes, cell size " << r->cellSize << " mm), dihedral " << q.minDihedralDeg << "…"
            << q.maxDihedralDeg << "°, radius-edge ≤ " << q.maxRadiusEdge << ", volume error "
            << 100 * (m.totalVolume() / box - 1) << " %, " << s << " s ]\n";
  // The trajectory through the middle of the box and its corners' markers embed.
  const auto h = bindToMesh(m, {{15.0, 0.0, 18.0}, {55.0, 20.0, 18.0}}, {{16.0, 10.0, 13.0}, {35.0, 10.0, 13.0}});
  EXPECT_EQ(h.trajectory.size(), 2u);
  EXPECT_EQ(h.trajectoryOutside, 0);
  ASSERT_EQ(h.markers.size(), 2u);
  EXPECT_LT(h.markers[0].distance, 1e-3);
}

TEST(MeshCgal, RejectsBadInput) {
  LabelImage empty;
  EXPECT_FALSE(meshLabelImage(empty).ok());
  LabelImage air = boxImage();
  std::fill(air.labels.begin(), air.labels.end(), kLabelAir);
  auto r = meshLabelImage(air);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("no foam"), std::string::npos);
  TetMeshingOptions o;
  o.radiusEdgeRatio = 1.0;
  EXPECT_FALSE(meshLabelImage(boxImage(), o).ok());
}

TEST(MeshQuality, KuhnSplitAnglesAndRadiusEdge) {
  // The 6 tetrahedra of a cube's Kuhn split have dihedral angles of 45°, 60° and 90° and circumradius √3/2
  // of the edge (half the cube's diagonal).
  const auto q = meshQuality(engine::makeBoxTetMesh(engine::Vec3(1, 1, 1), {1, 1, 1}));
  EXPECT_EQ(q.tets, 6);
  EXPECT_NEAR(q.minDihedralDeg, 45.0, 1e-9);
  EXPECT_NEAR(q.maxDihedralDeg, 90.0, 1e-9);
  EXPECT_NEAR(q.minRadiusEdge, std::sqrt(3.0) / 2, 1e-12);
  EXPECT_NEAR(q.maxRadiusEdge, std::sqrt(3.0) / 2, 1e-12);
  EXPECT_NEAR(q.totalVolume, 1.0, 1e-12);
  EXPECT_NEAR(q.minVolume, 1.0 / 6, 1e-12);
  int angles = 0;
  for (int c : q.dihedralHistogram) angles += c;
  EXPECT_EQ(angles, 36);
}

TEST(MeshBox, PhantomFoamGivesThePapers2592Elements) {
  const Phantom ph = makePhantom();
  auto seg = segment(ph.volume);
  ASSERT_TRUE(seg.ok()) << seg.error();
  auto m = boxTetMesh(seg->foam.boundsMin, seg->foam.boundsMax);
  ASSERT_TRUE(m.ok()) << m.error();
  EXPECT_EQ(m->tetCount(), 2592);
  EXPECT_EQ(m->nodeCount(), 25 * 7 * 4);
  EXPECT_NEAR(m->totalVolume(), 120e-3 * 60e-3 * 10e-3, 1e-9);
  const auto h = bindToMesh(*m, [&] {
    std::vector<std::array<double, 3>> c;
    for (const auto& mk : seg->markers) c.push_back(mk.centroid);
    return c;
  }(), seg->centerline);
  ASSERT_EQ(h.markers.size(), 25u);
  for (const auto& sp : h.markers) {
    EXPECT_NEAR(sp.distance, 1e-3, 0.1e-3);  // the beads (radius 1 mm) rest on the top face
    EXPECT_NEAR(sp.normal[2], 1.0, 1e-9);
  }
  EXPECT_EQ(h.trajectoryOutside, 0);
  EXPECT_EQ(h.trajectory.size(), seg->centerline.size());
  Eigen::Matrix3Xd x(3, m->nodeCount());
  for (int i = 0; i < m->nodeCount(); ++i) x.col(i) = m->nodes[static_cast<std::size_t>(i)];
  const auto& p = seg->centerline[10];
  EXPECT_LT((h.trajectory[10].position(x) - engine::Vec3(p[0], p[1], p[2]) * 1e-3).norm(), 1e-12);
  EXPECT_FALSE(boxTetMesh({0, 0, 0}, {1, 0, 1}).ok());
  // VTU export that VTK reads back.
  const needlesteer::test::TempDir dir("box");
  ASSERT_TRUE(writeVtuTetMesh(*m, (dir / "box.vtu").string()).ok());
  auto back = readVtuTetMesh((dir / "box.vtu").string());
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back->tetCount(), 2592);
}

TEST(MeshSurface, FlyingEdgesSmoothedAndDecimatedBox) {
  const LabelImage im = boxImage();
  auto s = extractSurface(im);
  ASSERT_TRUE(s.ok()) << s.error();
  EXPECT_GT(s->triangles.size(), 100u);
  for (const auto& p : s->points) {
    EXPECT_GT(p[0], 14.0);
    EXPECT_LT(p[0], 56.0);
    EXPECT_GT(p[1], -1.0);
    EXPECT_LT(p[1], 21.0);
    EXPECT_GT(p[2], 7.0);
    EXPECT_LT(p[2], 19.0);
  }
  SurfaceOptions full;
  full.targetReduction = 0.0;
  auto s0 = extractSurface(im, full);
  ASSERT_TRUE(s0.ok());
  EXPECT_LT(s->triangles.size(), s0->triangles.size());
  const needlesteer::test::TempDir dir("surface");
  ASSERT_TRUE(writeSurfaceStl(*s, (dir / "s.stl").string()).ok());
  ASSERT_TRUE(writeSurfaceVtp(*s, (dir / "s.vtp").string()).ok());
  EXPECT_EQ(fs::file_size(dir / "s.stl"), 84 + 50 * s->triangles.size());  // binary STL: header + 50 B each
  EXPECT_GT(fs::file_size(dir / "s.vtp"), 100u);
  LabelImage air = im;
  std::fill(air.labels.begin(), air.labels.end(), kLabelAir);
  EXPECT_FALSE(extractSurface(air).ok());
}
