#include "needlesteer/engine/corotational_tetra_force_field.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace ne = needlesteer::engine;
using Field = ne::CorotationalTetraForceField;

namespace {

Eigen::Matrix3Xd positionsOf(const ne::TetMesh& m) {
  Eigen::Matrix3Xd x(3, m.nodeCount());
  for (int n = 0; n < m.nodeCount(); ++n) x.col(n) = m.nodes[static_cast<size_t>(n)];
  return x;
}

Field makeField(const ne::TetMesh& m, double e, double nu) {
  auto r = Field::create(m, {ne::ElasticMaterial{e, nu}});
  EXPECT_TRUE(r.ok()) << r.error();
  return std::move(r).value();
}

Eigen::SparseMatrix<double> stiffness(const Field& ff) {
  Eigen::SparseMatrix<double> k = ff.stiffnessPattern();
  EXPECT_TRUE(ff.assembleInto(k).ok());
  return k;
}

// Solves K u = f for the free dofs (u given on the fixed ones), as a static linear FE problem.
Eigen::VectorXd solveWithFixed(const Eigen::SparseMatrix<double>& k, const std::vector<bool>& fixedDof,
                               Eigen::VectorXd u, const Eigen::VectorXd& f) {
  std::vector<int> freeIndex(fixedDof.size(), -1);
  int nFree = 0;
  for (size_t i = 0; i < fixedDof.size(); ++i)
    if (!fixedDof[i]) freeIndex[i] = nFree++;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nFree);
  std::vector<Eigen::Triplet<double>> t;
  for (int c = 0; c < k.outerSize(); ++c) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(k, c); it; ++it) {
      const int fr = freeIndex[static_cast<size_t>(it.row())], fc = freeIndex[static_cast<size_t>(c)];
      if (fr < 0) continue;
      if (fc >= 0)
        t.emplace_back(fr, fc, it.value());
      else
        rhs[fr] -= it.value() * u[c];
    }
  }
  for (size_t i = 0; i < fixedDof.size(); ++i)
    if (freeIndex[i] >= 0) rhs[freeIndex[i]] += f[static_cast<Eigen::Index>(i)];
  Eigen::SparseMatrix<double> kff(nFree, nFree);
  kff.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(kff);
  EXPECT_EQ(ldlt.info(), Eigen::Success);
  const Eigen::VectorXd uf = ldlt.solve(rhs);
  for (size_t i = 0; i < fixedDof.size(); ++i)
    if (freeIndex[i] >= 0) u[static_cast<Eigen::Index>(i)] = uf[freeIndex[i]];
  return u;
}

ne::Mat3 isotropicStress(const ne::Mat3& eps, double e, double nu) {
  const ne::ElasticMaterial m{e, nu};
  return m.lameLambda() * eps.trace() * ne::Mat3::Identity() + 2 * m.lameMu() * eps;
}

double vonMises(const ne::Mat3& s) {
  const ne::Mat3 dev = s - s.trace() / 3.0 * ne::Mat3::Identity();
  return std::sqrt(1.5 * dev.squaredNorm());
}

}  // namespace

