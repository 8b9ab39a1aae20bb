#pragma once
// A live guidance session (the Guide step): the inverse controller and its plant simulation
// (engine::runClosedLoop) on a worker thread, everything recorded (docs/recording-format.md), and the
// latest state published for views and plots that poll it from the GUI thread at their own rate.
//
// The operator's controls: pause (no command, the robot holds its pose), resume, stop (the run ends at
// the next command, status "cancelled"), and emergencyStop(): the same plus EMERGENCY to the robot at once,
// from any thread, whatever the session is doing.
//
// With a robot link, each command's pose X is also sent to the robot (RobotLink::sendTarget, which
// enforces the velocity limit and the workspace) while it is inserting; a robot that leaves the moving
// states (fault, link lost, stopped from its own panel) stops the session. A tracking check (e.g.
// TrackerReceiver's staleness) pauses the session while it fails; the operator resumes.
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Geometry>

#include "needlesteer/engine/closed_loop.hpp"
#include "needlesteer/io/recording/recording_samples.hpp"
#include "needlesteer/io/devices/robot_link.hpp"

namespace needlesteer::io {

class RecordingWriter;

struct GuidanceOptions {
  engine::Scenario scenario = engine::paperScenario();
  engine::JacobianSpace space = engine::JacobianSpace::constraint;
  std::string recordingPath;        // empty: no recording (the GUI always gives one)
  bool overwriteRecording = false;
  std::string caseJson = "{}";      // stored in the recording's parameters
  double frameRate = 30;            // at most this many frames a second are published [Hz]
  int simulationStateEvery = 5;     // record the simulation state every this many plant steps (and the last)
  RobotLink* robot = nullptr;       // not owned; must outlive the session (with it: the threaded loop)
  // The model (case, plant) frame to the robot's frame: the registration (hand–eye calibration). The
  // simulated robot's frame is the plant's: identity.
  Eigen::Isometry3d robotFromModel = Eigen::Isometry3d::Identity();
  double startTolerance = 0.001;         // the robot within this of the first command's pose [m] ...
  double startAngleTolerance = 0.0175;   // ... and angle [rad] (1°), or the session stops
  double maxLag = 0.005;                 // the robot more than this behind the command: stop [m] ...
  double maxLagAngle = 0.05;             // ... or turned more than this from it [rad] (2.9°)
  // The real foam (externalMarkers): before each command the controller waits until the robot's
  // read-back pose is within these of the last target it was sent (re-sending that target every
  // period meanwhile, for a link that clamped it), so that the markers it registers with were taken
  // at about the pose it last commanded: one command in flight, as engine::Scenario::maxLead = 1 in the
  // simulated loop. A slower robot paces the controller instead of falling behind it. A robot that
  // does not arrive within followTimeout stops the session.
  double followTolerance = 0.15e-3;      // [m]: robots' usual repeatability; one command is 0.27 mm
  double followAngleTolerance = 0.002;   // [rad] (0.11°): one command's largest rotation
  double followTimeout = 1.0;            // [s]
  // Polled before each command: false pauses the session (stale tracking data).
  std::function<bool()> trackingFresh;
  // The real foam: when set (a robot is required), no plant is simulated. Each command, the controller
  // registers its model on these marker observations (model frame [m], in the order of the scenario's
  // markers; nothing: none fresh, the session pauses) and the robot moves the real needle. Errors are
  // then the controller's estimate (no ground truth exists).
  std::function<std::optional<std::vector<engine::Vec3>>()> externalMarkers;
};

// The latest state of the plant, for the 3D and AR views (SI units).
struct GuidanceFrame {
  int command = 0;
  double time = 0;                     // [s] since the start
  Eigen::Matrix3Xd tissue;             // the plant's node positions
  std::vector<double> vonMises;        // per tetrahedron [Pa]
  std::vector<engine::Vec3> needle;    // the plant needle's nodes, base to tip
  std::vector<engine::Vec3> trajectory;  // the desired trajectory in the deformed plant
  engine::Vec3 target = engine::Vec3::Zero();  // its end
  engine::ClosedLoopSample sample;
};

// One point of the live plots per plant step.
struct GuidancePlotPoint {
  double time = 0;          // [s]
  double depth = 0;         // [m]
  double tipError = 0;      // [m]
  bool inserted = false;
  double commandsPerSecond = 0;  // of the controller, over the last second
  double controllerForce = 0, plantForce = 0, contactForce = 0;  // [N]
};

enum class GuidanceState { running, paused, finished };

class GuidanceSession {
 public:
  // Validates the scenario, creates the recording (errors name the file) and starts the worker.
  static engine::Result<std::unique_ptr<GuidanceSession>> start(GuidanceOptions options);
  ~GuidanceSession();  // stop() and join
  GuidanceSession(const GuidanceSession&) = delete;
  GuidanceSession& operator=(const GuidanceSession&) = delete;

