#include "needlesteer/engine/scene.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

namespace needlesteer::engine {

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}
// The pose a fraction t of the way from a to b: position linear, orientation by slerp.
Pose between(const Pose& a, const Pose& b, double t) {
  if (t >= 1.0) return b;
  return {a.position + t * (b.position - a.position), a.orientation.slerp(t, b.orientation)};
}

// a + t (b − a), an empty vector standing for zero.
Eigen::VectorXd blend(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double t) {
  if (t >= 1.0 || (a.size() == 0 && b.size() == 0)) return b;
  const Eigen::Index n = std::max(a.size(), b.size());
  const Eigen::VectorXd a0 = a.size() == n ? a : Eigen::VectorXd::Zero(n);
  const Eigen::VectorXd b0 = b.size() == n ? b : Eigen::VectorXd::Zero(n);
  return a0 + t * (b0 - a0);
}

std::string mm(double m) {
  std::ostringstream s;
  s.precision(3);
  s << m * 1e3 << " mm";
  return s.str();
}
}  // namespace

Status NewtonSettings::validate() const {
  if (maxIterations < 1) return makeError("newton.max_iterations must be >= 1");
  if (!(displacementTolerance > 0) || !std::isfinite(displacementTolerance))
    return makeError("newton.displacement_tolerance must be > 0 m");
  if (!(forceTolerance > 0) || !std::isfinite(forceTolerance)) return makeError("newton.force_tolerance must be > 0 N");
  if (maxSubdivisions < 0 || maxSubdivisions > 30) return makeError("newton.max_subdivisions must be in [0, 30]");
  return {};
}

Result<Scene> Scene::create(SceneDescription d) {
  if (Status st = d.needle.validate(); !st) return makeError(st.error());
  if (Status st = d.insertion.validate(); !st) return makeError(st.error());
  auto field = CorotationalTetraForceField::create(d.mesh, d.materials);
  if (!field) return makeError(field.error());
  auto tissue = TissueSystem::create(std::move(*field), d.fixedNodes);
  if (!tissue) return makeError(tissue.error());
  auto needle = CorotationalBeamModel::create(d.needle, d.needleBase.position, d.needleBase.orientation);
  if (!needle) return makeError(needle.error());
  if (!std::isfinite(d.needleRegularisation) || d.needleRegularisation <= 0)
    return makeError("needle_regularisation (k_n) must be > 0");
  if (!std::isfinite(d.tissueRegularisation) || d.tissueRegularisation < 0)
    return makeError("tissue_regularisation (k_v) must be >= 0");
  if (!(d.stepLength > 0 && d.stepLength <= 1)) return makeError("step_length must be in (0, 1]");
  if (!std::isfinite(d.maxStepMove) || d.maxStepMove < 0) return makeError("max_step_move must be >= 0");
  if (!std::isfinite(d.fastStepLimit) || d.fastStepLimit < 0) return makeError("fast_step_limit must be >= 0");
  if (Status st = d.newton.validate(); !st) return makeError(st.error());

  Scene s;
  s.tissue_ = std::make_unique<TissueSystem>(std::move(*tissue));
  s.needle_ = std::make_unique<NeedleSystem>(std::move(*needle));
  s.needle_->setRegularisation(d.needleRegularisation);
  s.setTangents(d.needleTangent, d.tissueTangent);
  s.setNewtonSettings(d.newton);
  s.insertion_ = std::make_unique<NeedleInsertion>(d.mesh.tets, d.mesh.surfaceTriangles(), d.insertion,
                                                 d.mesh.restPositions());
  s.observations_ = std::make_unique<ObservationConstraints>(std::move(d.markers));
  if (d.tissueRegularisation > 0) s.tissue_->setRegularisation(s.observations_->carrierNodes(), d.tissueRegularisation);
  s.base_.setTarget(d.needleBase);
  s.statePose_ = d.needleBase;
  s.bindDistance_ = d.observationBindDistance;
  s.pairing_ = d.markerPairing;
  s.stepLength_ = d.stepLength;
  s.maxStepMove_ = d.maxStepMove;
  s.fastStepLimit_ = d.fastStepLimit;
  s.tissue_->setMode(d.tissueSolver);
  Eigen::AlignedBox3d box;
  for (const Vec3& p : d.mesh.nodes) box.extend(p);
  s.sceneSize_ = std::max(box.diagonal().norm(), d.needle.length);
  s.solver_.setSettings(d.solver);
  return s;
}

Status Scene::freeMotion() {
  if (Status st = tissue_->freeMotion(tissueLoad_, tissueFree_); !st) return st;
  return needle_->freeMotion(needleLoad_, needleFree_);
}

