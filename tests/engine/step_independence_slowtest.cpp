// The forward mechanics with converged steps (issue 17): the same robot motion in N, 2N and 4N steps gives
// the same foam and the same forces, and the shaft's friction is the closed form of its law.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "needlesteer/engine/paper_scene.hpp"
#include "needlesteer/engine/scene.hpp"

namespace ne = needlesteer::engine;

namespace {

struct Outcome {
  double tissueAxial = 0;  // mean axial displacement of the two nodes next to the shaft at x = 10 mm [m]
  double baseForce = 0;    // the robot base's axial force [N]
  int iterations = 0;
  int activePoints = 0;    // coupling points the tip has passed by the activation length (they carry rows)
};

ne::SceneDescription paperScene(double mu, double youngModulus = 1300.0, bool fullTangents = false) {
  auto d = ne::paperSceneDescription();
  d.insertion.axialResistance = mu;
  d.materials.assign(1, ne::ElasticMaterial{youngModulus, 0.45});
  d.markers.clear();
  d.insertion.axialLaw = ne::InsertionParameters::AxialLaw::coulomb;
  d.newton.maxIterations = 60;
  if (fullTangents) {
    d.tissueTangent = ne::TissueTangent::full;
    d.needleTangent = ne::BeamTangent::full;
  }
  return d;
}

// Pushes the needle `stroke` along its axis in `steps` equal steps.
Outcome push(const ne::SceneDescription& d, int steps, double stroke) {
  auto s = ne::Scene::create(d);
  EXPECT_TRUE(s.ok()) << s.error();
  Outcome o;
  if (!s.ok()) return o;
  std::vector<int> near;
  const auto& rest = d.mesh.nodes;
  for (int n = 0; n < int(rest.size()); ++n)
    if (std::abs(rest[size_t(n)].x() - 0.010) < 1e-6 && std::abs(rest[size_t(n)].y() - 0.030) < 1e-6 &&
        std::abs(rest[size_t(n)].z() - 0.005) < 2e-3)
      near.push_back(n);
  EXPECT_EQ(near.size(), 2u);  // z = 3.3 and 6.7 mm, either side of the shaft
  ne::Pose p = s->robotPose();
  const double start = p.position.x();
  for (int i = 1; i <= steps; ++i) {
    p.position.x() = start + stroke * i / steps;
    s->setRobotPose(p);
    auto r = s->step();
    EXPECT_TRUE(r.ok()) << "step " << i << ": " << r.error();
    if (!r.ok()) return o;
    EXPECT_TRUE(r->converged);
    o.iterations += r->iterations;
  }
  for (int n : near) o.tissueAxial += (s->tissue().positions()(0, n) - rest[size_t(n)].x()) / double(near.size());
  o.baseForce = s->lambda()(s->baseRow());
  const ne::Vec3 tip = s->needle().tipPosition();
  const auto& points = s->insertion().couplingPoints();
  for (size_t i = 0; i < points.size(); ++i)
    if (i == 0 || tip.x() - points[i].position(s->tissue().positions()).x() >= d.insertion.activationLength)
      ++o.activePoints;
  return o;
}

// 40 mm into the paper's foam in 80, 160 and 320 steps (0.5, 0.25, 0.125 mm): with the one-step scheme and
// the paper's law the nodes next to the shaft moved 2.10, 1.08 and 0.59 mm at mu_n = 0.5 (issue 17).
// mu_n = 0.9 (b = 0.18 N a point: the foam is dragged along by centimetres) needs the full tangents: with R K0 Rᵀ
// its Newton steps stall (0.95 a step) just after the puncture.
TEST(StepIndependence, PaperSceneFoamAndForcesDoNotDependOnTheStep) {
  for (const double mu : {0.1, 0.5, 0.9}) {
    const auto d = paperScene(mu, 1300.0, mu > 0.6);
    const Outcome a = push(d, 80, 0.040), b = push(d, 160, 0.040), c = push(d, 320, 0.040);
    std::printf("mu_n %.1f: tissue %.4f %.4f %.4f mm, base %.5f %.5f %.5f N, iterations %d %d %d\n", mu,
                a.tissueAxial * 1e3, b.tissueAxial * 1e3, c.tissueAxial * 1e3, a.baseForce, b.baseForce, c.baseForce,
                a.iterations, b.iterations, c.iterations);
    ASSERT_GT(std::abs(c.tissueAxial), 0.5e-3) << "the shaft drags the foam";
    for (const Outcome* o : {&a, &b}) {
      EXPECT_NEAR(o->tissueAxial, c.tissueAxial, 0.02 * std::abs(c.tissueAxial)) << "mu_n " << mu;
      EXPECT_NEAR(o->baseForce, c.baseForce, 0.02 * std::abs(c.baseForce)) << "mu_n " << mu;
    }
  }
}

// A straight needle pushed through a block stiff enough that no coupling point can hold (every sticking
// force is over its bound): each active point slides at f d_n, so the robot pushes with n f d_n, with f from
// μ_n by the documented map f = μ_n / (1 − μ_n) p_f / d_n.
TEST(StepIndependence, StraightNeedleAxialForceIsTheFrictionLaw) {
  for (const double mu : {0.1, 0.3}) {
    const auto d = paperScene(mu, 130e3);
    const Outcome o = push(d, 100, 0.030);
    const double f = mu / (1 - mu) * d.insertion.punctureForce / d.insertion.spacing;
    const double expected = o.activePoints * f * d.insertion.spacing;
    std::printf("mu_n %.1f: %d active points, base force %.6f N, closed form %.6f N\n", mu, o.activePoints,
                o.baseForce, expected);
    ASSERT_GE(o.activePoints, 4);
    EXPECT_NEAR(o.baseForce, expected, 0.02 * expected) << "mu_n " << mu;
  }
}

}  // namespace

