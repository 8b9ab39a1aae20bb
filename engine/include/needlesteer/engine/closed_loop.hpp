#pragma once
// The closed loop of the paper's synthetic validation (§VI-A, Fig. 11): the inverse controller's
// simulation drives an INDEPENDENT plant simulation (its own parameters, mesh resolution and marker
// noise seed). Each command:
//   1. the controller (InverseController::command()) computes the robot pose X;
//   2. the plant's robot moves to X (limited by the same velocity limit) and the plant takes one step;
//   3. the plant's marker positions (its model points m̄ in its deformed mesh, plus Gaussian noise σ,
//      optionally delayed by k commands) become the controller's observations (Scene::setObservations),
//      used by the controller's next step (the corrective step of Fig. 11).
// Two loop modes (Fig. 6):
//  - synchronous (default, deterministic: the tests' mode): the three steps above in turn, one plant
//    step per command;
//  - threaded: a simulation thread produces commands from the latest observations while a robot
//    thread, ticking `robotTicks` times per command period in real time, interpolates the plant's
//    robot pose towards the latest command under the velocity limit, steps the plant and publishes its
//    markers. The simulation thread is paced at the command period and never runs more than `maxLead`
//    commands ahead of the robot (the robot's pose is read back, as from its encoders).
// Ground truth is measured in the plant only: the distance from the plant's needle tip to the desired
// trajectory embedded in the plant's mesh (the same physical curve, deformed with the plant), and at
// the end the distances of the plant's inserted shaft nodes to it.
//
// Scenario: a plain struct with dotted-key overrides (applyOverride), the engine side of the JSON
// scenario files of io/scenario_file.hpp (docs/scenario-format.md). SI units throughout.
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "needlesteer/engine/inverse_controller.hpp"
#include "needlesteer/engine/model_geometry.hpp"

