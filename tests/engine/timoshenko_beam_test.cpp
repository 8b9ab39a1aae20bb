// One Timoshenko element and the needle's cross-section against textbook values: Timoshenko cantilever
// theory, Cowper's (1966) shear coefficients, the hand-computed 21 G section.
#include "needlesteer/engine/timoshenko_beam.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "needlesteer/engine/needle_properties.hpp"

namespace ne = needlesteer::engine;

namespace {

ne::NeedleProperties stubbyTube() {
  ne::NeedleProperties p;
  p.length = 0.010;
  p.outerDiameter = 8e-3;
  p.innerDiameter = 5e-3;
  p.beamCount = 4;
  return p;
}

// Displacements of node 2 of a cantilever clamped at node 1 under the nodal load f2.
ne::Vec12 cantilever(const ne::TimoshenkoBeam& beam, const Eigen::Matrix<double, 6, 1>& f2) {
  const Eigen::Matrix<double, 6, 6> k22 = beam.localStiffness().bottomRightCorner<6, 6>();
  ne::Vec12 u = ne::Vec12::Zero();
  u.tail<6>() = k22.ldlt().solve(f2);
  return u;
}

}  // namespace

TEST(BeamSection, DefaultNeedleMatchesHandValues) {
  const ne::NeedleProperties p;  // 21 G: 0.8192 / 0.514 mm
  ASSERT_TRUE(p.validate().ok());
  EXPECT_NEAR(p.area(), 3.19573e-7, 1e-12);          // π/4 (D² − d²)
  EXPECT_NEAR(p.secondMoment(), 1.86807e-14, 1e-19);  // π/64 (D⁴ − d⁴)
  EXPECT_DOUBLE_EQ(p.polarMoment(), 2.0 * p.secondMoment());
  EXPECT_NEAR(p.shearModulus(), 76.923e9, 1e6);       // E / 2(1+ν)
  EXPECT_NEAR(p.shearArea(), p.shearCoefficient() * p.area(), 1e-20);
}

TEST(BeamSection, CowperShearCoefficientLimits) {
  ne::NeedleProperties p;
  p.poissonRatio = 0.3;
  p.innerDiameter = 0.0;
  EXPECT_NEAR(p.shearCoefficient(), 0.886, 5e-4);  // Cowper: solid circle 6(1+ν)/(7+6ν)
  p.innerDiameter = 0.9999 * p.outerDiameter;
  EXPECT_NEAR(p.shearCoefficient(), 0.531, 5e-4);  // thin-walled tube 2(1+ν)/(4+3ν)
  const ne::NeedleProperties tube = stubbyTube();
  EXPECT_NEAR(tube.shearCoefficient(), 0.5749, 1e-4);
}

TEST(BeamTimoshenko, SymmetricWithExactlySixRigidModes) {
  const ne::NeedleProperties p;
  auto beam = ne::TimoshenkoBeam::create(p.section(), 0.12 / 28, 0);
  ASSERT_TRUE(beam.ok()) << beam.error();
  const ne::Mat12& k = beam->localStiffness();
  EXPECT_LT((k - k.transpose()).norm(), 1e-12 * k.norm());
  // Rigid motions: translations, and rotations ω about node 1 (u = ω × r, θ = ω).
  const ne::Vec3 r2(beam->length(), 0.0, 0.0);
  for (int i = 0; i < 3; ++i) {
    ne::Vec12 t = ne::Vec12::Zero();
    t.segment<3>(0) = t.segment<3>(6) = ne::Vec3::Unit(i);
    EXPECT_LT((k * t).norm(), 1e-9 * k.norm());
    ne::Vec12 w = ne::Vec12::Zero();
    w.segment<3>(3) = w.segment<3>(9) = ne::Vec3::Unit(i);
    w.segment<3>(6) = ne::Vec3::Unit(i).cross(r2);
    EXPECT_LT((k * w).norm(), 1e-9 * k.norm());
  }
  Eigen::SelfAdjointEigenSolver<ne::Mat12> eig(k);
  const auto& values = eig.eigenvalues();
  for (int i = 0; i < 6; ++i) EXPECT_LT(std::abs(values(i)), 1e-9 * values(11));
  for (int i = 6; i < 12; ++i) EXPECT_GT(values(i), 1e-9 * values(11));
}

