#pragma once
// The forward-step benchmark of the paper's Fig. 14 table: the paper's scene with the needle inserted
// 80 mm (its sliding constraints in place) and 25 observation markers, then per-phase timings of
// steady steps. Shared by the Google Benchmark program and `needlesteer-cli bench`.
#include <functional>
#include <vector>

#include "needlesteer/engine/scene.hpp"

namespace needlesteer::engine {

struct PhaseStatistics {
  double median = 0, min = 0, max = 0;  // ms
};

// Converged steps for the timed steps (the insertion before them is the one-step scheme's): Newton with the
// full tangents of needle and tissue (issue 17). maxIterations 1 (the default): the paper's one-step scheme.
struct ForwardBenchmarkNewton {
  NewtonSettings newton{};
  BeamTangent needleTangent = BeamTangent::full;
  TissueTangent tissueTangent = TissueTangent::full;
};

struct ForwardBenchmarkResult {
  TissueSolverMode mode = TissueSolverMode::exact;
  int newtonIterations = 1;  // the setting; 1: one-step scheme
  int tetrahedra = 0, beams = 0, constraintRows = 0, couplingPoints = 0, markers = 0, steps = 0;
  double insertionDepth = 0;  // m
  PhaseStatistics freeMotion, constraintDefinition, compliance, constraintSolve, correctiveMotion, total;
  PhaseStatistics iterations;  // Newton iterations per step (all sub-steps), 1 each for the one-step scheme
};

// Inserts the needle (progress in [0, 1] reported through `progress`, which may return false to
// cancel), then times `steps` steps while the robot keeps pushing slowly.
Result<Scene> makeInsertedPaperScene(TissueSolverMode mode, const std::function<bool(double)>& progress = {});
Result<ForwardBenchmarkResult> runForwardBenchmark(TissueSolverMode mode, int steps,
                                                   const std::function<bool(double)>& progress = {},
                                                   const ForwardBenchmarkNewton& converged = {});

}  // namespace needlesteer::engine
