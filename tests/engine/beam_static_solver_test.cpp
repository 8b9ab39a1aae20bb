// The needle model against outside solutions, through the static solver: Timoshenko's cantilever
// (with its shear term), the elastica of Bisshopp & Drucker (1945), and the circular arc of an end moment.
#include "needlesteer/engine/beam_static_solver.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

namespace ne = needlesteer::engine;

namespace {

ne::VecX tipLoad(const ne::CorotationalBeamModel& m, const ne::Vec3& force, const ne::Vec3& moment) {
  ne::VecX f = ne::VecX::Zero(m.dofCount());
  f.segment<3>(m.dofCount() - 6) = force;
  f.segment<3>(m.dofCount() - 3) = moment;
  return f;
}

// A slender solid rod, L/D = 25: shear and stretch change the elastica by < 0.1 %.
ne::NeedleProperties slenderRod(int beams) {
  ne::NeedleProperties p;
  p.length = 1.0;
  p.outerDiameter = 0.04;
  p.innerDiameter = 0.0;
  p.beamCount = beams;
  return p;
}

// Cantilever tip deflection under a small tip load, from the FE model and from Timoshenko theory.
void expectTimoshenkoCantilever(const ne::NeedleProperties& p, bool shearMatters) {
  auto m = ne::CorotationalBeamModel::create(p, ne::Vec3::Zero(), ne::Quat::Identity());
  ASSERT_TRUE(m.ok()) << m.error();
  const double ei = p.youngModulus * p.secondMoment();
  const double force = 1e-3 * ei / (p.length * p.length);  // PL²/EI = 1e-3: geometrically linear
  const ne::BeamStaticSolver solver(ne::BeamStaticOptions{.loadSteps = 1});
  auto report = solver.solve(*m, tipLoad(*m, ne::Vec3(0.0, 0.0, -force), ne::Vec3::Zero()));
  ASSERT_TRUE(report.ok()) << report.error();
  const double l3 = p.length * p.length * p.length;
  const double bending = force * l3 / (3.0 * ei);
  const double shear = force * p.length / (p.shearModulus() * p.shearArea());
  const double deflection = -m->tipPosition().z();
  EXPECT_NEAR(deflection, bending + shear, 5e-3 * (bending + shear));
  std::printf("tip deflection %.6e m, Timoshenko %.6e m (shear part %.1f %%), error %.2e\n", deflection,
              bending + shear, 100.0 * shear / (bending + shear), deflection / (bending + shear) - 1.0);
  EXPECT_LT(std::abs(m->tipPosition().y()), 1e-12 * deflection);
  if (shearMatters) {
    EXPECT_GT(std::abs(deflection - bending) / deflection, 0.03);  // shear is real
  }
}

}  // namespace

TEST(BeamSmallDeflection, DefaultNeedleMatchesTimoshenkoCantilever) {
  expectTimoshenkoCantilever(ne::NeedleProperties{}, false);
}

TEST(BeamSmallDeflection, StubbyTubeNeedsTheShearTerm) {
  ne::NeedleProperties p;
  p.length = 0.010;
  p.outerDiameter = 8e-3;
  p.innerDiameter = 5e-3;
  p.beamCount = 4;
  expectTimoshenkoCantilever(p, true);
}

// Bisshopp & Drucker (1945), cantilever under a vertical tip dead load, α = PL²/EI.
struct ElasticaPoint {
  double alpha;
  double vertical;    // δv / L
  double horizontal;  // δh / L = 1 − x_tip / L
};
constexpr std::array<ElasticaPoint, 4> kBisshoppDrucker{{
    {1.0, 0.30172, 0.05643},
    {2.0, 0.49346, 0.16064},
    {5.0, 0.71379, 0.38763},
    {10.0, 0.81061, 0.55500},
}};

// Independent check of the table: θ'' = −α cos θ, θ(0) = 0, θ'(1) = 0, shot on θ'(0), RK4.
ElasticaPoint shootElastica(double alpha) {
  constexpr int steps = 2000;
  const auto integrate = [alpha](double curvature0) {
    Eigen::Vector4d y(0.0, curvature0, 0.0, 0.0);  // θ, θ', x, z
    const auto rhs = [alpha](const Eigen::Vector4d& s) {
      return Eigen::Vector4d(s(1), -alpha * std::cos(s(0)), std::cos(s(0)), std::sin(s(0)));
    };
    const double h = 1.0 / steps;
    for (int i = 0; i < steps; ++i) {
      const Eigen::Vector4d k1 = rhs(y);
      const Eigen::Vector4d k2 = rhs(y + 0.5 * h * k1);
      const Eigen::Vector4d k3 = rhs(y + 0.5 * h * k2);
      const Eigen::Vector4d k4 = rhs(y + h * k3);
      y += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    return y;
  };
  double lo = 0.0;  // θ'(1) < 0
  double hi = alpha;  // θ'(1) > 0
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (integrate(mid)(1) < 0.0 ? lo : hi) = mid;
  }
  const Eigen::Vector4d y = integrate(0.5 * (lo + hi));
  return {alpha, y(3), 1.0 - y(2)};
}

