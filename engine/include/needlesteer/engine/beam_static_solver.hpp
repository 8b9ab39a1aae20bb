#pragma once
// Static equilibrium of a needle clamped at its base (node 0) under dead nodal loads: load increments,
// each solved by Newton–Raphson on K_t Δx = f_ext + f_int; a step that fails is halved. Used to check
// the beam model against closed-form and tabulated solutions, and to pre-bend a needle.
#include "needlesteer/engine/corotational_beam_model.hpp"
#include "needlesteer/engine/result.hpp"
#include "needlesteer/engine/types.hpp"

namespace needlesteer::engine {

struct BeamStaticOptions {
  int loadSteps = 10;
  int maxIterations = 30;  // per load step, before the step is halved
  int maxStepHalvings = 6;
  // On ‖f_ext + f_int‖ / ‖f_ext‖ over the free DoFs, moments divided by the mean beam length.
  double tolerance = 1e-10;
  // Or: a full Newton correction below this fraction of the needle length (round-off level).
  double incrementTolerance = 1e-13;
  // Largest nodal rotation of one Newton correction [rad]; a longer correction is scaled down.
  double maxRotationIncrement = 0.5;
  BeamTangent tangent = BeamTangent::full;
};

struct BeamStaticReport {
  int loadSteps = 0;   // steps taken, halvings included
  int iterations = 0;  // Newton iterations over all steps
  int maxIterationsPerStep = 0;
  double relativeResidual = 0.0;
};

class BeamStaticSolver {
 public:
  explicit BeamStaticSolver(BeamStaticOptions options = {}) : options_(options) {}

  // load: dofCount() world forces and moments, fixed in direction (dead). Node 0 keeps its pose.
  // On failure the model is restored to its state on entry.
  Result<BeamStaticReport> solve(CorotationalBeamModel& model, const VecX& load) const;

 private:
  BeamStaticOptions options_;
};

}  // namespace needlesteer::engine
