#include "needlesteer/io/guidance/guidance_session.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "needlesteer/engine/thread_role.hpp"
#include "needlesteer/io/recording/recording_writer.hpp"
#include "needlesteer/io/devices/robot_state.hpp"
#include "needlesteer/io/files/scenario_file.hpp"

namespace needlesteer::io {

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point from, Clock::time_point to) { return std::chrono::duration<double>(to - from).count(); }

std::string parametersJson(const GuidanceOptions& o) {
  char buf[256];
  std::snprintf(buf, sizeof buf, R"({"jacobian_space":"%s","frame_rate":%.17g,"simulation_state_every":%d,"robot":%s,"case":)",
                engine::toString(o.space), o.frameRate, o.simulationStateEvery, o.robot ? "true" : "false");
  return std::string(buf) + (o.caseJson.empty() ? "{}" : o.caseJson) + "}";
}

}  // namespace

engine::Result<std::unique_ptr<GuidanceSession>> GuidanceSession::start(GuidanceOptions options) {
  if (engine::Status st = engine::validate(options.scenario); !st) return engine::makeError("guidance: " + st.error());
  if (!(options.frameRate > 0)) return engine::makeError("guidance: the frame rate must be positive");
  if (options.simulationStateEvery < 1) return engine::makeError("guidance: simulation_state_every must be at least 1");
  if (!(options.startTolerance > 0) || !(options.startAngleTolerance > 0) || !(options.maxLag > 0) ||
      !(options.maxLagAngle > 0))
    return engine::makeError("guidance: the robot's start tolerances and lag limit must be positive");
  // A robot moves in real time: the commands are paced at the controller's period (the threaded loop of
  // Fig. 6), never computed faster than the robot can follow.
  if (options.robot) options.scenario.loop = engine::LoopMode::threaded;
  if (options.externalMarkers && !options.robot)
    return engine::makeError("guidance: a real foam (external markers) needs a robot to move the needle");
  const std::string unlocked = engine::lockProcessMemory();  // before the threads of the pose path start
  std::unique_ptr<GuidanceSession> s(new GuidanceSession(std::move(options)));
  // The views' mesh: the plant's, or with a real foam the controller's model (registered on it).
  const bool real = static_cast<bool>(s->options_.externalMarkers);
  s->restMesh_ = engine::sceneDescription(real ? s->options_.scenario.controller : s->options_.scenario.plant).mesh;
  if (!s->options_.recordingPath.empty()) {
    RecordingMetadata meta;
    meta.scenarioJson = toScenarioJson(s->options_.scenario);
    meta.parametersJson = parametersJson(s->options_);
    RecordingWriterOptions wo;
    wo.overwrite = s->options_.overwriteRecording;
    auto w = RecordingWriter::create(s->options_.recordingPath, std::move(meta), wo);
    if (!w) return engine::makeError(w.error());
    s->recording_ = std::move(w).value();
  }
  s->started_ = Clock::now();
  s->event("status", "progressing");
  if (!unlocked.empty()) s->event("warning", unlocked);
  s->worker_ = std::thread([p = s.get()] { p->run(); });
  return s;
}

GuidanceSession::GuidanceSession(GuidanceOptions options) : options_(std::move(options)) {}

GuidanceSession::~GuidanceSession() {
  stop();
  if (worker_.joinable()) worker_.join();
}

void GuidanceSession::pause() {
  if (!finished_) hold("paused by the operator");
}

void GuidanceSession::hold(const std::string& why) {
  if (pause_.exchange(true)) return;  // paused already: the first reason stands
  ++pauses_;
  setReason(why);
  event("pause", why);
}

void GuidanceSession::resume() {
  if (finished_ || !pause_.exchange(false)) return;
  setReason({});
  event("resume", "resumed by the operator");
}

void GuidanceSession::stop() {
  if (finished_ || cancel_.exchange(true)) return;
  setReason("stopped by the operator");
  event("stop", "stopped by the operator");
}

