#pragma once
// The Case: everything a plan is made of (the image it was made on, labels, meshes, thread, markers,
// obstacles, the trajectory and its embedding in the mesh, the parameters), as plain data, and its file:
// a folder `<name>.nscase/` holding case.json and sidecar files (docs/case-format.md). Opening a saved case
// gives back exactly what was saved, doubles bit for bit.
//
// Also the trajectory's geometry that the planning step shows: the curve sampled through the control
// points, its length, curvature and clearance to the obstacles.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "needlesteer/engine/mesh_queries.hpp"
#include "needlesteer/engine/support_selector.hpp"
#include "needlesteer/engine/result.hpp"
#include "needlesteer/engine/tet_mesh.hpp"
#include "needlesteer/io/meshing/meshing.hpp"
#include "needlesteer/io/imaging/segmentation.hpp"

namespace needlesteer::io {

inline constexpr int kCaseSchemaVersion = 1;

using PointMm = std::array<double, 3>;  // LPS millimetres

// A reference to the image the case was planned on (not a copy): where it was, which series, and its
// geometry, so that a re-import can be checked against it.
struct CaseImage {
  std::string path;       // file or folder; empty when the image was generated (the demo phantom)
  std::string seriesUid;  // DICOM series; empty otherwise
  std::string format;     // VolumeMetadata::sourceFormat
  std::string description;
  std::array<int, 3> size{0, 0, 0};
  std::array<double, 3> spacing{1, 1, 1};
  std::array<double, 3> origin{0, 0, 0};
  std::array<double, 9> direction{1, 0, 0, 0, 1, 0, 0, 0, 1};
  bool operator==(const CaseImage&) const = default;
};

// An obstacle as the vertical cylinder (axis along z, LPS) that the closed loop avoids.
struct CaseObstacle {
  PointMm centre{};  // mm, the middle of the axis
  double radius = 0.0;  // mm
  double zMin = 0.0, zMax = 0.0;  // mm, the axis' extent
  bool operator==(const CaseObstacle&) const = default;
};

// The cylinder of a segmented obstacle region: its centroid, its z extent, and the radius that gives the
// region's volume (V = π r² h).
CaseObstacle obstacleCylinder(const ObstacleRegion& region);

enum class TrajectorySource { None, Thread, Manual };

struct CaseTrajectory {
  TrajectorySource source = TrajectorySource::None;
  std::vector<PointMm> controlPoints;  // entry first, target last
  std::vector<PointMm> curve;          // sampled through the control points (sampleTrajectory)
  std::vector<engine::EmbeddedPoint> embedding;  // the curve's points in the case's tet mesh; empty: not embedded
  int pointsOutsideMesh = 0;                     // curve points no tetrahedron holds
  bool operator==(const CaseTrajectory&) const;
};

struct CaseParameters {
  // Segmentation thresholds (HU).
  double foamThresholdHu = -925.0;
  double brightThresholdHu = 500.0;
  double obstacleMinHu = -400.0;
  // Meshing.
  bool cgalMesher = false;  // false: the structured box mesh of the foam's bounds
  int targetTets = 10000;   // CGAL
  std::array<int, 3> boxCells{24, 6, 3};
  // Trajectory sampling (mm between curve points).
  double curveStep = 1.0;
  // The dry run (engine::Scenario keys).
  double tissueE = 1300.0;  // Pa
  double tissueNu = 0.45;
  double muN = 0.1;
  double dN = 0.007;  // m
  int maxCommands = 3000;
  bool operator==(const CaseParameters&) const = default;
};

// What the case's simulations are built from beside its mesh, markers and trajectory (io::caseScenario):
// the foam's supports and the needle. Defaults: the paper's clamping (the corner edges of the foam's
// oriented box) and its 21 G, 12 cm needle, its tip 0.5 mm before the entry point.
struct CaseModel {
  engine::SupportSelector supports;  // lengths in metres, as the engine's
  double needleLengthMm = 120.0;
  double needleOuterDiameterMm = 0.8192;
  double needleInnerDiameterMm = 0.514;
  double standOffMm = 0.5;
  bool operator==(const CaseModel&) const = default;
};

struct Case {
  std::string name;
  CaseImage image;
  std::optional<LabelImage> labels;
  std::vector<PointMm> threadCenterline;
  std::vector<PointMm> markers;
  std::vector<CaseObstacle> obstacles;
  std::optional<SurfaceMesh> surface;
  std::optional<engine::TetMesh> mesh;  // metres (SI), as the engine uses it
  CaseTrajectory trajectory;
  CaseParameters parameters;
  CaseModel model;
};

// Field by field, doubles compared exactly (==).
bool operator==(const Case& a, const Case& b);
// The first field in which two cases differ ("trajectory.controlPoints[3]"), or empty when equal.
std::string firstDifference(const Case& a, const Case& b);

// Writes the case into `folder` (conventionally named *.nscase): everything goes into a fresh sibling folder
// first, which then replaces `folder` by renames, so a failure leaves the previous case intact.
engine::Status saveCase(const Case& c, const std::string& folder);
// Opens a case folder (or its case.json). Errors name the file and what is wrong: missing file, another
// schema version, malformed JSON (with the line), a sidecar that does not match the JSON.
engine::Result<Case> openCase(const std::string& folderOrJson);

// Trajectory geometry -------------------------------------------------------------------------------------

// The curve through the control points: a centripetal Catmull–Rom spline (no cusps or self-intersections
// within a segment), passing through every control point, sampled about every `stepMm`. Two points give a
// straight segment; fewer give an empty curve.
std::vector<PointMm> sampleTrajectory(const std::vector<PointMm>& controlPoints, double stepMm);

struct TrajectoryMetrics {
  double lengthMm = 0.0;
  double maxCurvature = 0.0;  // 1/mm: the largest of the circles through three consecutive curve points
  double minClearanceMm = 0.0;  // to the nearest obstacle's surface (negative: through it); NaN-free, +inf without obstacles
  int closestObstacle = -1;
  double clearanceAtMm = 0.0;  // arc length where the clearance is smallest
};

TrajectoryMetrics measureTrajectory(const std::vector<PointMm>& curve, const std::vector<CaseObstacle>& obstacles);
// Distance from p to the cylinder's surface, negative inside.
double obstacleClearance(const PointMm& p, const CaseObstacle& obstacle);

// The curve embedded in the case's mesh (empty embedding when there is no mesh).
void embedTrajectory(Case& c);

}  // namespace needlesteer::io