TEST(TetForceField, PatchTestReproducesHomogeneousStrain) {
  const double e = 2e4, nu = 0.35, h = 0.01;
  ne::TetMesh m = ne::makeBoxTetMesh(ne::Vec3(4 * h, 3 * h, 3 * h), {4, 3, 3});
  std::vector<bool> onBoundary(m.nodes.size());
  unsigned seed = 12345;  // distorted interior nodes make the patch test meaningful
  for (size_t n = 0; n < m.nodes.size(); ++n) {
    const ne::Vec3 p = m.nodes[n] / h;
    onBoundary[n] = p.minCoeff() < 1e-9 || std::abs(p.x() - 4) < 1e-9 || std::abs(p.y() - 3) < 1e-9 ||
                    std::abs(p.z() - 3) < 1e-9;
    for (int c = 0; c < 3 && !onBoundary[n]; ++c) {
      seed = seed * 1103515245u + 12345u;
      m.nodes[n][c] += 0.15 * h * ((seed >> 8) % 2001 / 1000.0 - 1.0);
    }
  }
  const Field ff = makeField(m, e, nu);
  ne::Mat3 gSym, gNonSym;
  gSym << 1, 2, 0.5, 2, -1, 0.3, 0.5, 0.3, 1.5;
  gNonSym << 1, 3, -2, 0.5, -1, 1, 2, -0.7, 0.4;
  for (const ne::Mat3& g : {ne::Mat3(1e-4 * gSym), ne::Mat3(1e-4 * gNonSym)}) {
    const Eigen::Matrix3Xd x0 = positionsOf(m);
    const Eigen::Matrix3Xd exact = g * x0;
    Eigen::VectorXd u = Eigen::VectorXd::Zero(ff.dofCount());
    std::vector<bool> fixedDof(static_cast<size_t>(ff.dofCount()));
    for (int n = 0; n < m.nodeCount(); ++n) {
      for (int c = 0; c < 3; ++c)
        fixedDof[static_cast<size_t>(3 * n + c)] = onBoundary[static_cast<size_t>(n)];
      if (onBoundary[static_cast<size_t>(n)]) u.segment<3>(3 * n) = exact.col(n);
    }
    Field linear = ff;  // rotations are the identity until updateRotations: K is the linear K0
    u = solveWithFixed(stiffness(linear), fixedDof, u, Eigen::VectorXd::Zero(ff.dofCount()));
    const Eigen::Map<const Eigen::Matrix3Xd> uu(u.data(), 3, m.nodeCount());
    EXPECT_LT((uu - exact).cwiseAbs().maxCoeff(), 1e-10 * exact.cwiseAbs().maxCoeff());

    // Linear stress: sigma = lambda tr(eps) I + 2 mu eps, eps = sym(G), in every element.
    const Eigen::Matrix3Xd x = x0 + uu;
    const ne::Mat3 sigma = isotropicStress(0.5 * (g + g.transpose()), e, nu);
    const auto vm = linear.vonMisesStress(x);
    for (int el = 0; el < ff.elementCount(); ++el) {
      ASSERT_LT((linear.stress(el, x) - sigma).norm(), 1e-10 * sigma.norm()) << "element " << el;
      ASSERT_NEAR(vm[static_cast<size_t>(el)], vonMises(sigma), 1e-10 * sigma.norm());
    }
    // Co-rotated: R and S of the polar decomposition I + G = R S, computed here from eig(F^T F).
    const ne::Mat3 f = ne::Mat3::Identity() + g;
    const Eigen::SelfAdjointEigenSolver<ne::Mat3> eig(f.transpose() * f);
    const ne::Mat3 s =
        eig.eigenvectors() * eig.eigenvalues().cwiseSqrt().asDiagonal() * eig.eigenvectors().transpose();
    const ne::Mat3 r = f * s.inverse();
    const ne::Mat3 sigmaCo = r * isotropicStress(s - ne::Mat3::Identity(), e, nu) * r.transpose();
    linear.updateRotations(x);
    for (int el = 0; el < ff.elementCount(); ++el) {
      ASSERT_LT((linear.rotation(el) - r).norm(), 1e-12) << "element " << el;
      ASSERT_LT((linear.stress(el, x) - sigmaCo).norm(), 1e-9 * sigmaCo.norm()) << "element " << el;
    }
  }
  // Any homogeneous F, even large, leaves the interior nodes in equilibrium with the co-rotational force.
  Field big = ff;
  const Eigen::Matrix3Xd x = (ne::Mat3::Identity() + 0.2 * gNonSym) * positionsOf(m);
  big.updateRotations(x);
  Eigen::VectorXd force = Eigen::VectorXd::Zero(ff.dofCount());
  big.addForce(x, force);
  for (int n = 0; n < m.nodeCount(); ++n) {
    if (!onBoundary[static_cast<size_t>(n)]) {
      ASSERT_LT(force.segment<3>(3 * n).norm(), 1e-12 * e * h * h) << "node " << n;
    }
  }
}

