#include "needlesteer/engine/corotational_tetra_force_field.hpp"

#include "polar_rotations.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <string>

namespace needlesteer::engine {
namespace {

using Mat34 = Eigen::Matrix<double, 3, 4>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat6x12 = Eigen::Matrix<double, 6, 12>;

// Strain-displacement matrix C of eq. (2), Voigt order xx yy zz xy yz zx with engineering shears.
Mat6x12 strainDisplacement(const Mat34& grad) {
  Mat6x12 b = Mat6x12::Zero();
  for (int a = 0; a < 4; ++a) {
    const double gx = grad(0, a), gy = grad(1, a), gz = grad(2, a);
    const int c = 3 * a;
    b(0, c) = gx;
    b(1, c + 1) = gy;
    b(2, c + 2) = gz;
    b(3, c) = gy, b(3, c + 1) = gx;
    b(4, c + 1) = gz, b(4, c + 2) = gy;
    b(5, c) = gz, b(5, c + 2) = gx;
  }
  return b;
}

// Stress-strain matrix D of eq. (2), isotropic.
Mat6 stressStrain(double lambda, double mu) {
  Mat6 d = Mat6::Zero();
  d.topLeftCorner<3, 3>().setConstant(lambda);
  d.diagonal() << lambda + 2 * mu, lambda + 2 * mu, lambda + 2 * mu, mu, mu, mu;
  return d;
}

// Polar rotation of F from its SVD, a proper rotation even when det F <= 0.
Mat3 svdRotation(const Mat3& f) {
  const Eigen::JacobiSVD<Mat3, Eigen::NoQRPreconditioner> svd(f, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 u = svd.matrixU();
  const Mat3& v = svd.matrixV();
  if ((u * v.transpose()).determinant() < 0.0) u.col(2) = -u.col(2);  // singular values sorted decreasing
  return u * v.transpose();
}

// Polar factor of y by Higham's scaled Newton iteration X <- (g X + X^-T / g) / 2, which converges
// quadratically to the same U V^T as the SVD while det y > 0. Started from R_prev^T F, that is close to
// the stretch, it takes about three iterations: several times cheaper than a JacobiSVD.
// Returns false (y nearly singular or inverted, or no convergence) so that the caller uses the SVD.
bool newtonPolar(const Mat3& y, Mat3& q) {
  const double scale = y.squaredNorm() / 3.0;
  if (!(y.determinant() > 1e-6 * scale * std::sqrt(scale))) return false;
  q = y;
  double step = 1.0;
  for (int it = 0; it < 12; ++it) {
    Mat3 cof;  // cofactor matrix: X^-T = cof / det X
    cof.col(0) = q.col(1).cross(q.col(2));
    cof.col(1) = q.col(2).cross(q.col(0));
    cof.col(2) = q.col(0).cross(q.col(1));
    const double det = q.col(0).dot(cof.col(0));
    if (!(det > 0.0)) return false;
    const double invDet = 1.0 / det;
    // g = (|X^-1| / |X|)^(1/2) speeds up the first iterations of a large stretch; near the end g ~ 1.
    const double g = step > 1e-4 ? std::sqrt(std::sqrt(cof.squaredNorm() / q.squaredNorm()) * invDet) : 1.0;
    const Mat3 next = (0.5 * g) * q + (0.5 * invDet / g) * cof;
    step = (next - q).squaredNorm();
    q = next;
    if (step < 1e-16) return true;  // quadratic: the error of `next` is about step < 1e-16
  }
  return false;
}

}  // namespace

Result<CorotationalTetraForceField> CorotationalTetraForceField::create(
    const TetMesh& rest, std::vector<ElasticMaterial> perRegion) {
  if (Status s = rest.validate(); !s) return makeError("tissue mesh: " + s.error());
  if (perRegion.empty()) return makeError("tissue: no elastic material given");
  for (size_t r = 0; r < perRegion.size(); ++r) {
    if (Status s = perRegion[r].validate("tissue region " + std::to_string(r)); !s)
      return makeError(s.error());
  }
  CorotationalTetraForceField ff;
  ff.rest_ = rest;
  const int ne = rest.tetCount();
  ff.elements_.resize(static_cast<size_t>(ne));
  ff.restStiffness_.resize(static_cast<size_t>(ne));
  for (int e = 0; e < ne; ++e) {
    const int region = rest.region(e);
    if (region >= static_cast<int>(perRegion.size())) {
      return makeError("tissue mesh: tetrahedron " + std::to_string(e) + " is in region " +
                       std::to_string(region) + " but only " + std::to_string(perRegion.size()) +
                       " material(s) are given");
    }
    Element& el = ff.elements_[static_cast<size_t>(e)];
    el.nodes = rest.tets[static_cast<size_t>(e)];
    const Vec3& x0 = rest.nodes[static_cast<size_t>(el.nodes[0])];
    Mat3 dm;  // rest edge matrix Dm = [x1 - x0, x2 - x0, x3 - x0]
    for (int c = 0; c < 3; ++c)
      dm.col(c) = rest.nodes[static_cast<size_t>(el.nodes[static_cast<size_t>(c + 1)])] - x0;
    const Mat3 dmInv = dm.inverse();
    el.grad.rightCols<3>() = dmInv.transpose();  // grad N_i = row i of Dm^-1
    el.grad.col(0) = -el.grad.rightCols<3>().rowwise().sum();
    el.volume = dm.determinant() / 6.0;
    el.lambda = perRegion[static_cast<size_t>(region)].lameLambda();
    el.mu = perRegion[static_cast<size_t>(region)].lameMu();
    const Mat6x12 b = strainDisplacement(el.grad);
    ff.restStiffness_[static_cast<size_t>(e)] =
        el.volume * b.transpose() * stressStrain(el.lambda, el.mu) * b;
  }

  // Pattern: every 3x3 block (m, n) with m, n in a common element, so each column of node n holds
  // the rows of all its neighbours (itself included), in increasing order.
  const int nn = rest.nodeCount();
  std::vector<std::vector<int>> neighbours(static_cast<size_t>(nn));
  for (const auto& el : ff.elements_) {
    for (int a : el.nodes)
      neighbours[static_cast<size_t>(a)].insert(neighbours[static_cast<size_t>(a)].end(), el.nodes.begin(),
                                                el.nodes.end());
  }
  ff.columnStride_.resize(static_cast<size_t>(nn));
  std::vector<Eigen::Triplet<double>> ones;
  for (int n = 0; n < nn; ++n) {
    auto& nb = neighbours[static_cast<size_t>(n)];
    nb.push_back(n);  // an unused node still gets its diagonal so a regularised system stays solvable
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
    ff.columnStride_[static_cast<size_t>(n)] = 3 * static_cast<int>(nb.size());
    for (int m : nb) {
      for (int j = 0; j < 3; ++j) {
        for (int i = 0; i < 3; ++i) ones.emplace_back(3 * m + i, 3 * n + j, 1.0);
      }
    }
  }
  ff.pattern_.resize(3 * nn, 3 * nn);
  ff.pattern_.setFromTriplets(ones.begin(), ones.end());
  ff.pattern_.makeCompressed();
  const auto offsetOf = [&ff](int row, int col) {
    const int* inner = ff.pattern_.innerIndexPtr();
    const int* begin = inner + ff.pattern_.outerIndexPtr()[col];
    const int* end = inner + ff.pattern_.outerIndexPtr()[col + 1];
    return static_cast<int>(std::lower_bound(begin, end, row) - inner);
  };
  ff.blockOffset_.resize(static_cast<size_t>(ne));
  for (int e = 0; e < ne; ++e) {
    const auto& nodes = ff.elements_[static_cast<size_t>(e)].nodes;
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b < 4; ++b)
        ff.blockOffset_[static_cast<size_t>(e)][static_cast<size_t>(4 * a + b)] =
            offsetOf(3 * nodes[static_cast<size_t>(a)], 3 * nodes[static_cast<size_t>(b)]);
    }
  }
  ff.pattern_.coeffs().setZero();
  return ff;
}

