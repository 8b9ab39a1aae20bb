// The forward scene (paper §III) against checks that come from mechanics, not from the code:
// equilibrium of reactions, Signorini/Coulomb conditions, stick/slip limits, exact registration.
#include "needlesteer/engine/scene.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "needlesteer/engine/paper_scene.hpp"

namespace ne = needlesteer::engine;

namespace {

// A coarse version of the paper's block, so that a test runs a few hundred steps quickly.
ne::SceneDescription coarseScene(double mu_n = 0.1, double d_n = 0.007) {
  ne::PaperSceneOptions o;
  o.cells = {12, 3, 2};
  auto d = ne::paperSceneDescription(o);
  d.insertion.axialResistance = mu_n;
  d.insertion.spacing = d_n;
  d.markers.clear();
  return d;
}

// Pushes the robot along +x by `step` per simulation step, `n` times.
void push(ne::Scene& s, double step, int n) {
  ne::Pose p = s.robotPose();
  for (int i = 0; i < n; ++i) {
    p.position.x() += step;
    s.setRobotPose(p);
    auto r = s.step();
    ASSERT_TRUE(r.ok()) << r.error();
  }
}

// Sum of the elastic forces on the fixed nodes: what the tissue transmits to its supports.
ne::Vec3 supportLoad(const ne::Scene& s, const std::vector<int>& fixed) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(s.tissue().dofCount());
  s.tissue().field().addForce(s.tissue().positions(), f);
  ne::Vec3 sum = ne::Vec3::Zero();
  for (int n : fixed) sum += f.segment<3>(3 * n);
  return sum;
}

// Total force the constraints apply to the tissue, H_vᵀ λ summed over the nodes.
ne::Vec3 constraintForceOnTissue(const ne::Scene& s) {
  const Eigen::VectorXd f = s.rows().tissueJacobian(s.tissue().dofCount()).transpose() * s.lambda();
  ne::Vec3 sum = ne::Vec3::Zero();
  for (int n = 0; n < s.tissue().nodeCount(); ++n) sum += f.segment<3>(3 * n);
  return sum;
}

}  // namespace

TEST(SceneContact, TipContactObeysSignoriniAndCoulombAndIsBalancedBySupports) {
  auto d = coarseScene();
  d.insertion.punctureForce = 1.0;  // never puncture in this test
  const auto fixed = d.fixedNodes;
  auto s = ne::Scene::create(d);
  ASSERT_TRUE(s.ok()) << s.error();
  push(*s, 0.2e-3, 12);
  // Let the last push settle: one Newton step per frame converges to the static equilibrium.
  for (int i = 0; i < 30; ++i) ASSERT_TRUE(s->step().ok());
  const double fc = s->insertion().contactForce();
  ASSERT_GT(fc, 1e-4);
  // Signorini and Coulomb at the solution of the last step.
  const auto& solverW = s->compliance();
  Eigen::VectorXd delta = s->rows().deltaFreeVector() + solverW * s->lambda();
  EXPECT_LT(ne::complementarityError(solverW, s->rows().blocks(), delta, s->lambda()), 1e-9);
  EXPECT_LT(ne::frictionConeError(s->rows().blocks(), s->lambda()), 1e-9);
  // Statics of the tissue: the supports carry exactly what the needle applies (contact force and
  // friction), and the normal part pushes along the entry face's inward normal, +x.
  const ne::Vec3 load = supportLoad(*s, fixed);
  const ne::Vec3 applied = constraintForceOnTissue(*s);
  EXPECT_LT((load - applied).norm(), 1e-6 * applied.norm()) << load.transpose() << " / " << applied.transpose();
  // (the deformed face tilts a little, so its normal is only close to -x).
  EXPECT_NEAR(applied.x(), fc, 0.01 * fc);
  // The tip slides on the deforming face: friction sits in the cone, at most mu_s times the normal force.
  const double tangential = std::sqrt(std::max(0.0, applied.squaredNorm() - fc * fc));
  EXPECT_LE(tangential, d.insertion.surfaceFriction * fc * (1 + 1e-6));
  // The needle base sits on the robot's pose (bilateral constraint H_chi).
  EXPECT_LT((s->needle().position(0) - s->robotPose().position).norm(), 1e-9);
}