  void pause();
  void resume();
  void stop();
  // stop(), and EMERGENCY to the robot now (on the caller's thread), whatever the state.
  void emergencyStop();

  GuidanceState state() const;
  // Why the session paused or ended, in words ("paused by the operator", "tracking data stale", ...).
  std::string reason() const;
  // The plant's rest mesh (the views' geometry).
  const engine::TetMesh& restMesh() const { return restMesh_; }
  const engine::Scenario& scenario() const { return options_.scenario; }
  const std::string& recordingPath() const { return options_.recordingPath; }

  // Records one camera frame (any thread; nothing once finished or without a recording). The time is
  // set here, on the recording's clock.
  void recordVideoFrame(VideoFrameSample frame);

  // The latest frame, if there is one newer than the last taken.
  std::optional<GuidanceFrame> takeFrame();
  // The plot points since the last call.
  std::vector<GuidancePlotPoint> takePlotPoints();
  // Once finished: the run's report or its error.
  std::optional<engine::Result<engine::ClosedLoopReport>> result() const;
  // Waits (bounded) for the end; true when finished.
  bool wait(std::chrono::milliseconds timeout);

 private:
  explicit GuidanceSession(GuidanceOptions options);
  void run();
  engine::Result<engine::ClosedLoopReport> runWithExternalPlant();
  void onCommand(int k, const engine::CommandReport& r, const engine::Pose& commanded);
  void onPlant(const engine::ClosedLoopSample& s, const engine::Scene& plant, const engine::Trajectory& trajectory);
  void event(const std::string& kind, const std::string& message);
  void setReason(const std::string& why);

  GuidanceOptions options_;
  engine::TetMesh restMesh_;
  std::unique_ptr<RecordingWriter> recording_;
  std::atomic<bool> pause_{false}, cancel_{false}, finished_{false};
  // Sends the command's pose to the robot after the checks; records it (robot frame) once sent.
  void followWithRobot(int command, const engine::Pose& commandedModel, const engine::Vec6& delta);
  void refuse(const std::string& why);
  void hold(const std::string& why);  // pauses (once) and says why
  engine::Pose toRobot(const engine::Pose& model) const;

  // The simulation thread's (hooks.command; in the threaded loop the plant has its own thread):
  bool robotWasMoving_ = false;
  bool following_ = false;            // the robot was checked at the commanded pose and follows since
  std::optional<engine::Pose> lastTarget_;  // the last target the link accepted (robot frame)
  // The real foam: waits until the robot is at lastTarget_ (GuidanceOptions::followTolerance); false
  // when it stopped the session.
  bool awaitRobot(std::chrono::steady_clock::duration period);
  // Pauses begun (hold()); after one, the robot is checked at the commanded pose again before it
  // gets a target: it may have been stopped, restarted, moved or turned meanwhile.
  std::atomic<int> pauses_{0};
  int pausesSeen_ = 0;  // worker thread
  std::vector<double> commandTimes_;  // wall times of the last second's commands
  std::atomic<double> commandsPerSecond_{0};  // read by the plant's thread
  int plantSteps_ = 0;                // worker thread
  std::chrono::steady_clock::time_point started_, lastFrame_;

  // Why the robot's link last changed state (its event's text, from the link's event tap): a session that
  // stops because the robot left the insertion says why the robot did. Its own lock: the tap runs under the
  // link's event lock, and nothing here calls the link while holding it.
  std::mutex robotReasonMutex_;
  std::string robotReason_;

  mutable std::mutex mutex_;  // guards what follows
  std::optional<GuidanceFrame> frame_;
  std::vector<GuidancePlotPoint> plot_;
  std::optional<engine::Result<engine::ClosedLoopReport>> result_;
  std::string reason_;
  std::thread worker_;
};

}  // namespace needlesteer::io