Mat3 CorotationalTetraForceField::deformationGradient(const Element& el, const Positions& x) const {
  Mat34 xe;
  for (int a = 0; a < 4; ++a) xe.col(a) = x.col(el.nodes[static_cast<size_t>(a)]);
  return xe * el.grad.transpose();  // F = sum_a x_a grad N_a^T = Ds Dm^-1
}

Mat3 CorotationalTetraForceField::localStress(const Element& el, const Positions& x) const {
  const Mat3 g = el.rotation.transpose() * deformationGradient(el, x);  // R^T F = I + grad of R^T x - x0
  return stressOfStretch(el, 0.5 * (g + g.transpose()));
}

Mat3 CorotationalTetraForceField::stressOfStretch(const Element& el, const Mat3& stretch) {
  const Mat3 eps = stretch - Mat3::Identity();
  return el.lambda * eps.trace() * Mat3::Identity() + 2.0 * el.mu * eps;
}

void CorotationalTetraForceField::addElementForce(const Element& el, const Mat3& localStress,
                                                  Eigen::Ref<Eigen::VectorXd> f) {
  // K0 (R^T x_e - x0_e) = V B^T D B u = V sigma grad N_a per node: the same product as eq. (4) without
  // the 12x12 matrix, since B u is the linear strain sym(R^T F) - I of the co-rotated displacement.
  const Mat34 fe = -el.volume * (el.rotation * localStress) * el.grad;
  for (int a = 0; a < 4; ++a) f.segment<3>(3 * el.nodes[static_cast<size_t>(a)]) += fe.col(a);
}

