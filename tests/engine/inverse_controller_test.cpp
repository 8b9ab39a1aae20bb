// The inverse controller (paper §IV, Algorithm 1) and the embedded trajectory: closed-form checks of
// the trajectory and of J, agreement of the constraint-space and motion-space Jacobians on the
// paper's scene, and closed-loop behaviour (tracking, and the stuck case of a needle that cannot slide).
#include "needlesteer/engine/inverse_controller.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <optional>

#include "needlesteer/engine/forward_benchmark.hpp"
#include "needlesteer/engine/paper_scene.hpp"

namespace ne = needlesteer::engine;

namespace {

ne::Mat3 skew(const ne::Vec3& v) {
  ne::Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Straight line along +x through the middle of the paper's foam, from just inside the entry face.
std::vector<ne::Vec3> straightLine(double from, double to, int n) {
  std::vector<ne::Vec3> p;
  for (int i = 0; i < n; ++i) p.emplace_back(from + (to - from) * i / (n - 1), 0.030, 0.005);
  return p;
}

double relativeDifference(const ne::Jacobian4x6& a, const ne::Jacobian4x6& b) { return (a - b).norm() / b.norm(); }

// A controller on `scene` (the inserted paper scene), at c = 0.8 of a straight line through the foam
// along the insertion, primed; nullopt (and a failed expectation) if any of it fails.
std::optional<ne::InverseController> primedOnTheStraightLine(ne::Scene& scene,
                                                             const ne::InverseControllerSettings& set) {
  const auto d = ne::paperSceneDescription();
  auto traj = ne::Trajectory::embed({{0.001, 0.03, 0.005}, {0.1, 0.03, 0.005}}, d.mesh.tets, d.mesh.restPositions());
  EXPECT_TRUE(traj.ok()) << traj.error();
  if (!traj) return std::nullopt;
  auto ctl = ne::InverseController::create(scene, *traj, set);
  EXPECT_TRUE(ctl.ok()) << ctl.error();
  if (!ctl) return std::nullopt;
  ctl->setC(0.8);
  const ne::Status primed = ctl->prime();
  EXPECT_TRUE(primed.ok()) << primed.error();
  if (!primed) return std::nullopt;
  return std::move(*ctl);
}

}  // namespace

TEST(Trajectory, EmbeddedLineFollowsARigidTranslationInClosedForm) {
  const auto mesh = ne::makeBoxTetMesh(ne::Vec3(0.12, 0.06, 0.01), {12, 3, 2});
  const auto x0 = mesh.restPositions();
  const auto pts = straightLine(0.001, 0.081, 5);
  auto t = ne::Trajectory::embed(pts, mesh.tets, x0);
  ASSERT_TRUE(t.ok()) << t.error();
  const ne::Vec3 shift(0.003, -0.002, 0.0015);
  Eigen::Matrix3Xd x = x0.colwise() + shift;
  EXPECT_NEAR(t->length(x), 0.080, 1e-12);
  for (double c : {0.0, 0.1, 0.37, 0.5, 0.9, 1.0}) {
    const ne::Vec3 expected = ne::Vec3(0.001 + 0.080 * c, 0.030, 0.005) + shift;
    EXPECT_LT((t->point(c, x) - expected).norm(), 1e-12) << "c = " << c;
    EXPECT_LT((t->tangent(c, x) - ne::Vec3::UnitX()).norm(), 1e-12);
  }
  // The same through an increment, without forming x + dx.
  Eigen::VectorXd dx(3 * mesh.nodeCount());
  for (int i = 0; i < mesh.nodeCount(); ++i) dx.segment<3>(3 * i) = shift;
  EXPECT_LT((t->point(0.37, x0, dx) - t->point(0.37, x)).norm(), 1e-14);
  const auto proj = t->project(ne::Vec3(0.041, 0.031, 0.005) + shift, x);
  EXPECT_NEAR(proj.arcLength, 0.040, 1e-12);
  EXPECT_NEAR(proj.distance, 0.001, 1e-12);
}

TEST(Trajectory, PointOutsideTheMeshIsNamed) {
  const auto mesh = ne::makeBoxTetMesh(ne::Vec3(0.12, 0.06, 0.01), {4, 2, 1});
  auto pts = straightLine(0.001, 0.081, 4);
  pts[2].z() = 0.02;
  auto t = ne::Trajectory::embed(pts, mesh.tets, mesh.restPositions());
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.error().find("point 2"), std::string::npos) << t.error();
  EXPECT_NE(t.error().find("outside"), std::string::npos) << t.error();
}

