// The co-rotational needle: layout, invariance under rigid motions and node order, the tangent against
// finite differences and against the paper's R K Rᵀ (eq. 11), and rejected inputs.
#include "needlesteer/engine/corotational_beam_model.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

namespace ne = needlesteer::engine;

namespace {

ne::MatX dense(const ne::CorotationalBeamModel& m, ne::BeamTangent tangent) {
  std::vector<Eigen::Triplet<double>> t;
  m.addStiffness(t, tangent);
  Eigen::SparseMatrix<double> k(m.dofCount(), m.dofCount());
  k.setFromTriplets(t.begin(), t.end());
  return ne::MatX(k);
}

ne::VecX force(const ne::CorotationalBeamModel& m) {
  ne::VecX f = ne::VecX::Zero(m.dofCount());
  m.addForce(f);
  return f;
}

// A generic 3-D deformed state: bending in both planes, twist, stretch.
ne::CorotationalBeamModel deformedNeedle(int beams, double rotation) {
  ne::NeedleProperties p;
  p.beamCount = beams;
  const ne::Quat base(Eigen::AngleAxisd(0.4, ne::Vec3(1.0, 2.0, 3.0).normalized()));
  auto m = ne::CorotationalBeamModel::create(p, ne::Vec3(0.01, -0.02, 0.03), base);
  EXPECT_TRUE(m.ok());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ne::VecX dx(m->dofCount());
  for (int i = 0; i < m->nodeCount(); ++i) {
    for (int j = 0; j < 3; ++j) dx(6 * i + j) = 1e-3 * p.length / beams * u(rng);
    for (int j = 3; j < 6; ++j) dx(6 * i + j) = rotation * u(rng);
  }
  m->applyIncrement(dx);
  return std::move(*m);
}

ne::BeamState moved(const ne::BeamState& s, const ne::Quat& r, const ne::Vec3& t) {
  ne::BeamState out = s;
  out.positions = (r.toRotationMatrix() * s.positions).colwise() + t;
  for (auto& q : out.orientations) q = r * q;
  return out;
}

}  // namespace

TEST(BeamModel, StraightNeedleAlongBaseAxisAtRest) {
  const ne::NeedleProperties p;
  const ne::Quat base(Eigen::AngleAxisd(1.1, ne::Vec3(0.3, -1.0, 0.5).normalized()));
  const ne::Vec3 origin(0.1, 0.2, -0.3);
  auto m = ne::CorotationalBeamModel::create(p, origin, base);
  ASSERT_TRUE(m.ok()) << m.error();
  EXPECT_EQ(m->nodeCount(), 29);
  EXPECT_EQ(m->dofCount(), 174);
  const ne::Vec3 axis = base * ne::Vec3::UnitX();
  EXPECT_LT((m->tipPosition() - (origin + p.length * axis)).norm(), 1e-15);
  EXPECT_LT((m->tipDirection() - axis).norm(), 1e-14);
  for (int i = 0; i < m->nodeCount(); ++i) {
    EXPECT_LT((m->position(i) - (origin + p.length * i / 28.0 * axis)).norm(), 1e-15);
    EXPECT_LT(m->orientation(i).angularDistance(base), 1e-12);
  }
  // Round-off only: against the forces of a 1e-9 rad bend.
  const double scale = p.youngModulus * p.secondMoment() / (p.length / 28) * 1e-9;
  EXPECT_LT(force(*m).norm(), scale);
  EXPECT_LT(m->strainEnergy(), 1e-9 * scale * p.length);
}

TEST(BeamRigidMotion, TranslatingAndRotatingTheNeedleGivesNoForce) {
  const ne::NeedleProperties p;
  auto m = ne::CorotationalBeamModel::create(p, ne::Vec3::Zero(), ne::Quat::Identity());
  ASSERT_TRUE(m.ok());
  const ne::BeamState rest = m->saveState();
  // Scale of the forces a 1° bend would cause, to judge "zero".
  const double scale = p.youngModulus * p.secondMoment() / (p.length / 28) * (std::numbers::pi / 180);
  for (double angle : {1e-9, 0.3, 2.0, 3.1}) {
    const ne::Quat r(Eigen::AngleAxisd(angle, ne::Vec3(-0.2, 0.9, 0.4).normalized()));
    ASSERT_TRUE(m->restoreState(moved(rest, r, ne::Vec3(0.05, -1.0, 2.0))).ok());
    EXPECT_LT(force(*m).norm(), 1e-6 * scale) << angle;
    EXPECT_LT(m->strainEnergy(), 1e-12 * scale * p.length);
  }
}

