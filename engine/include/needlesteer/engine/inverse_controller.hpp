#pragma once
// The inverse controller of paper §IV: robot commands from an inverse FE simulation.
//
// Objective (eq. 21): E = (n − t ; η ℓ θ), n the needle tip, t the trajectory point at c, θ the angle
// between the tip direction and the trajectory tangent. η ∈ [0, 1] as in the paper; ℓ = 1 mm/rad
// (`angleLength`) turns the angle into the paper's length unit (its scenes are in mm), so that the
// 4 rows are commensurable in SI.
//
// Jacobian (eq. 24): J[:, i] = (E(X) − E(X + δX_i)) / ‖δX_i‖ = −∂E/∂X, 4 × 6, for 3 translations and
// 3 rotations about the world axes (the end effector's point fixed). dX = J⁺ e (eq. 23).
//
// Loop organisation. Algorithm 1 per command does [fm, cd, cc] → 6 re-solves → dX → one more solve
// with X + dX on the same W. Scene's public API can only finish a step (insertion update: puncture,
// new coupling points, roll-back on divergence) through Scene::step(), so the loop is rotated by
// half a command, at the same cost: each command
//   1. takes the linearisation (A, H, W, x_free) that the last Scene::step() left in the scene, made
//      from the state p̄ before that step, and its result p = p̄ + Δp(X) as the reference E⁰ = E(X, p);
//   2. constraint space (Algorithm 1, lines 8–13): for each δX_i, new base-row violations
//      RobotBaseConstraint::violation(p̄, X + δX_i), solve with the same W, corrective increments
//      (not applied), E(X + δX_i, p̄ + Δp_i) → J[:, i]; no factorisation, and the increments are
//      formed on the needle and on the trajectory's tissue nodes only (what E reads), not the mesh;
//      motion space (the reference, "every step repeated"): restore p̄, set X + δX_i, Scene::step(),
//      E → J[:, i]; then restore p̄ and step with X again (7 factorisations);
//   3. dX = J⁺ E⁰, limited; X ← X + dX; Scene::step() — lines 15–18 merged with lines 1–4 of the next
//      command: the new pose is solved with a fresh W (one factorisation per command in all).
// Because both Jacobians are taken about the same p̄ and the same linearisation, they agree to the
// constraint solver's precision (machine precision on the direct path of the inserted needle).
//
// Both spaces evaluate E after the WHOLE step p̄ + Δp, also when the scene applies only α Δp
// (SceneDescription::stepLength): J is the derivative of where a full linearised step goes, i.e. of
// the equilibrium that the damped steps approach, not of the damped step itself (which would be α J
// and ask 1/α times too much of the robot).
//
// The reference E⁰ replaces the paper's E(X̄, p̄) of line 12: the difference E(X̄, p̄) − E(X̄ + δX_i, p_i)
// also holds the motion of the unperturbed step itself, which divided by ‖δX_i‖ swamps the derivative
// whenever the model is not exactly at rest.
//
// The markers while J is taken (`markers`). held, the paper's (its footnote 1): H_Ω stays in the
// re-solves, so the perturbed foam is pinned at the observed markers. That needs no boundary
// conditions, but it stiffens the foam: on the paper's scene the sideways and vertical singular
// values of J are 1.4–2.2× those of a foam that is free to move (inverse_controller_test.cpp), and
// against a plant whose foam is fixed at its corners only the loop stops at 17 mm (the controller
// lifts the needle to bend it about the pinned foam; the real foam rises with it).
// forces: the registration forces λ_Ω of the step stay instead, moved to the right-hand side
// (constraint space: the rows before H_Ω re-solved with δ_free + W_RΩ λ_Ω; motion space: the steps
// repeated without H_Ω and with H_Ωᵀ λ_Ω as nodal loads), so the markers move as the model's own
// boundary conditions let them. The registration still corrects the model at every step.
//
// Pseudo-inverse: SVD of the 4 × 6 J, singular values below `singularCutoff` σ_max dropped, the others
// damped, σ / (σ² + μ²) with μ = `damping` σ_max (damped least squares: bounded steps near singular
// configurations, e.g. the needle that cannot advance).
#include <algorithm>
#include <optional>
#include <string>