TEST(SceneContact, PunctureHappensAtTheThresholdForce) {
  for (double pf : {0.005, 0.01}) {
    auto d = coarseScene();
    d.insertion.punctureForce = pf;
    auto s = ne::Scene::create(d);
    ASSERT_TRUE(s.ok()) << s.error();
    double lastForce = 0.0;
    bool punctured = false;
    ne::Pose p = s->robotPose();
    for (int i = 0; i < 2000 && !punctured; ++i) {
      p.position.x() += 0.01e-3;  // slow enough that one step adds well under 5% of p_f
      s->setRobotPose(p);
      auto r = s->step();
      ASSERT_TRUE(r.ok()) << r.error();
      punctured = r->punctured;
      if (punctured) lastForce = r->contactForce;
    }
    ASSERT_TRUE(punctured) << "no puncture for p_f = " << pf;
    EXPECT_NEAR(lastForce, pf, 0.05 * pf);
    EXPECT_EQ(s->insertion().couplingPoints().size(), 1u);
  }
}

TEST(SceneInsertion, CouplingPointsEveryDnAlongTheInsertedShaft) {
  auto d = coarseScene(0.1, 0.005);
  d.insertion.punctureForce = 0.005;
  auto s = ne::Scene::create(d);
  ASSERT_TRUE(s.ok()) << s.error();
  push(*s, 0.25e-3, 200);  // 50 mm of robot motion
  ASSERT_TRUE(s->insertion().punctured());
  const double entry = 0.0;
  const double depth = s->needle().tipPosition().x() - entry;
  ASSERT_GT(depth, 0.030);
  const auto& pts = s->insertion().couplingPoints();
  // One point at the entry, then one each time the tip has gone d_n further.
  EXPECT_NEAR(double(pts.size()), std::floor(depth / 0.005) + 1, 1.0);
  for (size_t i = 1; i < pts.size(); ++i) {
    const double gap = (pts[i].position(s->tissue().positions()) - pts[i - 1].position(s->tissue().positions())).norm();
    EXPECT_NEAR(gap, 0.005, 0.0006) << i;
  }
  // Every coupling point lies on the shaft (lateral rows are bilateral).
  for (const auto& p : pts) {
    const ne::Vec3 x = p.position(s->tissue().positions());
    EXPECT_LT((ne::NeedleInsertion::projectOnShaft(s->needle(), x).position - x).norm(), 1e-5);
  }
}

TEST(SceneInsertion, AxialResistanceOneSticksAndZeroSlides) {
  for (double mu : {0.0, 1.0}) {
    auto d = coarseScene(mu, 0.2);  // d_n longer than the stroke: only the entry point exists
    d.insertion.punctureForce = 0.005;
    auto s = ne::Scene::create(d);
    ASSERT_TRUE(s.ok()) << s.error();
    push(*s, 0.05e-3, 400);
    ASSERT_TRUE(s->insertion().punctured());
    ASSERT_EQ(s->insertion().couplingPoints().size(), 1u);
    const ne::EmbeddedPoint point = s->insertion().couplingPoints().front();
    const ne::Vec3 before = point.position(s->tissue().positions());
    const ne::Vec3 tipBefore = s->needle().tipPosition();
    push(*s, 0.05e-3, 20);  // 1 mm more
    const double needleMove = (s->needle().tipPosition() - tipBefore).x();
    const double tissueMove = (point.position(s->tissue().positions()) - before).x();
    ASSERT_GT(needleMove, 0.5e-3);
    if (mu == 0.0) EXPECT_LT(std::abs(tissueMove), 1e-3 * needleMove) << "mu_n = 0 must slide freely";
    else EXPECT_NEAR(tissueMove, needleMove, 0.02 * needleMove) << "mu_n = 1 must stick";
  }
}

TEST(SceneObservation, BoundSurfacePointsReachTheMarkers) {
  ne::PaperSceneOptions o;
  o.cells = {12, 3, 2};
  o.markerRows = 3;
  o.markerColumns = 3;
  auto d = ne::paperSceneDescription(o);
  ASSERT_EQ(d.markers.size(), 9u);
  auto s = ne::Scene::create(d);
  ASSERT_TRUE(s.ok()) << s.error();
  std::vector<ne::Vec3> observed;
  for (size_t i = 0; i < d.markers.size(); ++i) {
    ne::Vec3 p = d.markers[i].position(s->tissue().positions());
    if (i == 4) p.z() += 2e-3;  // the middle marker is lifted by 2 mm
    observed.push_back(p);
  }
  s->setObservations(observed);
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(s->step().ok());
  for (size_t i = 0; i < d.markers.size(); ++i) {
    EXPECT_LT((d.markers[i].position(s->tissue().positions()) - observed[i]).norm(), 1e-8) << i;
  }
}