void CorotationalTetraForceField::updateRotations(const Positions& x) {
  assert(x.cols() == nodeCount());
  invertedCount_ = 0;
  // A few elements at a time from their previous rotations (polar_rotations.hpp); an element that is
  // inverted, or that the batch leaves unconverged, goes through the polar iteration, then the SVD.
  constexpr int kBatch = kPolarLanes;
  const int n = elementCount();
  for (int first = 0; first < n; first += kBatch) {
    const int count = std::min(kBatch, n - first);
    Mat3 f[kBatch], r[kBatch], stretch[kBatch];
    bool near[kBatch] = {};
    for (int k = 0; k < count; ++k) {
      const Element& el = elements_[static_cast<size_t>(first + k)];
      f[k] = deformationGradient(el, x);
      r[k] = el.rotation;
      near[k] = f[k].allFinite() && f[k].determinant() > 0.0;
      if (!near[k]) f[k] = r[k];  // a lane that converges at once; its result is not used
    }
    const unsigned converged = polarRotationsNear(f, r, count, stretch);
    for (int k = 0; k < count; ++k) {
      Element& el = elements_[static_cast<size_t>(first + k)];
      if (near[k] && (converged >> k & 1u)) {
        el.rotation = r[k];
        el.stretch = stretch[k];
        continue;
      }
      const Mat3 fe = near[k] ? f[k] : deformationGradient(el, x);
      if (!fe.allFinite()) {
        el.stretch.setConstant(std::numeric_limits<double>::quiet_NaN());  // as addForce(x) would give
        continue;
      }
      if (fe.determinant() <= 0.0) ++invertedCount_;
      // polar(F) = R_prev polar(R_prev^T F) for any rotation R_prev: a warm start, same result.
      Mat3 q;
      if (newtonPolar(el.rotation.transpose() * fe, q)) {
        el.rotation = el.rotation * q;
      } else {
        el.rotation = svdRotation(fe);
      }
      const Mat3 g = el.rotation.transpose() * fe;
      el.stretch = 0.5 * (g + g.transpose());
    }
  }
}

void CorotationalTetraForceField::copyRotations(std::vector<Mat3>& out) const {
  out.resize(elements_.size());
  for (size_t e = 0; e < elements_.size(); ++e) out[e] = elements_[e].rotation;
}

std::vector<Mat3> CorotationalTetraForceField::rotations() const {
  std::vector<Mat3> r;
  copyRotations(r);
  return r;
}

