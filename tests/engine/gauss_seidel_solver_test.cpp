#include "needlesteer/engine/gauss_seidel_solver.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace ne = needlesteer::engine;
using ne::ConstraintBlock;
using ne::ConstraintLaw;

namespace {

// W = BᵀB / m + small I with B tall (60×n): a well-conditioned SPD compliance with full coupling.
Eigen::MatrixXd randomSpd(int n, unsigned seed, double scale = 1.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd B(2 * n, n);
  for (Eigen::Index i = 0; i < B.size(); ++i) B.data()[i] = normal(rng);
  Eigen::MatrixXd W = B.transpose() * B / (2.0 * n);
  W.diagonal().array() += 1e-2;
  return scale * W;
}

Eigen::VectorXd randomVector(int n, unsigned seed, double scale = 1.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v(i) = scale * normal(rng);
  return v;
}

std::vector<ConstraintBlock> uniformBlocks(int count, ConstraintLaw law, int rows, double friction = 0.0) {
  std::vector<ConstraintBlock> blocks;
  for (int k = 0; k < count; ++k) blocks.push_back({law, k * rows, rows, friction});
  return blocks;
}

ne::GaussSeidelSolver tightSolver(double tolerance = 1e-14, bool direct = true) {
  ne::GaussSeidelSettings settings;
  settings.tolerance = tolerance;
  settings.maxIterations = 100000;
  settings.directLinear = direct;
  return ne::GaussSeidelSolver(settings);
}

// Prepares and solves from zero; fails the test on any error.
Eigen::VectorXd solveOrFail(ne::GaussSeidelSolver& solver, const Eigen::MatrixXd& W,
                            const std::vector<ConstraintBlock>& blocks, const Eigen::VectorXd& deltaFree) {
  const ne::Status prepared = solver.prepare(W, blocks);
  EXPECT_TRUE(prepared.ok()) << (prepared.ok() ? "" : prepared.error());
  Eigen::VectorXd lambda;
  const auto report = solver.solve(deltaFree, lambda);
  EXPECT_TRUE(report.ok()) << (report.ok() ? "" : report.error());
  if (report.ok()) {
    EXPECT_TRUE(report->converged);
  }
  return lambda;
}

double relativeError(const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return (a - b).norm() / b.norm(); }

}  // namespace

TEST(ConstraintSolver, BilateralMatchesDirectSolve) {
  const int n = 30;
  const Eigen::MatrixXd W = randomSpd(n, 1);
  const Eigen::VectorXd deltaFree = randomVector(n, 2);
  // Mixed sizes 6 + 3 + 3 + 1 + 2 + 5 + 4 + 6 = 30.
  std::vector<ConstraintBlock> blocks;
  int row = 0;
  for (int rows : {6, 3, 3, 1, 2, 5, 4, 6}) {
    blocks.push_back({ConstraintLaw::Bilateral, row, rows});
    row += rows;
  }
  ASSERT_EQ(row, n);
  const Eigen::VectorXd reference = W.ldlt().solve(-deltaFree);  // W λ = −δ_free
  for (bool direct : {false, true}) {
    auto solver = tightSolver(1e-14, direct);
    const Eigen::VectorXd lambda = solveOrFail(solver, W, blocks, deltaFree);
    EXPECT_EQ(solver.direct(), direct);
    EXPECT_LT(relativeError(lambda, reference), 1e-9) << "direct " << direct;
    EXPECT_LT(solver.violation().cwiseAbs().maxCoeff(), 1e-12) << "direct " << direct;
  }
}

TEST(ConstraintSolver, UnilateralSignoriniOnRandomSpd) {
  const int n = 30;
  const Eigen::MatrixXd W = randomSpd(n, 3, 1e-2);             // m/N
  const Eigen::VectorXd deltaFree = randomVector(n, 4, 1e-3);  // m, about half penetrating
  const auto blocks = uniformBlocks(n, ConstraintLaw::Unilateral, 1);
  ne::GaussSeidelSolver solver;  // default tolerance 1e-10 m
  const Eigen::VectorXd lambda = solveOrFail(solver, W, blocks, deltaFree);
  const Eigen::VectorXd delta = deltaFree + W * lambda;  // recomputed here, not taken from the solver
  const double tol = 1e-9;
  int active = 0;
  for (int i = 0; i < n; ++i) {
    EXPECT_GE(delta(i), -tol) << "row " << i;
    EXPECT_GE(lambda(i), 0.0) << "row " << i;
    EXPECT_LE(std::abs(delta(i) * lambda(i)), tol * 1e-2) << "row " << i;
    active += lambda(i) > 0.0;
  }
  EXPECT_GT(active, 3);
  EXPECT_LT(active, n - 3);
  EXPECT_LT(ne::complementarityError(W, blocks, delta, lambda), tol);
}