TEST(TetForceField, UniaxialStressVonMisesIsSigmaXX) {
  const double e = 1300, nu = 0.45, strain = 1e-3;  // the paper's foam
  const ne::TetMesh m = ne::makeBoxTetMesh(ne::Vec3(0.03, 0.02, 0.01), {3, 2, 1});
  const Field ff = makeField(m, e, nu);
  const ne::Vec3 stretch(1 + strain, 1 - nu * strain, 1 - nu * strain);
  const Eigen::Matrix3Xd x = stretch.asDiagonal() * positionsOf(m);
  for (double vm : ff.vonMisesStress(x)) EXPECT_NEAR(vm, e * strain, 1e-9 * e * strain);
}

TEST(TetForceField, RigidRotationGivesNoForceAndItsRotation) {
  const double e = 1e5, h = 0.01;
  const ne::TetMesh m = ne::makeBoxTetMesh(ne::Vec3(3 * h, 2 * h, 2 * h), {3, 2, 2});
  Field ff = makeField(m, e, 0.3);
  for (const ne::Mat3& q : {ne::Mat3(Eigen::AngleAxisd(M_PI / 2, ne::Vec3::UnitZ())),
                            ne::Mat3(Eigen::AngleAxisd(2.3, ne::Vec3(1, -2, 3).normalized()))}) {
    const Eigen::Matrix3Xd x = (q * positionsOf(m)).colwise() + ne::Vec3(0.1, -0.2, 0.05);
    ff.updateRotations(x);
    for (int el = 0; el < ff.elementCount(); ++el) ASSERT_LT((ff.rotation(el) - q).norm(), 1e-12) << el;
    Eigen::VectorXd f = Eigen::VectorXd::Zero(ff.dofCount());
    ff.addForce(x, f);
    EXPECT_LT(f.cwiseAbs().maxCoeff(), 1e-9 * e * h * h);
    EXPECT_EQ(ff.invertedElementCount(), 0);
  }
}

TEST(TetForceField, RotationDoesNotDependOnNodeOrder) {
  const std::vector<ne::Vec3> rest{
      {0.01, 0, 0.002}, {0.03, 0.004, 0}, {0.012, 0.025, 0.001}, {0.015, 0.01, 0.02}};
  ne::Mat3 def;  // a large, non-symmetric deformation; its negation-of-a-column twin inverts the element
  def << 1.3, 0.4, -0.2, -0.3, 0.8, 0.5, 0.1, -0.6, 1.1;
  for (const ne::Mat3& f : {def, ne::Mat3(def * ne::Vec3(1, 1, -0.5).asDiagonal())}) {
    std::array<int, 4> perm{0, 1, 2, 3};
    ne::Mat3 first = ne::Mat3::Zero();
    int tried = 0;
    do {
      ne::TetMesh m;
      for (int p : perm) m.nodes.push_back(rest[static_cast<size_t>(p)]);
      m.tets = {{0, 1, 2, 3}};
      if (m.signedVolume(0) < 0) continue;  // odd permutations are inverted meshes
      Field ff = makeField(m, 1e4, 0.3);
      const Eigen::Matrix3Xd x = f * positionsOf(m);
      ff.updateRotations(x);
      const ne::Mat3& r = ff.rotation(0);
      ASSERT_TRUE(r.allFinite());
      EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
      EXPECT_LT((r.transpose() * r - ne::Mat3::Identity()).norm(), 1e-12);
      if (tried++ == 0) first = r;
      EXPECT_LT((r - first).norm(), 1e-12);
      EXPECT_EQ(ff.invertedElementCount(), f.determinant() < 0 ? 1 : 0);
    } while (std::next_permutation(perm.begin(), perm.end()));
    EXPECT_EQ(tried, 12);
    if (f.determinant() > 0) {  // the polar factor F (F^T F)^-1/2
      const Eigen::SelfAdjointEigenSolver<ne::Mat3> eig(f.transpose() * f);
      EXPECT_LT((first - f * eig.operatorInverseSqrt()).norm(), 1e-12);
    }
  }
}

