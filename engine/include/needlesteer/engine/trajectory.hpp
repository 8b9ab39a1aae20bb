#pragma once
// The desired trajectory of the needle tip (paper §IV): a polyline of points s_j embedded in the
// tissue mesh by barycentric coordinates, s = Nᵀ p_v, so that it deforms with the model even though
// nothing tracks it in images. A point on it is given by c ∈ [0, 1], the arc length fraction in the
// CURRENT (deformed) configuration.
#include <vector>

#include "needlesteer/engine/mesh_queries.hpp"
#include "needlesteer/engine/result.hpp"

namespace needlesteer::engine {

// The closest point of the polyline to a point p.
struct TrajectoryProjection {
  double c = 0.0;         // arc length fraction of the closest point
  double arcLength = 0.0;  // its arc length from the first point [m]
  double distance = 0.0;  // |p − closest| [m]
  Vec3 point = Vec3::Zero();
};

class Trajectory {
 public:
  // Embeds each point in the tetrahedron that holds it in restPositions (3 × N). Fails, naming the
  // point, when a point is not finite or lies outside the mesh; fewer than 2 points or two
  // coincident consecutive points are errors too.
  static Result<Trajectory> embed(const std::vector<Vec3>& points, const std::vector<std::array<int, 4>>& tets,
                                  const Eigen::Matrix3Xd& restPositions, double tolerance = 1e-9);

  int size() const { return static_cast<int>(points_.size()); }
  const std::vector<EmbeddedPoint>& embedded() const { return points_; }

  // Vertex j in the tissue configuration x, or in x + dx (dx: 3 per node, e.g. a corrected tissue
  // increment of Scene::correctedIncrements) without forming x + dx.
  Vec3 vertex(int j, const Eigen::Matrix3Xd& x) const { return points_[static_cast<size_t>(j)].position(x); }
  Vec3 vertex(int j, const Eigen::Matrix3Xd& x, const Eigen::VectorXd& dx) const;

  double length(const Eigen::Matrix3Xd& x) const;
  double length(const Eigen::Matrix3Xd& x, const Eigen::VectorXd& dx) const;

  // The point at arc length fraction c (clamped to [0, 1]).
  Vec3 point(double c, const Eigen::Matrix3Xd& x) const;
  Vec3 point(double c, const Eigen::Matrix3Xd& x, const Eigen::VectorXd& dx) const;
  // Unit tangent of the segment holding c (the last segment for c = 1).
  Vec3 tangent(double c, const Eigen::Matrix3Xd& x) const;
  Vec3 tangent(double c, const Eigen::Matrix3Xd& x, const Eigen::VectorXd& dx) const;

  // Closest point of the deformed polyline to p.
  TrajectoryProjection project(const Vec3& p, const Eigen::Matrix3Xd& x) const;

 private:
  template <typename VertexFn>
  void evaluate(double c, const VertexFn& vertexAt, Vec3* point, Vec3* tangent) const;

  std::vector<EmbeddedPoint> points_;
};

}  // namespace needlesteer::engine