// A rigid bar of length L on a vertical spring k_z and a torsional spring k_θ at its centre rests on
// two contacts at its ends x = ∓L/2; a downward force F acts at x = a. H = [1 −L/2; 1 L/2],
// W = H diag(1/k_z, 1/k_θ) Hᵀ, δ_free_i = −F/k_z − F a x_i / k_θ (touching at rest).
struct RigidBar {
  double kz = 1000.0, ktheta = 20.0, length = 0.2, force = 1.0;
  Eigen::Matrix2d W() const {
    const double c = 1.0 / kz, r = length * length / (4.0 * ktheta);
    return (Eigen::Matrix2d() << c + r, c - r, c - r, c + r).finished();
  }
  Eigen::Vector2d deltaFree(double a) const {
    const double x[2] = {-length / 2.0, length / 2.0};
    return {-force / kz - force * a * x[0] / ktheta, -force / kz - force * a * x[1] / ktheta};
  }
};

TEST(ConstraintSolver, UnilateralRigidBarBothContacts) {
  const RigidBar bar;
  const double a = 0.09;  // between the supports: both push, by statics
  const auto blocks = uniformBlocks(2, ConstraintLaw::Unilateral, 1);
  auto solver = tightSolver(1e-15);
  const Eigen::VectorXd lambda = solveOrFail(solver, bar.W(), blocks, bar.deltaFree(a));
  EXPECT_NEAR(lambda(0), bar.force * (0.5 - a / bar.length), 1e-10);
  EXPECT_NEAR(lambda(1), bar.force * (0.5 + a / bar.length), 1e-10);
}

TEST(ConstraintSolver, UnilateralRigidBarLiftOff) {
  const RigidBar bar;
  const double a = 0.15;  // beyond the right support: the left end lifts off
  const auto blocks = uniformBlocks(2, ConstraintLaw::Unilateral, 1);
  auto solver = tightSolver(1e-15);
  const Eigen::VectorXd lambda = solveOrFail(solver, bar.W(), blocks, bar.deltaFree(a));
  // Only the right contact carries: it cancels the free penetration through its own compliance.
  const double compliance = 1.0 / bar.kz + bar.length * bar.length / (4.0 * bar.ktheta);
  const double right = bar.force * (1.0 / bar.kz + a * bar.length / (2.0 * bar.ktheta)) / compliance;
  EXPECT_EQ(lambda(0), 0.0);
  EXPECT_NEAR(lambda(1), right, 1e-10);
  // The left end rises by the free motion plus the rotation the right contact force causes.
  const double leftGap = -bar.force / bar.kz + bar.force * a * bar.length / (2.0 * bar.ktheta) +
                         right * (1.0 / bar.kz - bar.length * bar.length / (4.0 * bar.ktheta));
  EXPECT_GT(leftGap, 0.0);
  EXPECT_NEAR(solver.violation()(0), leftGap, 1e-12);
  EXPECT_NEAR(solver.violation()(1), 0.0, 1e-14);
}

TEST(ConstraintSolver, FrictionClosedFormSlideAndStick) {
  const double wn = 2e-3, wt = 5e-3, mu = 0.4, pen = 1e-3;
  const Eigen::Matrix3d W = Eigen::Vector3d(wn, wt, wt).asDiagonal();
  const std::vector<ConstraintBlock> blocks{{ConstraintLaw::UnilateralFriction, 0, 3, mu}};
  const double normal = pen / wn;  // decoupled: the normal force cancels the penetration
  const Eigen::Vector2d direction = Eigen::Vector2d(3.0, -4.0).normalized();
  auto solver = tightSolver();
  {  // Sliding: the sticking force |s|/w_t exceeds μ λ_n.
    const double s = 2.0 * mu * normal * wt;
    const Eigen::Vector3d deltaFree(-pen, s * direction(0), s * direction(1));
    const Eigen::VectorXd lambda = solveOrFail(solver, W, blocks, deltaFree);
    EXPECT_NEAR(lambda(0), normal, 1e-10);
    EXPECT_NEAR(lambda(1), -mu * normal * direction(0), 1e-10);
    EXPECT_NEAR(lambda(2), -mu * normal * direction(1), 1e-10);
    const Eigen::Vector2d slide = solver.violation().tail<2>();  // keeps sliding along s, by s − w_t μ λ_n
    EXPECT_NEAR(slide(0), (s - wt * mu * normal) * direction(0), 1e-14);
    EXPECT_NEAR(slide(1), (s - wt * mu * normal) * direction(1), 1e-14);
  }
  {  // Sticking: the sticking force is inside the cone; δ_t = 0.
    const double s = 0.5 * mu * normal * wt;
    const Eigen::Vector3d deltaFree(-pen, s * direction(0), s * direction(1));
    const Eigen::VectorXd lambda = solveOrFail(solver, W, blocks, deltaFree);
    EXPECT_NEAR(lambda(1), -s * direction(0) / wt, 1e-10);
    EXPECT_NEAR(lambda(2), -s * direction(1) / wt, 1e-10);
    EXPECT_NEAR(solver.violation()(1), 0.0, 1e-14);
    EXPECT_NEAR(solver.violation()(2), 0.0, 1e-14);
  }
}