// updateRotations() takes the elements four at a time from their previous rotations (see
// polar_rotations.hpp), and an element the batch cannot take through the polar iteration or the SVD.
// Whichever way: each rotation must be the polar factor F (FᵀF)^-1/2, computed here by an eigensolver.
TEST(TetForceField, EveryElementGetsThePolarFactorStepAfterStep) {
  // 30 elements (not a multiple of four): a 5 × 1 × 1 bar of 6-tet hexahedra.
  const ne::TetMesh m = ne::makeBoxTetMesh(ne::Vec3(0.05, 0.01, 0.01), {5, 1, 1});
  ASSERT_EQ(m.tetCount() % 4, 2);
  Field ff = makeField(m, 1e4, 0.3);
  const Eigen::Matrix3Xd rest = positionsOf(m);
  auto expectPolar = [&](const Eigen::Matrix3Xd& x, int inverted) {
    int checked = 0;
    for (int e = 0; e < ff.elementCount(); ++e) {
      ne::Mat3 ds, dm;
      const auto& t = m.tets[static_cast<size_t>(e)];
      for (int c = 0; c < 3; ++c) {
        ds.col(c) = x.col(t[static_cast<size_t>(c + 1)]) - x.col(t[0]);
        dm.col(c) = rest.col(t[static_cast<size_t>(c + 1)]) - rest.col(t[0]);
      }
      const ne::Mat3 f = ds * dm.inverse();
      if (f.determinant() <= 0) continue;
      const Eigen::SelfAdjointEigenSolver<ne::Mat3> eig(f.transpose() * f);
      ASSERT_LT((ff.rotation(e) - f * eig.operatorInverseSqrt()).norm(), 1e-12) << "element " << e;
      ++checked;
    }
    EXPECT_EQ(ff.invertedElementCount(), inverted);
    EXPECT_EQ(checked, ff.elementCount() - inverted);
    // The force from the stretch the update kept is the force from x.
    Eigen::VectorXd fromX = Eigen::VectorXd::Zero(ff.dofCount()), kept = fromX;
    ff.addForce(x, fromX);
    ff.addForceAtLastRotations(kept);
    ASSERT_GT(fromX.norm(), 0.0);
    EXPECT_LT((kept - fromX).cwiseAbs().maxCoeff(), 1e-12 * fromX.cwiseAbs().maxCoeff());
  };
  // A bar bent and twisted a little more at each of 40 steps (the warm-started case), stretched by up
  // to 30 %, then turned by 1 rad at once (too far for the batch: the fallback must take over).
  Eigen::Matrix3Xd x(3, m.nodeCount());
  for (int step = 1; step <= 41; ++step) {
    const double s = step <= 40 ? step / 40.0 : 1.0;
    const ne::Mat3 turn = step <= 40 ? ne::Mat3::Identity() : ne::Mat3(Eigen::AngleAxisd(1.0, ne::Vec3(1, 2, -1).normalized()));
    for (int n = 0; n < m.nodeCount(); ++n) {
      const ne::Vec3 p = rest.col(n);
      const ne::Vec3 bent = Eigen::AngleAxisd(8.0 * s * p.x(), ne::Vec3::UnitX()) *
                            ne::Vec3((1.0 + 0.3 * s) * p.x(), p.y() - 0.005, p.z() - 0.005);
      x.col(n) = turn * (bent + ne::Vec3(0, 0, 4.0 * s * p.x() * p.x()));
    }
    ff.updateRotations(x);
    expectPolar(x, 0);
  }
  // One node pushed through its opposite faces: its elements invert (their rotation is the SVD's
  // proper one and is not checked); their batch neighbours still get the polar factor.
  Eigen::Matrix3Xd pushed = x;
  pushed.col(0) += 3.0 * (x.col(1) - x.col(0)) + 3.0 * (x.col(m.nodeCount() - 1) - x.col(0));
  ff.updateRotations(pushed);
  int inverted = 0;
  for (int e = 0; e < ff.elementCount(); ++e) {
    ne::Mat3 ds;
    const auto& t = m.tets[static_cast<size_t>(e)];
    for (int c = 0; c < 3; ++c) ds.col(c) = pushed.col(t[static_cast<size_t>(c + 1)]) - pushed.col(t[0]);
    if (ds.determinant() * m.signedVolume(e) <= 0) ++inverted;
  }
  ASSERT_GT(inverted, 0);
  ASSERT_LT(inverted, ff.elementCount());
  expectPolar(pushed, inverted);
}

