// J of a converged step (issue 17): with Newton steps, the controller's Jacobian (eq. 24) in both its forms,
// constraint space and motion space, against central finite differences of the converged nonlinear model:
// whole Newton steps to X ± h e_i from the same start, each solved to equilibrium with its own tangents and
// constraints (not the same linearisation re-solved).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <ostream>

#include "needlesteer/engine/inverse_controller.hpp"
#include "needlesteer/engine/paper_scene.hpp"

namespace ne = needlesteer::engine;

namespace {

// X ± h along axis i: a translation, or a rotation about the world axis (the end effector's point fixed),
// as InverseController::perturbed with step ±h.
ne::Pose shifted(const ne::Pose& x, int i, double h) {
  ne::Pose p = x;
  if (i < 3) p.position[i] += h;
  else p.orientation = (ne::Quat(Eigen::AngleAxisd(h, ne::Vec3::Unit(i - 3))) * p.orientation).normalized();
  return p;
}

struct Case {
  const char* name;
  bool markers;  // the paper's markers observed at rest (held in the re-solves), or none
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

// The paper's scene with the rate-independent law and the full tangents of needle and tissue, pushed in
// 0.5 mm one-step increments to 30 mm, then switched to Newton steps solved far below the finite
// differences' step; nullopt on failure.
struct Setup {
  ne::Scene scene;
  ne::Trajectory line;  // straight through the foam along the insertion
};
std::optional<Setup> insertedConvergedScene(bool markers) {
  auto d = ne::paperSceneDescription();
  d.insertion.axialLaw = ne::InsertionParameters::AxialLaw::coulomb;
  d.needleTangent = ne::BeamTangent::full;
  d.tissueTangent = ne::TissueTangent::full;
  if (!markers) d.markers.clear();
  auto traj = ne::Trajectory::embed({{0.001, 0.03, 0.005}, {0.1, 0.03, 0.005}}, d.mesh.tets, d.mesh.restPositions());
  EXPECT_TRUE(traj.ok()) << traj.error();
  if (!traj) return std::nullopt;
  const auto embedded = d.markers;
  auto s = ne::Scene::create(std::move(d));
  EXPECT_TRUE(s.ok()) << s.error();
  if (!s) return std::nullopt;
  std::vector<ne::Vec3> observed;
  for (const auto& m : embedded) observed.push_back(m.position(s->tissue().positions()));
  s->setObservations(observed);
  ne::Pose p = s->robotPose();
  const double start = p.position.x();
  for (int k = 1; k <= 60; ++k) {
    p.position.x() = start + 0.5e-3 * k;
    s->setRobotPose(p);
    auto r = s->step();
    EXPECT_TRUE(r.ok()) << "push step " << k << ": " << r.error();
    if (!r) return std::nullopt;
  }
  EXPECT_TRUE(s->insertion().punctured());
  ne::NewtonSettings n;
  n.maxIterations = 400;
  n.displacementTolerance = 1e-12;
  n.forceTolerance = 1e-9;
  s->setNewtonSettings(n);
  // Two converged steps onwards, so that the start state is an equilibrium and the shaft slides.
  for (int k = 1; k <= 2; ++k) {
    p.position.x() += 0.1e-3;
    s->setRobotPose(p);
    auto r = s->step();
    EXPECT_TRUE(r.ok()) << "settling step " << k << ": " << r.error();
    if (!r) return std::nullopt;
  }
  return Setup{std::move(*s), std::move(*traj)};
}

}  // namespace

class ConvergedJacobian : public ::testing::TestWithParam<Case> {};

TEST_P(ConvergedJacobian, BothFormsMatchCentralDifferencesOfTheConvergedModel) {
  auto setup = insertedConvergedScene(GetParam().markers);
  ASSERT_TRUE(setup);
  ne::Scene* scene = &setup->scene;
  ne::InverseControllerSettings set;
  set.keepMotionReference = true;
  auto ctl = ne::InverseController::create(*scene, setup->line, set);
  ASSERT_TRUE(ctl.ok()) << ctl.error();
  ctl->setC(0.4);
  // The step J is taken about: 0.1 mm further along the shaft (every point slides forward, in the
  // perturbed steps too: no stick-slip switch within ±h), and a little sideways and tilted.
  const ne::SceneState start = scene->saveState();
  ne::Pose x = scene->robotPose();
  x.position += ne::Vec3(0.1e-3, 0.05e-3, -0.03e-3);
  x.orientation = (ne::Quat(Eigen::AngleAxisd(2e-3, ne::Vec3::UnitZ())) * x.orientation).normalized();
  scene->setRobotPose(x);
  ASSERT_TRUE(ctl->prime().ok());
  auto jc = ctl->constraintSpaceJacobian();
  ASSERT_TRUE(jc.ok()) << jc.error();
  auto jm = ctl->motionSpaceJacobian();
  ASSERT_TRUE(jm.ok()) << jm.error();
  // Central differences, J = −∂E/∂X: every column from the same start state, two converged steps.
  ne::Jacobian4x6 jfd;
  int iterations = 0;
  for (int i = 0; i < 6; ++i) {
    const double h = 0.5 * ctl->perturbationSize(i);
    ne::Vec4 e[2];
    for (int side = 0; side < 2; ++side) {
      ASSERT_TRUE(scene->restoreState(start).ok());
      scene->setRobotPose(shifted(x, i, side == 0 ? h : -h));
      auto r = scene->step();
      ASSERT_TRUE(r.ok()) << "column " << i << ": " << r.error();
      ASSERT_TRUE(r->converged);
      iterations += r->iterations;
      e[side] = ctl->objective();
    }
    jfd.col(i) = -(e[0] - e[1]) / (2 * h);
  }
  const double dc = (*jc - jfd).norm() / jfd.norm(), dm = (*jm - jfd).norm() / jfd.norm();
  std::printf("%s: |J_c - J_fd| / |J_fd| = %.3g, |J_m - J_fd| / |J_fd| = %.3g (%d Newton iterations for 12 steps)\n",
              GetParam().name, dc, dm, iterations);
  for (int r = 0; r < 4; ++r)
    std::printf("  J_fd row %d: % .4f % .4f % .4f % .4f % .4f % .4f | J_c: % .4f % .4f % .4f % .4f % .4f % .4f\n", r,
                jfd(r, 0), jfd(r, 1), jfd(r, 2), jfd(r, 3), jfd(r, 4), jfd(r, 5), (*jc)(r, 0), (*jc)(r, 1),
                (*jc)(r, 2), (*jc)(r, 3), (*jc)(r, 4), (*jc)(r, 5));
  for (int i = 0; i < 6; ++i)
    std::printf("  column %d: |J_fd| %.4g, J_c off by %.3g, J_m by %.3g of it\n", i, jfd.col(i).norm(),
                (jc->col(i) - jfd.col(i)).norm() / jfd.col(i).norm(), (jm->col(i) - jfd.col(i)).norm() / jfd.col(i).norm());
  EXPECT_GT(jfd.norm(), 0.5);  // a real Jacobian: pushing the base moves the tip
  // Motion space is a forward difference of the same converged model: O(h) from the central one.
  // Constraint space re-solves the converged state's linearisation with its constraint rows H frozen (their
  // directions and points do not follow the perturbation): measured 0.20 % and 0.16 % over J with the full
  // tangents, 2.5 % on the smallest (sideways) column without markers (4.2 % with the tissue's R K₀ Rᵀ).
  // (Before p̄ was the converged state, with Newton steps, both were off by a factor of 10 and more.)
  EXPECT_LT(dm, 0.005);
  EXPECT_LT(dc, 0.01);
  for (int i = 0; i < 6; ++i) {
    EXPECT_LT((jm->col(i) - jfd.col(i)).norm(), 0.01 * jfd.col(i).norm()) << "column " << i;
    EXPECT_LT((jc->col(i) - jfd.col(i)).norm(), 0.05 * jfd.col(i).norm()) << "column " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(PaperScene, ConvergedJacobian,
                         ::testing::Values(Case{"markers held", true}, Case{"no markers", false}),
                         [](const auto& info) { return info.param.markers ? "MarkersHeld" : "NoMarkers"; });