TEST(BeamRigidMotion, ForcesOfADeformedNeedleRotateWithIt) {
  ne::CorotationalBeamModel m = deformedNeedle(12, 0.05);
  const ne::VecX f = force(m);
  const double energy = m.strainEnergy();
  const ne::Quat r(Eigen::AngleAxisd(2.5, ne::Vec3(1.0, -0.5, 0.2).normalized()));
  ASSERT_TRUE(m.restoreState(moved(m.saveState(), r, ne::Vec3(0.3, 0.1, -0.2))).ok());
  const ne::VecX g = force(m);
  for (int i = 0; i < m.nodeCount(); ++i) {
    EXPECT_LT((g.segment<3>(6 * i) - r * ne::Vec3(f.segment<3>(6 * i))).norm(), 1e-8 * f.norm());
    EXPECT_LT((g.segment<3>(6 * i + 3) - r * ne::Vec3(f.segment<3>(6 * i + 3))).norm(), 1e-8 * f.norm());
  }
  EXPECT_NEAR(m.strainEnergy(), energy, 1e-9 * energy);
  // Internal forces of a free body balance: no net force, no net moment.
  ne::Vec3 net = ne::Vec3::Zero();
  ne::Vec3 moment = ne::Vec3::Zero();
  for (int i = 0; i < m.nodeCount(); ++i) {
    net += g.segment<3>(6 * i);
    moment += g.segment<3>(6 * i + 3) + m.position(i).cross(ne::Vec3(g.segment<3>(6 * i)));
  }
  EXPECT_LT(net.norm(), 1e-9 * g.norm());
  EXPECT_LT(moment.norm(), 1e-9 * g.norm());
}

TEST(BeamRigidMotion, ReversedNodeOrderGivesTheSameForces) {
  ne::CorotationalBeamModel m = deformedNeedle(10, 0.08);
  const ne::BeamState s = m.saveState();
  const int n = m.nodeCount();
  // The same needle numbered from the tip: nodes reversed, frames turned by π about z so that x
  // points along the new order.
  const ne::Quat flip(Eigen::AngleAxisd(std::numbers::pi, ne::Vec3::UnitZ()));
  ne::NeedleProperties p;
  p.beamCount = 10;
  auto straight = ne::CorotationalBeamModel::create(p, ne::Vec3(0.01, -0.02, 0.03),
                                                    ne::Quat(Eigen::AngleAxisd(0.4, ne::Vec3(1.0, 2.0, 3.0).normalized())));
  ASSERT_TRUE(straight.ok());
  const Eigen::Matrix3Xd rest = straight->positions().rowwise().reverse();
  auto r = ne::CorotationalBeamModel::createFromPositions(p, rest, straight->orientation(0) * flip);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_LT(r->strainEnergy(), 1e-20);
  ne::BeamState reversed = s;
  for (int i = 0; i < n; ++i) {
    reversed.positions.col(i) = s.positions.col(n - 1 - i);
    reversed.orientations[static_cast<std::size_t>(i)] = s.orientations[static_cast<std::size_t>(n - 1 - i)] * flip;
  }
  ASSERT_TRUE(r->restoreState(reversed).ok());
  const ne::VecX f = force(m);
  const ne::VecX g = force(*r);
  for (int i = 0; i < n; ++i) {
    EXPECT_LT((g.segment<6>(6 * i) - f.segment<6>(6 * (n - 1 - i))).norm(), 1e-9 * f.norm()) << i;
  }
  EXPECT_NEAR(r->strainEnergy(), m.strainEnergy(), 1e-9 * m.strainEnergy());
}