TEST(TetForceField, ForceIsEquation4AndStiffnessIsItsFrozenRotationTangent) {
  const ne::TetMesh m = ne::makeBoxTetMesh(ne::Vec3(0.02, 0.02, 0.01), {2, 2, 1});
  Field ff = makeField(m, 5e3, 0.4);
  const Eigen::Matrix3Xd x0 = positionsOf(m);
  const Eigen::Matrix3Xd x = ne::Mat3(Eigen::AngleAxisd(0.7, ne::Vec3(1, 1, 0).normalized())) *
                             (x0 + 0.002 * Eigen::Matrix3Xd::Random(3, m.nodeCount()));
  ff.updateRotations(x);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(ff.dofCount());
  ff.addForce(x, f);
  Eigen::VectorXd fRef = Eigen::VectorXd::Zero(ff.dofCount());
  for (int el = 0; el < ff.elementCount(); ++el) {  // f_e = -R K0 (R^T x_e - x0_e), literally
    const auto& t = m.tets[static_cast<size_t>(el)];
    ne::Mat12 r = ne::Mat12::Zero();
    ne::Vec12 xe, x0e;
    for (int a = 0; a < 4; ++a) {
      r.block<3, 3>(3 * a, 3 * a) = ff.rotation(el);
      xe.segment<3>(3 * a) = x.col(t[a]);
      x0e.segment<3>(3 * a) = x0.col(t[a]);
    }
    const ne::Vec12 fe = -r * ff.restStiffness(el) * (r.transpose() * xe - x0e);
    for (int a = 0; a < 4; ++a) fRef.segment<3>(3 * t[a]) += fe.segment<3>(3 * a);
  }
  EXPECT_LT((f - fRef).norm(), 1e-10 * fRef.norm());

  std::vector<Eigen::Triplet<double>> trip;
  ff.addStiffness(trip);
  Eigen::SparseMatrix<double> kt(ff.dofCount(), ff.dofCount());
  kt.setFromTriplets(trip.begin(), trip.end());
  const Eigen::SparseMatrix<double> ka = stiffness(ff);
  EXPECT_LT((kt - ka).norm(), 1e-12 * kt.norm());
  EXPECT_LT((ka - Eigen::SparseMatrix<double>(ka.transpose())).norm(), 1e-12 * ka.norm());
  // With R frozen the force is linear in x: f(x + dx) - f(x) = -K dx exactly.
  const Eigen::Matrix3Xd dx = 1e-3 * Eigen::Matrix3Xd::Random(3, m.nodeCount());
  Eigen::VectorXd f2 = Eigen::VectorXd::Zero(ff.dofCount());
  ff.addForce(x + dx, f2);
  const Eigen::VectorXd kdx = ka * Eigen::Map<const Eigen::VectorXd>(dx.data(), dx.size());
  EXPECT_LT((f2 - f + kdx).norm(), 1e-10 * kdx.norm());
  // The rest stiffness has the six rigid modes in its kernel: the trace check of translations.
  EXPECT_LT((ff.restStiffness(0) * ne::Vec12::Ones()).norm(), 1e-10 * ff.restStiffness(0).norm());

  Eigen::SparseMatrix<double> wrong(ff.dofCount(), ff.dofCount());
  wrong.setIdentity();
  EXPECT_FALSE(ff.assembleInto(wrong).ok());
}