TEST(BeamElastica, PublishedTableMatchesTheShootingSolution) {
  for (const ElasticaPoint& ref : kBisshoppDrucker) {
    const ElasticaPoint shot = shootElastica(ref.alpha);
    EXPECT_NEAR(shot.vertical, ref.vertical, 1e-5) << "alpha " << ref.alpha;
    EXPECT_NEAR(shot.horizontal, ref.horizontal, 1e-5) << "alpha " << ref.alpha;
  }
}

TEST(BeamElastica, TipDeadLoadMatchesBisshoppDrucker) {
  for (const ElasticaPoint& ref : kBisshoppDrucker) {
    const ne::NeedleProperties p = slenderRod(32);
    auto m = ne::CorotationalBeamModel::create(p, ne::Vec3::Zero(), ne::Quat::Identity());
    ASSERT_TRUE(m.ok()) << m.error();
    const double force = ref.alpha * p.youngModulus * p.secondMoment() / (p.length * p.length);
    const ne::BeamStaticSolver solver(ne::BeamStaticOptions{.loadSteps = 2});
    auto report = solver.solve(*m, tipLoad(*m, ne::Vec3(0.0, force, 0.0), ne::Vec3::Zero()));
    ASSERT_TRUE(report.ok()) << report.error();
    const double vertical = m->tipPosition().y() / p.length;
    const double horizontal = 1.0 - m->tipPosition().x() / p.length;
    EXPECT_NEAR(vertical, ref.vertical, 0.01 * ref.vertical) << "alpha " << ref.alpha;
    EXPECT_NEAR(horizontal, ref.horizontal, 0.01 * ref.horizontal) << "alpha " << ref.alpha;
    EXPECT_LT(report->relativeResidual, 1e-9);
    RecordProperty("alpha_" + std::to_string(static_cast<int>(ref.alpha)) + "_iterations", report->iterations);
    std::printf("alpha %g: %d steps, %d iterations (max %d per step), residual %.2e, dv %.5f dh %.5f\n",
                ref.alpha, report->loadSteps, report->iterations, report->maxIterationsPerStep,
                report->relativeResidual, vertical, horizontal);
  }
}

TEST(BeamEndMoment, RollsTheCantileverIntoACircularArc) {
  for (double theta : {std::numbers::pi / 2.0, std::numbers::pi, 2.0 * std::numbers::pi}) {
    const ne::NeedleProperties p = slenderRod(40);
    auto m = ne::CorotationalBeamModel::create(p, ne::Vec3::Zero(), ne::Quat::Identity());
    ASSERT_TRUE(m.ok()) << m.error();
    const double moment = theta * p.youngModulus * p.secondMoment() / p.length;  // θ = ML/EI
    const ne::BeamStaticSolver solver(ne::BeamStaticOptions{.loadSteps = 2});
    auto report = solver.solve(*m, tipLoad(*m, ne::Vec3::Zero(), ne::Vec3(0.0, 0.0, moment)));
    ASSERT_TRUE(report.ok()) << report.error();
    const double u = 1.0 - m->tipPosition().x() / p.length;
    const double w = m->tipPosition().y() / p.length;
    const double uRef = 1.0 - std::sin(theta) / theta;
    const double wRef = (1.0 - std::cos(theta)) / theta;
    EXPECT_NEAR(u, uRef, 0.01 * uRef) << "theta " << theta;
    EXPECT_NEAR(w, wRef, std::max(0.01 * wRef, 1e-6)) << "theta " << theta;
    const double tipAngle = std::atan2(m->tipDirection().y(), m->tipDirection().x());
    EXPECT_NEAR(std::remainder(tipAngle - theta, 2.0 * std::numbers::pi), 0.0, 1e-6);
    std::printf("theta %g: %d steps, %d iterations (max %d per step), residual %.2e, u %.5f w %.5f\n", theta,
                report->loadSteps, report->iterations, report->maxIterationsPerStep, report->relativeResidual, u, w);
  }
}

TEST(BeamInput, SolverRejectsAWrongLoadSize) {
  auto m = ne::CorotationalBeamModel::create(ne::NeedleProperties{}, ne::Vec3::Zero(), ne::Quat::Identity());
  ASSERT_TRUE(m.ok());
  auto report = ne::BeamStaticSolver().solve(*m, ne::VecX::Zero(5));
  EXPECT_FALSE(report.ok());
}