TEST(ConstraintSolver, FrictionConeAndCoulombLawOnRandomSpd) {
  const int contacts = 10, n = 3 * contacts;
  const Eigen::MatrixXd W = randomSpd(n, 5, 1e-2);  // anisotropic, coupled tangential blocks
  Eigen::VectorXd deltaFree = randomVector(n, 6, 1e-3);
  for (int c = 0; c < contacts; ++c) deltaFree.segment<2>(3 * c + 1) *= 0.2;  // some stick, some slide
  const auto blocks = uniformBlocks(contacts, ConstraintLaw::UnilateralFriction, 3, 0.5);
  auto solver = tightSolver(1e-13);
  const Eigen::VectorXd lambda = solveOrFail(solver, W, blocks, deltaFree);
  const Eigen::VectorXd delta = deltaFree + W * lambda;
  const double tol = 1e-9;  // m
  EXPECT_LT(ne::frictionConeError(blocks, lambda), 1e-9);
  EXPECT_LT(ne::complementarityError(W, blocks, delta, lambda), tol);
  int sliding = 0, sticking = 0;
  for (const ConstraintBlock& b : blocks) {
    const double ln = lambda(b.firstRow);
    const Eigen::Vector2d lt = lambda.segment<2>(b.firstRow + 1), dt = delta.segment<2>(b.firstRow + 1);
    if (ln <= 0.0) {
      EXPECT_EQ(lt.norm(), 0.0);
    } else if (dt.norm() > tol) {  // sliding: on the cone, opposite to the sliding motion
      EXPECT_NEAR(lt.norm(), b.friction * ln, 1e-9 * ln);
      EXPECT_NEAR(lt.dot(dt) / (lt.norm() * dt.norm()), -1.0, 1e-6);
      ++sliding;
    } else {
      ++sticking;
    }
  }
  EXPECT_GT(sliding, 0);
  EXPECT_GT(sticking, 0);
}

TEST(ConstraintSolver, SlidingLawDecoupled) {
  const Eigen::Vector3d w(4e-3, 2e-3, 3e-3);
  const Eigen::Matrix3d W = w.asDiagonal();
  const Eigen::Vector3d deltaFree(1e-3, -2e-3, 5e-4);  // axial, lateral, lateral
  for (const auto& [direct, mu] :
       {std::pair{false, 1.0}, {false, 0.5}, {false, 0.0}, {true, 1.0}, {true, 0.5}, {true, 0.0}}) {
    auto solver = tightSolver(1e-14, direct);
    const std::vector<ConstraintBlock> blocks{{ConstraintLaw::Sliding, 0, 3, mu}};
    const Eigen::VectorXd lambda = solveOrFail(solver, W, blocks, deltaFree);
    const double sticking = -deltaFree(0) / w(0);
    EXPECT_NEAR(lambda(0), mu * sticking, 1e-12) << "mu_n " << mu;
    EXPECT_NEAR(solver.violation()(0), (1.0 - mu) * deltaFree(0), 1e-14) << "mu_n " << mu;
    EXPECT_NEAR(solver.violation()(1), 0.0, 1e-14);
    EXPECT_NEAR(solver.violation()(2), 0.0, 1e-14);
  }
}

// The law is a fixed point, λ_a = μ_n × the sticking force, whatever the start and the tolerance.
// The authors' update (μ_n times the correction added to the current force, an under-relaxation)
// would stay at the sticking force when started there, and stop nearer to it at a looser tolerance.
TEST(ConstraintSolver, SlidingLawIgnoresTheWarmStartAndTheTolerance) {
  const Eigen::Vector3d w(4e-3, 2e-3, 3e-3);
  const Eigen::Matrix3d W = w.asDiagonal();
  const Eigen::Vector3d deltaFree(1e-3, -2e-3, 5e-4);
  const double sticking = -deltaFree(0) / w(0), mu = 0.3;
  for (const double tolerance : {1e-7, 1e-13}) {
    auto solver = tightSolver(tolerance, /*direct=*/false);
    ASSERT_TRUE(solver.prepare(W, {{ConstraintLaw::Sliding, 0, 3, mu}}).ok());
    Eigen::VectorXd lambda(3);
    lambda << sticking, -deltaFree(1) / w(1), -deltaFree(2) / w(2);  // the sticking forces
    const auto report = solver.solve(deltaFree, lambda);
    ASSERT_TRUE(report.ok()) << (report.ok() ? "" : report.error());
    // Within a tolerance's worth of violation of μ_n × sticking: (1 − μ_n) sticking is far outside.
    EXPECT_NEAR(lambda(0), mu * sticking, 2 * tolerance / w(0)) << "tolerance " << tolerance;
  }
}

