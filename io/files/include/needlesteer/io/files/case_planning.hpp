#pragma once
// A case planned from a CT in one go, as the GUI's Segment, Mesh and Plan steps build it one after another
// (and `needlesteer-cli plan` does): segment the imported volume, mesh the foam (CGAL with a target element
// count, or the structured box of the foam's bounds), extract its surface, take its markers, obstacles and
// thread, and plan the trajectory from the thread (control points every 10 mm along it, sampled every
// CaseParameters::curveStep mm and embedded in the mesh). The result is ready for saveCase and for
// caseScenario (the closed loop on the case's own model).
#include <atomic>
#include <string>
#include <vector>

#include "needlesteer/engine/result.hpp"
#include "needlesteer/engine/support_selector.hpp"
#include "needlesteer/io/files/case_file.hpp"
#include "needlesteer/io/imaging/image_import.hpp"
#include "needlesteer/io/imaging/volume.hpp"

namespace needlesteer::io {

// Along the thread, between the control points of the trajectory planned from it (the GUI's and the CLI's).
inline constexpr double kThreadControlPointSpacingMm = 10.0;
// The structured box mesh is the box of the foam's bounds in the scanner's (LPS) axes: a foam whose own
// axes are farther than this from them would be meshed as the wrong shape.
inline constexpr double kBoxMesherMaxTiltDegrees = 2.0;

// Control points along a centerline: both ends and about one every `spacingMm` of arc length in between,
// each a point of the centerline (the one nearest to its arc length; not interpolated). Fewer than two
// points are returned as they are.
std::vector<PointMm> controlPointsFromCenterline(const std::vector<PointMm>& centerline, double spacingMm);

// The reference a case keeps to the image it is planned on: the volume's source path, series, format,
// description and geometry (VolumeMetadata and the grid).
CaseImage caseImageReference(const Volume& volume);

// The largest angle (degrees) between one of the foam's principal axes (those of engine::orientedBoundingBox
// of the tissue voxels: foam, thread, obstacles) and the nearest scanner (LPS) axis. An axis whose spread
// equals another's (a foam with a square cross-section) is not determined by its points and is not
// measured; a foam whose axes are all undetermined gives 0. An error when the labels hold no tissue.
engine::Result<double> foamTiltDegrees(const LabelImage& labels);

struct CasePlanningOptions {
  std::string name;  // the case's name (Case::name)
  // Segmentation thresholds (foamThresholdHu, brightThresholdHu, obstacleMinHu), the mesher (cgalMesher
  // with targetTets, or the box with boxCells) and curveStep; the dry run's keys are copied into the case.
  CaseParameters parameters;
  engine::SupportSelector supports;  // Case::model.supports; the default: the corner edges (the paper's)
  double controlPointSpacingMm = kThreadControlPointSpacingMm;
  // Fraction done over the whole planning (non-decreasing, 1 at the end); returning false cancels, as
  // setting *cancel does: the error is then "planning cancelled" (or the segmentation's or meshing's).
  ProgressCallback progress;
  const std::atomic<bool>* cancel = nullptr;
};

struct CasePlan {
  Case plannedCase;                   // image reference, labels, thread, markers, obstacles, surface, mesh,
                                      // trajectory (source Thread), parameters, model.supports
  std::vector<int> supportNodes;      // model.supports resolved on the mesh (engine::selectSupports)
  std::vector<std::string> warnings;  // the segmentation's, then the planning's own
  double cellSizeMm = 0.0;            // CGAL: the cell size of the final pass (0 for the box)
  int meshPasses = 0;                 // CGAL: meshing passes (0 for the box)
};

// The case planned on `volume` (an imported CT in HU), its image reference from caseImageReference. The
// trajectory follows the thread from its first point inside the mesh (a mesher's surface may lie a fraction
// of a voxel inside the segmented one, where the thread's entry is; up to 1 mm of it is left out), so that
// every point of the closed loop's path lies in the tissue; threadCenterline keeps the whole thread. Errors,
// each saying what to do: the segmentation's (no foam, not a CT, cancelled…), no thread ("no trajectory can
// be planned without a thread"), fewer than 3 markers, the box mesher on a foam tilted more than
// kBoxMesherMaxTiltDegrees (use the CGAL mesher), the mesher's, supports that select no node.
engine::Result<CasePlan> planCase(const Volume& volume, const CasePlanningOptions& options = {});

}  // namespace needlesteer::io