// Needle far from the tissue: one step moves it rigidly with its base. With J = −∂E/∂X (eq. 23–24)
// and E = n − t: a base translation u moves the tip by u, so J_t = −I; a small rotation ω about the
// base moves it by ω × r, r = n − b, so ∂n/∂ω = −[r]× and J_ω = [r]×.
TEST(InverseJacobian, FreeNeedleGivesTheRigidBodyJacobianInClosedForm) {
  ne::PaperSceneOptions o;
  o.cells = {12, 3, 2};
  o.tipGap = 0.02;  // 20 mm from the foam: no contact
  auto d = ne::paperSceneDescription(o);
  const auto mesh = d.mesh;
  auto scene = ne::Scene::create(d);
  ASSERT_TRUE(scene.ok()) << scene.error();
  auto traj = ne::Trajectory::embed(straightLine(0.001, 0.081, 3), mesh.tets, mesh.restPositions());
  ASSERT_TRUE(traj.ok());
  ne::InverseControllerSettings set;
  set.keepMotionReference = true;
  auto ctl = ne::InverseController::create(*scene, *traj, set);
  ASSERT_TRUE(ctl.ok()) << ctl.error();
  ASSERT_TRUE(ctl->prime().ok());
  auto jc = ctl->constraintSpaceJacobian();
  ASSERT_TRUE(jc.ok()) << jc.error();
  const ne::Vec3 r = scene->needle().tipPosition() - scene->robotPose().position;
  Eigen::Matrix<double, 3, 6> expected;
  expected << -ne::Mat3::Identity(), skew(r);
  const double err = (jc->topRows<3>() - expected).norm() / expected.norm();
  std::printf("free needle: |J_c - closed form| / |closed form| = %.3g\n", err);
  EXPECT_LT(err, 1e-6);
  auto jm = ctl->motionSpaceJacobian();
  ASSERT_TRUE(jm.ok()) << jm.error();
  EXPECT_LT((jm->topRows<3>() - expected).norm() / expected.norm(), 1e-6);
}

// Algorithm 1 lines 8–13 (same A, H, W, x_free; only the base-row violations change) against six
// whole forward steps from the same start state p̄ ("every step repeated"). Both are taken about the
// same linearisation, so they agree to the constraint solver's precision: on the inserted needle
// every block is linear and the solver takes its direct (LU) path, so the agreement is at the level
// of round-off.
TEST(InverseJacobian, ConstraintSpaceMatchesMotionSpaceOnTheInsertedPaperScene) {
  auto scene = ne::makeInsertedPaperScene(ne::TissueSolverMode::warped);
  ASSERT_TRUE(scene.ok()) << scene.error();
  ne::InverseControllerSettings set;
  set.keepMotionReference = true;
  auto ctl = primedOnTheStraightLine(*scene, set);
  ASSERT_TRUE(ctl);
  const ne::Vec4 before = ctl->objective();
  auto jc = ctl->constraintSpaceJacobian();
  ASSERT_TRUE(jc.ok()) << jc.error();
  auto jm = ctl->motionSpaceJacobian();
  ASSERT_TRUE(jm.ok()) << jm.error();
  const double rel = relativeDifference(*jc, *jm);
  std::printf("inserted paper scene (warped): |J_c - J_m| / |J_m| = %.3g\n", rel);
  EXPECT_LT(rel, 1e-6);
  EXPECT_GT(jm->norm(), 0.5);  // a real Jacobian: pushing the base moves the tip
  // The motion-space variant put the scene back where it was.
  EXPECT_LT((ctl->objective() - before).norm(), 1e-15);
  auto again = ctl->constraintSpaceJacobian();
  ASSERT_TRUE(again.ok());
  EXPECT_LT(relativeDifference(*again, *jc), 1e-12);
}

