#include "needlesteer/engine/needle_insertion.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace needlesteer::engine {

namespace {
// Two unit vectors completing d into an orthonormal basis.
std::pair<Vec3, Vec3> orthonormalPair(const Vec3& d) {
  const Vec3 helper = std::abs(d.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 u = d.cross(helper).normalized();
  return {u, d.cross(u)};
}
}  // namespace

Status InsertionParameters::validate() const {
  std::ostringstream s;
  auto check = [&s](bool ok, const char* name, double v, const char* rule) {
    if (!ok && s.tellp() == 0) s << "insertion parameter " << name << " = " << v << " " << rule;
  };
  check(std::isfinite(punctureForce) && punctureForce > 0, "puncture_force (p_f)", punctureForce, "must be > 0 N");
  check(std::isfinite(surfaceFriction) && surfaceFriction >= 0, "surface_friction (mu_s)", surfaceFriction,
        "must be >= 0");
  check(std::isfinite(axialResistance) && axialResistance >= 0 && axialResistance <= 1, "mu_n", axialResistance,
        "must be in [0, 1]");
  check(std::isfinite(spacing) && spacing > 0, "d_n", spacing, "must be > 0 m");
  check(!std::isnan(shaftFriction) && std::isfinite(shaftFriction), "shaft_friction", shaftFriction,
        "must be a finite number of N/m (< 0: from mu_n)");
  check(std::isfinite(contactDistance) && contactDistance > 0, "contact_distance", contactDistance, "must be > 0 m");
  check(std::isfinite(activationLength) && activationLength >= 0, "activation_length", activationLength,
        "must be >= 0 m");
  if (s.tellp() != 0) return makeError(s.str());
  return {};
}

double InsertionParameters::shaftFrictionPerLength() const {
  if (shaftFriction >= 0) return shaftFriction;
  if (axialResistance >= 1) return std::numeric_limits<double>::infinity();
  return axialResistance / (1.0 - axialResistance) * punctureForce / spacing;
}

NeedleInsertion::NeedleInsertion(std::vector<std::array<int, 4>> tets, std::vector<std::array<int, 3>> surface,
                                 InsertionParameters params, const Eigen::Matrix3Xd& rest)
    : tets_(std::move(tets), rest), surface_(std::move(surface), rest), params_(params) {
  nodeTriangles_.resize(static_cast<size_t>(rest.cols()));
  const auto& triangles = surface_.triangles();
  for (size_t t = 0; t < triangles.size(); ++t)
    for (int n : triangles[t]) nodeTriangles_[static_cast<size_t>(n)].push_back(static_cast<int>(t));
}

Vec3 NeedleInsertion::smoothNormal(const SurfacePoint& q, const Eigen::Matrix3Xd& x) const {
  const auto& triangles = surface_.triangles();
  Vec3 n = Vec3::Zero();
  for (int k = 0; k < 3; ++k) {
    Vec3 nodeNormal = Vec3::Zero();
    for (int t : nodeTriangles_[static_cast<size_t>(q.nodes[static_cast<size_t>(k)])]) {
      const auto& tri = triangles[static_cast<size_t>(t)];
      nodeNormal += (x.col(tri[1]) - x.col(tri[0])).cross(x.col(tri[2]) - x.col(tri[0]));  // 2 × area × normal
    }
    n += q.weights[static_cast<size_t>(k)] * nodeNormal.normalized();
  }
  return n.allFinite() && n.norm() > 0 ? Vec3(n.normalized()) : q.normal;
}

ShaftPoint NeedleInsertion::projectOnShaft(const CorotationalBeamModel& needle, const Vec3& p) {
  ShaftPoint best;
  double bestDistance = std::numeric_limits<double>::infinity();
  for (int e = 0; e < needle.nodeCount() - 1; ++e) {
    const Vec3 a = needle.position(e), b = needle.position(e + 1);
    const Vec3 ab = b - a;
    const double s = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const Vec3 q = a + s * ab;
    const double d = (p - q).squaredNorm();
    if (d < bestDistance) {
      bestDistance = d;
      best = {e, s, q, ab.normalized()};
    }
  }
  return best;
}

void NeedleInsertion::define(ConstraintRows& rows, const ConstraintContext& ctx) {
  contactRow_ = -1;
  if (punctured_) defineSliding(rows, ctx);
  else defineContact(rows, ctx);
}

void NeedleInsertion::defineContact(ConstraintRows& rows, const ConstraintContext& ctx) {
  const int tip = ctx.needle.nodeCount() - 1;
  std::optional<SurfacePoint> closest;
  if (contactAnchor_) {  // the step's material point of the surface, where the tissue has taken it
    closest = contactAnchor_;
    closest->point = closest->position(ctx.tissue);
    const auto& tri = surface_.triangles()[static_cast<size_t>(closest->triangle)];
    const Vec3 facet = (ctx.tissue.col(tri[1]) - ctx.tissue.col(tri[0])).cross(ctx.tissue.col(tri[2]) - ctx.tissue.col(tri[0]));
    if (facet.norm() > 0) closest->normal = facet.normalized();
  } else {
    surface_.refit(ctx.tissue);  // the tissue has moved since the last step
    closest = surface_.closest(ctx.tissue, ctx.needle.tipPosition());
  }
  if (!closest) return;
  const Vec3 n = params_.smoothNormal ? smoothNormal(*closest, ctx.tissue) : closest->normal;
  const double gap = n.dot(ctx.needle.tipPosition() - closest->point);
  if (gap > params_.contactDistance || gap < -params_.contactDistance) return;
  if (!contactAnchor_) {
    contactAnchor_ = *closest;
    stepStartOffset_ = ctx.needle.tipPosition() - closest->point;
  }
  contact_ = *closest;
  contact_.normal = n;
  const auto [t1, t2] = orthonormalPair(n);
  contactRow_ = rows.beginBlock(ConstraintLaw::UnilateralFriction, 3, params_.surfaceFriction);
  Vec3 surfaceFree = Vec3::Zero();
  for (int k = 0; k < 3; ++k)
    surfaceFree += contact_.weights[static_cast<size_t>(k)] * ctx.tissueFreePosition(contact_.nodes[static_cast<size_t>(k)]);
  const Vec3 gapFree = ctx.needleFreePosition(tip) - surfaceFree;
  const Vec3 dirs[3] = {n, t1, t2};
  for (int r = 0; r < 3; ++r) {
    rows.needleTranslation(contactRow_ + r, tip, dirs[r], 1.0);
    rows.tissuePoint(contactRow_ + r, dirs[r], contact_.nodes.data(), contact_.weights.data(), 3, -1.0);
    // The tangential rows measure the relative slip over this step: zero at its start, where the
    // surface point is the tip's projection, and accumulated over its Newton iterations since, on the
    // surface's material point kept for the step (beginStep).
    rows.setDeltaFree(contactRow_ + r,
                      r == 0 ? dirs[r].dot(gapFree)
                             : dirs[r].dot(gapFree - (stepStartOffset_)));
  }
}

void NeedleInsertion::defineSliding(ConstraintRows& rows, const ConstraintContext& ctx) {
  const Vec3 tip = ctx.needle.tipPosition(), tipDir = ctx.needle.tipDirection();
  for (size_t i = 0; i < points_.size(); ++i) {
    const EmbeddedPoint& point = points_[i];
    const Vec3 p = point.position(ctx.tissue);
    // Not yet covered by the shaft by activationLength (see InsertionParameters): no rows yet. The
    // entry point acts at once: it holds the needle in the puncture (with μ_n = 1 it sticks there).
    // Each point carries the friction of the d_n of shaft it stands for.
    if (i > 0 && tipDir.dot(tip - p) < params_.activationLength) continue;
    if (anchors_.size() <= i) anchors_.resize(i + 1, ShaftPoint{-1, 0.0, Vec3::Zero(), Vec3::Zero()});
    ShaftPoint& sp = anchors_[i];
    if (sp.beam < 0) {
      sp = projectOnShaft(ctx.needle, p);
    } else {  // the step's material point, where the shaft has taken it
      const Vec3 a = ctx.needle.position(sp.beam), b = ctx.needle.position(sp.beam + 1);
      sp.position = a + sp.s * (b - a);
      sp.tangent = (b - a).normalized();
    }
    const auto [l1, l2] = orthonormalPair(sp.tangent);
    const int first =
        params_.axialLaw == InsertionParameters::AxialLaw::coulomb
            ? rows.beginBlock(ConstraintLaw::ShaftFriction, 3, params_.shaftFrictionPerLength() * params_.spacing)
            : rows.beginBlock(ConstraintLaw::Sliding, 3, params_.axialResistance);
    Vec3 tissueFree = Vec3::Zero();
    for (int k = 0; k < 4; ++k)
      tissueFree += point.weights[static_cast<size_t>(k)] * ctx.tissueFreePosition(point.nodes[static_cast<size_t>(k)]);
    const Vec3 needleFree =
        (1.0 - sp.s) * ctx.needleFreePosition(sp.beam) + sp.s * ctx.needleFreePosition(sp.beam + 1);
    const Vec3 dirs[3] = {sp.tangent, l1, l2};
    for (int r = 0; r < 3; ++r) {
      rows.needleTranslation(first + r, sp.beam, dirs[r], 1.0 - sp.s);
      rows.needleTranslation(first + r, sp.beam + 1, dirs[r], sp.s);
      rows.tissuePoint(first + r, dirs[r], point.nodes.data(), point.weights.data(), 4, -1.0);
      rows.setDeltaFree(first + r, dirs[r].dot(needleFree - tissueFree));
    }
  }
}

void NeedleInsertion::addPointAt(const Vec3& p, const Eigen::Matrix3Xd& tissue) {
  tets_.refit(tissue);  // only here: a point is added every d_n, not every step
  if (auto e = tets_.locate(tissue, p, 1e-6)) points_.push_back(*e);
}

void NeedleInsertion::update(const Eigen::VectorXd& lambda, const Eigen::Matrix3Xd& tissue,
                             const CorotationalBeamModel& needle) {
  contactForce_ = contactRow_ >= 0 ? lambda[contactRow_] : 0.0;
  const Vec3 tip = needle.tipPosition();
  if (!punctured_) {
    if (contactRow_ >= 0 && contactForce_ > params_.punctureForce) {
      punctured_ = true;
      points_.clear();
      anchors_.clear();
      // The first coupling point: just inside the surface where the tip touches it.
      const Vec3 entry = contact_.position(tissue) - 1e-6 * contact_.normal;
      addPointAt(entry, tissue);
    }
    return;
  }
  // Retraction: drop the points the tip has moved back behind.
  const Vec3 dir = needle.tipDirection();
  while (!points_.empty() && dir.dot(points_.back().position(tissue) - tip) > 0.0) points_.pop_back();
  if (anchors_.size() > points_.size()) anchors_.resize(points_.size());
  if (points_.empty()) {
    punctured_ = false;  // the needle has left the tissue
    return;
  }
  if ((tip - points_.back().position(tissue)).norm() >= params_.spacing) addPointAt(tip, tissue);
}

}  // namespace needlesteer::engine
