#include "needlesteer/io/files/case_planning.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "needlesteer/engine/model_geometry.hpp"
#include "needlesteer/io/files/case_scenario.hpp"
#include "needlesteer/io/imaging/segmentation.hpp"
#include "needlesteer/io/meshing/meshing.hpp"

namespace needlesteer::io {

namespace {

constexpr double kPi = 3.14159265358979323846;
// Two principal spreads closer than this (relative) leave the axes in their plane undetermined.
constexpr double kDistinctSpread = 0.05;
// A foam whose axes PCA cannot determine must fill the box of its bounds at least this much for the box
// mesher (a box turned by 2° about its thickness fills about 93 % of its bounds).
constexpr double kMinBoxFill = 0.95;
// The most of the thread's start that is left out of the trajectory when it lies outside the mesh.
constexpr double kMaxEntryTrimMm = 1.0;
// About this many voxel centres are enough for the principal axes: larger foams are subsampled evenly.
constexpr double kAxisSamples = 1e6;

bool isTissue(std::uint8_t v) { return v == kLabelFoam || v == kLabelThread || v == kLabelObstacle; }

struct FoamAxes {
  double tiltDegrees = 0.0;  // over the determined axes
  bool allDetermined = true;
};

engine::Result<FoamAxes> foamAxes(const LabelImage& l) {
  size_t tissue = 0;
  for (auto v : l.labels) tissue += isTissue(v) ? 1 : 0;
  if (tissue == 0 || l.labels.size() != static_cast<size_t>(l.size[0]) * l.size[1] * l.size[2])
    return engine::makeError("the labels hold no foam");
  const int stride = std::max(1, static_cast<int>(std::ceil(std::cbrt(static_cast<double>(tissue) / kAxisSamples))));
  std::vector<engine::Vec3> points;
  points.reserve(tissue / (static_cast<size_t>(stride) * stride * stride) + 1);
  for (int k = 0; k < l.size[2]; k += stride)
    for (int j = 0; j < l.size[1]; j += stride)
      for (int i = 0; i < l.size[0]; i += stride) {
        if (!isTissue(l.labels[static_cast<size_t>(i) + static_cast<size_t>(l.size[0]) * (j + static_cast<size_t>(l.size[1]) * k)]))
          continue;
        const double ijk[3] = {i * l.spacing[0], j * l.spacing[1], k * l.spacing[2]};
        engine::Vec3 p;
        for (int r = 0; r < 3; ++r)
          p[r] = l.origin[static_cast<size_t>(r)] + l.direction[static_cast<size_t>(3 * r)] * ijk[0] +
                 l.direction[static_cast<size_t>(3 * r + 1)] * ijk[1] + l.direction[static_cast<size_t>(3 * r + 2)] * ijk[2];
        points.push_back(p);
      }
  if (points.size() < 4) return FoamAxes{};
  const engine::OrientedBox box = engine::orientedBoundingBox(points);
  engine::Vec3 mean = engine::Vec3::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  engine::Vec3 spread = engine::Vec3::Zero();  // variance along each principal axis
  for (const auto& p : points) spread += (box.axes.transpose() * (p - mean)).cwiseAbs2();
  FoamAxes out;
  for (int a = 0; a < 3; ++a) {
    bool determined = true;
    for (int b = 0; b < 3; ++b)
      if (b != a && std::abs(spread[a] - spread[b]) <= kDistinctSpread * std::max(spread[a], spread[b])) determined = false;
    if (!determined) {
      out.allDetermined = false;
      continue;
    }
    const double cosine = std::min(1.0, box.axes.col(a).cwiseAbs().maxCoeff());
    out.tiltDegrees = std::max(out.tiltDegrees, std::acos(cosine) * 180.0 / kPi);
  }
  return out;
}

// The thread from its first point inside the mesh: a mesher's surface may lie a fraction of a voxel inside
// the segmented one (CGAL's facets), which leaves the thread's entry point, on the segmented surface, just
// outside the mesh, and the closed loop needs every point of its path in the tissue. At most
// kMaxEntryTrimMm of the thread is left out; beyond that it is kept as it is (and its outside points warned).
std::vector<PointMm> threadInMesh(const engine::TetMesh& mesh, const std::vector<PointMm>& thread) {
  const Eigen::Matrix3Xd x = mesh.restPositions();
  double arc = 0.0;
  for (size_t i = 0; i + 1 < thread.size(); ++i) {
    const PointMm& p = thread[i];
    if (engine::locatePoint(mesh.tets, x, engine::Vec3(p[0], p[1], p[2]) * kMmToM, 1e-9)) {
      return std::vector<PointMm>(thread.begin() + static_cast<std::ptrdiff_t>(i), thread.end());
    }
    const PointMm& q = thread[i + 1];
    arc += std::hypot(q[0] - p[0], q[1] - p[1], q[2] - p[2]);
    if (arc > kMaxEntryTrimMm) break;
  }
  return thread;
}

std::string fixed(double v, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

}  // namespace

std::vector<PointMm> controlPointsFromCenterline(const std::vector<PointMm>& c, double spacingMm) {
  if (c.size() < 2) return c;
  std::vector<double> arc{0.0};
  for (size_t i = 1; i < c.size(); ++i)
    arc.push_back(arc.back() + std::hypot(c[i][0] - c[i - 1][0], c[i][1] - c[i - 1][1], c[i][2] - c[i - 1][2]));
  const double length = arc.back();
  const int segments = std::max(1, static_cast<int>(std::lround(length / std::max(spacingMm, 1e-3))));
  std::vector<PointMm> out{c.front()};
  // The centerline point nearest to each equally spaced arc length (not interpolated: they lie on it).
  size_t j = 0;
  for (int s = 1; s < segments; ++s) {
    const double target = length * s / segments;
    while (j + 1 < arc.size() && arc[j + 1] < target) ++j;
    const size_t k = (j + 1 < arc.size() && arc[j + 1] - target < target - arc[j]) ? j + 1 : j;
    if (c[k] != out.back()) out.push_back(c[k]);
  }
  if (c.back() != out.back()) out.push_back(c.back());
  return out;
}

CaseImage caseImageReference(const Volume& v) {
  CaseImage im;
  im.path = v.metadata.sourcePath;
  im.seriesUid = v.metadata.seriesUid;
  im.format = v.metadata.sourceFormat;
  im.description = v.metadata.seriesDescription;
  im.size = v.size;
  im.spacing = v.spacing;
  im.origin = v.origin;
  im.direction = v.direction;
  return im;
}

engine::Result<double> foamTiltDegrees(const LabelImage& labels) {
  auto axes = foamAxes(labels);
  if (!axes) return engine::makeError(axes.error());
  return axes->tiltDegrees;
}

engine::Result<CasePlan> planCase(const Volume& volume, const CasePlanningOptions& options) {
  const CaseParameters& p = options.parameters;
  const bool cgal = p.cgalMesher;
  auto stop = [&](double fraction) {
    if (options.cancel && options.cancel->load()) return true;
    return options.progress && !options.progress(fraction);
  };
  const auto cancelled = [] { return engine::makeError("planning cancelled"); };
  // The stages' shares of the progress: CGAL takes most of the time when it meshes, segmentation otherwise.
  const double segmentEnd = cgal ? 0.2 : 0.8, meshEnd = cgal ? 0.9 : 0.82, surfaceEnd = 0.97;

  // Segment.
  SegmentationOptions so;
  so.foamThresholdHu = p.foamThresholdHu;
  so.brightThresholdHu = p.brightThresholdHu;
  so.obstacleMinHu = p.obstacleMinHu;
  so.cancel = options.cancel;
  if (options.progress) so.progress = [&](double f) { return options.progress(segmentEnd * std::clamp(f, 0.0, 1.0)); };
  auto seg = segment(volume, so);
  if (!seg) return engine::makeError(seg.error());
  if (stop(segmentEnd)) return cancelled();
  // The box mesher meshes the box of the foam's bounds: refused, before anything else, for a foam that is not
  // such a box (aligned with the image's axes), whatever else the segmentation found.
  if (!cgal) {
    auto axes = foamAxes(seg->labels);
    if (!axes) return engine::makeError(axes.error());
    const double boundsVolume = (seg->foam.boundsMax[0] - seg->foam.boundsMin[0]) *
                                (seg->foam.boundsMax[1] - seg->foam.boundsMin[1]) *
                                (seg->foam.boundsMax[2] - seg->foam.boundsMin[2]);
    const double fill = boundsVolume > 0 ? seg->foam.volume / boundsVolume : 0.0;
    if (axes->tiltDegrees > kBoxMesherMaxTiltDegrees) {
      return engine::makeError("the box mesher cannot mesh this foam: its axes are " + fixed(axes->tiltDegrees, 1) +
                               "° off the image's (LPS) axes (more than " + fixed(kBoxMesherMaxTiltDegrees, 0) +
                               "°), and the box of its bounds would be the wrong shape; use the CGAL mesher instead");
    }
    if (!axes->allDetermined && fill < kMinBoxFill) {
      return engine::makeError("the box mesher cannot mesh this foam: it fills only " + fixed(100 * fill, 0) +
                               " % of the box of its bounds (it is not a box aligned with the image's axes); use the "
                               "CGAL mesher instead");
    }
  }
  if (seg->centerline.size() < 2) {
    std::string why;
    for (const auto& w : seg->warnings)
      if (w.rfind("no thread", 0) == 0) why = " (" + w + ")";
    return engine::makeError("no trajectory can be planned without a thread: the segmentation found none" + why +
                             "; plan one by hand in the GUI, or check the bright threshold (" +
                             fixed(p.brightThresholdHu, 0) + " HU)");
  }
  if (seg->markers.size() < 3) {
    return engine::makeError("the segmentation found " + std::to_string(seg->markers.size()) +
                             " marker(s) on the foam's surface; at least 3 are needed to register the foam "
                             "(check the bright threshold, " + fixed(p.brightThresholdHu, 0) + " HU)");
  }

  // Mesh.
  CasePlan plan;
  engine::TetMesh mesh;
  if (cgal) {
    TetMeshingOptions mo;
    mo.targetTets = p.targetTets;
    mo.cancel = options.cancel;
    if (options.progress)
      mo.progress = [&](double f) { return options.progress(segmentEnd + (meshEnd - segmentEnd) * std::clamp(f, 0.0, 1.0)); };
    auto m = meshLabelImage(seg->labels, mo);
    if (!m) return engine::makeError(m.error());
    mesh = std::move(m->mesh);
    plan.cellSizeMm = m->cellSize;
    plan.meshPasses = m->passes;
  } else {
    auto m = boxTetMesh(seg->foam.boundsMin, seg->foam.boundsMax, p.boxCells);
    if (!m) return engine::makeError(m.error());
    mesh = std::move(m).value();
  }
  if (stop(meshEnd)) return cancelled();

  // Surface (as the GUI's mesh step: decimated, a 0.5 mm CT gives ~10⁵ triangles before).
  SurfaceOptions surfaceOptions;
  surfaceOptions.targetReduction = 0.9;
  auto surface = extractSurface(seg->labels, surfaceOptions);
  if (!surface) return engine::makeError(surface.error());
  if (stop(surfaceEnd)) return cancelled();

  // The case.
  Case& c = plan.plannedCase;
  c.name = options.name;
  c.image = caseImageReference(volume);
  c.parameters = p;
  c.model.supports = options.supports;
  c.threadCenterline = seg->centerline;
  for (const auto& m : seg->markers) c.markers.push_back(m.centroid);
  for (const auto& o : seg->obstacles) c.obstacles.push_back(obstacleCylinder(o));
  c.mesh = std::move(mesh);
  c.surface = std::move(surface).value();
  auto supports = engine::selectSupports(*c.mesh, c.model.supports);
  if (!supports) return engine::makeError("the supports: " + supports.error());
  plan.supportNodes = std::move(supports).value();
  c.trajectory.source = TrajectorySource::Thread;
  c.trajectory.controlPoints = controlPointsFromCenterline(threadInMesh(*c.mesh, c.threadCenterline), options.controlPointSpacingMm);
  c.trajectory.curve = sampleTrajectory(c.trajectory.controlPoints, p.curveStep);
  embedTrajectory(c);
  c.labels = std::move(seg->labels);

  plan.warnings = std::move(seg->warnings);
  if (c.trajectory.pointsOutsideMesh > 0) {
    plan.warnings.push_back(std::to_string(c.trajectory.pointsOutsideMesh) + " of the trajectory's " +
                            std::to_string(c.trajectory.curve.size()) + " points lie outside the mesh");
  }
  // What the closed loop on this case would refuse, said now rather than at the dry run.
  if (auto g = caseModelGeometry(c); !g) plan.warnings.push_back("the case's closed loop cannot be built: " + g.error());
  if (options.progress) options.progress(1.0);
  return plan;
}

}  // namespace needlesteer::io