// JacobianMarkers::forces: the perturbations keep the registration forces λ_Ω of the step instead of
// the marker positions. Constraint space re-solves the rows before H_Ω with λ_Ω moved to the right-hand
// side; motion space repeats the step without H_Ω and with H_Ωᵀ λ_Ω as nodal loads, a different code
// path through the whole step. The markers are observed 0.5 mm off their rest positions so that λ_Ω
// is not zero. Without the markers pinned, the foam moves with the needle: the sideways and vertical
// responses are softer than with them held (the stiffening of the paper's footnote 1).
TEST(InverseJacobian, MarkerForcesJacobianMatchesMotionSpaceAndIsSofterThanHeldMarkers) {
  auto scene = ne::makeInsertedPaperScene(ne::TissueSolverMode::warped);
  ASSERT_TRUE(scene.ok()) << scene.error();
  std::vector<ne::Vec3> observed = scene->observations().observations();
  ASSERT_FALSE(observed.empty());
  for (auto& m : observed) m.z() += 0.5e-3;
  scene->setObservations(observed);
  ne::InverseControllerSettings set;
  set.keepMotionReference = true;
  set.markers = ne::JacobianMarkers::forces;
  auto ctl = primedOnTheStraightLine(*scene, set);
  ASSERT_TRUE(ctl);
  const int obsRows = scene->rows().rows() - scene->observationRow();
  ASSERT_GT(obsRows, 0);
  ASSERT_GT(scene->lambda().tail(obsRows).norm(), 0.0);
  const ne::Vec4 before = ctl->objective();
  auto jc = ctl->constraintSpaceJacobian();
  ASSERT_TRUE(jc.ok()) << jc.error();
  auto jm = ctl->motionSpaceJacobian();
  ASSERT_TRUE(jm.ok()) << jm.error();
  const double rel = relativeDifference(*jc, *jm);
  std::printf("marker forces (warped): |J_c - J_m| / |J_m| = %.3g\n", rel);
  EXPECT_LT(rel, 1e-6);
  EXPECT_LT((ctl->objective() - before).norm(), 1e-15);  // the markers and loads are back
  EXPECT_EQ(scene->observations().observations().size(), observed.size());
  // The same scene with the markers held (the paper's choice).
  ne::InverseControllerSettings heldSet = set;
  heldSet.markers = ne::JacobianMarkers::held;
  auto held = primedOnTheStraightLine(*scene, heldSet);
  ASSERT_TRUE(held);
  auto jh = held->constraintSpaceJacobian();
  ASSERT_TRUE(jh.ok()) << jh.error();
  const Eigen::JacobiSVD<ne::Jacobian4x6> sf(*jc), sh(*jh);
  std::printf("singular values, forces: %.3g %.3g %.3g; held: %.3g %.3g %.3g\n", sf.singularValues()[0],
              sf.singularValues()[1], sf.singularValues()[2], sh.singularValues()[0], sh.singularValues()[1],
              sh.singularValues()[2]);
  EXPECT_GT(relativeDifference(*jc, *jh), 1e-2);
  EXPECT_LT(sf.singularValues()[2], sh.singularValues()[2]);
}