TEST(ConstraintSolver, SlidingLawsCoupledLimits) {
  // Four coupled sliding points, under either axial law: sticking (μ_n = 1, or an infinite bound) is the
  // bilateral solution of all rows; sliding freely (μ_n = 0, or a zero bound) is the bilateral solution of
  // the lateral rows alone, with no axial force.
  const int points = 4, n = 3 * points;
  const Eigen::MatrixXd W = randomSpd(n, 7, 1e-2);
  const Eigen::VectorXd deltaFree = randomVector(n, 8, 1e-3);
  struct Limits {
    ConstraintLaw law;
    double stick, slide;
  };
  for (const Limits& l : {Limits{ConstraintLaw::Sliding, 1.0, 0.0},
                          Limits{ConstraintLaw::ShaftFriction, std::numeric_limits<double>::infinity(), 0.0}})
    for (bool direct : {false, true}) {
      auto solver = tightSolver(1e-14, direct);
      const Eigen::VectorXd stick = solveOrFail(solver, W, uniformBlocks(points, l.law, 3, l.stick), deltaFree);
      EXPECT_LT(relativeError(stick, W.ldlt().solve(-deltaFree)), 1e-9);

      const Eigen::VectorXd slide = solveOrFail(solver, W, uniformBlocks(points, l.law, 3, l.slide), deltaFree);
      std::vector<int> lateral;
      for (int p = 0; p < points; ++p) lateral.insert(lateral.end(), {3 * p + 1, 3 * p + 2});
      const Eigen::MatrixXd Wll = W(lateral, lateral);
      const Eigen::VectorXd expected = Wll.ldlt().solve(-deltaFree(lateral));
      for (int p = 0; p < points; ++p) EXPECT_EQ(slide(3 * p), 0.0);
      EXPECT_LT(relativeError(slide(lateral), expected), 1e-9);
      EXPECT_LT(solver.violation()(lateral).cwiseAbs().maxCoeff(), 1e-12);
    }
}

TEST(ConstraintSolver, DirectPathEqualsGaussSeidelFixedPoint) {
  // Needle base, five coupled sliding points with partial axial resistance, two observation points.
  std::vector<ConstraintBlock> blocks{{ConstraintLaw::Bilateral, 0, 6}};
  for (int p = 0; p < 5; ++p) blocks.push_back({ConstraintLaw::Sliding, 6 + 3 * p, 3, 0.2 * p + 0.1});
  blocks.push_back({ConstraintLaw::Bilateral, 21, 3});
  blocks.push_back({ConstraintLaw::Bilateral, 24, 2});
  const int n = 26;
  const Eigen::MatrixXd W = randomSpd(n, 15, 1e-2);
  const Eigen::VectorXd deltaFree = randomVector(n, 16, 1e-3);
  auto iterative = tightSolver(1e-15, false);
  auto direct = tightSolver(1e-15, true);
  const Eigen::VectorXd a = solveOrFail(iterative, W, blocks, deltaFree);
  const Eigen::VectorXd b = solveOrFail(direct, W, blocks, deltaFree);
  ASSERT_TRUE(direct.direct());
  EXPECT_LT(relativeError(b, a), 1e-9);
  // The bilateral rows eliminated (the default) or the whole system's LU: the same solution.
  ne::GaussSeidelSettings wholeLu = direct.settings();
  wholeLu.eliminateBilateral = false;
  ne::GaussSeidelSolver whole(wholeLu);
  const Eigen::VectorXd c = solveOrFail(whole, W, blocks, deltaFree);
  ASSERT_TRUE(whole.direct());
  EXPECT_LT(relativeError(c, a), 1e-9);
  EXPECT_LT(relativeError(b, c), 1e-12);
  Eigen::VectorXd again = Eigen::VectorXd::Constant(n, 123.0);  // the direct path ignores the warm start
  const auto report = direct.solve(deltaFree, again);
  ASSERT_TRUE(report.ok());
  EXPECT_EQ(report->iterations, 1);
  EXPECT_LT(relativeError(again, a), 1e-9);
}

// The shaft's friction on one point with a decoupled W: the sticking force λ* = −δ_a / w_a = −0.25 N is
// kept when within the bound, else the force is the bound against the slip, and the point slips by
// δ_a + w_a λ_a.
TEST(ConstraintSolver, ShaftFrictionDecoupled) {
  const Eigen::Vector3d w(4e-3, 2e-3, 3e-3);
  const Eigen::Matrix3d W = w.asDiagonal();
  const Eigen::Vector3d deltaFree(1e-3, -2e-3, 5e-4);  // axial, lateral, lateral
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    double bound, force, slip;
  };
  for (const bool direct : {false, true})
    for (const Case& c : {Case{inf, -0.25, 0.0}, Case{0.5, -0.25, 0.0}, Case{0.25, -0.25, 0.0},
                          Case{0.1, -0.1, 1e-3 - 4e-3 * 0.1}, Case{0.0, 0.0, 1e-3}}) {
      auto solver = tightSolver(1e-14, direct);
      const std::vector<ConstraintBlock> blocks{{ConstraintLaw::ShaftFriction, 0, 3, c.bound}};
      const Eigen::VectorXd lambda = solveOrFail(solver, W, blocks, deltaFree);
      EXPECT_NEAR(lambda(0), c.force, 1e-12) << "bound " << c.bound << (direct ? " direct" : " sweeps");
      EXPECT_NEAR(solver.violation()(0), c.slip, 1e-14) << "bound " << c.bound;
      EXPECT_NEAR(lambda(1), 1.0, 1e-12);  // the lateral rows stick: −δ / w
      EXPECT_NEAR(lambda(2), -5e-4 / 3e-3, 1e-12);
      EXPECT_NEAR(solver.violation()(1), 0.0, 1e-14);
      EXPECT_NEAR(solver.violation()(2), 0.0, 1e-14);
    }
}

