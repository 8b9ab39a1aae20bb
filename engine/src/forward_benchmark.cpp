#include "needlesteer/engine/forward_benchmark.hpp"

#include <algorithm>

#include "needlesteer/engine/paper_scene.hpp"
#include "needlesteer/engine/paper_setup.hpp"

namespace needlesteer::engine {

namespace {
constexpr double kPushPerStep = 0.26e-3;  // 25 mm/s at 94 commands per second (§VI-C)

PhaseStatistics statistics(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v.front(), v.back()};
}
}  // namespace

Result<Scene> makeInsertedPaperScene(TissueSolverMode mode, const std::function<bool(double)>& progress) {
  SceneDescription d = paperSceneDescription();
  d.tissueSolver = mode;
  std::vector<EmbeddedPoint> markers = d.markers;
  auto scene = Scene::create(std::move(d));
  if (!scene) return scene;
  std::vector<Vec3> observed;
  for (const auto& m : markers) observed.push_back(m.position(scene->tissue().positions()));
  scene->setObservations(observed);
  Pose pose = scene->robotPose();
  const double target = paper::kInsertionDepth;
  while (scene->needle().tipPosition().x() < target) {
    pose.position.x() += kPushPerStep;
    scene->setRobotPose(pose);
    auto r = scene->step();
    if (!r) return makeError(r.error());
    if (progress && !progress(std::clamp(scene->needle().tipPosition().x() / target, 0.0, 1.0)))
      return makeError("cancelled");
    if (pose.position.x() > target + paper::kNeedleLength) return makeError("the needle did not go in");
  }
  return scene;
}

Result<ForwardBenchmarkResult> runForwardBenchmark(TissueSolverMode mode, int steps,
                                                   const std::function<bool(double)>& progress,
                                                   const ForwardBenchmarkNewton& converged) {
  if (steps < 1) return makeError("bench: steps must be >= 1");
  if (Status st = converged.newton.validate(); !st) return makeError("bench: " + st.error());
  auto scene = makeInsertedPaperScene(mode, progress);
  if (!scene) return makeError(scene.error());
  if (converged.newton.maxIterations > 1) {
    scene->setNewtonSettings(converged.newton);
    scene->setTangents(converged.needleTangent, converged.tissueTangent);
  }
  std::vector<double> fm, cd, cc, sc, cm, total, iterations;
  ForwardBenchmarkResult out;
  Pose pose = scene->robotPose();
  for (int i = 0; i < steps; ++i) {
    pose.position.x() += 0.01e-3;  // keep the problem moving: a real insertion never sits still
    scene->setRobotPose(pose);
    auto r = scene->step();
    if (!r) return makeError(r.error());
    fm.push_back(r->times.freeMotion);
    cd.push_back(r->times.constraintDefinition);
    cc.push_back(r->times.compliance);
    sc.push_back(r->times.constraintSolve);
    cm.push_back(r->times.correctiveMotion);
    total.push_back(r->times.total());
    iterations.push_back(r->iterations);
    out.constraintRows = r->constraintRows;
    out.couplingPoints = r->couplingPoints;
  }
  out.mode = mode;
  out.newtonIterations = converged.newton.maxIterations;
  out.iterations = statistics(iterations);
  out.tetrahedra = scene->tissue().field().elementCount();
  out.beams = scene->needle().beamCount();
  out.markers = static_cast<int>(scene->observations().modelPoints().size());
  out.steps = steps;
  out.insertionDepth = scene->needle().tipPosition().x();
  out.freeMotion = statistics(fm);
  out.constraintDefinition = statistics(cd);
  out.compliance = statistics(cc);
  out.constraintSolve = statistics(sc);
  out.correctiveMotion = statistics(cm);
  out.total = statistics(total);
  return out;
}

}  // namespace needlesteer::engine