Status CorotationalTetraForceField::setRotations(const std::vector<Mat3>& rotations) {
  if (rotations.size() != elements_.size())
    return makeError("tissue state: " + std::to_string(rotations.size()) + " rotations for " +
                     std::to_string(elements_.size()) + " elements");
  for (size_t e = 0; e < elements_.size(); ++e) elements_[e].rotation = rotations[e];
  return {};
}

void CorotationalTetraForceField::addForce(const Positions& x, Eigen::Ref<Eigen::VectorXd> f) const {
  assert(x.cols() == nodeCount() && f.size() == dofCount());
  for (const auto& el : elements_) addElementForce(el, localStress(el, x), f);
}

void CorotationalTetraForceField::addForceAtLastRotations(Eigen::Ref<Eigen::VectorXd> f) const {
  assert(f.size() == dofCount());
  // As addForce(), with sym(RᵀF) from updateRotations() instead of from x again.
  for (const auto& el : elements_) addElementForce(el, stressOfStretch(el, el.stretch), f);
}

void CorotationalTetraForceField::addStiffness(std::vector<Eigen::Triplet<double>>& triplets, double scale,
                                               int dofOffset) const {
  triplets.reserve(triplets.size() + 144 * elements_.size());
  for (int e = 0; e < elementCount(); ++e) {
    const Element& el = elements_[static_cast<size_t>(e)];
    const Mat12& k0 = restStiffness_[static_cast<size_t>(e)];
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b < 4; ++b) {
        const Mat3 block =
            scale * el.rotation * k0.block<3, 3>(3 * a, 3 * b) * el.rotation.transpose();  // eq. (11)
        const int r0 = dofOffset + 3 * el.nodes[static_cast<size_t>(a)];
        const int c0 = dofOffset + 3 * el.nodes[static_cast<size_t>(b)];
        for (int j = 0; j < 3; ++j) {
          for (int i = 0; i < 3; ++i) triplets.emplace_back(r0 + i, c0 + j, block(i, j));
        }
      }
    }
  }
}

Mat12 CorotationalTetraForceField::fullTangent(int e) const {
  const Element& el = elements_[static_cast<size_t>(e)];
  const Mat3& r = el.rotation;
  const Mat3& s = el.stretch;
  Mat12 k;
  const Mat3 spin = s.trace() * Mat3::Identity() - s;  // (tr S I − S) ω = v for δR = R [ω]×
  const double scaleOfS = std::max(s.norm(), 1e-300);
  if (!s.allFinite() || !(std::abs(spin.determinant()) > 1e-8 * scaleOfS * scaleOfS * scaleOfS)) {
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        k.block<3, 3>(3 * a, 3 * b) = r * restStiffness_[static_cast<size_t>(e)].block<3, 3>(3 * a, 3 * b) * r.transpose();
    return k;
  }
  const Mat3 spinInv = spin.inverse();
  const Mat3 sigma = stressOfStretch(el, s);  // local (co-rotated) stress at the stretch
  // Column (b, i): δF = e_i g_bᵀ, Y = Rᵀ δF = (Rᵀ e_i) g_bᵀ, skew(Y) = ½ [g_b × Rᵀ e_i]×.
  for (int b = 0; b < 4; ++b) {
    const Vec3 gb = el.grad.col(b);
    for (int i = 0; i < 3; ++i) {
      const Vec3 ri = r.row(i).transpose();
      const Mat3 y = ri * gb.transpose();
      const Vec3 omega = spinInv * gb.cross(ri);
      const Mat3 w = skew(omega);
      const Mat3 ds = y - w * s;                          // δ(RᵀF), symmetric to rounding
      const Mat3 dsSym = 0.5 * (ds + ds.transpose());
      const Mat3 dsigma = el.lambda * dsSym.trace() * Mat3::Identity() + 2.0 * el.mu * dsSym;
      const Mat3 dp = r * (w * sigma + dsigma);           // δP of P = R σ
      for (int a = 0; a < 4; ++a) k.block<3, 1>(3 * a, 3 * b + i) = el.volume * dp * el.grad.col(a);
    }
  }
  return 0.5 * (k + k.transpose());  // the Hessian of the co-rotated energy: symmetric up to rounding
}

