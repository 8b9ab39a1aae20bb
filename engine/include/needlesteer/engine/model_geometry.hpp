#pragma once
// What a simulation of the closed loop is built from besides its parameters (closed_loop.hpp's
// ModelParameters): the tissue mesh with its regions, the nodes that support it, the markers, and the
// needle with its start pose. The paper's set-up is one instance (the box of paper_scene.hpp, used when a
// ModelParameters has no geometry); a planned case gives its own (io/files/case_scenario.hpp). Nothing here
// assumes a box, an axis-aligned foam, an up direction, a number of markers or a direction of entry.
//
// The foam's own axes are those of its oriented bounding box (principal axes of its nodes, ordered by
// extent): length (the longest), width, thickness (the shortest), each signed so that its largest
// component is positive. Supports are named in these axes.
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "needlesteer/engine/mesh_queries.hpp"
#include "needlesteer/engine/needle_properties.hpp"
#include "needlesteer/engine/result.hpp"
#include "needlesteer/engine/robot_base_constraint.hpp"
#include "needlesteer/engine/scene.hpp"
#include "needlesteer/engine/support_selector.hpp"
#include "needlesteer/engine/tet_mesh.hpp"

namespace needlesteer::engine {

// The oriented bounding box of a point set: centre, unit axes (columns: length, width, thickness) and the
// half extents along them.
struct OrientedBox {
  Vec3 centre = Vec3::Zero();
  Mat3 axes = Mat3::Identity();
  Vec3 halfExtent = Vec3::Zero();
};
OrientedBox orientedBoundingBox(const std::vector<Vec3>& points);

// The selected nodes, sorted; an error naming the selector when it selects none, names an unknown face or
// gives an index outside the mesh.
Result<std::vector<int>> selectSupports(const TetMesh& mesh, const SupportSelector& selector);

// The q-quantile (0 … 1) of the lengths of the mesh's element edges [m] (each edge counted once per
// element); the median, and the short edges' scale (the 0.1 quantile): "near" for this mesh.
double edgeLengthQuantile(const TetMesh& mesh, double q);
double medianEdgeLength(const TetMesh& mesh);
double shortEdgeLength(const TetMesh& mesh);

struct ModelGeometry {
  std::string source;  // where it came from, for messages and reports ("case Foam.nscase", a mesh file)
  TetMesh mesh;        // rest positions [m], regions
  std::vector<int> supports;  // fixed nodes
  // The markers' rest positions [m], named M0, M1, … by their index here: the plant reports them and the
  // tracker names them in this order. A marker outside the mesh (a bead resting on the surface) is carried
  // by the closest point of the surface within markerSnapDistance.
  std::vector<Vec3> markers;
  double markerSnapDistance = 3e-3;  // [m]: a 2 mm bead's radius plus the segmentation's error, with margin
  NeedleProperties needle;           // length, diameters (E and ν come from ModelParameters)
  Pose needleBase;                   // the needle lies along the local x axis of this pose, its tip ahead
  // Filled by makeModelGeometry: marker k's point in the mesh (inside it, or the closest point of its surface).
  std::vector<EmbeddedPoint> embeddedMarkers;

  // Fails, naming the culprit: an invalid mesh, no supports or supports on one line (the foam would have
  // no equilibrium), a support index out of range, fewer than 3 markers, a marker farther than
  // markerSnapDistance from the mesh, a needle whose tip starts inside the mesh.
  Status validate() const;
};

// The geometry, validated and with its markers embedded, ready to be shared by simulations; the error of
// validate() otherwise.
Result<std::shared_ptr<const ModelGeometry>> makeModelGeometry(ModelGeometry geometry);

// The scene's geometry from a model made by makeModelGeometry: its mesh, supports, needle and start, and its
// embedded markers, paired with observations by name. The caller sets the materials (one per region is
// made), the needle's material and the insertion's and solver's parameters.
SceneDescription geometryScene(const ModelGeometry& geometry);

// The needle's base pose for a tip `standOff` [m] before `entry`, pointing along `direction` (the first
// segment of the planned path); the needle's local x axis is `direction`.
Pose needleStartPose(const Vec3& entry, const Vec3& direction, double needleLength, double standOff);

// Where the path enters the mesh: walking back from `first` (a point of the path, inside or on the mesh)
// against `direction` to the mesh's surface, in steps of a tenth of the median edge length; `first` itself
// when it is already outside. An error when no surface is found within `maxWalk` [m].
Result<Vec3> entryOnSurface(const TetMesh& mesh, const Vec3& first, const Vec3& direction, double maxWalk = 0.05);

}  // namespace needlesteer::engine