void Scene::buildConstraintJacobian() {
  rows_.clear();
  const ConstraintContext ctx = context();
  baseRow_ = base_.define(rows_, ctx);
  insertion_->define(rows_, ctx);
  if (pairing_ == SceneDescription::MarkerPairing::byName) {
    observations_->bindByName();
  } else {
    observations_->bind(tissue_->positions(), bindDistance_);
  }
  observationRow_ = rows_.rows();
  observations_->define(rows_, tissue_->positions(), tissueFree_);
}

Status Scene::computeCompliance() {
  hn_ = rows_.needleJacobian(needle_->dofCount());
  hv_ = rows_.tissueJacobian(tissue_->dofCount());
  const auto& hn = hn_;
  const auto& hv = hv_;
  // A_n⁻¹ H_nᵀ for the rows that touch the needle only (the observation rows, most of them, do not):
  // the same columns, column by column, as solving for all of them, without the zero ones.
  needleRows_.clear();
  for (int r = 0; r < hn.outerSize(); ++r)
    if (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator(hn, r)) needleRows_.push_back(r);
  needleRhs_.setZero(needle_->dofCount(), Eigen::Index(needleRows_.size()));
  for (size_t k = 0; k < needleRows_.size(); ++k)
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(hn, needleRows_[k]); it; ++it)
      needleRhs_(it.col(), Eigen::Index(k)) = it.value();
  needle_->solve(needleRhs_, needleSolved_);
  needleResponse_.setZero(needle_->dofCount(), rows_.rows());
  for (size_t k = 0; k < needleRows_.size(); ++k) needleResponse_.col(needleRows_[k]) = needleSolved_.col(Eigen::Index(k));
  Eigen::MatrixXd w = hn * needleResponse_, wv;
  if (Status st = tissue_->compliance(hv, wv); !st) return st;
  w += wv;
  return solver_.prepare(w, rows_.blocks());
}

Result<SolveReport> Scene::solveConstraints(const Eigen::VectorXd& deltaFree, Eigen::VectorXd& lambda) {
  return solver_.solve(deltaFree, lambda);
}

void Scene::correctedIncrements(const Eigen::VectorXd& lambda, Eigen::VectorXd& needleDx,
                                Eigen::VectorXd& tissueDx) const {
  needleDx = needleFree_ + needleResponse_ * lambda;
  tissue_->response(lambda, tissueDx);
  tissueDx += tissueFree_;
}

void Scene::correctedIncrements(const Eigen::VectorXd& lambda, const std::vector<int>& tissueNodes,
                                Eigen::VectorXd& needleDx, Eigen::VectorXd& tissueDx) const {
  needleDx.noalias() = needleResponse_ * lambda;
  needleDx += needleFree_;
  tissue_->response(lambda, tissueNodes, tissueDx);
  for (int n : tissueNodes) tissueDx.segment<3>(3 * n) += tissueFree_.segment<3>(3 * n);
}

Status Scene::correctiveMotion(const Eigen::VectorXd& lambda) {
  Eigen::VectorXd& needleDx = needleDx_;
  Eigen::VectorXd& tissueDx = tissueDx_;
  correctedIncrements(lambda, needleDx, tissueDx);
  // A step that moves anything by more than a tenth of the scene's size (the whole scene when steps
  // are cut to maxStepMove) is a blow-up, not a motion.
  if (!needleDx.allFinite() || !tissueDx.allFinite()) return makeError("the corrective motion is not finite");
  const double moveLimit = (maxStepMove_ > 0 ? 1.0 : 0.1) * sceneSize_;
  double largest = 0;
  // The nodes' translations are the first 3 of every `stride` entries of dx.
  auto check = [&](const Eigen::VectorXd& dx, int stride, const char* what) -> Status {
    for (Eigen::Index n = 0; n < dx.size() / stride; ++n) {
      const double m = dx.segment<3>(stride * n).norm();
      if (m > moveLimit)
        return makeError(std::string("the ") + what + " node " + std::to_string(n) + " would move " +
                         std::to_string(m * 1e3) + " mm in one step (divergence)" +
                         (newton_.maxIterations > 1 ? ""
                                                    : "; a large load or motion needs steps iterated to "
                                                      "equilibrium (solver newton_iterations > 1)"));
      largest = std::max(largest, m);
    }
    return {};
  };
  if (Status st = check(needleDx, 6, "needle"); !st) return st;
  if (Status st = check(tissueDx, 3, "tissue"); !st) return st;
  if (fastStepLimit_ > 0 && tissue_->stepMode() != TissueSolverMode::exact && largest > fastStepLimit_)
    return makeError("the fast tissue step would move a node " + std::to_string(largest * 1e3) + " mm (over " +
                     std::to_string(fastStepLimit_ * 1e3) + " mm)");
  // The damped Newton step (SceneDescription::stepLength), shortened to maxStepMove; the increments
  // stay whole.
  double alpha = stepLength_;
  if (maxStepMove_ > 0 && alpha * largest > maxStepMove_) alpha = maxStepMove_ / largest;
  lastLargestMove_ = largest;
  needle_->model().applyIncrement(needleDx, alpha);
  tissue_->applyIncrement(tissueDx, alpha);
  appliedFraction_ = alpha;
  return {};
}