// TissueTangent::full is the derivative of the force itself: central differences of addForce() with the
// rotations updated at each perturbed state (the polar factor moves with x), on a mesh stretched by 20 %,
// sheared and turned by 0.7 rad. The frozen-rotation tangent misses the rotation's derivative there.
TEST(TetForceField, FullTangentIsTheDerivativeOfTheCorotationalForce) {
  const ne::TetMesh m = ne::makeBoxTetMesh(ne::Vec3(0.02, 0.02, 0.01), {2, 2, 1});
  Field ff = makeField(m, 5e3, 0.4);
  const Eigen::Matrix3Xd x0 = positionsOf(m);
  ne::Mat3 stretch;
  stretch << 1.2, 0.15, 0.0, 0.0, 0.9, 0.1, 0.05, 0.0, 1.1;
  std::srand(7);
  const Eigen::Matrix3Xd x = ne::Mat3(Eigen::AngleAxisd(0.7, ne::Vec3(1, 1, 0).normalized())) * stretch *
                             (x0 + 0.001 * Eigen::Matrix3Xd::Random(3, m.nodeCount()));
  ff.updateRotations(x);
  Eigen::SparseMatrix<double> full = ff.stiffnessPattern(), material = ff.stiffnessPattern();
  ASSERT_TRUE(ff.assembleInto(full, 1.0, ne::TissueTangent::full).ok());
  ASSERT_TRUE(ff.assembleInto(material).ok());
  const Eigen::MatrixXd kFull(full), kMaterial(material);
  const double h = 1e-7;  // m, against node spacings of 10 mm
  Eigen::MatrixXd kFd(ff.dofCount(), ff.dofCount());
  for (int j = 0; j < ff.dofCount(); ++j) {
    Eigen::VectorXd fp = Eigen::VectorXd::Zero(ff.dofCount()), fm = fp;
    Eigen::Matrix3Xd xp = x, xm = x;
    xp(j % 3, j / 3) += h;
    xm(j % 3, j / 3) -= h;
    ff.updateRotations(xp);
    ff.addForce(xp, fp);
    ff.updateRotations(xm);
    ff.addForce(xm, fm);
    kFd.col(j) = -(fp - fm) / (2 * h);
  }
  const double errFull = (kFull - kFd).norm() / kFd.norm(), errMaterial = (kMaterial - kFd).norm() / kFd.norm();
  std::printf("|K_full - K_fd| / |K_fd| = %.3g, |R K0 R^T - K_fd| / |K_fd| = %.3g\n", errFull, errMaterial);
  EXPECT_LT(errFull, 1e-6);
  EXPECT_GT(errMaterial, 1e-2);  // the test can tell the two apart
  EXPECT_LT((kFull - kFull.transpose()).norm(), 1e-12 * kFull.norm());
  // At rest (R = I, S = I, no stress) both are K0.
  ff.updateRotations(x0);
  ASSERT_TRUE(ff.assembleInto(full, 1.0, ne::TissueTangent::full).ok());
  ASSERT_TRUE(ff.assembleInto(material).ok());
  EXPECT_LT((Eigen::MatrixXd(full) - Eigen::MatrixXd(material)).norm(), 1e-12 * Eigen::MatrixXd(material).norm());
}

namespace {

// Tip deflection of a cantilever L x b x b clamped at x = 0 under a tip shear P (-y), spread over the
// tip face as the consistent load of a uniform traction; the work-conjugate mean tip displacement.
double cantileverTipDeflection(const std::array<int, 3>& cells, double length, double side, double e,
                               double nu, double p) {
  const ne::TetMesh m = ne::makeBoxTetMesh(ne::Vec3(length, side, side), cells);
  const Field ff = makeField(m, e, nu);
  Eigen::VectorXd load = Eigen::VectorXd::Zero(ff.dofCount());
  const double traction = p / (side * side);
  for (const auto& t : m.surfaceTriangles()) {
    if (std::any_of(t.begin(), t.end(),
                    [&](int n) { return m.nodes[static_cast<size_t>(n)].x() < length * (1 - 1e-9); }))
      continue;
    const double area = 0.5 * (m.nodes[t[1]] - m.nodes[t[0]]).cross(m.nodes[t[2]] - m.nodes[t[0]]).norm();
    for (int n : t) load[3 * n + 1] -= traction * area / 3.0;
  }
  std::vector<bool> fixedDof(static_cast<size_t>(ff.dofCount()));
  for (int n = 0; n < m.nodeCount(); ++n) {
    for (int c = 0; c < 3; ++c)
      fixedDof[static_cast<size_t>(3 * n + c)] = m.nodes[static_cast<size_t>(n)].x() < 1e-12;
  }
  const Eigen::VectorXd u =
      solveWithFixed(stiffness(ff), fixedDof, Eigen::VectorXd::Zero(ff.dofCount()), load);
  return u.dot(load) / p;
}

}  // namespace