void GuidanceSession::emergencyStop() {
  // The robot first: nothing on this path waits for the worker.
  // Once finished, the session lets go of the link (the robot panel may replace it): its own emergency
  // stop is the panel's then.
  if (options_.robot && !finished_) {
    if (engine::Status st = options_.robot->request(RobotAction::emergencyStop); !st)
      event("emergency_stop", "EMERGENCY refused by the robot link: " + st.error());
  }
  const bool wasStopped = cancel_.exchange(true);
  setReason("emergency stop");
  if (!wasStopped || !finished_) event("emergency_stop", "emergency stop by the operator");
}

GuidanceState GuidanceSession::state() const {
  if (finished_) return GuidanceState::finished;
  return pause_ ? GuidanceState::paused : GuidanceState::running;
}

std::string GuidanceSession::reason() const {
  std::lock_guard lock(mutex_);
  return reason_;
}

void GuidanceSession::setReason(const std::string& why) {
  std::lock_guard lock(mutex_);
  reason_ = why;
}

std::optional<GuidanceFrame> GuidanceSession::takeFrame() {
  std::lock_guard lock(mutex_);
  std::optional<GuidanceFrame> f = std::move(frame_);
  frame_.reset();
  return f;
}

std::vector<GuidancePlotPoint> GuidanceSession::takePlotPoints() {
  std::lock_guard lock(mutex_);
  std::vector<GuidancePlotPoint> out;
  out.swap(plot_);
  return out;
}

std::optional<engine::Result<engine::ClosedLoopReport>> GuidanceSession::result() const {
  std::lock_guard lock(mutex_);
  return result_;
}