TEST(BeamTangent, MaterialPartIsTheWarpedLocalStiffnessAtRest) {
  const ne::NeedleProperties p;
  const ne::Quat base(Eigen::AngleAxisd(0.7, ne::Vec3(0.0, 1.0, 1.0).normalized()));
  auto m = ne::CorotationalBeamModel::create(p, ne::Vec3(1.0, 2.0, 3.0), base);
  ASSERT_TRUE(m.ok());
  const ne::MatX k = dense(*m, ne::BeamTangent::material);
  ne::MatX expected = ne::MatX::Zero(m->dofCount(), m->dofCount());
  ne::Mat12 r = ne::Mat12::Zero();
  for (int b = 0; b < 4; ++b) r.block<3, 3>(3 * b, 3 * b) = base.toRotationMatrix();
  for (int e = 0; e < m->beamCount(); ++e) {
    expected.block<12, 12>(6 * e, 6 * e) += r * m->beam(e).localStiffness() * r.transpose();  // eq. 11
  }
  EXPECT_LT((k - expected).norm(), 1e-10 * expected.norm());
  EXPECT_LT((dense(*m, ne::BeamTangent::full) - k).norm(), 1e-10 * k.norm());
}

TEST(BeamTangent, FullTangentIsTheDerivativeOfTheForce) {
  for (double rotation : {0.0, 0.02, 0.1, 0.3}) {
    ne::CorotationalBeamModel m = deformedNeedle(8, rotation);
    const ne::MatX k = dense(m, ne::BeamTangent::full);
    const ne::BeamState s = m.saveState();
    ne::MatX fd(m.dofCount(), m.dofCount());
    for (int j = 0; j < m.dofCount(); ++j) {
      const double h = j % 6 < 3 ? 1e-9 : 1e-7;
      ne::VecX dx = ne::VecX::Zero(m.dofCount());
      dx(j) = h;
      m.applyIncrement(dx);
      const ne::VecX plus = force(m);
      ASSERT_TRUE(m.restoreState(s).ok());
      m.applyIncrement(-dx);
      const ne::VecX minus = force(m);
      ASSERT_TRUE(m.restoreState(s).ok());
      fd.col(j) = -(plus - minus) / (2.0 * h);
    }
    const double err = (fd - k).norm() / k.norm();
    const double errMaterial = (fd - dense(m, ne::BeamTangent::material)).norm() / k.norm();
    std::printf("rotation %g: tangent error %.2e, material-only %.2e\n", rotation, err, errMaterial);
    EXPECT_LT(err, 1e-6) << "rotation " << rotation << " material-only error " << errMaterial;
  }
}

TEST(BeamInput, ZeroLengthBeamInExplicitPositionsIsNamed) {
  Eigen::Matrix3Xd x(3, 4);
  x << 0.0, 0.01, 0.01, 0.02, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  auto m = ne::CorotationalBeamModel::createFromPositions(ne::NeedleProperties{}, x, ne::Quat::Identity());
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().find("beam 1"), std::string::npos) << m.error();
}

TEST(BeamInput, BadNeedlePropertiesAreReported) {
  ne::NeedleProperties p;
  p.youngModulus = std::numeric_limits<double>::quiet_NaN();
  auto m = ne::CorotationalBeamModel::create(p, ne::Vec3::Zero(), ne::Quat::Identity());
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().find("youngModulus"), std::string::npos) << m.error();
  p = {};
  p.innerDiameter = 2.0 * p.outerDiameter;
  m = ne::CorotationalBeamModel::create(p, ne::Vec3::Zero(), ne::Quat::Identity());
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().find("innerDiameter"), std::string::npos) << m.error();
  auto q = ne::CorotationalBeamModel::create(ne::NeedleProperties{}, ne::Vec3::Zero(), ne::Quat(0, 0, 0, 0));
  EXPECT_FALSE(q.ok());
  auto good = ne::CorotationalBeamModel::create(ne::NeedleProperties{}, ne::Vec3::Zero(), ne::Quat::Identity());
  ASSERT_TRUE(good.ok());
  ne::BeamState bad = good->saveState();
  bad.positions(1, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(good->restoreState(bad).ok());
  EXPECT_TRUE(good->positions().allFinite());
}