namespace {

struct LoopResult {
  ne::ControllerStatus status = ne::ControllerStatus::progressing;
  std::string message;
  double meanError = 0, maxError = 0, depth = 0, msPerCommand = 0;
  int commands = 0;
  bool finite = true;
};

// The paper's foam (warped solver), markers observed at rest, a straight line from just inside the
// entry face 79 mm deep (lateral offset dy at the end), driven by the controller in constraint space.
LoopResult runStraightLine(double mu_n, double dy, int maxCommands) {
  auto d = ne::paperSceneDescription();
  d.tissueSolver = ne::TissueSolverMode::warped;
  d.insertion.axialResistance = mu_n;
  const auto x0 = d.mesh.restPositions();
  const auto tets = d.mesh.tets;
  std::vector<ne::Vec3> observed;
  for (const auto& m : d.markers) observed.push_back(m.position(x0));
  auto scene = ne::Scene::create(d);
  EXPECT_TRUE(scene.ok()) << scene.error();
  scene->setObservations(observed);
  std::vector<ne::Vec3> pts;
  for (int i = 0; i <= 10; ++i) pts.emplace_back(0.001 + 0.079 * i / 10.0, 0.030 + dy * i / 10.0, 0.005);
  auto traj = ne::Trajectory::embed(pts, tets, x0);
  EXPECT_TRUE(traj.ok()) << traj.error();
  auto ctl = ne::InverseController::create(*scene, *traj);
  EXPECT_TRUE(ctl.ok()) << ctl.error();
  LoopResult out;
  int inside = 0;
  double total = 0;
  for (int k = 0; k < maxCommands; ++k) {
    auto r = ctl->command();
    EXPECT_TRUE(r.ok()) << r.error();
    if (!r) break;
    out.status = r->status;
    out.message = r->message;
    if (r->status != ne::ControllerStatus::progressing) break;
    ++out.commands;
    total += r->times.total;
    out.finite = out.finite && r->command.allFinite() && r->error.allFinite() && r->jacobian.allFinite();
    out.depth = r->depth;
    if (scene->insertion().punctured()) {
      out.meanError += r->trajectoryDistance;
      out.maxError = std::max(out.maxError, r->trajectoryDistance);
      ++inside;
    }
  }
  for (int i = 0; i < scene->needle().nodeCount(); ++i) out.finite = out.finite && scene->needle().position(i).allFinite();
  out.finite = out.finite && scene->tissue().positions().allFinite();
  out.meanError /= std::max(inside, 1);
  out.msPerCommand = total / std::max(out.commands, 1);
  return out;
}

}  // namespace

TEST(InverseController, DrivesTheTipAlongAStraightLineInThePaperFoam) {
  const LoopResult r = runStraightLine(0.1, 0.004, 1500);
  std::printf("straight line: %s after %d commands, mean %.4f mm, max %.4f mm, depth %.2f mm, %.2f ms/command\n",
              ne::toString(r.status), r.commands, r.meanError * 1e3, r.maxError * 1e3, r.depth * 1e3, r.msPerCommand);
  EXPECT_EQ(r.status, ne::ControllerStatus::reached) << r.message;
  EXPECT_TRUE(r.finite);
  EXPECT_LT(r.meanError, 0.1e-3);
  EXPECT_LT(r.maxError, 1.2e-3);
  EXPECT_GT(r.depth, 0.078);
}

// μ_n = 1: the shaft sticks to the foam, so pushing drags the foam and the trajectory along with the
// tip: the target is never approached. The controller must stop and say so.
TEST(InverseController, HighAxialResistanceEndsStuckWithoutDiverging) {
  const LoopResult r = runStraightLine(1.0, 0.0, 1500);
  std::printf("mu_n = 1: %s after %d commands (%s), depth %.2f mm\n", ne::toString(r.status), r.commands,
              r.message.c_str(), r.depth * 1e3);
  EXPECT_EQ(r.status, ne::ControllerStatus::stuck);
  EXPECT_FALSE(r.message.empty());
  EXPECT_TRUE(r.finite);
  EXPECT_LT(r.commands, 1000);
}

// Bit for bit: the tissue, its rotations, the needle, the forces and the robot pose.
void expectSameState(const ne::SceneState& a, const ne::SceneState& b, const char* what) {
  EXPECT_TRUE(a.tissue.cwiseEqual(b.tissue).all()) << what;
  EXPECT_TRUE(a.needle.positions.cwiseEqual(b.needle.positions).all()) << what;
  ASSERT_EQ(a.needle.orientations.size(), b.needle.orientations.size()) << what;
  for (std::size_t i = 0; i < a.needle.orientations.size(); ++i)
    EXPECT_EQ(a.needle.orientations[i].coeffs(), b.needle.orientations[i].coeffs()) << what << ", needle node " << i;
  ASSERT_EQ(a.tissueRotations.size(), b.tissueRotations.size()) << what;
  for (std::size_t i = 0; i < a.tissueRotations.size(); ++i)
    EXPECT_EQ(a.tissueRotations[i], b.tissueRotations[i]) << what << ", element " << i;
  ASSERT_EQ(a.lambda.size(), b.lambda.size()) << what;
  EXPECT_TRUE(a.lambda.cwiseEqual(b.lambda).all()) << what;
  EXPECT_EQ(a.robot.position, b.robot.position) << what;
  EXPECT_EQ(a.robot.orientation.coeffs(), b.robot.orientation.coeffs()) << what;
}

