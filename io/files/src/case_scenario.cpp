#include "needlesteer/io/files/case_scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "needlesteer/engine/mesh_queries.hpp"
#include "needlesteer/engine/spatial_index.hpp"
#include "needlesteer/io/meshing/meshing.hpp"

namespace needlesteer::io {

namespace {

engine::Vec3 metres(const PointMm& p) { return engine::Vec3(p[0], p[1], p[2]) * kMmToM; }

// The direction of the path's first segment: from its first point to the first one at least 2 mm away
// (the curve is sampled every ~1 mm; one step would carry the sampling's wiggle), or to its last point.
engine::Vec3 firstDirection(const std::vector<PointMm>& curve) {
  const engine::Vec3 a = metres(curve.front());
  for (const auto& p : curve)
    if ((metres(p) - a).norm() >= 2e-3) return (metres(p) - a).normalized();
  return (metres(curve.back()) - a).normalized();
}

constexpr double kPlantStepMoveCommands = 2.0;  // the plant's step cut, in the robot's largest motion per command
// A warped step that moves a node farther than this many of the robot's largest motions per command is
// redone exactly (1.06 mm at the paper's 25 mm/s and 94 Hz; 1 and 2 mm gave the same outcome on the CGAL
// meshes of docs/validation.md).
constexpr double kFastStepLimitCommands = 4.0;

constexpr double kEntryOutsideMm = 2.0;  // the thread's entry on the segmented surface, outside the mesh's facets
// The controller's path starts this far inside the foam, as the paper's does (1 mm): a target on the
// surface itself moves with the surface that the tip indents before the puncture, and holds the tip
// there. On the paper's set-up planned from its phantom, a path from the surface with the needle along the
// thread's first 2 mm pressed the entry face for ~45 commands and missed by 0.81 mm on average; from 1 mm
// in, 0.080 mm (docs/validation.md).
constexpr double kPathStartDepthMm = 1.0;

std::string mmText(const PointMm& p) {
  char s[96];
  std::snprintf(s, sizeof s, "(%.2f, %.2f, %.2f) mm", p[0], p[1], p[2]);
  return s;
}

// The case's curve from kPathStartDepthMm past its first point inside the mesh: a thread's entry point lies
// on the segmented surface, which a CGAL mesh's facets may leave just outside; up to kEntryOutsideMm of it
// is dropped. A point outside the mesh farther along is an error naming it.
engine::Result<std::vector<PointMm>> insidePath(const Case& c) {
  const Eigen::Matrix3Xd x = c.mesh->restPositions();
  const engine::TetLocator tets(c.mesh->tets, x);
  const auto& curve = c.trajectory.curve;
  std::size_t first = 0;
  double outside = 0.0;
  const auto inside = [&](const PointMm& p) { return tets.locate(x, metres(p), 1e-6).has_value(); };
  while (first < curve.size() && !inside(curve[first])) {
    if (first > 0) outside += (metres(curve[first]) - metres(curve[first - 1])).norm() / kMmToM;
    if (outside > kEntryOutsideMm) break;
    ++first;
  }
  if (first == curve.size() || outside > kEntryOutsideMm) {
    return engine::makeError("the trajectory does not enter the mesh within " + std::to_string(int(kEntryOutsideMm)) +
                             " mm of its start " + mmText(curve.front()) + ": move its entry onto the foam");
  }
  for (std::size_t i = first; i < curve.size(); ++i) {
    if (!inside(curve[i])) {
      return engine::makeError("the trajectory leaves the mesh at " + mmText(curve[i]) + " (curve point " +
                               std::to_string(i) + " of " + std::to_string(curve.size()) +
                               "): keep the path inside the foam");
    }
  }
  // From exactly kPathStartDepthMm of arc length past the first point inside (interpolated on the
  // segment that crosses it: the curve is sampled every ~1 mm, and starting at the next sample instead
  // put the start ~2 mm in, which doubled the depth the tip lags at the puncture), keeping at least two
  // points.
  double along = 0.0;
  for (std::size_t i = first; i + 1 < curve.size(); ++i) {
    const engine::Vec3 a = metres(curve[i]), b = metres(curve[i + 1]);
    const double len = (b - a).norm() / kMmToM;
    if (along + len < kPathStartDepthMm) {
      along += len;
      continue;
    }
    if (i + 2 >= curve.size()) break;  // too short to cut: the last segment stays whole
    const double t = len > 0 ? (kPathStartDepthMm - along) / len : 0.0;
    const engine::Vec3 s = (a + t * (b - a)) / kMmToM;
    std::vector<PointMm> out{PointMm{s.x(), s.y(), s.z()}};
    out.insert(out.end(), curve.begin() + static_cast<std::ptrdiff_t>(i + 1), curve.end());
    return out;
  }
  return std::vector<PointMm>(curve.begin() + static_cast<std::ptrdiff_t>(first), curve.end());
}

// The case's model, its needle started on `path` (insidePath's).
engine::Result<std::shared_ptr<const engine::ModelGeometry>> modelGeometry(const Case& c, const std::vector<PointMm>& path) {
  engine::ModelGeometry g;
  g.source = "case " + (c.name.empty() ? std::string("(unnamed)") : c.name);
  g.mesh = *c.mesh;
  auto supports = engine::selectSupports(g.mesh, c.model.supports);
  if (!supports) return engine::makeError(supports.error());
  g.supports = std::move(*supports);
  for (const auto& m : c.markers) g.markers.push_back(metres(m));
  g.needle.length = c.model.needleLengthMm * kMmToM;
  g.needle.outerDiameter = c.model.needleOuterDiameterMm * kMmToM;
  g.needle.innerDiameter = c.model.needleInnerDiameterMm * kMmToM;
  const engine::Vec3 direction = firstDirection(path);
  if (!direction.allFinite()) return engine::makeError("the trajectory's first points coincide: it has no direction");
  auto entry = engine::entryOnSurface(g.mesh, metres(path.front()), direction);
  if (!entry) return engine::makeError(entry.error());
  g.needleBase = engine::needleStartPose(*entry, direction, g.needle.length, c.model.standOffMm * kMmToM);
  return engine::makeModelGeometry(std::move(g));
}

// The case's path inside its mesh, after the checks that a model needs a mesh and a trajectory.
engine::Result<std::vector<PointMm>> checkedPath(const Case& c) {
  if (!c.mesh) return engine::makeError("the case has no tetrahedral mesh: mesh the foam first");
  if (c.trajectory.curve.size() < 2) return engine::makeError("the case has no trajectory: plan one first");
  return insidePath(c);
}

}  // namespace

engine::Result<std::shared_ptr<const engine::ModelGeometry>> caseModelGeometry(const Case& c) {
  auto path = checkedPath(c);
  if (!path) return engine::makeError(path.error());
  return modelGeometry(c, *path);
}

engine::Result<engine::Scenario> caseScenario(const Case& c) {
  auto path = checkedPath(c);
  if (!path) return engine::makeError(path.error());
  auto geometry = modelGeometry(c, *path);
  if (!geometry) return engine::makeError(geometry.error());
  engine::Scenario scenario = engine::paperScenario();
  scenario.name = c.name.empty() ? "case" : c.name;
  scenario.trajectory.clear();
  // The controller's path: the curve about every 5 mm (the paper's scenario uses 17 points on 80 mm).
  const std::vector<PointMm>& curve = *path;
  const size_t stride = std::max<size_t>(1, static_cast<size_t>(std::lround(5.0 / c.parameters.curveStep)));
  for (size_t i = 0; i < curve.size(); i += stride) scenario.trajectory.push_back(metres(curve[i]));
  if ((curve.size() - 1) % stride != 0) scenario.trajectory.push_back(metres(curve.back()));
  scenario.hasObstacle = !c.obstacles.empty();
  if (scenario.hasObstacle) {
    const auto& o = c.obstacles.front();
    scenario.obstacle.center = metres(o.centre);
    scenario.obstacle.radius = o.radius * kMmToM;
  }
  scenario.maxCommands = c.parameters.maxCommands;
  // The plant's steps are cut to twice the robot's largest motion per command (a line search on the
  // displacement, SceneDescription::maxStepMove; equilibria unchanged). The one linearised step per
  // command can fall into a step-to-step oscillation that the plant, standing for a real foam, must not
  // have: on a 100 × 50 × 15 mm foam the tip swung 6 mm from command to command at 34 mm depth under
  // 0.25 mm moves of the robot, and the loop ended stuck; with the cut it reached (docs/validation.md).
  // The controller's model keeps whole steps: its J is the derivative of the step it predicts with.
  const double commandMove = scenario.maxSpeed * engine::InverseControllerSettings{}.period;  // [m]
  scenario.plant.maxStepMove = kPlantStepMoveCommands * commandMove;
  for (engine::ModelParameters* m : {&scenario.plant, &scenario.controller}) {
    // A case's mesh is any mesh: its surface faceted (InsertionParameters::smoothNormal), its foam
    // dragged far from the warped solver's rest tangent (SceneDescription::fastStepLimit).
    m->smoothContactNormal = true;
    m->fastStepLimit = kFastStepLimitCommands * commandMove;
    m->tissueE = c.parameters.tissueE;
    m->tissueNu = c.parameters.tissueNu;
    m->muN = c.parameters.muN;
    m->dN = c.parameters.dN;
    m->geometry = *geometry;
  }
  return scenario;
}

engine::Status setPlantCase(engine::Scenario& scenario, const Case& plantCase) {
  if (!scenario.controller.geometry) return engine::makeError("the scenario has no case model to pair a plant case with");
  auto plant = caseModelGeometry(plantCase);
  if (!plant) return engine::makeError("plant case: " + plant.error());
  const engine::ModelGeometry& c = *scenario.controller.geometry;
  const engine::ModelGeometry& p = **plant;
  if (p.markers.size() != c.markers.size()) {
    return engine::makeError("plant case: " + std::to_string(p.markers.size()) + " markers, the case has " +
                             std::to_string(c.markers.size()) + " (they are paired by name M0, M1, ...)");
  }
  const engine::Vec3 axis = c.needleBase.orientation * engine::Vec3::UnitX();
  const engine::Pose start = axis.dot(p.needleBase.position - c.needleBase.position) < 0 ? p.needleBase : c.needleBase;
  auto rebuilt = [&start](const engine::ModelGeometry& g) {
    engine::ModelGeometry copy = g;
    copy.embeddedMarkers.clear();
    copy.needleBase = start;
    return engine::makeModelGeometry(std::move(copy));
  };
  auto controller = rebuilt(c);
  if (!controller) return engine::makeError("the case with the plant case's start: " + controller.error());
  auto plantModel = rebuilt(p);
  if (!plantModel) return engine::makeError("plant case: " + plantModel.error());
  scenario.controller.geometry = std::move(*controller);
  scenario.plant.geometry = std::move(*plantModel);
  return {};
}

}  // namespace needlesteer::io