Status CorotationalTetraForceField::assembleInto(Eigen::SparseMatrix<double>& k, double scale,
                                                 TissueTangent tangent) const {
  if (k.rows() != pattern_.rows() || k.cols() != pattern_.cols() || !k.isCompressed() ||
      k.nonZeros() != pattern_.nonZeros()) {
    return makeError("tissue stiffness: the matrix does not have the pattern of stiffnessPattern()");
  }
  double* values = k.valuePtr();
  std::fill(values, values + k.nonZeros(), 0.0);
  if (tangent == TissueTangent::full) {
    for (size_t e = 0; e < elements_.size(); ++e) {
      const Mat12 ke = scale * fullTangent(static_cast<int>(e));
      const Element& el = elements_[e];
      const auto& off = blockOffset_[e];
      for (int a = 0; a < 4; ++a) {
        for (int b = 0; b < 4; ++b) {
          const int strideB = columnStride_[static_cast<size_t>(el.nodes[static_cast<size_t>(b)])];
          double* ab = values + off[static_cast<size_t>(4 * a + b)];
          for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 3; ++i) ab[j * strideB + i] += ke(3 * a + i, 3 * b + j);
        }
      }
    }
    return Status::success();
  }
  // For isotropic D, block (a, b) of K0 is V (lambda g_a g_b^T + mu g_b g_a^T + mu g_a.g_b I), so
  // R K0_ab R^T needs only h = R g: the same numbers as eq. (11) at a third of the cost.
  for (size_t e = 0; e < elements_.size(); ++e) {
    const Element& el = elements_[e];
    const Mat34 h = el.rotation * el.grad;
    const double sl = scale * el.volume * el.lambda, sm = scale * el.volume * el.mu;
    const auto& off = blockOffset_[e];
    for (int a = 0; a < 4; ++a) {
      const int strideA = columnStride_[static_cast<size_t>(el.nodes[static_cast<size_t>(a)])];
      for (int b = a; b < 4; ++b) {
        const int strideB = columnStride_[static_cast<size_t>(el.nodes[static_cast<size_t>(b)])];
        Mat3 block = sl * h.col(a) * h.col(b).transpose() + sm * h.col(b) * h.col(a).transpose();
        block.diagonal().array() += sm * el.grad.col(a).dot(el.grad.col(b));
        double* ab = values + off[static_cast<size_t>(4 * a + b)];
        for (int j = 0; j < 3; ++j) {
          for (int i = 0; i < 3; ++i) ab[j * strideB + i] += block(i, j);
        }
        if (b == a) continue;
        double* ba = values + off[static_cast<size_t>(4 * b + a)];  // block (b, a) = block (a, b)^T
        for (int j = 0; j < 3; ++j) {
          for (int i = 0; i < 3; ++i) ba[j * strideA + i] += block(j, i);
        }
      }
    }
  }
  return Status::success();
}

Mat3 CorotationalTetraForceField::stress(int e, const Positions& x) const {
  const Element& el = elements_[static_cast<size_t>(e)];
  return el.rotation * localStress(el, x) * el.rotation.transpose();
}

std::vector<double> CorotationalTetraForceField::vonMisesStress(const Positions& x) const {
  std::vector<double> out;
  out.reserve(elements_.size());
  for (const auto& el : elements_) {
    const Mat3 s = localStress(el, x);  // invariant under the rotation
    const double d = (s(0, 0) - s(1, 1)) * (s(0, 0) - s(1, 1)) + (s(1, 1) - s(2, 2)) * (s(1, 1) - s(2, 2)) +
                     (s(2, 2) - s(0, 0)) * (s(2, 2) - s(0, 0));
    const double shear = s(0, 1) * s(0, 1) + s(1, 2) * s(1, 2) + s(2, 0) * s(2, 0);
    out.push_back(std::sqrt(0.5 * d + 3.0 * shear));
  }
  return out;
}

}  // namespace needlesteer::engine
