#pragma once
// The needle–tissue interaction of paper §III-C-2 and §III-C-3.
//  - Before puncture, H_φ: a unilateral contact with Coulomb friction (μ_s) between the needle tip and
//    the closest point of the tissue surface. Puncture happens when the contact force exceeds p_f.
//  - After puncture, H_ψ: sliding constraints along the inserted shaft, one every d_n, each embedded in
//    a tetrahedron by barycentric coordinates, re-projected onto the current shaft every step, with
//    rate-independent axial friction (stick below a bound, slide at it: constraint_block.hpp) and two
//    bilateral lateral rows, acting once the shaft has covered the point by
//    InsertionParameters::activationLength; removed on retraction.
#include <optional>
#include <vector>

#include "needlesteer/engine/constraint_context.hpp"
#include "needlesteer/engine/constraint_rows.hpp"
#include "needlesteer/engine/mesh_queries.hpp"
#include "needlesteer/engine/result.hpp"
#include "needlesteer/engine/spatial_index.hpp"

namespace needlesteer::engine {

struct InsertionParameters {
  double punctureForce = 0.02;    // p_f [N]
  double surfaceFriction = 0.1;   // μ_s
  // μ_n ∈ [0, 1], the paper's "penetration resistance along the shaft (0 no friction, 1 sticking)".
  double axialResistance = 0.1;
  // The law of the axial rows (docs/mechanics.md): paper, the axial force is μ_n times the force that would
  // stick the point (ConstraintLaw::Sliding; a viscosity per step, whose drag scales with the step size),
  // or coulomb, rate-independent friction bounded by f d_n a point (ConstraintLaw::ShaftFriction), with
  // f = shaftFrictionPerLength().
  enum class AxialLaw { paper, coulomb };
  AxialLaw axialLaw = AxialLaw::paper;
  // coulomb: f [N/m] ≥ 0 given directly (a friction per unit length measured on a real foam); < 0: from
  // μ_n, f = μ_n / (1 − μ_n) × p_f / d_n: the only force and length of the paper's interaction model, and
  // a map that keeps its two ends (0: no friction, 1: f = ∞, sticking). At μ_n = 0.5 each d_n of inserted
  // shaft holds at most p_f.
  double shaftFriction = -1.0;
  double spacing = 0.007;         // d_n [m]
  double contactDistance = 1e-3;  // the tip–surface contact is active below this gap [m]
  // A coupling point is created at the tip; its sliding rows act once the shaft has covered it by this
  // length [m] (all but the entry point, which holds the needle in the puncture at once). A point acting at the tip itself ties the tip laterally to the tissue that also carries
  // the target just ahead: the lateral tip error becomes uncontrollable (J loses two singular values)
  // until the tip has advanced, and when that happens near the end of the path (d_n = 20 mm puts a
  // point at 79.2 mm of an 80 mm path) the controller drags the foam sideways at full speed chasing a
  // target that moves with the tip (plant shaft error 14 mm). With 3 mm (about an element: 5 × 10 ×
  // 3.3 mm in the paper's mesh) the tip always keeps a free length to steer with. Closed loop, scenario
  // paper: d_n = 7 mm shaft max 1.29 -> 0.68 mm; 1 and 2 mm gave a max tip error of 1.41 and 1.08 mm
  // with the controller's E 20 % low, 3 mm 1.00 mm (tests/engine/closed_loop_test.cpp).
  double activationLength = 3e-3;
  // The normal of the tip's contact before the puncture: the normal of the closest surface triangle
  // (false, the paper's box, whose entry face is one plane), or the surface's normal interpolated from its
  // nodes' normals (true, NeedleInsertion::smoothNormal). On a faceted surface (a CGAL mesh of a segmented
  // foam) the tip indents a small triangle near one of its nodes: the triangle tilts under it and the tip
  // slides down its facet and off it into the foam with no puncture (the contact force reached 0.011 N of
  // p_f = 0.02 N on the paper's set-up meshed by CGAL); on the interpolated normal, which turns smoothly
  // from facet to facet, it stays on the surface and punctures it at p_f (docs/validation.md).
  bool smoothNormal = false;
  Status validate() const;
  // f [N/m], as above; each coupling point's axial force is bounded by f d_n.
  double shaftFrictionPerLength() const;
};

// Where a coupling point projects on the shaft: beam `beam`, parameter s ∈ [0, 1] along it.
struct ShaftPoint {
  int beam = 0;
  double s = 0.0;
  Vec3 position;
  Vec3 tangent;
};

class NeedleInsertion {
 public:
  // rest: the tissue's rest positions, where the spatial indices are built (refitted before each query).
  NeedleInsertion(std::vector<std::array<int, 4>> tets, std::vector<std::array<int, 3>> surface,
                  InsertionParameters params, const Eigen::Matrix3Xd& rest);