namespace needlesteer::engine {

// One simulation of the loop (plant or controller).
struct ModelParameters {
  double tissueE = 1300.0;   // tissue.E [Pa]
  double tissueNu = 0.45;    // tissue.nu (the paper gives none: a soft foam's usual value)
  std::array<int, 3> cells{24, 6, 3};  // tissue.cells: 24 × 6 × 3 hexahedra = 2592 tetrahedra
  TissueSolverMode solver = TissueSolverMode::warped;  // solver.tissue: warped (default) or exact
  double stepLength = 0.7;   // solver.step_length: α of SceneDescription::stepLength, (0, 1]
  double maxStepMove = 0.0;  // solver.max_step_move [m]: SceneDescription::maxStepMove (0: off)
  double fastStepLimit = 0.0;  // solver.fast_step_limit [m]: SceneDescription::fastStepLimit (0: off)
  // solver.newton_iterations: SceneDescription::newton.maxIterations (1: the one-step scheme), and
  // solver.newton_tolerance [m]: its displacement tolerance.
  int newtonIterations = 1;
  // axial_law: paper | coulomb (InsertionParameters::axialLaw).
  InsertionParameters::AxialLaw axialLaw = InsertionParameters::AxialLaw::paper;
  double newtonTolerance = 1e-6;
  // solver.needle_tangent: material | full (SceneDescription::needleTangent).
  BeamTangent needleTangent = BeamTangent::material;
  // solver.tissue_tangent: material | full (SceneDescription::tissueTangent; the exact tissue solver's).
  TissueTangent tissueTangent = TissueTangent::material;
  bool smoothContactNormal = false;  // contact.normal: facet (false) | smooth, InsertionParameters::smoothNormal
  double muN = 0.1;          // mu_n
  double dN = 0.007;         // d_n [m] (the paper prints 0.007 mm: a unit slip, see its 5–40 mm sweep)
  double needleE = 200e9;    // needle.E [Pa]
  double markerNoise = 0.0;  // markers.noise: σ of the Gaussian noise on each coordinate [m] (plant side)
  int markerLatency = 0;     // markers.latency: observations delayed by this many commands (plant side)
  unsigned markerSeed = 1;   // markers.seed (plant side)
  // markers.hold (plant side): the plant's foam held at its 25 markers' rest positions, as the
  // forward scenes of the engine are (forward_benchmark.cpp). Default false: the paper's plant, fixed
  // at its corners only. A held plant needs controller.jacobian_markers held (docs/validation.md).
  bool holdMarkers = false;
  // The model's mesh, supports, markers and needle start (model_geometry.hpp, made by makeModelGeometry,
  // so always valid); none: the paper's box of `cells` (paper_scene.hpp). Shared, not copied, by the
  // scenarios that use it: a real mesh is large.
  std::shared_ptr<const ModelGeometry> geometry;
};

struct Obstacle {
  Vec3 center{0.060, 0.030, 0.005};  // a vertical cylinder through the foam (z axis) ...
  double radius = 0.003;             // ... that the straight insertion along y = 30 mm would hit
};

enum class LoopMode { synchronous, threaded };
const char* toString(LoopMode mode);

struct Scenario {
  std::string name = "paper";
  std::vector<Vec3> trajectory;  // trajectory.points [m], in the rest configuration
  bool hasObstacle = true;
  Obstacle obstacle;
  int maxCommands = 3000;        // max_commands
  double eta = 0.2;              // controller.eta
  double maxSpeed = 0.025;       // controller.max_speed [m/s]
  // controller.jacobian_markers: how the controller's markers behave while J is taken
  // (InverseControllerSettings::markers): forces (default), for a foam that moves as its corners let
  // it; held (the paper's footnote 1) for a plant held at its markers (markers.hold).
  JacobianMarkers jacobianMarkers = JacobianMarkers::forces;
  ModelParameters plant, controller;
  LoopMode loop = LoopMode::synchronous;  // loop.mode: synchronous | threaded
  int robotTicks = 2;            // loop.robot_ticks: robot (and plant) ticks per command period (threaded)
  // loop.max_lead (threaded): the simulation never runs more than this many commands' motion ahead of
  // the robot's pose (read back as from its encoders): before a command it waits until the robot is
  // within max_lead − 1 commands' motion of the last one. 1 (default): one command in flight, so the
  // markers the controller registers with were taken at the pose it last commanded. Each command of
  // lead delays the registration by one more command, against a foam the needle drags sideways at the
  // velocity limit: on the paper's scenario 10 threaded runs each took 830–861 commands to reach with
  // a mean error of 0.057–0.089 mm at 1, 1004–1225 commands and 0.071–0.341 mm at 2, and at up to 3
  // (the loop before max_lead) 2 of 28 runs ended stuck (docs/validation.md).
  int maxLead = 1;
};

// The built-in scenario `paper` (§VI-A): the paper's foam and needle (paper_scene.hpp), ν = 0.45,
// μ_n = 0.1, d_n = 7 mm, 25 markers, warped tissue solver with step length 0.7, the plant's foam
// fixed at its corners only, the controller's J taken with the markers' forces, and a curved planar
// trajectory in the foam's mid-plane z = 5 mm from just inside the entry (1, 30, 5) mm to 80 mm depth:
// y = 30 mm + 10 mm (x / 80 mm)², ending 10 mm off the straight line. A straight insertion would hit
// the obstacle, a vertical cylinder of radius 3 mm at (60, 30) mm; the curve passes 2.6 mm clear of it.
// The needle cannot bend that much by itself in this foam: the robot must deform the foam.
Scenario paperScenario();
// The scenario's curved trajectory for a depth and lateral offset [m].
std::vector<Vec3> paperTrajectory(double depth = 0.080, double lateralOffset = 0.010, int points = 17);

// Sets one value by its dotted key. Model keys (tissue.E, tissue.nu, tissue.cells "24,6,3",
// solver.tissue, solver.step_length, solver.max_step_move, solver.fast_step_limit, solver.newton_iterations,
// solver.newton_tolerance, solver.needle_tangent and solver.tissue_tangent (material|full), axial_law (paper|coulomb), contact.normal (facet|smooth), mu_n, d_n, needle.E, markers.noise, markers.latency, markers.seed,
// markers.hold) apply to both simulations, or to one with the prefix "plant." or "controller.";
// scenario keys: name, trajectory.points "x,y,z;x,y,z;...", trajectory.paper "depth,offset", obstacle
// "x,y,z,r" or "none", max_commands, controller.eta, controller.max_speed, controller.jacobian_markers
// (held|forces), loop.mode (synchronous|threaded), loop.robot_ticks, loop.max_lead.
// An unknown key or a bad value is an error naming it.
Status applyOverride(Scenario& scenario, const std::string& key, const std::string& value);
Status applyOverride(ModelParameters& model, const std::string& key, const std::string& value);
Status validate(const Scenario& scenario);

// The simulation's scene: the model's geometry (or the paper's box) with the model's parameters.
SceneDescription sceneDescription(const ModelParameters& model);

struct ClosedLoopSample {
  int command = 0;
  double depth = 0;          // plant: arc length of the tip's projection on its trajectory [m]
  double tipError = 0;       // plant: tip to deformed trajectory [m]
  bool inserted = false;     // the plant's needle has punctured the foam
  Vec6 command6 = Vec6::Zero();  // dX
  double controllerForce = 0;    // |λ| of the controller's last solve
  double plantForce = 0;         // |λ| of the plant's step
  double contactForce = 0;       // plant's tip contact force [N]
  int plantRows = 0;             // constraint rows of the plant's step
  ControllerStatus status = ControllerStatus::progressing;
  Vec3 plantTip = Vec3::Zero();
  double time = 0;                 // [s]: command × period (synchronous), wall clock since the start (threaded)
  Vec3 plantRobot = Vec3::Zero();  // the plant's robot position after the step [m]
  double robotMove = 0;            // its translation over this step [m] ...
  double robotRotation = 0;        // ... and rotation [rad]
  double commandMs = 0;            // the controller's command (synchronous mode) [ms]
  double robotPeriod = 0;          // over this time [s] (velocity = robotMove / robotPeriod; threaded: measured)
};

struct ClosedLoopReport {
  std::vector<ClosedLoopSample> samples;
  double meanError = 0, maxError = 0;          // over the commands with the plant's needle inserted [m]
  double finalDepth = 0;                        // [m]
  double shaftMeanError = 0, shaftMaxError = 0;  // inserted plant shaft nodes at the end [m]
  int shaftNodes = 0;
  double obstacleClearance = 0;  // smallest distance from the plant's tip to the obstacle's surface [m]
  int commands = 0;
  int plantFailures = 0;         // plant steps that failed (rolled back, retried at the next command)
  double commandsPerSecond = 0;  // controller's wall clock only, its first step (setup) excluded
  double setupSeconds = 0;       // the controller's first step: factorisations and cached columns [s]
  std::string status;            // progressing (max_commands hit), reached, stuck, failed, plant_failed, cancelled
  std::string message;
  JacobianSpace space = JacobianSpace::constraint;
  double fm = 0, cd = 0, cc = 0, sc = 0, total = 0;  // medians per command [ms]
  bool finite = true;
  LoopMode loop = LoopMode::synchronous;
  // The warped tissue solver's cache of rest columns at the end (TissueSystem::restCacheBytes) [bytes].
  std::size_t plantCacheBytes = 0, controllerCacheBytes = 0;
  double maxRobotSpeed = 0;     // largest robotMove / robotPeriod over the run [m/s]
  double wallSeconds = 0;       // the whole loop, both threads [s]
  std::vector<Vec3> plantTrajectory;  // the desired trajectory's vertices in the plant's deformed foam at the end [m]
  std::vector<Vec3> plantShaft;       // the plant needle's nodes at the end [m]
};

// Called after every plant step with its ground-truth sample, on the thread that steps the plant (the
// caller's in synchronous mode, the robot thread in threaded mode): for progress bars and live
// recording. Returning false cancels the run, which then ends with status "cancelled".
using ClosedLoopObserver = std::function<bool(const ClosedLoopSample&)>;

// What a live view, a recording or an operator needs of a run beyond the ground-truth samples. All
// members are optional.
struct ClosedLoopHooks {
  ClosedLoopObserver sample;  // as above
  // After each plant step, on the thread that steps the plant, with the plant scene and the desired
  // trajectory embedded in it: copy what a view needs (needle nodes, tissue positions, stresses) and
  // return; the plant does not move while it runs.
  std::function<void(const ClosedLoopSample&, const Scene& plant, const Trajectory& plantTrajectory)> plant;
  // After each controller command, on the simulation thread (the caller's), with the whole command
  // report (E, J, dX, c, status) and the robot pose X it commands.
  std::function<void(int command, const CommandReport& report, const Pose& commanded)> command;
  // While *pause is true no command is computed and the plant's robot holds its pose (the operator's
  // pause); the run waits, polling it and *cancel every few milliseconds.
  const std::atomic<bool>* pause = nullptr;
  // Set: the run ends at the next command or plant step with status "cancelled" (an operator's stop).
  const std::atomic<bool>* cancel = nullptr;
};

Result<ClosedLoopReport> runClosedLoop(const Scenario& scenario, JacobianSpace space = JacobianSpace::constraint);
Result<ClosedLoopReport> runClosedLoop(const Scenario& scenario, JacobianSpace space, const ClosedLoopObserver& observer);
Result<ClosedLoopReport> runClosedLoop(const Scenario& scenario, JacobianSpace space, const ClosedLoopHooks& hooks);

}  // namespace needlesteer::engine