bool GuidanceSession::wait(std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  while (!finished_ && Clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  return finished_;
}

void GuidanceSession::recordVideoFrame(VideoFrameSample frame) {
  if (!recording_ || finished_) return;
  frame.time = recording_->now();
  recording_->add(std::move(frame));
}

void GuidanceSession::event(const std::string& kind, const std::string& message) {
  if (recording_) recording_->add(EventSample{recording_->now(), kind, message});
}

namespace {
// A robot link's event as a recording event (kind, message; the caller sets the time); nothing for a
// pose (the session records the robot's pose at each command) or a target that went out as requested
// (robot_commands has it).
std::optional<EventSample> recordedRobotEvent(const RobotEvent& e) {
  char buf[160];
  switch (e.kind) {
    case RobotEventKind::stateChanged: {
      std::string text = std::string(robotStateName(e.state)) + (e.text.empty() ? "" : ": " + e.text);
      if (e.state == RobotState::fault && e.detectionLatency > 0 && std::isfinite(e.detectionLatency)) {
        std::snprintf(buf, sizeof buf, " (detected %.1f ms after the last pose)", e.detectionLatency * 1e3);
        text += buf;
      }
      return EventSample{0, "robot_state", text};
    }
    case RobotEventKind::status:
      return EventSample{0, "robot_status", std::to_string(e.status.code) + " " + e.status.errorName +
                                                (e.status.text.empty() ? "" : ": " + e.status.text)};
    case RobotEventKind::acknowledged: return EventSample{0, "robot_ack", e.text};
    case RobotEventKind::targetSent:
      if (!e.clamped) return std::nullopt;
      std::snprintf(buf, sizeof buf, "target clamped by the link's limits: sent %.3f mm short of the request",
                    (e.requested.position - e.pose.position).norm() * 1e3);
      return EventSample{0, "robot_clamp", buf};
    case RobotEventKind::rejected: return EventSample{0, "robot_rejected", e.text};
    case RobotEventKind::error: return EventSample{0, "robot_error", e.text};
    case RobotEventKind::pose: return std::nullopt;
  }
  return std::nullopt;
}
}  // namespace

void GuidanceSession::onCommand(int k, const engine::CommandReport& r, const engine::Pose& commanded) {
  const double now = seconds(started_, Clock::now());
  commandTimes_.push_back(now);
  commandTimes_.erase(commandTimes_.begin(),
                      std::find_if(commandTimes_.begin(), commandTimes_.end(), [&](double t) { return t >= now - 1.0; }));
  commandsPerSecond_ = static_cast<double>(commandTimes_.size());  // read by the plant's thread
  if (recording_) {
    const double t = recording_->now();
    // With a robot, robot_commands holds what was sent to it (followWithRobot); without, the
    // commands that the simulated plant's robot follows.
    if (!options_.robot) recording_->add(RobotCommandSample{t, k, commanded, r.command});
    ControllerStateSample c;
    c.time = t;
    c.command = k;
    c.status = r.status;
    c.c = r.c;
    c.error = r.error;
    c.jacobian = r.jacobian;
    c.delta = r.command;
    c.tipError = r.trajectoryDistance;
    c.depth = r.depth;
    recording_->add(std::move(c));
  }
  // Nothing goes to the robot once the operator paused or stopped, or while tracking is stale, and
  // nothing from a controller that is stuck or failed (its command is recorded, not executed).
  if (cancel_ || pause_ || engine::stopped(r.status)) return;
  if (options_.trackingFresh && !options_.trackingFresh()) {
    hold("tracking data stale");
    return;
  }
  if (options_.robot) followWithRobot(k, commanded, r.command);
}

void GuidanceSession::refuse(const std::string& why) {
  setReason(why);
  event("fault", why);
  cancel_ = true;
}

// The robot follows the commands while it is inserting. It must be where the session thinks it is when it
// starts following (no chord through the tissue to a far first target), and must keep up; a robot that
// pauses pauses the session; one that leaves the moving states, refuses a target or lags stops it.
void GuidanceSession::followWithRobot(int command, const engine::Pose& commandedModel, const engine::Vec6& delta) {
  RobotLink& robot = *options_.robot;
  const RobotState rs = robot.state();
  const engine::Pose commanded = toRobot(commandedModel);
  if (const int p = pauses_.load(); p != pausesSeen_) {  // the robot is checked afresh after a pause
    pausesSeen_ = p;
    following_ = false;
  }
  if (rs == RobotState::paused) {
    following_ = false;
    hold("the robot was paused");
    return;
  }
  if (rs != RobotState::inserting) {
    if (robotWasMoving_ && !robotMayMove(rs)) {
      std::string why;
      {
        std::lock_guard lock(robotReasonMutex_);
        why = robotReason_;
      }
      refuse("the robot left the insertion (" + std::string(robotStateName(rs)) + (why.empty() ? "" : ": " + why) + ")");
    }
    following_ = false;
    return;
  }
  const std::optional<engine::Pose> at = robot.lastPose();
  if (!at) {
    refuse("the robot sends no pose: the insertion cannot follow it");
    return;
  }
  // Where the real robot was when this command was checked (its frame), for the incident record.
  if (recording_) recording_->add(RobotPoseSample{recording_->now(), *at, "robot"});
  const double apart = (at->position - commanded.position).norm();
  const double turned = at->orientation.angularDistance(commanded.orientation);
  if (!following_) {
    lastTarget_.reset();
    if (apart > options_.startTolerance || turned > options_.startAngleTolerance) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "the robot is %.2f mm and %.2f° from the insertion's pose: not following "
                    "(check the registration, or move the robot to the start)", apart * 1e3, turned * 180 / std::numbers::pi);
      refuse(buf);
      return;
    }
    following_ = true;
  } else if (apart > options_.maxLag) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "the robot lags %.2f mm behind the commands (limit %.2f mm)", apart * 1e3, options_.maxLag * 1e3);
    refuse(buf);
    return;
  } else if (turned > options_.maxLagAngle) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "the robot is turned %.2f° from the commands (limit %.2f°)", turned * 180 / std::numbers::pi,
                  options_.maxLagAngle * 180 / std::numbers::pi);
    refuse(buf);
    return;
  }
  robotWasMoving_ = true;
  if (engine::Status st = robot.sendTarget(commanded); !st) {
    refuse("the robot link refused a target: " + st.error());
    return;
  }
  lastTarget_ = commanded;
  if (recording_) recording_->add(RobotCommandSample{recording_->now(), command, commanded, delta});
}