// Linear tetrahedra lock in bending (parasitic shear: a constant-strain element cannot bend), so the
// tip deflection converges from below and slowly. Measured errors vs Euler-Bernoulli + Timoshenko shear,
// nu = 0: 73% (8,2,2), 41% (16,4,4), 21% (32,4,4), 15% (32,8,8), 6.3% (64,8,8);
// nu = 0.3: 71%, 40%, 15% for (8,2,2), (16,4,4), (32,8,8). The error follows the element length
// along the beam at least as much as the count through the section.
TEST(TetForceField, CantileverConvergesToTimoshenkoBeam) {
  const double length = 0.1, side = 0.01, e = 1e5, p = 1e-4;  // tip deflection 0.4 mm: small, linear
  const std::vector<std::array<int, 3>> refinements0{
      {8, 2, 2}, {16, 4, 4}, {32, 4, 4}, {32, 8, 8}, {64, 8, 8}};
  const std::vector<std::array<int, 3>> refinements3{{8, 2, 2}, {16, 4, 4}, {32, 8, 8}};
  for (const double nu : {0.0, 0.3}) {
    const double inertia = side * side * side * side / 12.0, shear = e / (2 * (1 + nu)), kappa = 5.0 / 6.0;
    const double exact =
        p * length * length * length / (3 * e * inertia) + p * length / (kappa * shear * side * side);
    double error = 1.0;
    for (const auto& cells : nu == 0.0 ? refinements0 : refinements3) {
      const double d = cantileverTipDeflection(cells, length, side, e, nu, p);
      const double refined = std::abs(d - exact) / exact;
      EXPECT_LT(d, exact) << "locking makes linear tets stiffer, never softer";
      EXPECT_LT(refined, error) << "cells " << cells[0] << " x " << cells[1] << " x " << cells[2];
      error = refined;
    }
    EXPECT_LT(error, nu == 0.0 ? 0.07 : 0.16) << "nu " << nu;
  }
}

namespace {

// Damped Newton (K + k I) dx = f on the free nodes (paper eq. 11 with M = k I), rotations from the SVD
// rule each step. Returns false at the first non-finite number.
bool relax(Field& ff, Eigen::Matrix3Xd& x, const std::vector<bool>& fixedNode, double k, int steps) {
  std::vector<bool> fixedDof(static_cast<size_t>(ff.dofCount()));
  for (int n = 0; n < ff.nodeCount(); ++n) {
    for (int c = 0; c < 3; ++c) fixedDof[static_cast<size_t>(3 * n + c)] = fixedNode[static_cast<size_t>(n)];
  }
  Eigen::SparseMatrix<double> kt = ff.stiffnessPattern(), shift(ff.dofCount(), ff.dofCount());
  shift.setIdentity();
  for (int s = 0; s < steps; ++s) {
    ff.updateRotations(x);
    Eigen::VectorXd f = Eigen::VectorXd::Zero(ff.dofCount());
    ff.addForce(x, f);
    if (!ff.assembleInto(kt).ok()) return false;
    const Eigen::SparseMatrix<double> a = kt + k * shift;
    const Eigen::VectorXd dx = solveWithFixed(a, fixedDof, Eigen::VectorXd::Zero(ff.dofCount()), f);
    for (int el = 0; el < ff.elementCount(); ++el) {
      if (!ff.rotation(el).allFinite()) return false;
    }
    if (!f.allFinite() || !dx.allFinite()) return false;
    x += Eigen::Map<const Eigen::Matrix3Xd>(dx.data(), 3, ff.nodeCount());
  }
  return true;
}

}  // namespace

