#include "needlesteer/engine/beam_static_solver.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include <Eigen/SparseLU>

namespace needlesteer::engine {
namespace {

constexpr int kClamped = CorotationalBeamModel::dofsPerNode;  // node 0's DoFs

// Free-DoF residual f_ext + f_int with moments in force units, so that one norm weighs both.
VecX scaledResidual(const CorotationalBeamModel& model, const VecX& load, double fraction, double length) {
  VecX r = fraction * load;
  model.addForce(r);
  VecX free = r.tail(r.size() - kClamped);
  for (Eigen::Index i = 3; i < free.size(); i += 6) free.segment<3>(i) /= length;
  return free;
}

// Positions and rotations × beam length, so that one norm weighs both.
double incrementNorm(const VecX& dx, double length) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < dx.size(); i += 6) {
    sum += dx.segment<3>(i).squaredNorm() + length * length * dx.segment<3>(i + 3).squaredNorm();
  }
  return std::sqrt(sum);
}

}  // namespace

Result<BeamStaticReport> BeamStaticSolver::solve(CorotationalBeamModel& model, const VecX& load) const {
  const int n = model.dofCount();
  if (load.size() != n) {
    std::ostringstream s;
    s << "beam load has " << load.size() << " entries, the needle " << n << " DoFs";
    return makeError(s.str());
  }
  if (!load.allFinite()) return makeError("beam load is not finite");
  if (options_.loadSteps < 1 || options_.maxIterations < 1) {
    return makeError("beam static solver needs loadSteps >= 1 and maxIterations >= 1");
  }
  const BeamState entry = model.saveState();
  double totalLength = 0.0;
  for (int e = 0; e < model.beamCount(); ++e) totalLength += model.beam(e).length();
  const double length = totalLength / model.beamCount();

  VecX scaledLoad = load.tail(n - kClamped);
  for (Eigen::Index i = 3; i < scaledLoad.size(); i += 6) scaledLoad.segment<3>(i) /= length;
  const double reference = std::max(scaledLoad.norm(), 1e-300);

  BeamStaticReport report;
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::SparseMatrix<double> k(n - kClamped, n - kClamped);
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  bool analysed = false;
  VecX dx = VecX::Zero(n);

  double done = 0.0;
  double step = 1.0 / options_.loadSteps;
  int halvings = 0;
  while (done < 1.0 - 1e-12) {
    const double target = std::min(1.0, done + step);
    const BeamState start = model.saveState();
    bool converged = false;
    int iterations = 0;
    double residual = scaledResidual(model, load, target, length).norm() / reference;
    while (iterations < options_.maxIterations) {
      if (residual < options_.tolerance) {
        converged = true;
        break;
      }
      triplets.clear();
      // Shifted by −6: node 0's rows and columns fall below 0 and are dropped (clamped).
      model.addStiffness(triplets, options_.tangent, -kClamped);
      std::erase_if(triplets, [](const auto& t) { return t.row() < 0 || t.col() < 0; });
      k.setFromTriplets(triplets.begin(), triplets.end());
      if (!analysed) {
        lu.analyzePattern(k);
        analysed = true;
      }
      lu.factorize(k);
      if (lu.info() != Eigen::Success) break;
      VecX r = target * load;
      model.addForce(r);
      dx.tail(n - kClamped) = lu.solve(r.tail(n - kClamped));
      if (!dx.allFinite()) break;
      // No residual line search: the first step of a bending load stretches the chords, and the
      // residual grows before Newton brings it down. Only a rotation far beyond the linear range is
      // scaled back, so that the log map of the local rotations stays unambiguous.
      double alpha = 1.0;
      for (Eigen::Index i = 3; i < dx.size(); i += 6) {
        alpha = std::min(alpha, options_.maxRotationIncrement / std::max(dx.segment<3>(i).norm(), 1e-300));
      }
      model.applyIncrement(dx, alpha);
      ++iterations;
      residual = scaledResidual(model, load, target, length).norm() / reference;
      if (!std::isfinite(residual)) break;
      // Below some load level the round-off of the positions (ε |x| EA/L) dominates the residual:
      // a correction at round-off size is convergence too.
      if (alpha == 1.0 && incrementNorm(dx, length) < options_.incrementTolerance * totalLength) {
        converged = true;
        break;
      }
    }
    report.iterations += iterations;
    if (converged) {
      done = target;
      ++report.loadSteps;
      report.maxIterationsPerStep = std::max(report.maxIterationsPerStep, iterations);
      report.relativeResidual = residual;
      continue;
    }
    (void)model.restoreState(start);
    if (++halvings > options_.maxStepHalvings) {
      (void)model.restoreState(entry);
      std::ostringstream s;
      s << "beam static solve did not converge at load fraction " << target << " (relative residual "
        << residual << " after " << iterations << " iterations)";
      return makeError(s.str());
    }
    step *= 0.5;
  }
  return report;
}

}  // namespace needlesteer::engine