  const InsertionParameters& parameters() const { return params_; }
  void setParameters(const InsertionParameters& p) { params_ = p; }
  bool punctured() const { return punctured_; }
  const std::vector<EmbeddedPoint>& couplingPoints() const { return points_; }

  // Writes the rows of this step: a contact block (before puncture, when the tip is near the surface)
  // or one sliding block per coupling point.
  void define(ConstraintRows& rows, const ConstraintContext& ctx);
  // After the constraint solve and the corrective motion: detect puncture from the contact force,
  // add a coupling point when the tip has advanced d_n past the last one, drop those the tip has
  // retracted behind.
  void update(const Eigen::VectorXd& lambda, const Eigen::Matrix3Xd& tissue, const CorotationalBeamModel& needle);
  // A new step (or sub-step) begins: each coupling point is projected onto the shaft again at its next
  // define(), and that material point of the shaft (its beam and parameter) is kept through the Newton
  // iterations of the step, so that the axial rows measure the slip over the whole step (Coulomb's
  // stick is no slip over the step; re-projecting at every iteration would let a sticking point creep).
  // The tip's contact keeps its surface point (triangle and weights) through the step the same way.
  void beginStep() {
    anchors_.clear();
    contactAnchor_.reset();
  }
  // Force of the tip contact in the last solve [N] (0 when inactive).
  double contactForce() const { return contactForce_; }

  struct State {
    bool punctured = false;
    std::vector<EmbeddedPoint> points;
  };
  State saveState() const { return {punctured_, points_}; }
  void restoreState(const State& s) {
    punctured_ = s.punctured;
    points_ = s.points;
    anchors_.clear();  // projected again at the next define()
    contactAnchor_.reset();
  }

  static ShaftPoint projectOnShaft(const CorotationalBeamModel& needle, const Vec3& p);
  // The surface's normal at a point of it, interpolated by the point's weights from its three nodes'
  // normals, each the area-weighted mean of the normals of the surface triangles around the node, in the
  // configuration x (the triangle's own normal where that is degenerate).
  Vec3 smoothNormal(const SurfacePoint& q, const Eigen::Matrix3Xd& x) const;

 private:
  void defineContact(ConstraintRows& rows, const ConstraintContext& ctx);
  void defineSliding(ConstraintRows& rows, const ConstraintContext& ctx);
  void addPointAt(const Vec3& p, const Eigen::Matrix3Xd& tissue);

  TetLocator tets_;
  SurfaceLocator surface_;
  std::vector<std::vector<int>> nodeTriangles_;  // per tissue node: the surface triangles around it
  InsertionParameters params_;
  bool punctured_ = false;
  std::vector<EmbeddedPoint> points_;
  std::vector<ShaftPoint> anchors_;
  std::optional<SurfacePoint> contactAnchor_;  // the tip contact's surface point this step
  Vec3 stepStartOffset_ = Vec3::Zero();       // tip − that point, when it was taken  // per coupling point, its material point on the shaft this step (beam −1: none yet)
  // Rows of this step.
  int contactRow_ = -1;
  SurfacePoint contact_;
  double contactForce_ = 0.0;
};

}  // namespace needlesteer::engine