#include "needlesteer/engine/scene.hpp"
#include "needlesteer/engine/trajectory.hpp"

namespace needlesteer::engine {

// reached: the target's end, within reachTolerance; stuck: a local minimum (no progress, the paper's
// μ_n > 0.6 case); failed: the controller's own simulation failed (a step rolled back, a solve that did
// not finish, a non-finite J or command). Neither stuck nor failed commands anything more.
enum class ControllerStatus { progressing, reached, stuck, failed };
// The controller has stopped without reaching: stuck or failed (its last command is not executed).
inline bool stopped(ControllerStatus s) { return s == ControllerStatus::stuck || s == ControllerStatus::failed; }
enum class JacobianSpace { constraint, motion };
enum class JacobianMarkers { held, forces };

const char* toString(ControllerStatus status);
const char* toString(JacobianSpace space);
const char* toString(JacobianMarkers markers);
std::optional<JacobianMarkers> parseJacobianMarkers(const std::string& name);  // held | forces

using Vec4 = Eigen::Matrix<double, 4, 1>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Jacobian4x6 = Eigen::Matrix<double, 4, 6>;

struct InverseControllerSettings {
  double eta = 0.2;              // η ∈ [0, 1]
  double angleLength = 1e-3;     // ℓ [m/rad]
  double translationStep = 1e-5;  // ‖δX_i‖ of the translations [m]
  double rotationStep = 1e-4;    // ‖δX_i‖ of the rotations [rad]
  double maxSpeed = 0.025;       // robot velocity limit [m/s]
  double period = 1.0 / 94.0;    // command period [s]: at most maxSpeed × period per command
  double maxRotation = 2e-3;     // largest rotation per command [rad]
  double targetStep = 0.2e-3;    // arc length by which t advances (δc = targetStep / length) [m]
  double advanceTolerance = 0.3e-3;  // t advances when eᵀe < advanceTolerance² (ε of Algorithm 1)
  double reachTolerance = 0.5e-3;    // reached: c = 1 and |n − t| below this [m]
  double singularCutoff = 1e-6;  // relative to σ_max
  double damping = 1e-3;         // relative to σ_max
  int stallCommands = 60;        // stuck: c has not advanced for this many commands and ...
  double minProgress = 0.2e-3;   // ... the tip's depth along the trajectory grew by less than this [m]
  int maxStalledCommands = 600;  // stuck in any case when c has not advanced for this many commands
  JacobianSpace space = JacobianSpace::constraint;
  JacobianMarkers markers = JacobianMarkers::held;  // see the header comment
  // Keep the whole scene state before each step, so that motionSpaceJacobian() can be called in
  // constraint-space mode too (comparisons). Always on in motion-space mode.
  bool keepMotionReference = false;
  Status validate() const;
};

struct CommandTimes {
  double fm = 0, cd = 0, cc = 0;  // of the command's forward step [ms]
  double sc = 0;                  // all constraint solves of the command [ms]
  int solves = 0;                 // how many (7 in constraint space)
  double jacobian = 0;            // building J, all included [ms]
  double total = 0;               // the whole command [ms]
};

struct CommandReport {
  ControllerStatus status = ControllerStatus::progressing;
  Vec4 error = Vec4::Zero();          // E⁰ used for the command
  Jacobian4x6 jacobian = Jacobian4x6::Zero();
  Vec6 command = Vec6::Zero();        // dX: translation [m], rotation vector [rad]
  double c = 0;                       // target parameter after the command
  double tipDistance = 0;             // |n − t| after the command [m]
  double trajectoryDistance = 0;      // distance from n to the deformed trajectory after it [m]
  double depth = 0;                   // arc length of n's projection on the trajectory [m]
  CommandTimes times;
  std::string message;                // why it is stuck or failed
};

class InverseController {
 public:
  // The scene must outlive the controller; the controller drives its robot pose.
  static Result<InverseController> create(Scene& scene, Trajectory trajectory, InverseControllerSettings settings = {});

