// Forward step of the paper's scene (Fig. 14 table): 2592 tetrahedra, 28 beams, needle inserted
// 80 mm with its sliding constraints, 25 observation markers. Counters give the per-phase times.
#include <benchmark/benchmark.h>

#include "needlesteer/engine/forward_benchmark.hpp"

namespace ne = needlesteer::engine;

static void forwardStep(benchmark::State& state, ne::TissueSolverMode mode) {
  auto scene = ne::makeInsertedPaperScene(mode);
  if (!scene) {
    state.SkipWithError(scene.error().c_str());
    return;
  }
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
  }
  const double n = double(state.iterations());
  state.counters["FM_ms"] = sum.freeMotion / n;
  state.counters["CD_ms"] = sum.constraintDefinition / n;
  state.counters["CC_ms"] = sum.compliance / n;
  state.counters["SC_ms"] = sum.constraintSolve / n;
  state.counters["CM_ms"] = sum.correctiveMotion / n;
}
BENCHMARK_CAPTURE(forwardStep, exact, ne::TissueSolverMode::exact)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(forwardStep, warped, ne::TissueSolverMode::warped)->Unit(benchmark::kMillisecond)->MinTime(2.0);