bool GuidanceSession::awaitRobot(Clock::duration period) {
  if (!options_.robot || !following_ || !lastTarget_) return true;
  RobotLink& robot = *options_.robot;
  const auto t0 = Clock::now();
  auto resend = t0 + period;
  double apart = 0, turned = 0;
  for (;;) {
    // A pause or a robot that left the insertion is for the loop and followWithRobot to handle.
    if (cancel_ || pause_ || robot.state() != RobotState::inserting) return true;
    if (const std::optional<engine::Pose> at = robot.lastPose()) {
      apart = (at->position - lastTarget_->position).norm();
      turned = at->orientation.angularDistance(lastTarget_->orientation);
      if (apart <= options_.followTolerance && turned <= options_.followAngleTolerance) return true;
    }
    const auto now = Clock::now();
    if (now - t0 > std::chrono::duration<double>(options_.followTimeout)) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "the robot did not reach its last target within %.1f s (%.2f mm, %.2f° away)",
                    options_.followTimeout, apart * 1e3, turned * 180 / std::numbers::pi);
      refuse(buf);
      return false;
    }
    if (now >= resend) {  // the same target again: a link that clamped it moves its setpoint on
      if (engine::Status st = robot.sendTarget(*lastTarget_); !st) {
        refuse("the robot link refused a target: " + st.error());
        return false;
      }
      resend += period;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

// The controller alone, paced at its period, its observations from the real foam's markers (Fig. 6
// with a real plant): the same commands, recording, robot checks and frames (of the registered model).
engine::Result<engine::ClosedLoopReport> GuidanceSession::runWithExternalPlant() {
  const engine::Scenario& sc = options_.scenario;
  engine::ClosedLoopReport rep;
  rep.space = options_.space;
  rep.loop = engine::LoopMode::threaded;
  const engine::SceneDescription desc = engine::sceneDescription(sc.controller);
  const Eigen::Matrix3Xd rest = desc.mesh.restPositions();
  auto trajectory = engine::Trajectory::embed(sc.trajectory, desc.mesh.tets, rest);
  if (!trajectory) return engine::makeError("controller trajectory: " + trajectory.error());
  auto scene = engine::Scene::create(desc);
  if (!scene) return engine::makeError("controller: " + scene.error());
  engine::InverseControllerSettings set;
  set.eta = sc.eta;
  set.maxSpeed = sc.maxSpeed;
  set.markers = sc.jacobianMarkers;
  set.space = options_.space;
  const engine::Trajectory view = *trajectory;  // for the frames: the trajectory in the model
  auto controller = engine::InverseController::create(*scene, std::move(*trajectory), set);
  if (!controller) return engine::makeError("controller: " + controller.error());
  const std::size_t markers = scene->observations().modelPoints().size();
  // The first observations (bounded wait): the model must be registered before the first command.
  std::optional<std::vector<engine::Vec3>> seen;
  for (int i = 0; i < 400 && !cancel_; ++i) {
    seen = options_.externalMarkers();
    if (seen && seen->size() == markers) break;
    seen.reset();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!seen) return engine::makeError("no marker observations from the tracker: the insertion cannot start");
  scene->setObservations(*seen);
  if (engine::Status st = controller->prime(); !st) return engine::makeError("controller, first step: " + st.error());
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(set.period));
  auto next = Clock::now();
  engine::ControllerStatus status = engine::ControllerStatus::progressing;
  int inserted = 0;
  for (int k = 0; k < sc.maxCommands && !cancel_; ++k) {
    while (pause_ && !cancel_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      next = Clock::now();
    }
    if (cancel_) break;
    std::this_thread::sleep_until(next);
    next += period;
    // One command in flight: the markers read next were taken with the robot at its last target.
    if (!awaitRobot(period)) break;
    // After a wait past this command's slot, the next one comes a period later, not in a burst.
    if (const auto now = Clock::now(); next < now) next = now + period;
    seen = options_.externalMarkers();
    if (!seen || seen->size() != markers) {
      hold("tracking data stale");
      --k;
      continue;
    }
    scene->setObservations(*seen);
    auto r = controller->command();
    if (!r) return engine::makeError("controller, command " + std::to_string(k) + ": " + r.error());
    status = r->status;
    if (engine::stopped(status)) {
      rep.message = r->message;
      break;
    }
    onCommand(k, *r, scene->robotPose());  // the command that reaches the target is executed too
    engine::ClosedLoopSample s;
    s.command = k;
    s.depth = r->depth;
    s.tipError = r->trajectoryDistance;
    s.inserted = scene->insertion().punctured();
    s.command6 = r->command;
    s.controllerForce = scene->lambda().norm();
    s.status = r->status;
    s.plantTip = scene->needle().tipPosition();
    s.time = seconds(started_, Clock::now());
    rep.samples.push_back(s);
    if (s.inserted) {
      rep.meanError += s.tipError;
      rep.maxError = std::max(rep.maxError, s.tipError);
      ++inserted;
    }
    rep.finalDepth = s.depth;
    onPlant(s, *scene, view);  // the registered model stands for the plant in the views
    if (status == engine::ControllerStatus::reached) {  // its command was executed: the run ends here
      rep.message = r->message;
      break;
    }
  }
  rep.commands = static_cast<int>(rep.samples.size());
  rep.meanError /= std::max(inserted, 1);
  rep.status = cancel_ ? "cancelled" : engine::toString(status);
  if (cancel_) rep.message = "cancelled by the caller";
  for (int i = 0; i < scene->needle().nodeCount(); ++i) rep.plantShaft.push_back(scene->needle().position(i));
  for (int j = 0; j < view.size(); ++j) rep.plantTrajectory.push_back(view.vertex(j, scene->tissue().positions()));
  return rep;
}