// Newton steps' hysteresis (GaussSeidelSolver::setFrictionHysteresis): on the decoupled point above (sticking
// force −0.25 N, w_a = 4 mm/N, free slip 1 mm), the warm start's stick or slide state is kept unless it is
// wrong by more than the hysteresis: a sticking force over the bound by more than 0.01 N, a slip against the
// sliding force of more than the slip tolerance. Each case's force and slip are the law's closed form.
TEST(ConstraintSolver, ShaftFrictionHysteresisKeepsAStateWithinItsTolerances) {
  const Eigen::Vector3d w(4e-3, 2e-3, 3e-3);
  const Eigen::Matrix3d W = w.asDiagonal();
  const Eigen::Vector3d deltaFree(1e-3, -2e-3, 5e-4);
  struct Case {
    double bound, slipTolerance, start, force;  // start: the warm start's axial force
  };
  for (const Case& c : {
           Case{0.249, 1e-6, -0.2, -0.25},     // sticks, 0.001 N over its bound: kept
           Case{0.249, 1e-6, -0.249, -0.249},  // slides at it, slip +4 µm with the force (the exact law too)
           Case{0.2, 1e-6, -0.1, -0.2},        // 0.05 N over: slides
           Case{0.251, 1e-5, -0.251, -0.251},  // slides, slip 4 µm against the force, under 10 µm: kept
           Case{0.251, 1e-6, -0.251, -0.25},   // the same over 1 µm: sticks
       }) {
    auto solver = tightSolver(1e-14, true);
    solver.setFrictionHysteresis(0.01, c.slipTolerance);
    ASSERT_TRUE(solver.prepare(W, {{ConstraintLaw::ShaftFriction, 0, 3, c.bound}}).ok());
    Eigen::VectorXd lambda(3);
    lambda << c.start, 0.0, 0.0;
    const auto report = solver.solve(deltaFree, lambda);
    ASSERT_TRUE(report.ok()) << report.error();
    EXPECT_TRUE(report->converged);
    EXPECT_NEAR(lambda(0), c.force, 1e-12) << "bound " << c.bound << " start " << c.start;
    EXPECT_NEAR(solver.violation()(0), 1e-3 + 4e-3 * c.force, 1e-14);  // δ_a = δ_free + w_a λ_a
    EXPECT_NEAR(lambda(1), 1.0, 1e-12);
    // The next solve (the next Newton iteration, a re-solve of the inverse loop), warm-started from this one,
    // keeps the state: a stick kept past its bound is not read back as a slide.
    const Eigen::VectorXd first = lambda;
    ASSERT_TRUE(solver.solve(deltaFree, lambda).ok());
    EXPECT_NEAR(lambda(0), first(0), 1e-12) << "bound " << c.bound << " start " << c.start << ", second solve";
  }
  // Without it, the exact law whatever the start.
  auto exact = tightSolver(1e-14, true);
  ASSERT_TRUE(exact.prepare(W, {{ConstraintLaw::ShaftFriction, 0, 3, 0.249}}).ok());
  Eigen::VectorXd lambda(3);
  lambda << -0.2, 0.0, 0.0;
  ASSERT_TRUE(exact.solve(deltaFree, lambda).ok());
  EXPECT_NEAR(lambda(0), -0.249, 1e-12);
}

// The law is a fixed point whatever the start: from the sticking forces, a bound under them slides.
TEST(ConstraintSolver, ShaftFrictionIgnoresTheWarmStart) {
  const Eigen::Vector3d w(4e-3, 2e-3, 3e-3);
  const Eigen::Matrix3d W = w.asDiagonal();
  const Eigen::Vector3d deltaFree(1e-3, -2e-3, 5e-4);
  for (const bool direct : {false, true})
    for (const double start : {-0.25, 0.1, 7.0}) {
      auto solver = tightSolver(1e-13, direct);
      ASSERT_TRUE(solver.prepare(W, {{ConstraintLaw::ShaftFriction, 0, 3, 0.1}}).ok());
      Eigen::VectorXd lambda(3);
      lambda << start, 1.0, 0.0;
      const auto report = solver.solve(deltaFree, lambda);
      ASSERT_TRUE(report.ok()) << (report.ok() ? "" : report.error());
      EXPECT_NEAR(lambda(0), -0.1, 1e-11) << "start " << start;
    }
}