TEST(TetForceField, InvertedTetRecoversItsRestShape) {
  const double e = 1e3;
  ne::TetMesh m;
  m.nodes = {ne::Vec3(0, 0, 0), ne::Vec3(1, 0, 0), ne::Vec3(0, 1, 0), ne::Vec3(0, 0, 1)};
  m.tets = {{0, 1, 2, 3}};
  Field ff = makeField(m, e, 0.3);
  Eigen::Matrix3Xd x = positionsOf(m);
  x.col(3) = ne::Vec3(0.2, 0.3, -0.4);  // pushed through the opposite face
  ff.updateRotations(x);
  EXPECT_EQ(ff.invertedElementCount(), 1);
  ASSERT_TRUE(relax(ff, x, {true, true, true, false}, 0.05 * e, 200));
  EXPECT_LT((x - positionsOf(m)).norm(), 1e-6);
  ff.updateRotations(x);
  EXPECT_EQ(ff.invertedElementCount(), 0);
  EXPECT_LT((ff.rotation(0) - ne::Mat3::Identity()).norm(), 1e-6);
  // A fully collapsed element (F = 0) still gets a proper rotation and a finite force.
  const Eigen::Matrix3Xd point = Eigen::Matrix3Xd::Constant(3, 4, 0.3);
  ff.updateRotations(point);
  EXPECT_NEAR(ff.rotation(0).determinant(), 1.0, 1e-12);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(12);
  ff.addForce(point, f);
  EXPECT_TRUE(f.allFinite());
  EXPECT_GT(f.norm(), 0.0);
}

TEST(TetForceField, InvertedElementsOfAMeshRecover) {
  const double e = 1e3;
  const ne::TetMesh m = ne::makeBoxTetMesh(ne::Vec3(1, 1, 1), {2, 2, 2});
  Field ff = makeField(m, e, 0.3);
  std::vector<bool> fixedNode(m.nodes.size(), true);
  fixedNode[13] = false;  // the centre node, (0.5, 0.5, 0.5)
  Eigen::Matrix3Xd x = positionsOf(m);
  x.col(13) = ne::Vec3(1.6, -0.3, 0.9);  // out of the box, through the faces of 10 of its 24 elements
  ff.updateRotations(x);
  EXPECT_EQ(ff.invertedElementCount(), 10);
  ASSERT_TRUE(relax(ff, x, fixedNode, 0.05 * e, 200));
  EXPECT_LT((x - positionsOf(m)).norm(), 1e-6);
  ff.updateRotations(x);
  EXPECT_EQ(ff.invertedElementCount(), 0);
}

TEST(TetForceField, BadInputIsReportedByName) {
  const ne::TetMesh good = ne::makeBoxTetMesh(ne::Vec3(0.02, 0.01, 0.01), {2, 1, 1});
  const auto expectError = [](const ne::TetMesh& m, std::vector<ne::ElasticMaterial> mats,
                              const std::string& part) {
    const auto r = Field::create(m, std::move(mats));
    ASSERT_FALSE(r.ok()) << "expected: " << part;
    EXPECT_NE(r.error().find(part), std::string::npos) << r.error();
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expectError(good, {{-5.0, 0.3}}, "youngModulus = -5");
  expectError(good, {{0.0, 0.3}}, "youngModulus = 0");
  expectError(good, {{nan, 0.3}}, "youngModulus = nan");
  expectError(good, {{1e3, 0.5}}, "poissonRatio = 0.5");
  expectError(good, {{1e3, -1.0}}, "poissonRatio = -1");
  expectError(good, {{1e3, nan}}, "poissonRatio = nan");
  expectError(good, {{1e3, 0.3}, {1e3, 0.7}}, "tissue region 1: poissonRatio = 0.7");
  expectError(good, {}, "no elastic material");
  ne::TetMesh regions = good;
  regions.regions.assign(good.tets.size(), 0);
  regions.regions[5] = 2;
  expectError(regions, {{1e3, 0.3}, {2e3, 0.3}}, "tetrahedron 5 is in region 2");
  ne::TetMesh inverted = good;
  std::swap(inverted.tets[4][2], inverted.tets[4][3]);
  expectError(inverted, {{1e3, 0.3}}, "tetrahedron 4");
  ne::TetMesh flat = good;
  flat.nodes[flat.tets[2][3]] = flat.nodes[flat.tets[2][0]];  // collapses element 2 (and neighbours)
  expectError(flat, {{1e3, 0.3}}, "degenerate");
  ne::TetMesh nanNode = good;
  nanNode.nodes[3].z() = nan;
  expectError(nanNode, {{1e3, 0.3}}, "node 3");
}