Result<StepReport> Scene::iteration() {
  auto report = attemptStep();
  if (!report && tissue_->mode() != TissueSolverMode::exact) {
    // A fast (approximate) tissue step failed: the state is rolled back; redo this one step exactly.
    tissue_->useExactForNextStep();
    auto retried = attemptStep();
    if (retried) retried->exactFallback = true;
    report = retried ? std::move(retried) : makeError(report.error() + "; the exact retry failed too: " + retried.error());
  }
  if (report) {
    report->increment = report->stepFraction * lastLargestMove_;
    report->residual = outOfBalance();
    report->converged = report->increment <= newton_.displacementTolerance && report->residual <= newton_.forceTolerance;
  }
  return report;
}

double Scene::outOfBalance() const {
  Eigen::VectorXd rt = tissue_->freeForce(), rn = needle_->freeForce();
  if (rows_.rows() > 0 && lambda_.size() == rows_.rows()) {  // H of this iteration, from computeCompliance
    rt.noalias() += hv_.transpose() * lambda_;
    rn.noalias() += hn_.transpose() * lambda_;
  }
  double r = 0;
  for (int n = 0; n < tissue_->nodeCount(); ++n)
    if (!tissue_->isFixed(n)) r = std::max(r, rt.segment<3>(3 * n).cwiseAbs().maxCoeff());
  constexpr int kNode = CorotationalBeamModel::dofsPerNode;
  for (Eigen::Index n = 0; n < rn.size() / kNode; ++n) r = std::max(r, rn.segment<3>(kNode * n).cwiseAbs().maxCoeff());
  return r;
}

void applyFrictionHysteresis(const NewtonSettings& newton, GaussSeidelSolver& solver) {
  if (newton.maxIterations > 1) solver.setFrictionHysteresis(newton.forceTolerance, newton.displacementTolerance);
  else solver.setFrictionHysteresis(0.0, 0.0);
}

void Scene::setNewtonSettings(const NewtonSettings& s) {
  newton_ = s;
  applyFrictionHysteresis(newton_, solver_);
}

Result<StepReport> Scene::step() {
  if (newton_.maxIterations > 1) return convergedStep();
  insertion_->beginStep();
  auto report = iteration();
  if (report) statePose_ = base_.target();
  else base_.setTarget(statePose_);
  return report;
}

Status Scene::converge(StepReport& total) {
  for (int k = 0; k < newton_.maxIterations; ++k) {
    auto r = iteration();
    if (!r) return makeError(r.error());
    ++total.iterations;
    total.times.freeMotion += r->times.freeMotion;
    total.times.constraintDefinition += r->times.constraintDefinition;
    total.times.compliance += r->times.compliance;
    total.times.constraintSolve += r->times.constraintSolve;
    total.times.correctiveMotion += r->times.correctiveMotion;
    total.solve = r->solve;
    total.constraintRows = r->constraintRows;
    total.punctured = r->punctured;
    total.couplingPoints = r->couplingPoints;
    total.contactForce = r->contactForce;
    total.exactFallback = total.exactFallback || r->exactFallback;
    total.stepFraction = r->stepFraction;
    total.residual = r->residual;
    total.increment = r->increment;
    if (r->converged) return {};
    // A true divergence (non-finite values, a blow-up) fails the iteration itself (correctiveMotion); a
    // slow or stalled approach runs out of iterations, and the step is sub-divided (convergedStep).
  }
  return makeError("no equilibrium within " + std::to_string(newton_.maxIterations) + " Newton iterations (out of balance " +
                   std::to_string(total.residual) + " N, last move " + mm(total.increment) + ")");
}