TEST(BeamTimoshenko, CantileverMatchesTimoshenkoTheoryInBothPlanes) {
  const ne::NeedleProperties p = stubbyTube();
  const double l = p.length;
  auto beam = ne::TimoshenkoBeam::create(p.section(), l, 0);
  ASSERT_TRUE(beam.ok()) << beam.error();
  const double e = p.youngModulus;
  const double i = p.secondMoment();
  const double force = 100.0;
  const double bending = force * l * l * l / (3.0 * e * i);
  const double shear = force * l / (p.shearModulus() * p.shearArea());
  EXPECT_GT(shear, 0.3 * bending);  // a stubby tube: shear matters

  Eigen::Matrix<double, 6, 1> f = Eigen::Matrix<double, 6, 1>::Zero();
  f(1) = force;  // +y: bends about +z
  ne::Vec12 u = cantilever(*beam, f);
  EXPECT_NEAR(u(7), bending + shear, 1e-9 * (bending + shear));
  EXPECT_NEAR(u(11), force * l * l / (2.0 * e * i), 1e-9 * std::abs(u(11)));
  f.setZero();
  f(2) = force;  // +z: bends about −y
  u = cantilever(*beam, f);
  EXPECT_NEAR(u(8), bending + shear, 1e-9 * (bending + shear));
  EXPECT_NEAR(u(10), -force * l * l / (2.0 * e * i), 1e-9 * std::abs(u(10)));

  const double moment = 2.0;
  f.setZero();
  f(5) = moment;  // end moment: θ = ML/EI, v = ML²/2EI, no shear strain
  u = cantilever(*beam, f);
  EXPECT_NEAR(u(11), moment * l / (e * i), 1e-9 * std::abs(u(11)));
  EXPECT_NEAR(u(7), moment * l * l / (2.0 * e * i), 1e-9 * std::abs(u(7)));

  f.setZero();
  f(0) = force;
  f(3) = moment;  // axial PL/EA, torsion TL/GJ
  u = cantilever(*beam, f);
  EXPECT_NEAR(u(6), force * l / (e * p.area()), 1e-9 * u(6));
  EXPECT_NEAR(u(9), moment * l / (p.shearModulus() * p.polarMoment()), 1e-9 * u(9));
}

TEST(BeamTimoshenko, ShearParameterAndEulerBernoulliLimit) {
  ne::BeamSection s = stubbyTube().section();
  const double l = 0.01;
  auto beam = ne::TimoshenkoBeam::create(s, l, 0);
  ASSERT_TRUE(beam.ok());
  const double ei = s.youngModulus * s.secondMoment;
  EXPECT_NEAR(beam->shearParameter(), 12.0 * ei / (s.shearModulus * s.shearArea * l * l), 1e-12);
  s.shearArea *= 1e9;  // shear-rigid: the Hermite (Euler–Bernoulli) matrix
  auto rigid = ne::TimoshenkoBeam::create(s, l, 0);
  ASSERT_TRUE(rigid.ok());
  const ne::Mat12& k = rigid->localStiffness();
  EXPECT_NEAR(k(1, 1), 12.0 * ei / (l * l * l), 1e-6 * k(1, 1));
  EXPECT_NEAR(k(1, 5), 6.0 * ei / (l * l), 1e-6 * k(1, 5));
  EXPECT_NEAR(k(5, 5), 4.0 * ei / l, 1e-6 * k(5, 5));
  EXPECT_NEAR(k(5, 11), 2.0 * ei / l, 1e-6 * k(5, 11));
  EXPECT_NEAR(k(2, 4), -6.0 * ei / (l * l), 1e-6 * k(1, 5));
}

TEST(BeamInput, ZeroLengthBeamIsRejectedByIndex) {
  const ne::NeedleProperties p;
  auto beam = ne::TimoshenkoBeam::create(p.section(), 0.0, 7);
  ASSERT_FALSE(beam.ok());
  EXPECT_NE(beam.error().find("beam 7"), std::string::npos) << beam.error();
  auto nan = ne::TimoshenkoBeam::create(p.section(), std::numeric_limits<double>::quiet_NaN(), 3);
  ASSERT_FALSE(nan.ok());
  EXPECT_NE(nan.error().find("beam 3"), std::string::npos) << nan.error();
}

TEST(BeamInput, BadPropertiesNameTheParameter) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    ne::NeedleProperties props;
    const char* name;
  };
  std::vector<Case> cases;
  ne::NeedleProperties p;
  p.innerDiameter = p.outerDiameter;
  cases.push_back({p, "innerDiameter"});
  p = {};
  p.innerDiameter = 1e-3;
  cases.push_back({p, "innerDiameter"});
  p = {};
  p.youngModulus = nan;
  cases.push_back({p, "youngModulus"});
  p = {};
  p.length = 0.0;
  cases.push_back({p, "length"});
  p = {};
  p.length = -0.1;
  cases.push_back({p, "length"});
  p = {};
  p.length = nan;
  cases.push_back({p, "length"});
  p = {};
  p.beamCount = 0;
  cases.push_back({p, "beamCount"});
  p = {};
  p.poissonRatio = 0.5;
  cases.push_back({p, "poissonRatio"});
  p = {};
  p.poissonRatio = -1.0;
  cases.push_back({p, "poissonRatio"});
  p = {};
  p.outerDiameter = -1e-3;
  cases.push_back({p, "outerDiameter"});
  for (const Case& c : cases) {
    const ne::Status st = c.props.validate();
    ASSERT_FALSE(st.ok()) << c.name;
    EXPECT_NE(st.error().find(c.name), std::string::npos) << st.error();
  }
  EXPECT_NE(cases[2].props.validate().error().find("nan"), std::string::npos);
}