TEST(SceneState, RestoringAStateReplaysBitForBit) {
  auto d = coarseScene();
  d.insertion.punctureForce = 0.005;
  auto s = ne::Scene::create(d);
  ASSERT_TRUE(s.ok()) << s.error();
  push(*s, 0.25e-3, 40);
  const ne::SceneState saved = s->saveState();
  push(*s, 0.25e-3, 20);
  const Eigen::Matrix3Xd tissueA = s->tissue().positions();
  const Eigen::Matrix3Xd needleA = s->needle().positions();
  ASSERT_TRUE(s->restoreState(saved).ok());
  push(*s, 0.25e-3, 20);
  EXPECT_EQ((s->tissue().positions() - tissueA).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((s->needle().positions() - needleA).cwiseAbs().maxCoeff(), 0.0);
}

TEST(SceneState, DivergingStepIsRolledBackAndReported) {
  auto d = coarseScene();
  auto s = ne::Scene::create(d);
  ASSERT_TRUE(s.ok()) << s.error();
  push(*s, 0.25e-3, 5);
  const Eigen::Matrix3Xd before = s->tissue().positions();
  Eigen::VectorXd load = Eigen::VectorXd::Zero(s->tissue().dofCount());
  load[3 * 100 + 2] = std::numeric_limits<double>::quiet_NaN();
  s->setTissueLoads(load);
  auto r = s->step();
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("rolled back"), std::string::npos) << r.error();
  EXPECT_EQ((s->tissue().positions() - before).cwiseAbs().maxCoeff(), 0.0);
  s->setTissueLoads({});
  EXPECT_TRUE(s->step().ok());
}

TEST(SceneState, BlowUpIsDetectedAndRolledBack) {
  auto d = coarseScene();
  auto s = ne::Scene::create(d);
  ASSERT_TRUE(s.ok()) << s.error();
  const Eigen::Matrix3Xd before = s->needle().positions();
  // A 1 kN tip load on a 21-gauge needle: the linearised step throws the tip metres away.
  Eigen::VectorXd load = Eigen::VectorXd::Zero(s->needle().dofCount());
  load[6 * (s->needle().nodeCount() - 1) + 1] = 1000.0;
  s->setNeedleLoads(load);
  auto r = s->step();
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("divergence"), std::string::npos) << r.error();
  EXPECT_EQ((s->needle().positions() - before).cwiseAbs().maxCoeff(), 0.0);
}

// The damped Newton step (SceneDescription::stepLength α): on a load small enough for the foam to be
// linear, a full step lands on the equilibrium u*, and each damped step covers α of what is left, so
// after k steps u_k = (1 − (1 − α)^k) u* (a geometric series, not the code's own arithmetic).
TEST(SceneState, DampedStepsCloseTheGapToTheFullStepGeometrically) {
  auto d = coarseScene();
  d.tissueSolver = ne::TissueSolverMode::exact;
  Eigen::VectorXd load;
  auto displacement = [&](double alpha, int steps) {
    d.stepLength = alpha;
    auto s = ne::Scene::create(d);
    EXPECT_TRUE(s.ok()) << s.error();
    const Eigen::Matrix3Xd rest = s->tissue().positions();
    load = Eigen::VectorXd::Zero(s->tissue().dofCount());
    for (int n = 0; n < s->tissue().nodeCount(); ++n) load[3 * n + 2] = -1e-8;  // 10 nN down on every node
    s->setTissueLoads(load);
    for (int k = 0; k < steps; ++k) EXPECT_TRUE(s->step().ok());
    return Eigen::Matrix3Xd(s->tissue().positions() - rest);
  };
  const Eigen::Matrix3Xd full = displacement(1.0, 1);
  ASSERT_GT(full.cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((displacement(1.0, 3) - full).norm(), 1e-5 * full.norm());  // the full step is the equilibrium
  for (int k : {1, 2, 5}) {
    const double covered = 1.0 - std::pow(1.0 - 0.4, k);
    EXPECT_LT((displacement(0.4, k) - covered * full).norm(), 1e-5 * full.norm()) << k << " steps";
  }
  d.stepLength = 0.0;
  auto bad = ne::Scene::create(d);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("step_length"), std::string::npos) << bad.error();
}

