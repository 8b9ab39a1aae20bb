// Forward step of the paper's scene (Fig. 14 table): 2592 tetrahedra, 28 beams, needle inserted
// 80 mm with its sliding constraints, 25 observation markers. Counters give the per-phase times.
#include <benchmark/benchmark.h>

#include "needlesteer/engine/forward_benchmark.hpp"

namespace ne = needlesteer::engine;

// newtonIterations > 1: converged steps (issue 17), with the full tangents; the counter `iterations` is
// their mean number of iterations per step.
static void forwardStep(benchmark::State& state, ne::TissueSolverMode mode, int newtonIterations = 1) {
  auto scene = ne::makeInsertedPaperScene(mode);
  if (!scene) {
    state.SkipWithError(scene.error().c_str());
    return;
  }
  if (newtonIterations > 1) {
    ne::NewtonSettings n;
    n.maxIterations = newtonIterations;
    scene->setNewtonSettings(n);
    scene->setTangents(ne::BeamTangent::full, ne::TissueTangent::full);
  }
  double iterations = 0;
  ne::Pose pose = scene->robotPose();
  ne::PhaseTimes sum;
  for (auto _ : state) {
    pose.position.x() += 0.01e-3;
    scene->setRobotPose(pose);
    auto r = scene->step();
    if (!r) {
      state.SkipWithError(r.error().c_str());
      return;
    }
    sum.freeMotion += r->times.freeMotion;
    sum.constraintDefinition += r->times.constraintDefinition;
    sum.compliance += r->times.compliance;
    sum.constraintSolve += r->times.constraintSolve;
    sum.correctiveMotion += r->times.correctiveMotion;
    iterations += r->iterations;
  }
  const double n = double(state.iterations());
  state.counters["FM_ms"] = sum.freeMotion / n;
  state.counters["CD_ms"] = sum.constraintDefinition / n;
  state.counters["CC_ms"] = sum.compliance / n;
  state.counters["SC_ms"] = sum.constraintSolve / n;
  state.counters["CM_ms"] = sum.correctiveMotion / n;
  state.counters["iterations"] = iterations / n;
}
BENCHMARK_CAPTURE(forwardStep, exact, ne::TissueSolverMode::exact)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(forwardStep, warped, ne::TissueSolverMode::warped)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(forwardStep, exact_newton, ne::TissueSolverMode::exact, 30)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(forwardStep, warped_newton, ne::TissueSolverMode::warped, 30)->Unit(benchmark::kMillisecond)->MinTime(2.0);