Result<StepReport> Scene::convergedStep() {
  saveStateInto(stepStart_);
  const Pose from = statePose_, to = base_.target();
  const Eigen::VectorXd tissueFrom = appliedTissueLoad_, tissueTo = tissueLoad_;
  const Eigen::VectorXd needleFrom = appliedNeedleLoad_, needleTo = needleLoad_;
  StepReport total;
  total.iterations = 0;
  total.substeps = 0;
  const double smallest = std::ldexp(1.0, -newton_.maxSubdivisions);
  double done = 0, size = 1;
  while (done < 1.0) {
    const double t = std::min(1.0, done + size);
    saveStateInto(substepStart_);
    base_.setTarget(between(from, to, t));
    tissueLoad_ = blend(tissueFrom, tissueTo, t);
    needleLoad_ = blend(needleFrom, needleTo, t);
    insertion_->beginStep();
    const Status st = converge(total);
    if (st) {
      insertion_->update(lambda_, tissue_->positions(), needle_->model());
      total.punctured = insertion_->punctured();
      total.couplingPoints = static_cast<int>(insertion_->couplingPoints().size());
      total.contactForce = insertion_->contactForce();
      statePose_ = base_.target();
      done = t;
      ++total.substeps;
      size = std::min(2 * size, 1.0);
      continue;
    }
    (void)restoreState(substepStart_);
    statePose_ = between(from, to, done);  // the pose the restored state was reached with
    base_.setTarget(statePose_);
    size *= 0.5;
    if (size < smallest) {
      (void)restoreState(stepStart_);
      statePose_ = from;
      base_.setTarget(from);
      tissueLoad_ = tissueTo;
      needleLoad_ = needleTo;
      return makeError("simulation step rolled back: no equilibrium at " + std::to_string(t) +
                       " of the step, even in steps of 1/" + std::to_string(1 << newton_.maxSubdivisions) +
                       " of it: " + st.error());
    }
  }
  appliedTissueLoad_ = tissueTo;
  appliedNeedleLoad_ = needleTo;
  total.converged = true;
  return total;
}

Result<StepReport> Scene::attemptStep() {
  saveStateInto(rollback_);
  auto fail = [&, statePose = statePose_](const std::string& why) -> Result<StepReport> {
    (void)restoreState(rollback_);
    statePose_ = statePose;  // the roll-back state holds the pose of this attempt, not the state's
    return makeError("simulation step rolled back: " + why);
  };
  StepReport report;
  auto t0 = Clock::now();
  if (Status st = freeMotion(); !st) return fail(st.error());
  if (!tissueFree_.allFinite() || !needleFree_.allFinite()) return fail("the free motion is not finite");
  report.times.freeMotion = msSince(t0);

  t0 = Clock::now();
  buildConstraintJacobian();
  report.times.constraintDefinition = msSince(t0);

  t0 = Clock::now();
  if (Status st = computeCompliance(); !st) return fail(st.error());
  report.times.compliance = msSince(t0);

  t0 = Clock::now();
  if (lambda_.size() != rows_.rows()) lambda_ = Eigen::VectorXd::Zero(rows_.rows());
  auto solved = solveConstraints(rows_.deltaFreeVector(), lambda_);
  if (!solved) return fail(solved.error());
  report.solve = *solved;
  report.times.constraintSolve = msSince(t0);

  t0 = Clock::now();
  if (Status st = correctiveMotion(lambda_); !st) return fail(st.error());
  if (!tissue_->positions().allFinite()) return fail("the tissue positions are not finite");
  for (int i = 0; i < needle().nodeCount(); ++i)
    if (!needle().position(i).allFinite()) return fail("the needle positions are not finite");
  // The insertion's discrete changes (puncture, coupling points added or dropped) once per step: after
  // its only iteration, or after the converged iterations of a Newton step (convergedStep), which
  // otherwise could flip the constraints' set from one iteration to the next.
  if (newton_.maxIterations <= 1) insertion_->update(lambda_, tissue_->positions(), needle_->model());
  report.times.correctiveMotion = msSince(t0);

  report.stepFraction = appliedFraction_;
  report.constraintRows = rows_.rows();
  report.punctured = insertion_->punctured();
  report.couplingPoints = static_cast<int>(insertion_->couplingPoints().size());
  report.contactForce = insertion_->contactForce();
  times_ = report.times;
  return report;
}

SceneState Scene::saveState() const {
  SceneState s;
  saveStateInto(s);
  return s;
}

void Scene::saveStateInto(SceneState& s) const {
  s.tissue = tissue_->positions();
  tissue_->copyRotations(s.tissueRotations);
  s.needle = needle_->model().saveState();
  s.insertion = insertion_->saveState();
  s.robot = base_.target();
  s.lambda = lambda_;
}

Status Scene::restoreState(const SceneState& s) {
  if (s.tissue.cols() != tissue_->nodeCount()) return makeError("scene state: tissue node count differs");
  if (Status st = needle_->model().restoreState(s.needle); !st) return st;
  if (Status st = tissue_->setRotations(s.tissueRotations); !st) return st;
  tissue_->setPositions(s.tissue);
  insertion_->restoreState(s.insertion);
  base_.setTarget(s.robot);
  statePose_ = s.robot;
  lambda_ = s.lambda;
  return {};
}

}  // namespace needlesteer::engine