// Coulomb's conditions on each axial row, checked from δ and λ alone: |λ_a| ≤ b; inside the bound no
// slip; at it, the force against the slip. Returns how many points stick and slide.
std::pair<int, int> expectFrictionLaw(const std::vector<ConstraintBlock>& blocks, const Eigen::VectorXd& delta,
                                      const Eigen::VectorXd& lambda) {
  int sticking = 0, sliding = 0;
  for (const ConstraintBlock& b : blocks) {
    if (b.law != ConstraintLaw::ShaftFriction) continue;
    const double l = lambda(b.firstRow), d = delta(b.firstRow);
    EXPECT_LE(std::abs(l), b.friction * (1 + 1e-9));
    if (std::abs(l) < b.friction * (1 - 1e-9)) {
      EXPECT_LT(std::abs(d), 1e-11) << "row " << b.firstRow;
      ++sticking;
    } else {
      EXPECT_LE(l * d, 1e-15) << "row " << b.firstRow;
      if (std::abs(d) > 1e-11) ++sliding;
    }
    EXPECT_LT(delta.segment<2>(b.firstRow + 1).cwiseAbs().maxCoeff(), 1e-11);
  }
  return {sticking, sliding};
}

TEST(ConstraintSolver, ShaftFrictionDirectPathEqualsGaussSeidel) {
  // Needle base, five coupled sliding points with different bounds, two observation points.
  std::vector<ConstraintBlock> blocks{{ConstraintLaw::Bilateral, 0, 6}};
  for (int p = 0; p < 5; ++p) blocks.push_back({ConstraintLaw::ShaftFriction, 6 + 3 * p, 3, 0.02 * p + 0.01});
  blocks.push_back({ConstraintLaw::Bilateral, 21, 3});
  blocks.push_back({ConstraintLaw::Bilateral, 24, 2});
  const int n = 26;
  const Eigen::MatrixXd W = randomSpd(n, 15, 1e-2);
  const Eigen::VectorXd deltaFree = randomVector(n, 16, 1e-3);
  auto iterative = tightSolver(1e-15, false);
  auto direct = tightSolver(1e-15, true);
  const Eigen::VectorXd a = solveOrFail(iterative, W, blocks, deltaFree);
  const Eigen::VectorXd b = solveOrFail(direct, W, blocks, deltaFree);
  ASSERT_TRUE(direct.direct());
  EXPECT_LT(relativeError(b, a), 1e-9);
  const auto [sticking, sliding] = expectFrictionLaw(blocks, direct.violation(), b);
  EXPECT_GT(sticking, 0);  // both cases occur
  EXPECT_GT(sliding, 0);
  // The bilateral rows eliminated (the default) or the active set on the whole W: the same solution.
  ne::GaussSeidelSettings wholeW = direct.settings();
  wholeW.eliminateBilateral = false;
  ne::GaussSeidelSolver whole(wholeW);
  const Eigen::VectorXd c = solveOrFail(whole, W, blocks, deltaFree);
  ASSERT_TRUE(whole.direct());
  EXPECT_LT(relativeError(c, a), 1e-9);
  EXPECT_LT(relativeError(b, c), 1e-12);
  Eigen::VectorXd again = Eigen::VectorXd::Constant(n, 123.0);  // a wild warm start: the same answer
  const auto report = direct.solve(deltaFree, again);
  ASSERT_TRUE(report.ok());
  EXPECT_EQ(report->iterations, 1);
  EXPECT_LT(relativeError(again, a), 1e-9);
}

