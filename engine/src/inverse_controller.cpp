#include "needlesteer/engine/inverse_controller.hpp"

#include <Eigen/SVD>
#include <chrono>
#include <cmath>

namespace needlesteer::engine {

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

Quat expMap(const Vec3& theta) {
  const double a = theta.norm();
  if (a < 1e-300) return Quat::Identity();
  return Quat(Eigen::AngleAxisd(a, theta / a));
}

double angleBetween(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }
}  // namespace

const char* toString(ControllerStatus s) {
  switch (s) {
    case ControllerStatus::progressing: return "progressing";
    case ControllerStatus::reached: return "reached";
    case ControllerStatus::stuck: return "stuck";
    case ControllerStatus::failed: return "failed";
  }
  return "?";
}

const char* toString(JacobianSpace s) { return s == JacobianSpace::constraint ? "constraint" : "motion"; }
const char* toString(JacobianMarkers m) { return m == JacobianMarkers::held ? "held" : "forces"; }

std::optional<JacobianMarkers> parseJacobianMarkers(const std::string& name) {
  if (name == "held") return JacobianMarkers::held;
  if (name == "forces") return JacobianMarkers::forces;
  return std::nullopt;
}

Status InverseControllerSettings::validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!std::isfinite(eta) || eta < 0 || eta > 1) return makeError("controller: eta must be in [0, 1]");
  if (!positive(angleLength)) return makeError("controller: angle_length must be > 0");
  if (!positive(translationStep) || !positive(rotationStep)) return makeError("controller: perturbations must be > 0");
  if (!positive(maxSpeed) || !positive(period) || !positive(maxRotation))
    return makeError("controller: max_speed, period and max_rotation must be > 0");
  if (!positive(targetStep) || !positive(advanceTolerance) || !positive(reachTolerance))
    return makeError("controller: target_step, advance_tolerance and reach_tolerance must be > 0");
  if (!(singularCutoff >= 0 && singularCutoff < 1) || !(damping >= 0 && damping < 1))
    return makeError("controller: singular_cutoff and damping must be in [0, 1)");
  if (stallCommands < 1 || maxStalledCommands < stallCommands || !(minProgress >= 0))
    return makeError("controller: stall_commands >= 1, max_stalled_commands >= stall_commands, min_progress >= 0");
  return {};
}

InverseController::InverseController(Scene& scene, Trajectory trajectory, InverseControllerSettings settings,
                                     CorotationalBeamModel needle)
    : scene_(&scene), trajectory_(std::move(trajectory)), settings_(settings), prevNeedle_(std::move(needle)) {
  for (const auto& p : trajectory_.embedded()) trajectoryNodes_.insert(trajectoryNodes_.end(), p.nodes.begin(), p.nodes.end());
  std::sort(trajectoryNodes_.begin(), trajectoryNodes_.end());
  trajectoryNodes_.erase(std::unique(trajectoryNodes_.begin(), trajectoryNodes_.end()), trajectoryNodes_.end());
}

Result<InverseController> InverseController::create(Scene& scene, Trajectory trajectory,
                                                    InverseControllerSettings settings) {
  if (Status st = settings.validate(); !st) return makeError(st.error());
  for (const auto& p : trajectory.embedded())
    for (int n : p.nodes)
      if (n < 0 || n >= scene.tissue().nodeCount())
        return makeError("controller: the trajectory was embedded in another mesh (node " + std::to_string(n) + ")");
  if (settings.space == JacobianSpace::motion) settings.keepMotionReference = true;
  return InverseController(scene, std::move(trajectory), settings, scene.needle());
}

Vec4 InverseController::objective(const Vec3& tip, const Vec3& direction, const Eigen::Matrix3Xd& x) const {
  Vec4 e;
  e.head<3>() = tip - trajectory_.point(c_, x);
  e[3] = settings_.eta * settings_.angleLength * angleBetween(direction, trajectory_.tangent(c_, x));
  return e;
}

Vec4 InverseController::objective(const Vec3& tip, const Vec3& direction, const Eigen::Matrix3Xd& x,
                                  const Eigen::VectorXd& dx) const {
  Vec4 e;
  e.head<3>() = tip - trajectory_.point(c_, x, dx);
  e[3] = settings_.eta * settings_.angleLength * angleBetween(direction, trajectory_.tangent(c_, x, dx));
  return e;
}

Vec4 InverseController::objective() const {
  return objective(scene_->needle().tipPosition(), scene_->needle().tipDirection(), scene_->tissue().positions());
}

Pose InverseController::perturbed(const Pose& x, int i) const {
  Pose p = x;
  if (i < 3) {
    p.position[i] += settings_.translationStep;
  } else {
    p.orientation = (Quat(Eigen::AngleAxisd(settings_.rotationStep, Vec3::Unit(i - 3))) * p.orientation).normalized();
  }
  return p;
}

