#pragma once
// Meshing of a segmentation into the FE model (paper §VI-B): the tissue's surface (VTK flying edges,
// windowed-sinc smoothing, decimation; STL/VTP export), its tetrahedra (CGAL Mesh_3 from the label image,
// or a structured box mesh for box-shaped phantoms: the paper's 2592 elements), a quality report, and the
// hand-over to the engine: markers bound to surface points, the trajectory embedded by barycentric
// coordinates. Image geometry is LPS mm; the TetMesh is in metres (SI, as the engine works).
#include <array>
#include <atomic>
#include <string>
#include <vector>

#include "needlesteer/engine/mesh_queries.hpp"
#include "needlesteer/engine/result.hpp"
#include "needlesteer/engine/tet_mesh.hpp"
#include "needlesteer/io/imaging/segmentation.hpp"

namespace needlesteer::io {

inline constexpr double kMmToM = 1e-3;

// Surface -------------------------------------------------------------------------------------------------

struct SurfaceOptions {
  std::vector<std::uint8_t> labels{kLabelFoam, kLabelThread, kLabelObstacle};  // the tissue
  int smoothingIterations = 15;
  double smoothingPassBand = 0.1;  // vtkWindowedSincPolyDataFilter's pass band (lower: smoother)
  double targetReduction = 0.5;    // fraction of the triangles decimation removes (0: none)
};

struct SurfaceMesh {
  std::vector<std::array<double, 3>> points;  // mm, LPS
  std::vector<std::array<int, 3>> triangles;
};

// An error when no voxel carries one of the labels.
engine::Result<SurfaceMesh> extractSurface(const LabelImage& labels, const SurfaceOptions& options = {});
engine::Status writeSurfaceStl(const SurfaceMesh& surface, const std::string& path);  // binary STL
engine::Status writeSurfaceVtp(const SurfaceMesh& surface, const std::string& path);  // VTK XML polydata

// Tetrahedra ---------------------------------------------------------------------------------------------

struct TetMeshingOptions {
  int targetTets = 10000;        // 2500 … 50000; sets the cell size unless cellSize > 0
  double cellSize = 0.0;         // mm, bound on the tetrahedra's circumradius (0: from targetTets)
  double facetSize = 0.0;        // mm, bound on the surface facets' circumradius (0: cellSize)
  double facetDistance = 0.0;    // mm, facet centre to the label boundary (0: cell size / 5, ≥ ½ voxel)
  double facetAngle = 25.0;      // degrees, lower bound on the surface facets' angles
  double radiusEdgeRatio = 2.5;  // upper bound on circumradius / shortest edge (≥ 2 for termination)
  bool retryTowardsTarget = true;  // mesh again once, rescaled, when the count is off by more than 30 %
  // Checked every few hundred vertex insertions of the refinement, and between the steps around it; the
  // optimisation after the refinement (CGAL's perturbation and exudation) cannot be interrupted but is
  // limited to the refinement's time. Cancelling gives the error "meshing cancelled".
  const std::atomic<bool>* cancel = nullptr;
  // Fraction done over all passes (non-decreasing, 1 at the end); returning false cancels.
  ProgressCallback progress;
};

struct MeshQuality {
  int nodes = 0;
  int tets = 0;
  double minDihedralDeg = 0.0;
  double maxDihedralDeg = 0.0;
  double minRadiusEdge = 0.0;  // circumradius / shortest edge; √6/4 ≈ 0.612 for the regular tetrahedron
  double maxRadiusEdge = 0.0;
  double meanRadiusEdge = 0.0;
  double minVolume = 0.0;  // m³
  double maxVolume = 0.0;
  double totalVolume = 0.0;
  std::vector<int> dihedralHistogram;    // 18 bins of 10°, 0…180°, over every element's 6 angles
  std::vector<int> radiusEdgeHistogram;  // bins of 0.25 from 0.5: [0.5, 0.75) … the last bin ≥ 2.5
};

MeshQuality meshQuality(const engine::TetMesh& mesh);

struct TetMeshingResult {
  engine::TetMesh mesh;  // metres; region = the label (kLabelFoam, kLabelObstacle); the thread is foam
  MeshQuality quality;
  double cellSize = 0.0;  // mm, the one of the final pass
  int passes = 0;
};

// CGAL Mesh_3 on the label image (markers are not tissue; the thread counts as foam).
engine::Result<TetMeshingResult> meshLabelImage(const LabelImage& labels, const TetMeshingOptions& options = {});

// The structured mesh of a box-shaped foam: its bounds (mm, LPS) split into cells[0]×cells[1]×cells[2]
// hexahedra of 6 tetrahedra each (24×6×3 → 2592, the paper's mesh); every region kLabelFoam.
engine::Result<engine::TetMesh> boxTetMesh(const std::array<double, 3>& boundsMinMm,
                                           const std::array<double, 3>& boundsMaxMm,
                                           const std::array<int, 3>& cells = {24, 6, 3});

// Hand-over --------------------------------------------------------------------------------------------

struct MeshHandOver {
  std::vector<engine::SurfacePoint> markers;        // each marker's closest point of the mesh's surface
  std::vector<engine::EmbeddedPoint> trajectory;    // the centerline points inside the mesh, in order
  int trajectoryOutside = 0;                        // centerline points no tetrahedron holds
  int trajectorySnapped = 0;  // points just outside (≤ kSurfaceSnapMm), bound at their closest surface point
};

// A mesher approximates the segmented surface: CGAL's facets may lie a fraction of a voxel inside it, so
// the entry point of a trajectory that starts on the foam's surface can fall just outside the mesh. Points
// within this distance (half a voxel of the demo CT) are bound at the closest surface point.
inline constexpr double kSurfaceSnapMm = 0.25;

// Markers and centerline in mm (LPS), bound to the mesh (metres).
MeshHandOver bindToMesh(const engine::TetMesh& mesh, const std::vector<std::array<double, 3>>& markersMm,
                        const std::vector<std::array<double, 3>>& centerlineMm);

}  // namespace needlesteer::io