TEST(ConstraintSolver, ResolveWithSamePreparedW) {
  // Needle base (bilateral 6), three sliding points, two frictionless contacts, an observation point.
  const std::vector<ConstraintBlock> blocks{
      {ConstraintLaw::Bilateral, 0, 6},    {ConstraintLaw::Sliding, 6, 3, 0.1},
      {ConstraintLaw::Sliding, 9, 3, 0.6}, {ConstraintLaw::Sliding, 12, 3, 0.3},
      {ConstraintLaw::Unilateral, 15, 1},  {ConstraintLaw::Unilateral, 16, 1},
      {ConstraintLaw::Bilateral, 17, 3}};
  const int n = 20;
  const Eigen::MatrixXd W = randomSpd(n, 9, 1e-2);
  const Eigen::VectorXd first = randomVector(n, 10, 1e-3);
  const Eigen::VectorXd second = first + randomVector(n, 11, 1e-4);
  auto reused = tightSolver();
  ASSERT_TRUE(reused.prepare(W, blocks).ok());
  Eigen::VectorXd lambda;
  ASSERT_TRUE(reused.solve(first, lambda).ok());
  const auto report = reused.solve(second, lambda);  // warm-started from the first solution
  ASSERT_TRUE(report.ok());
  auto fresh = tightSolver();
  const Eigen::VectorXd reference = solveOrFail(fresh, W, blocks, second);
  EXPECT_LT(relativeError(lambda, reference), 1e-9);
  EXPECT_LT((reused.violation() - fresh.violation()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ConstraintSolver, RegularisesSingularDiagonalBlock) {
  // Two rows of one block observe the same direction of the same point: W_bb has rank 1.
  Eigen::Matrix2d W;
  W << 1e-2, 1e-2, 1e-2, 1e-2;
  ne::GaussSeidelSolver solver;
  ASSERT_TRUE(solver.prepare(W, {{ConstraintLaw::Bilateral, 0, 2}}).ok());
  ASSERT_EQ(solver.regularisedBlocks(), std::vector<int>{0});
  Eigen::VectorXd lambda;
  ASSERT_TRUE(solver.solve(Eigen::Vector2d(-1e-3, -1e-3), lambda).ok());
  EXPECT_NEAR(lambda.sum(), 0.1, 1e-6);  // the two rows share the force that cancels 1 mm
  EXPECT_LT(solver.violation().cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ConstraintSolver, GlobalRegularisationSoftensInconsistentSet) {
  // Two bilateral constraints on the same point ask for different positions: no exact solution.
  const double w = 1e-2, r = 1e-3;
  Eigen::Matrix2d W;
  W << w, w, w, w;
  const Eigen::Vector2d deltaFree(-1e-3, -2e-3);
  const std::vector<ConstraintBlock> blocks{{ConstraintLaw::Bilateral, 0, 1},
                                            {ConstraintLaw::Bilateral, 1, 1}};
  ne::GaussSeidelSettings settings;
  settings.maxIterations = 200;
  ne::GaussSeidelSolver hard(settings);
  ASSERT_TRUE(hard.prepare(W, blocks).ok());
  EXPECT_FALSE(hard.direct());  // singular: the direct path is refused, Gauss-Seidel reports the failure
  Eigen::VectorXd lambda;
  const auto failed = hard.solve(deltaFree, lambda);
  ASSERT_FALSE(failed.ok());
  EXPECT_NE(failed.error().find("did not converge"), std::string::npos) << failed.error();

  settings.regularisation = r;
  settings.maxIterations = 100000;
  ne::GaussSeidelSolver soft(settings);
  const Eigen::VectorXd softLambda = solveOrFail(soft, W, blocks, deltaFree);
  const Eigen::Matrix2d Wr = W + r * Eigen::Matrix2d::Identity();
  EXPECT_LT(relativeError(softLambda, Wr.ldlt().solve(-deltaFree)), 1e-6);
}

TEST(ConstraintSolver, RejectsBadInput) {
  ne::GaussSeidelSolver solver;
  const Eigen::MatrixXd W = randomSpd(6, 12);
  const auto expectError = [&](const Eigen::MatrixXd& m, const std::vector<ConstraintBlock>& blocks,
                               const std::string& words) {
    const ne::Status s = solver.prepare(m, blocks);
    ASSERT_FALSE(s.ok()) << words;
    EXPECT_NE(s.error().find(words), std::string::npos) << s.error();
    EXPECT_FALSE(solver.prepared());
  };
  const auto two3 = uniformBlocks(2, ConstraintLaw::Bilateral, 3);
  expectError(Eigen::MatrixXd::Identity(6, 5), two3, "square");
  Eigen::MatrixXd nan = W;
  nan(2, 4) = std::nan("");
  expectError(nan, two3, "W(2, 4) is not finite");
  Eigen::MatrixXd asym = W;
  asym(0, 5) += 1e-3;
  expectError(asym, two3, "not symmetric");
  Eigen::MatrixXd negative = W;
  negative(3, 3) = -1.0;
  expectError(negative, two3, "W(3, 3) is negative");
  expectError(W, {{ConstraintLaw::Bilateral, 0, 4}, {ConstraintLaw::Bilateral, 3, 3}}, "overlap at row 3");
  expectError(W, {{ConstraintLaw::Bilateral, 0, 3}, {ConstraintLaw::Bilateral, 4, 2}},
              "row 3 of W belongs to no");
  expectError(W, {{ConstraintLaw::Bilateral, 0, 3}, {ConstraintLaw::Bilateral, 3, 4}}, "outside the 6 rows");
  expectError(W, {{ConstraintLaw::UnilateralFriction, 0, 3, -0.1}, {ConstraintLaw::Bilateral, 3, 3}},
              "mu_s = -0.1");
  expectError(W, {{ConstraintLaw::Sliding, 0, 3, 1.5}, {ConstraintLaw::Bilateral, 3, 3}}, "outside [0, 1]");
  expectError(W, {{ConstraintLaw::ShaftFriction, 0, 3, -0.5}, {ConstraintLaw::Bilateral, 3, 3}}, "bound -0.5 N is negative");
  expectError(W, {{ConstraintLaw::ShaftFriction, 0, 3, std::nan("")}, {ConstraintLaw::Bilateral, 3, 3}}, "not finite");
  expectError(W, {{ConstraintLaw::Unilateral, 0, 3}, {ConstraintLaw::Bilateral, 3, 3}}, "cannot have 3 rows");

  Eigen::VectorXd lambda;
  const auto early = solver.solve(Eigen::VectorXd::Zero(6), lambda);
  ASSERT_FALSE(early.ok());
  EXPECT_NE(early.error().find("before a successful prepare"), std::string::npos);
  ASSERT_TRUE(solver.prepare(W, two3).ok());
  const auto wrongSize = solver.solve(Eigen::VectorXd::Zero(5), lambda);
  ASSERT_FALSE(wrongSize.ok());
  EXPECT_NE(wrongSize.error().find("delta_free has 5 rows, W has 6"), std::string::npos);
  Eigen::VectorXd badDelta = Eigen::VectorXd::Zero(6);
  badDelta(1) = std::nan("");
  const auto nanDelta = solver.solve(badDelta, lambda);
  ASSERT_FALSE(nanDelta.ok());
  EXPECT_NE(nanDelta.error().find("delta_free(1) is not finite"), std::string::npos);
}

TEST(ConstraintSolver, ReportsNonConvergence) {
  ne::GaussSeidelSettings settings;
  settings.maxIterations = 2;
  settings.directLinear = false;  // bilateral only would be solved directly
  ne::GaussSeidelSolver solver(settings);
  const int n = 12;
  ASSERT_TRUE(solver.prepare(randomSpd(n, 13), uniformBlocks(4, ConstraintLaw::Bilateral, 3)).ok());
  Eigen::VectorXd lambda;
  const auto report = solver.solve(randomVector(n, 14), lambda);
  ASSERT_FALSE(report.ok());
  EXPECT_NE(report.error().find("did not converge in 2 iterations"), std::string::npos) << report.error();
}

// Bilateral rows next to contacts (the needle's base and the markers while the tip presses on the
// foam): they are eliminated exactly and Gauss-Seidel iterates on the contacts alone.
TEST(ConstraintSolver, BilateralRowsEliminatedAroundAContactClosedForm) {
  // Row 0 bilateral, row 1 unilateral, W = [2 1; 1 2]. Pressed: W λ = −δ_free gives λ = (−1, 1).
  // Pulled: the contact opens, λ = (−δ_0 / W_00, 0) = (−0.5, 0), and δ_1 = 1 − 0.5 = 0.5.
  Eigen::MatrixXd W(2, 2);
  W << 2, 1, 1, 2;
  const std::vector<ConstraintBlock> blocks{{ConstraintLaw::Bilateral, 0, 1, 0.0}, {ConstraintLaw::Unilateral, 1, 1, 0.0}};
  auto solver = tightSolver();
  Eigen::VectorXd lambda = solveOrFail(solver, W, blocks, Eigen::Vector2d(1, -1));
  EXPECT_TRUE(solver.eliminatesBilateral());
  EXPECT_NEAR(lambda(0), -1.0, 1e-13);
  EXPECT_NEAR(lambda(1), 1.0, 1e-13);
  lambda = solveOrFail(solver, W, blocks, Eigen::Vector2d(1, 1));
  EXPECT_NEAR(lambda(0), -0.5, 1e-13);
  EXPECT_EQ(lambda(1), 0.0);
  EXPECT_NEAR(solver.violation()(1), 0.5, 1e-13);
}

TEST(ConstraintSolver, BilateralRowsEliminatedAroundContactsOnRandomSpd) {
  // A 6-row base, ten 3-row markers and two friction contacts, the contacts amid the bilateral rows.
  std::vector<ConstraintBlock> blocks{{ConstraintLaw::Bilateral, 0, 6, 0.0}};
  int row = 6;
  for (int k = 0; k < 12; ++k) {
    const bool contact = k == 3 || k == 8;
    blocks.push_back({contact ? ConstraintLaw::UnilateralFriction : ConstraintLaw::Bilateral, row, 3, contact ? 0.3 : 0.0});
    row += 3;
  }
  const int n = row;
  // Strong coupling between every row (as a stiff needle gives): plain Gauss-Seidel is slow on it.
  Eigen::MatrixXd W = randomSpd(n, 11, 1e-2);
  const Eigen::VectorXd common = randomVector(n, 12);
  W += 0.5e-2 * common * common.transpose();
  const Eigen::VectorXd deltaFree = randomVector(n, 13, 1e-3);
  auto eliminating = tightSolver(1e-13);
  const Eigen::VectorXd lambda = solveOrFail(eliminating, W, blocks, deltaFree);
  ASSERT_TRUE(eliminating.eliminatesBilateral());
  const Eigen::VectorXd delta = deltaFree + W * lambda;
  for (const ConstraintBlock& b : blocks) {
    if (b.law == ConstraintLaw::Bilateral) {
      EXPECT_LT(delta.segment(b.firstRow, b.rows).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
  EXPECT_LT(ne::frictionConeError(blocks, lambda), 1e-12);
  EXPECT_LT(ne::complementarityError(W, blocks, delta, lambda), 1e-12);
  // The same fixed point as sweeping over everything, which takes many more sweeps to reach it.
  ne::GaussSeidelSettings plainSettings = eliminating.settings();
  plainSettings.eliminateBilateral = false;
  ne::GaussSeidelSolver plain(plainSettings);
  ASSERT_TRUE(plain.prepare(W, blocks).ok());
  EXPECT_FALSE(plain.eliminatesBilateral());
  Eigen::VectorXd plainLambda;
  const auto plainReport = plain.solve(deltaFree, plainLambda);
  ASSERT_TRUE(plainReport.ok()) << plainReport.error();
  EXPECT_LT(relativeError(lambda, plainLambda), 1e-8);
  Eigen::VectorXd again;
  const auto report = eliminating.solve(deltaFree, again);
  ASSERT_TRUE(report.ok());
  EXPECT_LE(report->iterations, 3);  // the verifying sweeps only
  EXPECT_GT(plainReport->iterations, 10 * report->iterations);
}
