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
