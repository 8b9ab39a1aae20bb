#include "needlesteer/engine/corotational_beam_model.hpp"

#include <cmath>
#include <sstream>
#include <utility>

namespace needlesteer::engine {
namespace {

using Mat7x12 = Eigen::Matrix<double, 7, 12>;
using Mat3x12 = Eigen::Matrix<double, 3, 12>;

// Unit quaternion of the rotation vector θ; the small-angle branch keeps it finite at θ = 0.
Quat expMap(const Vec3& theta) {
  const double a = theta.norm();
  const double k = a < 1e-8 ? 0.5 - a * a / 48.0 : std::sin(0.5 * a) / a;
  return Quat(std::cos(0.5 * a), k * theta.x(), k * theta.y(), k * theta.z());
}

// Rotation vector of a unit quaternion, angle in [0, π].
Vec3 logMap(const Quat& q) {
  const double sign = q.w() < 0.0 ? -1.0 : 1.0;
  const Vec3 v = sign * q.vec();
  const double w = sign * q.w();
  const double s = v.norm();
  if (s < 1e-300) return Vec3::Zero();
  return (2.0 * std::atan2(s, w) / s) * v;
}

// β of J⁻¹(θ) = I − ½[θ]× + β[θ]×², the inverse left Jacobian of SO(3).
double jacobianBeta(double a) {
  if (a < 1e-2) return 1.0 / 12.0 + a * a / 720.0 + a * a * a * a / 30240.0;
  return 1.0 / (a * a) - (1.0 + std::cos(a)) / (2.0 * a * std::sin(a));
}

// δ(exp θ) = exp(J δθ) exp θ  ⇒  δθ = J⁻¹ δφ.
Mat3 leftJacobianInverse(const Vec3& theta) {
  const Mat3 s = skew(theta);
  return Mat3::Identity() - 0.5 * s + jacobianBeta(theta.norm()) * s * s;
}

// ∂(J⁻ᵀ(θ) m)/∂θ, dropping the O(θ³) derivative of β.
Mat3 jacobianInverseTransposeDerivative(const Vec3& theta, const Vec3& m) {
  return -0.5 * skew(m) - jacobianBeta(theta.norm()) * (skew(theta.cross(m)) + skew(theta) * skew(m));
}

// δω_node − δω_e for node 0 (a) or 1 (b) of a beam, from the frame spin W.
Mat3x12 relativeSpin(const Mat3x12& spin, int node) {
  Mat3x12 rel = -spin;
  rel.middleCols<3>(3 + 6 * node) += Mat3::Identity();
  return rel;
}

// The corotated element frame: the SLERP mid-rotation of both (rest-corrected) nodal frames, turned
// minimally so that its x axis follows the chord. Symmetric in the two nodes.
Quat elementFrame(const Quat& qa, const Quat& qb, const Vec3& chordDirection) {
  Quat rel = qa.conjugate() * qb;
  const Quat mid = (qa * expMap(0.5 * logMap(rel))).normalized();
  const Vec3 midAxis = mid * Vec3::UnitX();
  return (Quat::FromTwoVectors(midAxis, chordDirection) * mid).normalized();
}

std::string beamLengthMessage(int e, double length) {
  std::ostringstream s;
  s << "beam " << e << " has length " << length << " m: nodes " << e << " and " << e + 1
    << " coincide or are not finite";
  return s.str();
}

}  // namespace

// Everything one beam needs from the current configuration.
struct CorotationalBeamModel::Kinematics {
  Vec3 e1;
  double length = 0.0;
  Mat3 frame;        // R_e, columns = element axes in world
  Vec7 deformation;  // d = [l − L0, θa, θb] (θ in the element frame)
  Mat3x12 spin;      // δω_e = W δx: the element frame's spin
  Mat7x12 b;         // δd = B δx: the virtual deformations of the 12 world DoFs
};

CorotationalBeamModel::CorotationalBeamModel(const NeedleProperties& props, Eigen::Matrix3Xd positions,
                                             std::vector<Quat> orientations, std::vector<Beam> beams)
    : props_(props), positions_(std::move(positions)), orientations_(std::move(orientations)),
      beams_(std::move(beams)) {}

Result<CorotationalBeamModel> CorotationalBeamModel::create(const NeedleProperties& props,
                                                            const Vec3& basePosition,
                                                            const Quat& baseOrientation) {
  if (Status st = props.validate(); !st) return makeError(st.error());
  if (!basePosition.allFinite()) return makeError("needle basePosition is not finite");
  const double n = baseOrientation.norm();
  if (!std::isfinite(n) || n < 1e-12) return makeError("needle baseOrientation is not a valid quaternion");
  const Vec3 axis = baseOrientation.normalized() * Vec3::UnitX();
  Eigen::Matrix3Xd x(3, props.beamCount + 1);
  for (int i = 0; i <= props.beamCount; ++i) {
    x.col(i) = basePosition + axis * (props.length * i / props.beamCount);
  }
  return createFromPositions(props, x, baseOrientation);
}

Result<CorotationalBeamModel> CorotationalBeamModel::createFromPositions(const NeedleProperties& props,
                                                                         const Eigen::Matrix3Xd& restPositions,
                                                                         const Quat& baseOrientation) {
  if (Status st = props.validateSection(); !st) return makeError(st.error());
  const int nodes = static_cast<int>(restPositions.cols());
  if (nodes < 2) return makeError("a needle needs at least 2 nodes (got " + std::to_string(nodes) + ")");
  const double qn = baseOrientation.norm();
  if (!std::isfinite(qn) || qn < 1e-12) return makeError("needle baseOrientation is not a valid quaternion");

  double total = 0.0;
  for (int e = 0; e + 1 < nodes; ++e) total += (restPositions.col(e + 1) - restPositions.col(e)).norm();
  const BeamSection section = props.section();
  std::vector<Beam> beams;
  std::vector<Vec3> chords;
  for (int e = 0; e + 1 < nodes; ++e) {
    const Vec3 chord = restPositions.col(e + 1) - restPositions.col(e);
    const double l = chord.norm();
    // Reject a beam that is zero against the needle's size: its frame would be undefined.
    if (!std::isfinite(l) || !std::isfinite(total) || !(l > 1e-9 * total)) {
      return makeError(beamLengthMessage(e, l));
    }
    auto beam = TimoshenkoBeam::create(section, l, e);
    if (!beam) return makeError(beam.error());
    beams.push_back(Beam{*beam, Quat::Identity(), Quat::Identity()});
    chords.push_back(chord / l);
  }

  // Node tangents: the beam direction at the ends, the mean of both beams inside.
  std::vector<Quat> q(static_cast<std::size_t>(nodes));
  Vec3 previous = baseOrientation.normalized() * Vec3::UnitX();
  Quat frame = baseOrientation.normalized();
  for (int i = 0; i < nodes; ++i) {
    Vec3 t = i == 0 ? chords.front() : i == nodes - 1 ? chords.back() : Vec3(chords[i - 1] + chords[i]);
    if (t.norm() < 1e-12) t = chords[static_cast<std::size_t>(i)];  // a beam folded back on itself
    t.normalize();
    frame = (Quat::FromTwoVectors(previous, t) * frame).normalized();
    q[static_cast<std::size_t>(i)] = frame;
    previous = t;
  }

  // Rest offsets so that the rest shape carries no deformation.
  for (int e = 0; e + 1 < nodes; ++e) {
    const Quat& qa = q[static_cast<std::size_t>(e)];
    const Quat& qb = q[static_cast<std::size_t>(e + 1)];
    const Quat re = elementFrame(qa, qb, chords[static_cast<std::size_t>(e)]);
    beams[static_cast<std::size_t>(e)].offsetA = qa.conjugate() * re;
    beams[static_cast<std::size_t>(e)].offsetB = qb.conjugate() * re;
  }
  return CorotationalBeamModel(props, restPositions, std::move(q), std::move(beams));
}

Vec3 CorotationalBeamModel::tipDirection() const { return orientations_.back() * Vec3::UnitX(); }

CorotationalBeamModel::Kinematics CorotationalBeamModel::kinematics(int e) const {
  const Beam& beam = beams_[static_cast<std::size_t>(e)];
  const Quat qa = orientation(e) * beam.offsetA;
  const Quat qb = orientation(e + 1) * beam.offsetB;
  Kinematics k;
  const Vec3 chord = positions_.col(e + 1) - positions_.col(e);
  k.length = chord.norm();
  // A collapsed beam keeps a frame (its mid-frame axis) rather than producing a NaN.
  const double l = std::max(k.length, 1e-12 * beam.stiffness.length());
  k.e1 = k.length > 0.0 ? Vec3(chord / k.length) : Vec3(qa * Vec3::UnitX());
  const Quat qe = elementFrame(qa, qb, k.e1);
  k.frame = qe.toRotationMatrix();
  const Vec3 thetaA = logMap(qe.conjugate() * qa);
  const Vec3 thetaB = logMap(qe.conjugate() * qb);
  k.deformation << k.length - beam.stiffness.length(), thetaA, thetaB;

  // Spin of the element frame: the chord's rotation across it, the mean nodal spin about it (exact
  // for rigid motions, so rigid motions deform nothing and internal forces balance exactly).
  const Mat3 axial = 0.5 * k.e1 * k.e1.transpose();
  k.spin << -skew(k.e1) / l, axial, skew(k.e1) / l, axial;
  k.b.setZero();
  k.b.block<1, 3>(0, 0) = -k.e1.transpose();
  k.b.block<1, 3>(0, 6) = k.e1.transpose();
  k.b.middleRows<3>(1) = leftJacobianInverse(thetaA) * k.frame.transpose() * relativeSpin(k.spin, 0);
  k.b.middleRows<3>(4) = leftJacobianInverse(thetaB) * k.frame.transpose() * relativeSpin(k.spin, 1);
  return k;
}

void CorotationalBeamModel::addForce(Eigen::Ref<VecX> f) const {
  for (int e = 0; e < beamCount(); ++e) {
    const Kinematics k = kinematics(e);
    // Eq. 4 in co-rotational form: f_e = −Bᵀ K d, B carrying the element rotation R_e.
    const Vec12 g = k.b.transpose() * (beam(e).naturalStiffness() * k.deformation);
    f.segment<12>(dofsPerNode * e) -= g;
  }
}

double CorotationalBeamModel::strainEnergy() const {
  double energy = 0.0;
  for (int e = 0; e < beamCount(); ++e) {
    const Kinematics k = kinematics(e);
    energy += 0.5 * k.deformation.dot(beam(e).naturalStiffness() * k.deformation);
  }
  return energy;
}

void CorotationalBeamModel::addStiffness(std::vector<Eigen::Triplet<double>>& triplets, BeamTangent tangent,
                                         int dofOffset) const {
  for (int e = 0; e < beamCount(); ++e) {
    const Mat12 kt = beamStiffness(e, tangent);
    // Every entry, zeros included: the sparsity pattern stays the same from step to step, so a
    // caller can analyse it once.
    const int base = dofOffset + dofsPerNode * e;
    for (int j = 0; j < 12; ++j) {
      for (int i = 0; i < 12; ++i) triplets.emplace_back(base + i, base + j, kt(i, j));
    }
  }
}

Mat12 CorotationalBeamModel::beamStiffness(int e, BeamTangent tangent) const {
  const Kinematics k = kinematics(e);
  const Mat7& kn = beam(e).naturalStiffness();
  Mat12 kt = k.b.transpose() * kn * k.b;  // eq. 11
  if (tangent == BeamTangent::full) {
    const Vec7 s = kn * k.deformation;
    const Vec3 thetaA = k.deformation.segment<3>(1);
    const Vec3 thetaB = k.deformation.segment<3>(4);
    // World moments M = R_e J⁻ᵀ m and their variation at fixed natural forces.
    const Mat3 jA = leftJacobianInverse(thetaA);
    const Mat3 jB = leftJacobianInverse(thetaB);
    const Vec3 mA = k.frame * jA.transpose() * s.segment<3>(1);
    const Vec3 mB = k.frame * jB.transpose() * s.segment<3>(4);
    const double l = std::max(k.length, 1e-12 * beam(e).length());
    Mat3x12 dx = Mat3x12::Zero();  // δ(x_b − x_a)
    dx.leftCols<3>() = -Mat3::Identity();
    dx.middleCols<3>(6) = Mat3::Identity();
    const Mat3 hA = k.frame * jacobianInverseTransposeDerivative(thetaA, s.segment<3>(1)) * jA *
                    k.frame.transpose();
    const Mat3 hB = k.frame * jacobianInverseTransposeDerivative(thetaB, s.segment<3>(4)) * jB *
                    k.frame.transpose();
    const Mat3x12 dmA = -skew(mA) * k.spin + hA * relativeSpin(k.spin, 0);
    const Mat3x12 dmB = -skew(mB) * k.spin + hB * relativeSpin(k.spin, 1);
    const Vec3 sum = mA + mB;
    const Mat3x12 dSum = dmA + dmB;
    const Mat3x12 de1 = (Mat3::Identity() - k.e1 * k.e1.transpose()) * dx / l;
    const double tau = k.e1.dot(sum);
    const Eigen::Matrix<double, 1, 12> dTau = sum.transpose() * de1 + k.e1.transpose() * dSum;
    const Mat3x12 dgXb = s(0) * de1 - (k.e1.cross(sum) / (l * l)) * (k.e1.transpose() * dx) -
                         skew(sum) * de1 / l + skew(k.e1) * dSum / l;
    kt.middleRows<3>(0) -= dgXb;
    kt.middleRows<3>(3) += dmA - 0.5 * k.e1 * dTau - 0.5 * tau * de1;
    kt.middleRows<3>(6) += dgXb;
    kt.middleRows<3>(9) += dmB - 0.5 * k.e1 * dTau - 0.5 * tau * de1;
  }
  return kt;
}

void CorotationalBeamModel::applyIncrement(const Eigen::Ref<const VecX>& dx, double scale) {
  for (int i = 0; i < nodeCount(); ++i) {
    positions_.col(i) += scale * dx.segment<3>(dofsPerNode * i);
    Quat& q = orientations_[static_cast<std::size_t>(i)];
    q = (expMap(scale * dx.segment<3>(dofsPerNode * i + 3)) * q).normalized();
  }
}

Status CorotationalBeamModel::restoreState(const BeamState& state) {
  if (state.positions.cols() != nodeCount() || state.orientations.size() != orientations_.size()) {
    return makeError("needle state has " + std::to_string(state.positions.cols()) + " nodes, the model " +
                     std::to_string(nodeCount()));
  }
  if (!state.positions.allFinite()) return makeError("needle state has non-finite node positions");
  for (std::size_t i = 0; i < state.orientations.size(); ++i) {
    const double n = state.orientations[i].norm();
    if (!std::isfinite(n) || n < 1e-12) {
      return makeError("needle state has an invalid orientation at node " + std::to_string(i));
    }
  }
  positions_ = state.positions;
  // A saved state is restored bit for bit (replay must be exact); only a foreign one is renormalised.
  for (std::size_t i = 0; i < orientations_.size(); ++i) {
    const Quat& q = state.orientations[i];
    orientations_[i] = std::abs(q.norm() - 1.0) < 1e-12 ? q : q.normalized();
  }
  return Status::success();
}

}  // namespace needlesteer::engine
