// The tip's contact before the puncture on a faceted surface (InsertionParameters::smoothNormal) and the
// warped solver's guard against steps far from its rest tangent (SceneDescription::fastStepLimit).
#include <gtest/gtest.h>

#include "needlesteer/engine/needle_insertion.hpp"
#include "needlesteer/engine/paper_scene.hpp"
#include "needlesteer/engine/scene.hpp"

namespace ne = needlesteer::engine;

namespace {

// A node of the paper's box on its entry face x = 0, away from the face's edges.
int entryFaceNode(const Eigen::Matrix3Xd& x) {
  for (Eigen::Index n = 0; n < x.cols(); ++n)
    if (x(0, n) == 0.0 && std::abs(x(1, n) - 0.030) < 1e-9 && x(2, n) > 0.002 && x(2, n) < 0.008) return static_cast<int>(n);
  return -1;
}

}  // namespace

// The area-weighted normal of a node whose ring of neighbours lies in a plane is that plane's normal,
// however far the node itself is pushed out of it (Σ (pᵢ − v) × (pᵢ₊₁ − v) = Σ pᵢ × pᵢ₊₁ over a closed
// ring): at a node of the entry face pushed 2 mm into the foam, the interpolated normal is still −x, while
// the facets around it tilt by atan(2 mm / edge).
TEST(NeedleContact, SmoothNormalOfADimpledFaceNodeIsTheFacesNormal) {
  const auto d = ne::paperSceneDescription();
  Eigen::Matrix3Xd x = d.mesh.restPositions();
  const int node = entryFaceNode(x);
  ASSERT_GE(node, 0);
  ne::NeedleInsertion insertion(d.mesh.tets, d.mesh.surfaceTriangles(), d.insertion, x);
  x(0, node) = 0.002;
  ne::SurfaceLocator surface(d.mesh.surfaceTriangles(), x);
  auto q = surface.closest(x, x.col(node) - ne::Vec3(0.5e-3, 0, 0));
  ASSERT_TRUE(q);
  // Put the point on the node itself.
  int k = 0;
  while (k < 3 && q->nodes[static_cast<size_t>(k)] != node) ++k;
  ASSERT_LT(k, 3) << "the closest triangle does not hold the pushed node";
  q->weights = {0, 0, 0};
  q->weights[static_cast<size_t>(k)] = 1.0;
  const ne::Vec3 n = insertion.smoothNormal(*q, x);
  EXPECT_NEAR(n.x(), -1.0, 1e-12);
  EXPECT_NEAR(n.y(), 0.0, 1e-12);
  EXPECT_NEAR(n.z(), 0.0, 1e-12);
  EXPECT_LT(-q->normal.x(), 0.99) << "the facet itself should be tilted by the dimple";
}

// On the flat, undeformed face the interpolated normal is the face's normal anywhere on it.
TEST(NeedleContact, SmoothNormalOfAFlatFaceIsItsNormal) {
  const auto d = ne::paperSceneDescription();
  const Eigen::Matrix3Xd x = d.mesh.restPositions();
  ne::NeedleInsertion insertion(d.mesh.tets, d.mesh.surfaceTriangles(), d.insertion, x);
  ne::SurfaceLocator surface(d.mesh.surfaceTriangles(), x);
  auto q = surface.closest(x, ne::Vec3(-0.5e-3, 0.0312, 0.0047));
  ASSERT_TRUE(q);
  const ne::Vec3 n = insertion.smoothNormal(*q, x);
  EXPECT_NEAR(n.x(), -1.0, 1e-12);
  EXPECT_NEAR(n.norm(), 1.0, 1e-12);
}

namespace {

// The paper's scene pushed `steps` steps of 0.25 mm along x (0.02 mm along y) from its start, with its
// markers observed at rest; the fallbacks counted.
struct Pushed {
  Eigen::Matrix3Xd tissue;
  ne::Vec3 tip;
  int fallbacks = 0;
};

Pushed push(ne::TissueSolverMode mode, double fastStepLimit, int steps) {
  auto d = ne::paperSceneDescription();
  d.tissueSolver = mode;
  d.fastStepLimit = fastStepLimit;
  auto s = ne::Scene::create(d);
  EXPECT_TRUE(s.ok()) << s.error();
  if (!s) return {};
  std::vector<ne::Vec3> rest;
  for (const auto& m : s->observations().modelPoints()) rest.push_back(m.position(s->tissue().positions()));
  s->setObservations(rest);
  ne::Pose p = s->robotPose();
  Pushed out;
  for (int i = 0; i < steps; ++i) {
    p.position.x() += 0.25e-3;
    p.position.y() += 0.02e-3;
    s->setRobotPose(p);
    auto r = s->step();
    EXPECT_TRUE(r.ok()) << r.error();
    if (!r) break;
    out.fallbacks += r->exactFallback ? 1 : 0;
  }
  out.tissue = s->tissue().positions();
  out.tip = s->needle().tipPosition();
  return out;
}

}  // namespace

// A warped step over the limit is redone with the exact tangent: with a limit that every step exceeds, the
// warped scene takes the exact scene's steps (the reference, computed by the exact mode's own path).
TEST(FastStepLimit, AStepOverTheLimitIsTheExactStep) {
  const int steps = 40;  // through the puncture, with coupling points
  const Pushed exact = push(ne::TissueSolverMode::exact, 0.0, steps);
  const Pushed guarded = push(ne::TissueSolverMode::warped, 1e-12, steps);
  const Pushed warped = push(ne::TissueSolverMode::warped, 0.0, steps);
  EXPECT_EQ(guarded.fallbacks, steps);
  EXPECT_EQ(warped.fallbacks, 0);
  ASSERT_EQ(guarded.tissue.cols(), exact.tissue.cols());
  EXPECT_LT((guarded.tissue - exact.tissue).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((guarded.tip - exact.tip).norm(), 1e-9);
  // The warped steps themselves differ from the exact ones (else the test would show nothing).
  EXPECT_GT((warped.tissue - exact.tissue).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(FastStepLimit, ANegativeLimitIsRefused) {
  auto d = ne::paperSceneDescription();
  d.fastStepLimit = -1e-3;
  auto s = ne::Scene::create(d);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("fast_step_limit"), std::string::npos) << s.error();
}