Status InverseController::forwardStep(const Pose& pose, CommandTimes& times) {
  if (settings_.keepMotionReference) {
    prevFull_ = scene_->saveState();
    prevObservations_ = scene_->observations().observations();
  }
  scene_->setRobotPose(pose);
  auto r = scene_->step();  // a failed step puts the robot pose back too
  if (!r) {  // rolled back: p̄ is the state the scene is back at
    if (Status st = prevNeedle_.restoreState(scene_->needle().saveState()); !st) return st;
    prevTissue_ = scene_->tissue().positions();
    return makeError(r.error());
  }
  // p̄ for the next Jacobian: the needle and tissue that the step's last linearisation was made about
  // (before the step; with Newton steps, before the last iteration, i.e. at the converged state).
  const SceneState& linearised = scene_->linearisationState();
  if (Status st = prevNeedle_.restoreState(linearised.needle); !st) return st;
  prevTissue_ = linearised.tissue;
  times.fm += r->times.freeMotion;
  times.cd += r->times.constraintDefinition;
  times.cc += r->times.compliance;
  times.sc += r->times.constraintSolve;
  times.solves += 1;
  primed_ = true;
  return {};
}

Status InverseController::prime() {
  if (primed_) return {};
  CommandTimes t;
  if (Status st = forwardStep(scene_->robotPose(), t); !st) return st;
  windowDepth_ = trajectory_.project(scene_->needle().tipPosition(), scene_->tissue().positions()).arcLength;
  return {};
}

bool InverseController::keepsMarkerForces() const {
  return settings_.markers == JacobianMarkers::forces && scene_->observationRow() < scene_->rows().rows();
}

Vec4 InverseController::objectiveAfter(const Eigen::VectorXd& needleDx, const Eigen::VectorXd& tissueDx) const {
  const int last = prevNeedle_.nodeCount() - 1;
  const Vec3 tip = prevNeedle_.tipPosition() + needleDx.segment<3>(6 * last);
  const Vec3 dir = expMap(needleDx.segment<3>(6 * last + 3)) * (prevNeedle_.orientation(last) * Vec3::UnitX());
  return objective(tip, dir, prevTissue_, tissueDx);
}

Result<Jacobian4x6> InverseController::constraintSpaceJacobian() {
  if (!primed_) return makeError("controller: no linearisation yet (prime() first)");
  Scene& s = *scene_;
  const ConstraintContext prev{prevTissue_, s.tissueFree(), prevNeedle_, s.needleFree()};
  auto evaluate = [&](const Eigen::VectorXd& lambda) {
    s.correctedIncrements(lambda, trajectoryNodes_, needleDx_, tissueDx_);  // the nodes E reads only
    return objectiveAfter(needleDx_, tissueDx_);
  };
  // E⁰: the last step's own λ, through the same increments as the perturbed states.
  const Vec4 e0 = evaluate(s.lambda());
  deltaFree_ = s.rows().deltaFreeVector();
  const RobotBaseConstraint base;
  const int row = s.baseRow();
  Jacobian4x6 j;
  lastSolveMs_ = 0;
  lastSolves_ = 0;
  const int obs = s.observationRow();
  const bool forces = keepsMarkerForces();
  if (forces) {  // the rows before H_Ω, and the violations that its fixed forces λ_Ω add to them
    const Eigen::MatrixXd& w = s.compliance();
    const int n = s.rows().rows();
    std::vector<ConstraintBlock> blocks;
    for (const auto& b : s.rows().blocks())
      if (b.firstRow < obs) blocks.push_back(b);
    applyFrictionHysteresis(s.newtonSettings(), freeMarkers_);  // the law the step's λ obeys
    if (Status st = freeMarkers_.prepare(w.topLeftCorner(obs, obs), std::move(blocks)); !st)
      return makeError("controller: constraint problem without the markers: " + st.error());
    markerShift_.noalias() = w.topRightCorner(obs, n - obs) * s.lambda().tail(n - obs);
  }
  for (int i = 0; i < 6; ++i) {
    deltaFree_.segment<6>(row) = base.violation(prev, perturbed(s.robotPose(), i));  // line 9
    lambda_ = s.lambda();                                           // same warm start as the step
    const auto t0 = Clock::now();
    Result<SolveReport> solved = SolveReport{};
    if (forces) {
      reducedFree_ = deltaFree_.head(obs) + markerShift_;
      reducedLambda_ = lambda_.head(obs);
      solved = freeMarkers_.solve(reducedFree_, reducedLambda_);
      lambda_.head(obs) = reducedLambda_;
    } else {
      solved = s.solveConstraints(deltaFree_, lambda_);             // line 10, same W
    }
    lastSolveMs_ += msSince(t0);
    ++lastSolves_;
    if (!solved) return makeError("controller: constraint solve of perturbation " + std::to_string(i) + ": " + solved.error());
    j.col(i) = (e0 - evaluate(lambda_)) / perturbationSize(i);  // lines 11–12
  }
  if (!j.allFinite()) return makeError("controller: the Jacobian is not finite");
  return j;
}