namespace {

struct TipContact {
  double normal = 0, tangential = 0;  // the tip contact's λ: normal, and the norm of the two friction rows [N]
  double slide = 0;                   // the tip's motion along the face, y [m] (with the face's own, when it sticks)
  bool punctured = false;
};

// The needle tilted by `tilt` in the x–y plane, its tip 0.5 mm from the entry face x = 0, pushed `stroke`
// along its own axis in `steps` Newton steps; p_f high enough that it never punctures.
TipContact pressTilted(double tilt, double muS, int steps, double stroke) {
  auto d = ne::paperSceneDescription();
  d.markers.clear();
  d.insertion.surfaceFriction = muS;
  d.insertion.punctureForce = 10.0;
  d.newton.maxIterations = 60;
  const ne::Vec3 axis(std::cos(tilt), std::sin(tilt), 0.0);
  const ne::Vec3 tip(-0.5e-3, 0.030, 0.005);
  d.needleBase.position = tip - d.needle.length * axis;
  d.needleBase.orientation = ne::Quat::FromTwoVectors(ne::Vec3::UnitX(), axis);
  auto s = ne::Scene::create(d);
  EXPECT_TRUE(s.ok()) << s.error();
  TipContact out;
  if (!s.ok()) return out;
  ne::Pose p = s->robotPose();
  const ne::Vec3 start = p.position;
  for (int i = 1; i <= steps; ++i) {
    p.position = start + stroke * i / steps * axis;
    s->setRobotPose(p);
    auto r = s->step();
    EXPECT_TRUE(r.ok()) << "step " << i << ": " << r.error();
    if (!r.ok()) return out;
  }
  for (const auto& b : s->rows().blocks()) {
    if (b.law != ne::ConstraintLaw::UnilateralFriction) continue;
    out.normal = s->lambda()(b.firstRow);
    out.tangential = s->lambda().segment<2>(b.firstRow + 1).norm();
  }
  out.slide = s->needle().tipPosition().y() - tip.y();
  out.punctured = s->insertion().punctured();
  return out;
}

}  // namespace

// The tip's surface friction μ_s before the puncture (Coulomb on the cone ‖λ_t‖ ≤ μ_s λ_n): a needle tilted
// by 30° slides on the face with ‖λ_t‖ = μ_s λ_n at μ_s 0.1 and 0.2, and sticks inside the cone at 0.8 (the
// face dimples under the tip, so the angle it meets is about 19°, |t|/n = 0.35: μ_s = 0.3 is at the edge and
// left out). The same push in 20, 40 and 80 steps gives the same contact force and the same tip motion.
TEST(StepIndependence, TiltedTipSlidesOnTheFaceAtTheCoulombBound) {
  constexpr double kTilt = 30.0 * 3.14159265358979323846 / 180.0;
  for (const double muS : {0.1, 0.2, 0.8}) {
    const TipContact a = pressTilted(kTilt, muS, 20, 4e-3), b = pressTilted(kTilt, muS, 40, 4e-3),
                     c = pressTilted(kTilt, muS, 80, 4e-3);
    std::printf("mu_s %.1f: normal %.5f %.5f %.5f N, |t|/n %.5f %.5f %.5f, slide %.4f %.4f %.4f mm\n", muS, a.normal,
                b.normal, c.normal, a.tangential / a.normal, b.tangential / b.normal, c.tangential / c.normal,
                a.slide * 1e3, b.slide * 1e3, c.slide * 1e3);
    for (const TipContact* o : {&a, &b, &c}) {
      ASSERT_FALSE(o->punctured);
      ASSERT_GT(o->normal, 1e-3) << "the tip presses the face";
      if (muS < 0.3) EXPECT_NEAR(o->tangential / o->normal, muS, 0.01 * muS) << "mu_s " << muS << " slides";
      else EXPECT_LT(o->tangential / o->normal, 0.6 * muS) << "mu_s " << muS << " sticks";
      EXPECT_GT(o->slide, 0.1e-3) << "the tip moves along +y";
    }
    for (const TipContact* o : {&a, &b}) {
      EXPECT_NEAR(o->normal, c.normal, 0.02 * c.normal) << "mu_s " << muS;
      EXPECT_NEAR(o->slide, c.slide, 0.02 * c.slide) << "mu_s " << muS;
    }
  }
}

