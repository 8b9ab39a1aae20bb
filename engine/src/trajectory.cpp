#include "needlesteer/engine/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "needlesteer/engine/spatial_index.hpp"

namespace needlesteer::engine {

namespace {
std::string describe(const Vec3& p) {
  std::ostringstream os;
  os << '(' << p.x() << ", " << p.y() << ", " << p.z() << ") m";
  return os.str();
}
}  // namespace

Result<Trajectory> Trajectory::embed(const std::vector<Vec3>& points, const std::vector<std::array<int, 4>>& tets,
                                     const Eigen::Matrix3Xd& restPositions, double tolerance) {
  if (points.size() < 2) return makeError("trajectory: needs at least 2 points, got " + std::to_string(points.size()));
  Trajectory t;
  t.points_.reserve(points.size());
  const TetLocator locator(tets, restPositions);  // built once: then O(log N) per point
  for (size_t j = 0; j < points.size(); ++j) {
    const Vec3& p = points[j];
    if (!p.allFinite()) return makeError("trajectory: point " + std::to_string(j) + " is not finite");
    if (j > 0 && (p - points[j - 1]).norm() <= 1e-12)
      return makeError("trajectory: point " + std::to_string(j) + " coincides with point " + std::to_string(j - 1));
    auto e = locator.locate(restPositions, p, tolerance);
    if (!e) return makeError("trajectory: point " + std::to_string(j) + " " + describe(p) + " lies outside the tissue mesh");
    t.points_.push_back(*e);
  }
  return t;
}

Vec3 Trajectory::vertex(int j, const Eigen::Matrix3Xd& x, const Eigen::VectorXd& dx) const {
  const EmbeddedPoint& e = points_[static_cast<size_t>(j)];
  Vec3 p = Vec3::Zero();
  for (int k = 0; k < 4; ++k) {
    const int n = e.nodes[static_cast<size_t>(k)];
    p += e.weights[static_cast<size_t>(k)] * (x.col(n) + dx.segment<3>(3 * n));
  }
  return p;
}

template <typename VertexFn>
void Trajectory::evaluate(double c, const VertexFn& vertexAt, Vec3* point, Vec3* tangent) const {
  // Two passes over the vertices (total length, then the segment holding c): nothing allocated.
  const int n = size();
  double total = 0.0;
  Vec3 prev = vertexAt(0);
  for (int j = 1; j < n; ++j) {
    const Vec3 v = vertexAt(j);
    total += (v - prev).norm();
    prev = v;
  }
  const double target = std::clamp(c, 0.0, 1.0) * total;
  double run = 0.0;
  prev = vertexAt(0);
  for (int j = 1; j < n; ++j) {
    const Vec3 v = vertexAt(j);
    const double len = (v - prev).norm();
    if (run + len >= target || j == n - 1) {
      const double s = len > 0 ? std::clamp((target - run) / len, 0.0, 1.0) : 0.0;
      if (point) *point = prev + s * (v - prev);
      if (tangent) *tangent = len > 0 ? Vec3((v - prev) / len) : Vec3::UnitX();
      return;
    }
    run += len;
    prev = v;
  }
}

double Trajectory::length(const Eigen::Matrix3Xd& x) const {
  double total = 0.0;
  for (int j = 1; j < size(); ++j) total += (vertex(j, x) - vertex(j - 1, x)).norm();
  return total;
}

double Trajectory::length(const Eigen::Matrix3Xd& x, const Eigen::VectorXd& dx) const {
  double total = 0.0;
  for (int j = 1; j < size(); ++j) total += (vertex(j, x, dx) - vertex(j - 1, x, dx)).norm();
  return total;
}

Vec3 Trajectory::point(double c, const Eigen::Matrix3Xd& x) const {
  Vec3 p;
  evaluate(c, [&](int j) { return vertex(j, x); }, &p, nullptr);
  return p;
}

Vec3 Trajectory::point(double c, const Eigen::Matrix3Xd& x, const Eigen::VectorXd& dx) const {
  Vec3 p;
  evaluate(c, [&](int j) { return vertex(j, x, dx); }, &p, nullptr);
  return p;
}

Vec3 Trajectory::tangent(double c, const Eigen::Matrix3Xd& x) const {
  Vec3 t;
  evaluate(c, [&](int j) { return vertex(j, x); }, nullptr, &t);
  return t;
}

Vec3 Trajectory::tangent(double c, const Eigen::Matrix3Xd& x, const Eigen::VectorXd& dx) const {
  Vec3 t;
  evaluate(c, [&](int j) { return vertex(j, x, dx); }, nullptr, &t);
  return t;
}

TrajectoryProjection Trajectory::project(const Vec3& p, const Eigen::Matrix3Xd& x) const {
  TrajectoryProjection best;
  best.distance = std::numeric_limits<double>::infinity();
  double run = 0.0;
  Vec3 prev = vertex(0, x);
  for (int j = 1; j < size(); ++j) {
    const Vec3 v = vertex(j, x);
    const Vec3 d = v - prev;
    const double len = d.norm();
    const double s = len > 0 ? std::clamp((p - prev).dot(d) / (len * len), 0.0, 1.0) : 0.0;
    const Vec3 q = prev + s * d;
    const double dist = (p - q).norm();
    if (dist < best.distance) best = {0.0, run + s * len, dist, q};
    run += len;
    prev = v;
  }
  best.c = run > 0 ? best.arcLength / run : 0.0;
  return best;
}

}  // namespace needlesteer::engine