engine::Pose GuidanceSession::toRobot(const engine::Pose& model) const {
  engine::Pose p;
  p.position = options_.robotFromModel * model.position;
  p.orientation = Eigen::Quaterniond(options_.robotFromModel.linear()) * model.orientation;
  return p;
}

void GuidanceSession::onPlant(const engine::ClosedLoopSample& s, const engine::Scene& plant,
                              const engine::Trajectory& trajectory) {
  const auto wall = Clock::now();
  ++plantSteps_;
  const Eigen::Matrix3Xd& x = plant.tissue().positions();
  const auto& beam = plant.needle();
  if (recording_) {
    const double t = recording_->now();
    recording_->add(RobotPoseSample{t, plant.robotPose(), options_.externalMarkers ? "model" : "plant"});
    ObservationSample obs;
    obs.time = t;
    const auto& model = plant.observations().modelPoints();
    for (std::size_t i = 0; i < model.size(); ++i) obs.markers.push_back({static_cast<int>(i), model[i].position(x)});
    recording_->add(std::move(obs));
    if ((plantSteps_ - 1) % options_.simulationStateEvery == 0) {
      SimulationStateSample sim;
      sim.time = t;
      sim.command = s.command;
      sim.needleNodes.resize(3, beam.nodeCount());
      for (int i = 0; i < beam.nodeCount(); ++i) sim.needleNodes.col(i) = beam.position(i);
      sim.tissueDisplacements = x;
      for (int i = 0; i < x.cols(); ++i) sim.tissueDisplacements.col(i) -= restMesh_.nodes[static_cast<std::size_t>(i)];
      recording_->add(std::move(sim));
    }
  }
  GuidancePlotPoint p;
  p.time = seconds(started_, wall);
  p.depth = s.depth;
  p.tipError = s.tipError;
  p.inserted = s.inserted;
  p.commandsPerSecond = commandsPerSecond_.load();
  p.controllerForce = s.controllerForce;
  p.plantForce = s.plantForce;
  p.contactForce = s.contactForce;
  const bool frameDue = seconds(lastFrame_, wall) >= 1.0 / options_.frameRate;
  std::optional<GuidanceFrame> f;
  if (frameDue) {
    lastFrame_ = wall;
    f.emplace();
    f->command = s.command;
    f->time = p.time;
    f->tissue = x;
    f->vonMises = plant.tissue().field().vonMisesStress(x);
    for (int i = 0; i < beam.nodeCount(); ++i) f->needle.push_back(beam.position(i));
    for (int j = 0; j < trajectory.size(); ++j) f->trajectory.push_back(trajectory.vertex(j, x));
    if (!f->trajectory.empty()) f->target = f->trajectory.back();
    f->sample = s;
  }
  std::lock_guard lock(mutex_);
  plot_.push_back(p);
  if (plot_.size() > 100000) plot_.erase(plot_.begin(), plot_.begin() + 50000);  // nobody polls: bounded
  if (f) frame_ = std::move(f);
}