  // One command (see the header comment). Once reached, stuck or failed, returns that status and moves nothing.
  // A command whose step fails leaves the robot pose where it was and reports a zero command.
  Result<CommandReport> command();

  // The first Scene::step() with the current pose that gives the linearisation; command() calls it
  // when needed.
  Status prime();

  // J about the current pose and the linearisation left by the last step (call after prime()). Both
  // leave the scene as they found it; motion space re-runs the last step with that step's markers,
  // also when new observations arrived since.
  Result<Jacobian4x6> constraintSpaceJacobian();
  Result<Jacobian4x6> motionSpaceJacobian();

  // E of the scene's current state for the current c.
  Vec4 objective() const;
  // E for a tip (position, direction) and a tissue configuration x (+ dx).
  Vec4 objective(const Vec3& tip, const Vec3& direction, const Eigen::Matrix3Xd& x) const;
  Vec4 objective(const Vec3& tip, const Vec3& direction, const Eigen::Matrix3Xd& x, const Eigen::VectorXd& dx) const;
  // E of p̄ + Δp: the state before the last step moved by whole increments (needle 6 per node, tissue
  // 3 per node; only the trajectory's nodes are read).
  Vec4 objectiveAfter(const Eigen::VectorXd& needleDx, const Eigen::VectorXd& tissueDx) const;

  const Trajectory& trajectory() const { return trajectory_; }
  const InverseControllerSettings& settings() const { return settings_; }
  double c() const { return c_; }
  void setC(double c) { c_ = std::clamp(c, 0.0, 1.0); }
  ControllerStatus status() const { return status_; }
  Pose perturbed(const Pose& x, int i) const;  // X + δX_i
  double perturbationSize(int i) const { return i < 3 ? settings_.translationStep : settings_.rotationStep; }

 private:
  InverseController(Scene& scene, Trajectory trajectory, InverseControllerSettings settings,
                    CorotationalBeamModel needle);
  Status forwardStep(const Pose& pose, CommandTimes& times);
  Vec6 solveCommand(const Jacobian4x6& j, const Vec4& e) const;
  // JacobianMarkers::forces and observation rows in the last step's problem.
  bool keepsMarkerForces() const;
  void updateStatus(CommandReport& report);

  Scene* scene_;
  Trajectory trajectory_;
  InverseControllerSettings settings_;
  double c_ = 0.0;
  ControllerStatus status_ = ControllerStatus::progressing;
  std::string message_;
  bool primed_ = false;
  // p̄: the state before the last step (what its linearisation was built from).
  CorotationalBeamModel prevNeedle_;
  Eigen::Matrix3Xd prevTissue_;
  std::optional<SceneState> prevFull_;
  std::vector<Vec3> prevObservations_;  // the markers of the last step (motion space re-runs it)
  // Work buffers of the constraint-space Jacobian.
  Eigen::VectorXd deltaFree_, lambda_, needleDx_, tissueDx_;
  GaussSeidelSolver freeMarkers_;  // JacobianMarkers::forces: the rows before the observations
  Eigen::VectorXd markerShift_, reducedFree_, reducedLambda_;  // W_RΩ λ_Ω, δ_free,R + it, λ_R
  std::vector<int> trajectoryNodes_;  // the tissue nodes the objective reads (the trajectory's)
  double lastSolveMs_ = 0;
  int lastSolves_ = 0;
  // Stall detection.
  int sinceAdvance_ = 0;
  double windowDepth_ = 0;
  int windowStart_ = 0;
};

}  // namespace needlesteer::engine