// The step cut (SceneDescription::maxStepMove c): on the same linear foam, the full step's
// displacement u* moves its farthest node by M. A cut step covers c / M of u* while more than c is
// left, then the rest: u_k = (k c / M) u* for k c < M, and u* after that (with c = M / 3.5: 1, 2, 3
// steps, then 4).
TEST(SceneState, CutStepsMoveNoNodeFartherThanTheCutAndReachTheSameEquilibrium) {
  auto d = coarseScene();
  d.tissueSolver = ne::TissueSolverMode::exact;
  auto displacement = [&](double cut, int steps, double* fraction = nullptr) {
    d.stepLength = 1.0;
    d.maxStepMove = cut;
    auto s = ne::Scene::create(d);
    EXPECT_TRUE(s.ok()) << s.error();
    const Eigen::Matrix3Xd rest = s->tissue().positions();
    Eigen::VectorXd load = Eigen::VectorXd::Zero(s->tissue().dofCount());
    for (int n = 0; n < s->tissue().nodeCount(); ++n) load[3 * n + 2] = -1e-8;
    s->setTissueLoads(load);
    for (int k = 0; k < steps; ++k) {
      auto r = s->step();
      EXPECT_TRUE(r.ok()) << r.error();
      if (r && fraction) *fraction = r->stepFraction;
    }
    return Eigen::Matrix3Xd(s->tissue().positions() - rest);
  };
  const Eigen::Matrix3Xd full = displacement(0.0, 1);
  const double farthest = full.colwise().norm().maxCoeff();
  ASSERT_GT(farthest, 1e-9);
  const double cut = farthest / 3.5;
  for (int k : {1, 2, 3}) {
    double fraction = 0;
    const Eigen::Matrix3Xd u = displacement(cut, k, &fraction);
    EXPECT_LT((u - (k / 3.5) * full).norm(), 1e-5 * full.norm()) << k << " steps";
    EXPECT_LT(std::abs(fraction - 1.0 / (3.5 - (k - 1))), 1e-5) << k << " steps";  // c / (what is left)
  }
  EXPECT_LT((displacement(cut, 4) - full).norm(), 1e-5 * full.norm());
  d.maxStepMove = -1e-3;
  auto bad = ne::Scene::create(d);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("max_step_move"), std::string::npos) << bad.error();
}

TEST(SceneInput, BadParametersAreNamed) {
  auto d = coarseScene();
  d.insertion.axialResistance = 1.5;
  auto s = ne::Scene::create(d);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("mu_n"), std::string::npos) << s.error();
  d = coarseScene();
  d.needle.outerDiameter = -1;
  s = ne::Scene::create(d);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("outerDiameter"), std::string::npos) << s.error();
  d = coarseScene();
  d.fixedNodes.push_back(100000);
  s = ne::Scene::create(d);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("100000"), std::string::npos) << s.error();
}

TEST(SceneModes, PcgTissueSolverMatchesTheDirectOne) {
  auto exactDesc = coarseScene();
  exactDesc.insertion.punctureForce = 0.005;
  exactDesc.tissueSolver = ne::TissueSolverMode::exact;
  auto pcgDesc = exactDesc;
  pcgDesc.tissueSolver = ne::TissueSolverMode::pcg;
  auto exact = ne::Scene::create(exactDesc), pcg = ne::Scene::create(pcgDesc);
  ASSERT_TRUE(exact.ok() && pcg.ok());
  ne::Pose pose = exact->robotPose();
  for (int i = 0; i < 80; ++i) {  // through the puncture and 15 mm into the foam, drifting sideways
    pose.position += ne::Vec3(0.25e-3, 0.02e-3, 0.0);
    exact->setRobotPose(pose);
    pcg->setRobotPose(pose);
    ASSERT_TRUE(exact->step().ok()) << i;
    auto r = pcg->step();
    ASSERT_TRUE(r.ok()) << i << ": " << r.error();
  }
  ASSERT_TRUE(exact->insertion().punctured() && pcg->insertion().punctured());
  // Both solve the same linear systems, one directly, one to a 1e-10 relative residual.
  EXPECT_LT((exact->needle().positions() - pcg->needle().positions()).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((exact->tissue().positions() - pcg->tissue().positions()).cwiseAbs().maxCoeff(), 1e-8);
}