void GuidanceSession::run() {
  engine::setThreadRole(engine::ThreadRole::compute, "ns-guidance");
  // The link's events go into the incident record while the session runs (faults, STATUS, ACKs,
  // clamped targets, rejected messages), beside the robot panel's log.
  if (options_.robot) {
    RecordingWriter* rec = recording_.get();
    options_.robot->setEventTap([this, rec](const RobotEvent& e) {
      if (e.kind == RobotEventKind::stateChanged) {
        std::lock_guard lock(robotReasonMutex_);
        robotReason_ = e.text;
      }
      if (!rec) return;
      if (auto s = recordedRobotEvent(e)) {  // a pose (100 a second) costs no clock read
        s->time = rec->now();
        rec->add(std::move(*s));
      }
    });
  }
  engine::ClosedLoopHooks hooks;
  hooks.pause = &pause_;
  hooks.cancel = &cancel_;
  hooks.command = [this](int k, const engine::CommandReport& r, const engine::Pose& x) { onCommand(k, r, x); };
  hooks.plant = [this](const engine::ClosedLoopSample& s, const engine::Scene& p, const engine::Trajectory& t) {
    onPlant(s, p, t);
  };
  engine::Result<engine::ClosedLoopReport> r = engine::makeError("guidance: not run");
  try {
    r = options_.externalMarkers ? runWithExternalPlant() : engine::runClosedLoop(options_.scenario, options_.space, hooks);
  } catch (const std::exception& e) {
    r = engine::makeError(std::string("guidance: ") + e.what());
  }
  std::string status = r ? r->status : "error";
  std::string message = r ? r->message : r.error();
  if (r && r->finite == false) {
    status = "diverged";
    message = "the simulation diverged (non-finite values)";
  }
  // Every end leaves the robot stopped, a reached target too: the next session starts from a robot that
  // the operator started again where that session begins.
  if (options_.robot && robotMayMove(options_.robot->state())) {
    if (engine::Status st = options_.robot->request(RobotAction::stop); !st) event("robot", "STOP refused: " + st.error());
    // The robot's answer to STOP goes into the record too (bounded: a robot that does not answer
    // faults on the link's watchdog, and the panel shows it).
    for (int i = 0; i < 100 && robotMayMove(options_.robot->state()); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (options_.robot) options_.robot->setEventTap({});
  {
    std::lock_guard lock(mutex_);
    if (reason_.empty() || status != "cancelled") reason_ = message;
    result_ = std::move(r);
  }
  event("status", status);
  if (recording_) {
    if (engine::Status st = recording_->close(); !st) {
      std::lock_guard lock(mutex_);
      reason_ += " (recording: " + st.error() + ")";
    }
  }
  finished_ = true;
}

}  // namespace needlesteer::io