Result<Jacobian4x6> InverseController::motionSpaceJacobian() {
  if (!primed_ || !prevFull_) return makeError("controller: no motion-space reference state (keep_motion_reference)");
  Scene& s = *scene_;
  const Pose pose = s.robotPose();
  Jacobian4x6 j;
  Vec4 ei[6];
  std::string failure;
  // JacobianMarkers::forces: the perturbed steps without H_Ω, its last forces λ_Ω applied as the
  // constant nodal loads H_Ωᵀ λ_Ω (the same linear system as the constraint-space re-solve).
  const bool forces = keepsMarkerForces();
  // The markers that arrived since the last step wait until J is taken: all seven steps re-run that
  // step with its own markers, so that the last one gives back the state bit for bit.
  std::vector<Vec3> arrived = s.observations().observations();
  s.setObservations(prevObservations_);
  struct PutBack {
    Scene& scene;
    std::vector<Vec3>& markers;
    ~PutBack() { scene.setObservations(std::move(markers)); }
  } putBack{s, arrived};
  Eigen::VectorXd loads;
  if (forces) {
    const int obs = s.observationRow(), rows = s.rows().rows();
    loads = s.tissueLoads();
    const auto hv = s.rows().tissueJacobian(s.tissue().dofCount());
    Eigen::VectorXd f = hv.bottomRows(rows - obs).transpose() * s.lambda().tail(rows - obs);
    if (loads.size() == f.size()) f += loads;
    s.setTissueLoads(std::move(f));
    s.setObservations({});
  }
  // E after the whole step: the one-step scheme's full increment (the equilibrium its damped steps approach),
  // or the converged state of a Newton step (a forward difference of the converged nonlinear step).
  const bool converged = s.newtonSettings().maxIterations > 1;
  auto afterStep = [&] {
    return converged ? objective() : objectiveAfter(s.lastNeedleIncrement(), s.lastTissueIncrement());
  };
  for (int i = 0; i < 6 && failure.empty(); ++i) {
    if (Status st = s.restoreState(*prevFull_); !st) {
      failure = st.error();
      break;
    }
    s.setRobotPose(perturbed(pose, i));
    auto r = s.step();
    if (!r) failure = "controller: motion-space step of perturbation " + std::to_string(i) + ": " + r.error();
    else ei[i] = afterStep();
  }
  if (forces) {  // the step's markers and loads back, whatever happened above
    s.setTissueLoads(std::move(loads));
    s.setObservations(prevObservations_);
  }
  // Back to p̄ and X: the same step again restores the state and the linearisation.
  if (Status st = s.restoreState(*prevFull_); !st) return makeError(st.error());
  s.setRobotPose(pose);
  auto r = s.step();
  if (!r) return makeError("controller: motion-space reference step: " + r.error());
  if (!failure.empty()) return makeError(failure);
  const Vec4 e0 = afterStep();
  for (int i = 0; i < 6; ++i) j.col(i) = (e0 - ei[i]) / perturbationSize(i);
  if (!j.allFinite()) return makeError("controller: the Jacobian is not finite");
  return j;
}