// A command whose step fails is rolled back: the robot pose stays where it was (the rolled-back
// state was saved with the new pose already set), and the report carries no command to execute.
TEST(InverseController, AFailedStepLeavesTheRobotWhereItWasAndReportsNoCommand) {
  auto scene = ne::makeInsertedPaperScene(ne::TissueSolverMode::warped);
  ASSERT_TRUE(scene.ok()) << scene.error();
  auto ctl = primedOnTheStraightLine(*scene, {});
  ASSERT_TRUE(ctl);
  for (int k = 0; k < 3; ++k) {
    auto r = ctl->command();
    ASSERT_TRUE(r.ok()) << r.error();
    ASSERT_EQ(r->status, ne::ControllerStatus::progressing) << r->message;
    ASSERT_GT(r->command.head<3>().norm(), 0.0);
  }
  const ne::SceneState before = scene->saveState();
  // Non-finite loads on the needle make the next free motion non-finite: the step fails.
  scene->setNeedleLoads(Eigen::VectorXd::Constant(6 * scene->needle().nodeCount(), std::nan("")));
  auto r = ctl->command();
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r->status, ne::ControllerStatus::failed);  // not stuck: no local minimum, a numerical failure
  EXPECT_NE(r->message.find("rolled back"), std::string::npos) << r->message;
  EXPECT_EQ(r->command, ne::Vec6::Zero());
  expectSameState(scene->saveState(), before, "after the failed step");
}

// The closed loop sets new markers between commands. Motion space re-runs the last step seven times;
// with the new markers its last run would leave a different state than the one the command started
// from (by 0.2 mm here). It re-runs that step with its own markers, so the state comes back bit for bit,
// and the new markers are still there for the next step.
TEST(InverseJacobian, MotionSpaceLeavesTheStateAsItWasWhenNewMarkersArrived) {
  auto scene = ne::makeInsertedPaperScene(ne::TissueSolverMode::warped);
  ASSERT_TRUE(scene.ok()) << scene.error();
  std::vector<ne::Vec3> markers;
  for (const auto& m : scene->observations().modelPoints()) markers.push_back(m.position(scene->tissue().positions()));
  ASSERT_FALSE(markers.empty());
  scene->setObservations(markers);
  for (const ne::JacobianMarkers mode : {ne::JacobianMarkers::held, ne::JacobianMarkers::forces}) {
    ne::InverseControllerSettings set;
    set.space = ne::JacobianSpace::motion;
    set.markers = mode;
    auto ctl = primedOnTheStraightLine(*scene, set);
    ASSERT_TRUE(ctl);
    std::vector<ne::Vec3> next = markers;
    for (auto& m : next) m += ne::Vec3(0, 0.2e-3, 0);
    scene->setObservations(next);
    const ne::SceneState before = scene->saveState();
    auto j = ctl->motionSpaceJacobian();
    ASSERT_TRUE(j.ok()) << j.error();
    expectSameState(scene->saveState(), before, mode == ne::JacobianMarkers::held ? "held" : "forces");
    EXPECT_EQ(scene->observations().observations(), next);
    scene->setObservations(markers);
  }
}

TEST(InverseController, RejectsBadSettings) {
  auto d = ne::paperSceneDescription({{4, 2, 1}});
  const auto mesh = d.mesh;
  auto scene = ne::Scene::create(d);
  ASSERT_TRUE(scene.ok());
  auto traj = ne::Trajectory::embed(straightLine(0.001, 0.081, 2), mesh.tets, mesh.restPositions());
  ASSERT_TRUE(traj.ok());
  ne::InverseControllerSettings s;
  s.eta = 2;
  auto ctl = ne::InverseController::create(*scene, *traj, s);
  ASSERT_FALSE(ctl.ok());
  EXPECT_NE(ctl.error().find("eta"), std::string::npos);
}