// Not only the paper's box: a thicker, stiffer foam (80 × 40 × 16 mm, E = 3 kPa, fixed on its bottom face),
// an 18 G needle 150 mm long entering off-centre and tilted 10° down, μ_n = 0.5, pushed 30 mm along its axis.
// Measured: the probe node moved 0.962 / 0.969 / 0.975 mm, the base 0.08001 N each time (4 points × p_f).
TEST(StepIndependence, AnotherFoamAndNeedleDoNotDependOnTheStepEither) {
  ne::SceneDescription d;
  d.mesh = ne::makeBoxTetMesh(ne::Vec3(0.080, 0.040, 0.016), {16, 8, 4});
  d.materials.assign(1, ne::ElasticMaterial{3000.0, 0.4});
  for (int n = 0; n < d.mesh.nodeCount(); ++n)
    if (d.mesh.nodes[size_t(n)].z() < 1e-9) d.fixedNodes.push_back(n);
  d.needle.length = 0.150;
  d.needle.outerDiameter = 1.27e-3;
  d.needle.innerDiameter = 0.84e-3;
  d.insertion.axialResistance = 0.5;
  d.insertion.axialLaw = ne::InsertionParameters::AxialLaw::coulomb;
  d.newton.maxIterations = 60;
  d.tissueTangent = ne::TissueTangent::full;
  d.needleTangent = ne::BeamTangent::full;
  const double tilt = 10.0 * 3.14159265358979323846 / 180.0;
  const ne::Vec3 axis(std::cos(tilt), 0.0, -std::sin(tilt));
  const ne::Vec3 entry(0.0, 0.015, 0.012);
  d.needleBase.position = entry - (d.needle.length + 0.5e-3) * axis;
  d.needleBase.orientation = ne::Quat::FromTwoVectors(ne::Vec3::UnitX(), axis);
  // The rest node nearest a point 2 mm beside the shaft, 12 mm in.
  const ne::Vec3 probe = entry + 0.012 * axis + ne::Vec3(0.0, 0.002, 0.0);
  int node = 0;
  for (int n = 1; n < d.mesh.nodeCount(); ++n)
    if ((d.mesh.nodes[size_t(n)] - probe).norm() < (d.mesh.nodes[size_t(node)] - probe).norm()) node = n;
  struct Result {
    double tissue = 0, baseForce = 0;
    int iterations = 0, points = 0;
  };
  auto run = [&](int steps) {
    Result o;
    auto s = ne::Scene::create(d);
    EXPECT_TRUE(s.ok()) << s.error();
    if (!s.ok()) return o;
    ne::Pose p = s->robotPose();
    const ne::Vec3 start = p.position;
    for (int i = 1; i <= steps; ++i) {
      p.position = start + 0.030 * i / steps * axis;
      s->setRobotPose(p);
      auto r = s->step();
      EXPECT_TRUE(r.ok()) << steps << " steps, step " << i << ": " << r.error();
      if (!r.ok()) return o;
      o.iterations += r->iterations;
    }
    EXPECT_TRUE(s->insertion().punctured());
    o.tissue = (s->tissue().positions().col(node) - d.mesh.nodes[size_t(node)]).norm();
    o.baseForce = s->lambda().segment<3>(s->baseRow()).dot(axis);
    o.points = static_cast<int>(s->insertion().couplingPoints().size());
    return o;
  };
  const Result a = run(60), b = run(120), c = run(240);
  std::printf("another foam: tissue %.4f %.4f %.4f mm, base axial %.5f %.5f %.5f N, points %d %d %d, iterations %d %d %d\n",
              a.tissue * 1e3, b.tissue * 1e3, c.tissue * 1e3, a.baseForce, b.baseForce, c.baseForce, a.points, b.points,
              c.points, a.iterations, b.iterations, c.iterations);
  ASSERT_GT(c.tissue, 0.2e-3) << "the shaft drags the foam";
  ASSERT_GT(c.points, 1);
  // Every point slides (the foam is dragged): each holds f d_n = μ_n / (1 − μ_n) p_f = p_f at μ_n = 0.5.
  EXPECT_NEAR(c.baseForce, c.points * d.insertion.punctureForce, 0.02 * c.points * d.insertion.punctureForce);
  for (const Result* o : {&a, &b}) {
    EXPECT_NEAR(o->tissue, c.tissue, 0.02 * c.tissue);
    EXPECT_NEAR(o->baseForce, c.baseForce, 0.02 * std::abs(c.baseForce));
  }
}