Vec6 InverseController::solveCommand(const Jacobian4x6& j, const Vec4& e) const {
  const Eigen::JacobiSVD<Jacobian4x6> svd(j, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto& sv = svd.singularValues();
  Vec6 dx = Vec6::Zero();
  const double smax = sv.size() > 0 ? sv[0] : 0.0;
  if (!(smax > 0)) return dx;
  const double mu = settings_.damping * smax;
  for (int k = 0; k < sv.size(); ++k) {
    const double s = sv[k];
    if (s <= settings_.singularCutoff * smax) continue;
    dx += (s / (s * s + mu * mu)) * svd.matrixU().col(k).dot(e) * svd.matrixV().col(k);
  }
  // Velocity and rotation limits: scale the whole command, keeping its direction.
  const double maxMove = settings_.maxSpeed * settings_.period;
  double scale = 1.0;
  const double t = dx.head<3>().norm(), r = dx.tail<3>().norm();
  if (t > maxMove) scale = std::min(scale, maxMove / t);
  if (r > settings_.maxRotation) scale = std::min(scale, settings_.maxRotation / r);
  return dx * scale;
}

void InverseController::updateStatus(CommandReport& rep) {
  const auto proj = trajectory_.project(scene_->needle().tipPosition(), scene_->tissue().positions());
  rep.depth = proj.arcLength;
  rep.trajectoryDistance = proj.distance;
  rep.tipDistance = objective().head<3>().norm();
  rep.c = c_;
  // Before its puncture the tip presses the surface, which gives way: that is no depth yet, and no stall
  // (on a finely meshed foam the point load indents it 5 mm and more before its force reaches p_f).
  if (!scene_->insertion().punctured()) {
    windowStart_ = sinceAdvance_;
    windowDepth_ = rep.depth;
  }
  if (c_ >= 1.0 && rep.tipDistance < settings_.reachTolerance) {
    status_ = ControllerStatus::reached;
  } else if (sinceAdvance_ >= settings_.maxStalledCommands) {
    status_ = ControllerStatus::stuck;
    message_ = "the target has not advanced for " + std::to_string(sinceAdvance_) + " commands (local minimum)";
  } else if (sinceAdvance_ - windowStart_ >= settings_.stallCommands) {
    if (rep.depth - windowDepth_ < settings_.minProgress) {
      status_ = ControllerStatus::stuck;
      message_ = "no progress in depth over " + std::to_string(settings_.stallCommands) +
                 " commands while the target waits (local minimum: the needle cannot advance)";
    }
    windowStart_ = sinceAdvance_;
    windowDepth_ = rep.depth;
  }
  rep.status = status_;
  rep.message = message_;
}

Result<CommandReport> InverseController::command() {
  CommandReport rep;
  if (status_ != ControllerStatus::progressing) {
    rep.status = status_;
    rep.message = message_;
    rep.c = c_;
    return rep;
  }
  const auto t0 = Clock::now();
  if (!primed_) {
    if (Status st = forwardStep(scene_->robotPose(), rep.times); !st) {
      status_ = ControllerStatus::failed;
      message_ = "simulation step failed: " + st.error();
      rep.status = status_;
      rep.message = message_;
      return rep;
    }
    windowDepth_ = trajectory_.project(scene_->needle().tipPosition(), scene_->tissue().positions()).arcLength;
  }
  // Lines 5–7: the error, and the target moves on when it is small.
  Vec4 e = objective();
  if (e.squaredNorm() < settings_.advanceTolerance * settings_.advanceTolerance && c_ < 1.0) {
    const double len = trajectory_.length(scene_->tissue().positions());
    c_ = std::min(1.0, c_ + (len > 0 ? settings_.targetStep / len : 1.0));
    sinceAdvance_ = 0;
    windowStart_ = 0;
    windowDepth_ = trajectory_.project(scene_->needle().tipPosition(), scene_->tissue().positions()).arcLength;
    e = objective();
  } else {
    ++sinceAdvance_;
  }
  // Lines 8–13.
  const auto tj = Clock::now();
  auto j = settings_.space == JacobianSpace::constraint ? constraintSpaceJacobian() : motionSpaceJacobian();
  if (!j) {  // a failed solve or a non-finite J: stop rather than command anything
    status_ = ControllerStatus::failed;
    message_ = j.error();
    rep.status = status_;
    rep.message = message_;
    rep.c = c_;
    return rep;
  }
  rep.times.jacobian = msSince(tj);
  if (settings_.space == JacobianSpace::constraint) {
    rep.times.sc += lastSolveMs_;
    rep.times.solves += lastSolves_;
  }
  if (settings_.space == JacobianSpace::motion) e = objective();
  rep.error = e;
  rep.jacobian = *j;
  // Line 14, then lines 15–18 (with the next linearisation, see the header).
  rep.command = solveCommand(*j, e);
  if (!rep.command.allFinite()) {  // never reached with a finite J and e; checked before anything moves
    status_ = ControllerStatus::failed;
    message_ = "the command is not finite: nothing was sent";
    rep.command.setZero();
    rep.status = status_;
    rep.message = message_;
    rep.c = c_;
    return rep;
  }
  Pose next = scene_->robotPose();
  next.position += rep.command.head<3>();
  next.orientation = (expMap(rep.command.tail<3>()) * next.orientation).normalized();
  if (Status st = forwardStep(next, rep.times); !st) {
    status_ = ControllerStatus::failed;
    message_ = "simulation step failed (rolled back, the robot stays): " + st.error();
    rep.command.setZero();  // not applied
    rep.status = status_;
    rep.message = message_;
    rep.c = c_;
    return rep;
  }
  updateStatus(rep);
  rep.times.total = msSince(t0);
  return rep;
}

}  // namespace needlesteer::engine
