#include "needlesteer/engine/closed_loop.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <limits>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

#include "needlesteer/engine/paper_scene.hpp"

namespace needlesteer::engine {

namespace {

Error badValue(const std::string& key, const std::string& value, const std::string& why) {
  return makeError("scenario key '" + key + "': " + why + ", got '" + value + "'");
}

Result<std::vector<double>> parseNumbers(const std::string& key, const std::string& value, char sep) {
  std::vector<double> out;
  std::stringstream ss(value);
  std::string item;
  while (std::getline(ss, item, sep)) {
    try {
      size_t used = 0;
      const double v = std::stod(item, &used);
      while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
      if (used != item.size() || !std::isfinite(v)) return badValue(key, value, "expected numbers");
      out.push_back(v);
    } catch (const std::exception&) {
      return badValue(key, value, "expected numbers");
    }
  }
  if (out.empty()) return badValue(key, value, "expected numbers");
  return out;
}

Result<double> parseNumber(const std::string& key, const std::string& value) {
  auto v = parseNumbers(key, value, '\x01');
  if (!v) return makeError(v.error());
  if (v->size() != 1) return badValue(key, value, "expected one number");
  return (*v)[0];
}

Result<int> parseInt(const std::string& key, const std::string& value, int lo) {
  auto v = parseNumber(key, value);
  if (!v) return makeError(v.error());
  if (*v != std::floor(*v) || *v < lo || *v > 1e9) return badValue(key, value, "expected an integer >= " + std::to_string(lo));
  return static_cast<int>(*v);
}

Status positive(const std::string& key, const std::string& value, double v) {
  if (!(v > 0)) return badValue(key, value, "must be > 0");
  return {};
}

// An error about a key without its prefix, named with it.
Status withFullKey(Status st, const std::string& inner, const std::string& full) {
  if (st) return st;
  std::string m = st.error();
  const auto at = m.find("'" + inner + "'");
  if (at != std::string::npos) m.replace(at, inner.size() + 2, "'" + full + "'");
  return makeError(m);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The pose `to`, limited to one command's motion from `from` (the robot's velocity limit).
Pose limitedPose(const Pose& from, const Pose& to, double maxMove, double maxRotation) {
  if (!to.position.allFinite() || !to.orientation.coeffs().allFinite()) return from;  // hold on NaN/inf
  Pose p = to;
  const Vec3 d = to.position - from.position;
  if (d.norm() > maxMove) p.position = from.position + d * (maxMove / d.norm());
  const double angle = from.orientation.angularDistance(to.orientation);
  if (angle > maxRotation) p.orientation = from.orientation.slerp(maxRotation / angle, to.orientation);
  return p;
}

}  // namespace

const char* toString(LoopMode mode) { return mode == LoopMode::threaded ? "threaded" : "synchronous"; }

std::vector<Vec3> paperTrajectory(double depth, double lateralOffset, int points) {
  std::vector<Vec3> p;
  const double x0 = 0.001;
  for (int i = 0; i < points; ++i) {
    const double x = x0 + (depth - x0) * i / (points - 1);
    const double s = x / depth;
    p.emplace_back(x, 0.030 + lateralOffset * s * s, 0.005);
  }
  return p;
}

Scenario paperScenario() {
  Scenario s;
  s.trajectory = paperTrajectory();
  return s;
}

Status applyOverride(ModelParameters& m, const std::string& key, const std::string& value) {
  if (key == "solver.tissue") {
    if (value == "warped") m.solver = TissueSolverMode::warped;
    else if (value == "exact") m.solver = TissueSolverMode::exact;
    else return badValue(key, value, "must be exact or warped");
    return {};
  }
  if (key == "tissue.cells") {
    auto v = parseNumbers(key, value, ',');
    if (!v) return makeError(v.error());
    if (v->size() != 3) return badValue(key, value, "expected 3 integers nx,ny,nz");
    for (int i = 0; i < 3; ++i) {
      const double c = (*v)[static_cast<size_t>(i)];
      if (c != std::floor(c) || c < 1 || c > 200) return badValue(key, value, "expected 3 integers in [1, 200]");
      m.cells[static_cast<size_t>(i)] = static_cast<int>(c);
    }
    return {};
  }
  if (key == "markers.hold") {
    if (value == "1" || value == "true") m.holdMarkers = true;
    else if (value == "0" || value == "false") m.holdMarkers = false;
    else return badValue(key, value, "must be true or false");
    return {};
  }
  if (key == "markers.latency") {
    auto v = parseInt(key, value, 0);
    if (!v) return makeError(v.error());
    m.markerLatency = *v;
    return {};
  }
  if (key == "markers.seed") {
    auto v = parseInt(key, value, 0);
    if (!v) return makeError(v.error());
    m.markerSeed = static_cast<unsigned>(*v);
    return {};
  }
  double* target = nullptr;
  if (key == "solver.step_length") {
    auto v = parseNumber(key, value);
    if (!v) return makeError(v.error());
    if (!(*v > 0 && *v <= 1)) return badValue(key, value, "must be in (0, 1]");
    m.stepLength = *v;
    return {};
  }
  if (key == "solver.max_step_move") {
    auto v = parseNumber(key, value);
    if (!v) return makeError(v.error());
    if (!(*v >= 0)) return badValue(key, value, "must be >= 0 (m; 0: off)");
    m.maxStepMove = *v;
    return {};
  }
  if (key == "tissue.E") target = &m.tissueE;
  else if (key == "tissue.nu") target = &m.tissueNu;
  else if (key == "mu_n") target = &m.muN;
  else if (key == "d_n") target = &m.dN;
  else if (key == "needle.E") target = &m.needleE;
  else if (key == "markers.noise") target = &m.markerNoise;
  if (!target) return makeError("unknown scenario key '" + key + "'");
  auto v = parseNumber(key, value);
  if (!v) return makeError(v.error());
  if (key == "tissue.nu" && !(*v > -1 && *v < 0.5)) return badValue(key, value, "must be in (-1, 0.5)");
  if (key == "mu_n" && !(*v >= 0 && *v <= 1)) return badValue(key, value, "must be in [0, 1]");
  if (key == "markers.noise" && !(*v >= 0)) return badValue(key, value, "must be >= 0");
  if (key == "tissue.E" || key == "d_n" || key == "needle.E") {
    if (Status st = positive(key, value, *v); !st) return st;
  }
  *target = *v;
  return {};
}

Status applyOverride(Scenario& s, const std::string& key, const std::string& value) {
  if (key.rfind("plant.", 0) == 0) {
    return withFullKey(applyOverride(s.plant, key.substr(6), value), key.substr(6), key);
  }
  if (key == "controller.eta" || key == "controller.max_speed") {
    auto v = parseNumber(key, value);
    if (!v) return makeError(v.error());
    if (key == "controller.eta") {
      if (!(*v >= 0 && *v <= 1)) return badValue(key, value, "must be in [0, 1]");
      s.eta = *v;
    } else {
      if (Status st = positive(key, value, *v); !st) return st;
      s.maxSpeed = *v;
    }
    return {};
  }
  if (key == "controller.jacobian_markers") {
    auto m = parseJacobianMarkers(value);
    if (!m) return badValue(key, value, "must be held or forces");
    s.jacobianMarkers = *m;
    return {};
  }
  if (key.rfind("controller.", 0) == 0) {
    return withFullKey(applyOverride(s.controller, key.substr(11), value), key.substr(11), key);
  }
  if (key == "name") {
    s.name = value;
    return {};
  }
  if (key == "loop.mode") {
    if (value == "synchronous") s.loop = LoopMode::synchronous;
    else if (value == "threaded") s.loop = LoopMode::threaded;
    else return badValue(key, value, "must be synchronous or threaded");
    return {};
  }
  if (key == "loop.robot_ticks") {
    auto v = parseInt(key, value, 1);
    if (!v) return makeError(v.error());
    if (*v > 100) return badValue(key, value, "expected an integer in [1, 100]");
    s.robotTicks = *v;
    return {};
  }
  if (key == "loop.max_lead") {
    auto v = parseInt(key, value, 1);
    if (!v) return makeError(v.error());
    if (*v > 10) return badValue(key, value, "expected an integer in [1, 10]");
    s.maxLead = *v;
    return {};
  }
  if (key == "max_commands") {
    auto v = parseInt(key, value, 1);
    if (!v) return makeError(v.error());
    s.maxCommands = *v;
    return {};
  }
  if (key == "trajectory.points") {
    std::vector<Vec3> pts;
    std::stringstream ss(value);
    std::string item;
    while (std::getline(ss, item, ';')) {
      auto v = parseNumbers(key, item, ',');
      if (!v) return badValue(key, value, "expected points x,y,z;x,y,z;...");
      if (v->size() != 3) return badValue(key, value, "expected 3 coordinates per point");
      pts.emplace_back((*v)[0], (*v)[1], (*v)[2]);
    }
    if (pts.size() < 2) return badValue(key, value, "expected at least 2 points");
    s.trajectory = std::move(pts);
    return {};
  }
  if (key == "trajectory.paper") {
    auto v = parseNumbers(key, value, ',');
    if (!v) return makeError(v.error());
    if (v->size() != 2 || !((*v)[0] > 0.002)) return badValue(key, value, "expected depth,offset [m], depth > 2 mm");
    s.trajectory = paperTrajectory((*v)[0], (*v)[1]);
    return {};
  }
  if (key == "obstacle") {
    if (value == "none") {
      s.hasObstacle = false;
      return {};
    }
    auto v = parseNumbers(key, value, ',');
    if (!v) return makeError(v.error());
    if (v->size() != 4 || !((*v)[3] > 0)) return badValue(key, value, "expected x,y,z,radius [m] or none");
    s.hasObstacle = true;
    s.obstacle.center = Vec3((*v)[0], (*v)[1], (*v)[2]);
    s.obstacle.radius = (*v)[3];
    return {};
  }
  // A model key without prefix: both simulations.
  ModelParameters p = s.plant, c = s.controller;
  if (Status st = applyOverride(p, key, value); !st) return st;
  if (Status st = applyOverride(c, key, value); !st) return st;
  s.plant = p;
  s.controller = c;
  return {};
}

Status validate(const Scenario& s) {
  if (s.trajectory.size() < 2) return makeError("scenario: the trajectory needs at least 2 points");
  if (s.maxCommands < 1) return makeError("scenario: max_commands must be >= 1");
  if (s.robotTicks < 1 || s.robotTicks > 100) return makeError("scenario: loop.robot_ticks must be in [1, 100]");
  if (s.maxLead < 1 || s.maxLead > 10) return makeError("scenario: loop.max_lead must be in [1, 10]");
  return {};
}

SceneDescription sceneDescription(const ModelParameters& m) {
  PaperSceneOptions o;
  o.cells = m.cells;
  SceneDescription d = paperSceneDescription(o);
  d.materials = {{m.tissueE, m.tissueNu}};
  d.needle.youngModulus = m.needleE;
  d.insertion.axialResistance = m.muN;
  d.insertion.spacing = m.dN;
  d.tissueSolver = m.solver;
  d.stepLength = m.stepLength;
  d.maxStepMove = m.maxStepMove;
  return d;
}

namespace {

// What the two simulations of one run share, set up once for both loop modes.
struct Loop {
  const Scenario& scenario;
  SceneDescription plantDesc;
  std::optional<Trajectory> plantTraj;
  std::optional<Scene> plant, ctlScene;
  std::optional<InverseController> ctl;
  InverseControllerSettings set;
  std::mt19937 rng;
  std::normal_distribution<double> noise{0.0, 1.0};
  std::deque<std::vector<Vec3>> pending;
  ClosedLoopReport rep;
  int inside = 0;
  ClosedLoopHooks hooks;
  std::atomic<bool> cancelled{false};

  bool stopRequested() {
    if (hooks.cancel && hooks.cancel->load()) cancelled = true;
    return cancelled;
  }
  bool paused() const { return hooks.pause && hooks.pause->load(); }
  // The operator's pause: waits while it lasts (false: cancelled meanwhile).
  bool waitWhilePaused() {
    while (paused() && !stopRequested()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    return !stopRequested();
  }

  explicit Loop(const Scenario& s) : scenario(s), rng(s.plant.markerSeed) {}

  Status create(JacobianSpace space) {
    plantDesc = sceneDescription(scenario.plant);
    const SceneDescription ctlDesc = sceneDescription(scenario.controller);
    auto pt = Trajectory::embed(scenario.trajectory, plantDesc.mesh.tets, plantDesc.mesh.restPositions());
    if (!pt) return makeError("plant trajectory: " + pt.error());
    plantTraj = std::move(*pt);
    auto ct = Trajectory::embed(scenario.trajectory, ctlDesc.mesh.tets, ctlDesc.mesh.restPositions());
    if (!ct) return makeError("controller trajectory: " + ct.error());
    auto p = Scene::create(plantDesc);
    if (!p) return makeError("plant: " + p.error());
    plant.emplace(std::move(*p));
    auto c = Scene::create(ctlDesc);
    if (!c) return makeError("controller: " + c.error());
    ctlScene.emplace(std::move(*c));
    set.eta = scenario.eta;
    set.maxSpeed = scenario.maxSpeed;
    set.markers = scenario.jacobianMarkers;
    set.space = space;
    auto k = InverseController::create(*ctlScene, std::move(*ct), set);
    if (!k) return makeError("controller: " + k.error());
    ctl.emplace(std::move(*k));
    // The plant's foam held at its markers' rest positions (see ModelParameters::holdMarkers).
    if (scenario.plant.holdMarkers) {
      std::vector<Vec3> rest;
      for (const auto& m : plant->observations().modelPoints()) rest.push_back(m.position(plant->tissue().positions()));
      plant->setObservations(rest);
    }
    rep.space = space;
    rep.loop = scenario.loop;
    rep.obstacleClearance = std::numeric_limits<double>::infinity();
    return {};
  }

  // The controller's first step, with the first observations (factorisations, cached columns of the
  // markers' nodes): setup, timed apart from the commands.
  Status prime() {
    const auto t0 = std::chrono::steady_clock::now();
    if (Status st = ctl->prime(); !st) return makeError("controller, first step: " + st.error());
    rep.setupSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return {};
  }

  // The plant's markers (model points in its deformed mesh) with noise, delayed by `delay` calls.
  const std::vector<Vec3>& observe(int delay) {
    std::vector<Vec3> m;
    const double sigma = scenario.plant.markerNoise;
    for (const auto& p : plant->observations().modelPoints()) {
      Vec3 v = p.position(plant->tissue().positions());
      if (sigma > 0) v += sigma * Vec3(noise(rng), noise(rng), noise(rng));
      m.push_back(v);
    }
    pending.push_back(std::move(m));
    while (static_cast<int>(pending.size()) > delay + 1) pending.pop_front();
    return pending.front();
  }

  // Ground truth of the plant after a step.
  void record(ClosedLoopSample s, const StepReport& ps) {
    s.plantTip = plant->needle().tipPosition();
    const auto proj = plantTraj->project(s.plantTip, plant->tissue().positions());
    s.depth = proj.arcLength;
    s.tipError = proj.distance;
    s.inserted = plant->insertion().punctured();
    s.plantForce = plant->lambda().norm();
    s.contactForce = ps.contactForce;
    s.plantRows = ps.constraintRows;
    s.plantRobot = plant->robotPose().position;
    rep.finite = rep.finite && s.plantTip.allFinite() && s.command6.allFinite() && std::isfinite(s.plantForce);
    if (s.inserted) {
      rep.meanError += s.tipError;
      rep.maxError = std::max(rep.maxError, s.tipError);
      ++inside;
    }
    if (scenario.hasObstacle) {
      const Vec3 d = s.plantTip - scenario.obstacle.center;
      rep.obstacleClearance = std::min(rep.obstacleClearance, std::hypot(d.x(), d.y()) - scenario.obstacle.radius);
    }
    if (s.robotPeriod > 0) rep.maxRobotSpeed = std::max(rep.maxRobotSpeed, s.robotMove / s.robotPeriod);
    rep.finalDepth = s.depth;
    rep.samples.push_back(s);
    if (hooks.plant) hooks.plant(s, *plant, *plantTraj);
    if (hooks.sample && !hooks.sample(s)) cancelled = true;
    stopRequested();
  }

  void finish() {
    rep.meanError /= std::max(inside, 1);
    if (!scenario.hasObstacle) rep.obstacleClearance = 0;
    // Shaft: the plant's needle nodes inside its deformed foam.
    const auto& x = plant->tissue().positions();
    for (int i = 0; i < plant->needle().nodeCount(); ++i) {
      const Vec3 p = plant->needle().position(i);
      rep.finite = rep.finite && p.allFinite();
      if (!locatePoint(plantDesc.mesh.tets, x, p, 1e-9)) continue;
      const double d = plantTraj->project(p, x).distance;
      rep.shaftMeanError += d;
      rep.shaftMaxError = std::max(rep.shaftMaxError, d);
      ++rep.shaftNodes;
    }
    rep.shaftMeanError /= std::max(rep.shaftNodes, 1);
    rep.finite = rep.finite && x.allFinite();
    for (int j = 0; j < plantTraj->size(); ++j) rep.plantTrajectory.push_back(plantTraj->vertex(j, x));
    for (int i = 0; i < plant->needle().nodeCount(); ++i) rep.plantShaft.push_back(plant->needle().position(i));
  }
};

constexpr int kMaxPlantFailures = 20;

struct PhaseSamples {
  std::vector<double> fm, cd, cc, sc, total;
  void add(const CommandTimes& t) {
    fm.push_back(t.fm);
    cd.push_back(t.cd);
    cc.push_back(t.cc);
    sc.push_back(t.sc);
    total.push_back(t.total);
  }
  void write(ClosedLoopReport& r) const {
    r.fm = median(fm);
    r.cd = median(cd);
    r.cc = median(cc);
    r.sc = median(sc);
    r.total = median(total);
  }
};

using Clock = std::chrono::steady_clock;

// The controller's next command (Algorithm 1), its wall clock added to `controllerSeconds`.
Result<CommandReport> timedCommand(Loop& L, int k, double& controllerSeconds) {
  const auto t0 = Clock::now();
  auto r = L.ctl->command();
  controllerSeconds += std::chrono::duration<double>(Clock::now() - t0).count();
  if (!r) return makeError("controller, command " + std::to_string(k) + ": " + r.error());
  if (L.hooks.command) L.hooks.command(k, *r, L.ctlScene->robotPose());
  return r;
}

// The run's outcome, the same for both loop modes: the controller's last status, unless the plant (or
// the robot thread) failed or the observer cancelled.
void conclude(Loop& L, ControllerStatus status, const std::string& failure, int commands, double controllerSeconds,
              const PhaseSamples& phases, Clock::time_point wall0) {
  ClosedLoopReport& rep = L.rep;
  rep.wallSeconds = std::chrono::duration<double>(Clock::now() - wall0).count();
  rep.commands = commands;
  rep.status = failure.empty() ? toString(status) : "plant_failed";
  if (!failure.empty()) rep.message = failure;
  if (status == ControllerStatus::progressing && rep.message.empty()) rep.message = "max_commands reached";
  if (L.cancelled) {
    rep.status = "cancelled";
    rep.message = "cancelled by the caller";
  }
  rep.commandsPerSecond = controllerSeconds > 0 ? commands / controllerSeconds : 0.0;
  phases.write(rep);
}

// Steps 1–3 of the header in turn: deterministic.
Status runSynchronous(Loop& L) {
  const Scenario& scenario = L.scenario;
  ClosedLoopReport& rep = L.rep;
  L.ctlScene->setObservations(L.observe(scenario.plant.markerLatency));
  if (Status st = L.prime(); !st) return st;
  PhaseSamples phases;
  double controllerSeconds = 0;
  Pose plantPose = L.plant->robotPose();
  ControllerStatus status = ControllerStatus::progressing;
  int plantFailuresInARow = 0;
  std::string plantFailed;
  const auto wall0 = Clock::now();
  for (int k = 0; k < scenario.maxCommands; ++k) {
    if (!L.waitWhilePaused()) break;
    auto r = timedCommand(L, k, controllerSeconds);
    if (!r) return makeError(r.error());
    status = r->status;
    // A stuck or failed controller's last command is not executed; the one that reached the target is.
    if (stopped(status)) {
      rep.message = r->message;
      break;
    }
    phases.add(r->times);
    // The plant's robot follows X, within the same velocity limit.
    // A plant step that fails is rolled back (the plant's robot stays) and retried towards the next
    // pose; many failures in a row end the run.
    const Pose tried = limitedPose(plantPose, L.ctlScene->robotPose(), L.set.maxSpeed * L.set.period, L.set.maxRotation);
    L.plant->setRobotPose(tried);
    auto ps = L.plant->step();
    if (!ps) {  // rolled back, the plant's robot pose included
      ++rep.plantFailures;
      if (++plantFailuresInARow > kMaxPlantFailures) {
        plantFailed = "plant, command " + std::to_string(k) + ": " + ps.error();
        break;
      }
      continue;
    }
    plantFailuresInARow = 0;
    ClosedLoopSample s;
    s.command = k;
    s.command6 = r->command;
    s.status = r->status;
    s.controllerForce = L.ctlScene->lambda().norm();
    s.time = (k + 1) * L.set.period;
    s.robotMove = (tried.position - plantPose.position).norm();
    s.robotRotation = plantPose.orientation.angularDistance(tried.orientation);
    s.robotPeriod = L.set.period;
    s.commandMs = r->times.total;
    plantPose = tried;
    L.ctlScene->setObservations(L.observe(scenario.plant.markerLatency));
    L.record(s, *ps);
    if (L.cancelled) break;
    if (status == ControllerStatus::reached) {
      rep.message = r->message;
      break;
    }
  }
  conclude(L, status, plantFailed, static_cast<int>(rep.samples.size()), controllerSeconds, phases, wall0);
  return {};
}

// Fig. 6: the simulation thread (the caller) and the robot thread. Everything the two share is in
// Shared, under its mutex; the plant, its noise generator and the samples belong to the robot thread
// until it is joined, the controller and its scene to the simulation thread.
struct Shared {
  std::mutex mutex;
  std::condition_variable changed;
  Pose command;            // the latest command X
  int commandIndex = -1;
  bool controllerDone = false;  // no more commands: the robot finishes its motion towards the last one
  bool abort = false;           // stop now (an error on the simulation side)
  std::vector<Vec3> observations;  // the latest markers
  int observationTick = -1;
  Pose robot;              // the plant's robot pose (its encoders)
  bool robotDone = false;
  std::string robotFailure;
};

void robotThread(Loop& L, Shared& sh) {
  const double period = L.set.period;
  const int ticks = L.scenario.robotTicks;
  const double dt = period / ticks;
  const int delay = L.scenario.plant.markerLatency * ticks;  // latency is given in commands
  const auto tick = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(dt));
  std::string failure;
  try {
    Pose pose = L.plant->robotPose();
    int failuresInARow = 0, ticksAfterDone = 0;
    const auto start = Clock::now();
    auto next = start, last = start;
    for (int t = 0;; ++t) {
      next += tick;
      if (next < Clock::now()) next = Clock::now();  // late (an overloaded machine): no burst of catch-up ticks
      std::this_thread::sleep_until(next);
      // The motion of this tick is limited by the time that has really passed since the last one
      // (at most one nominal tick): the robot never exceeds its velocity limit, whatever the scheduling.
      const auto now = Clock::now();
      const double elapsed = std::min(dt, std::chrono::duration<double>(now - last).count());
      last = now;
      const double maxMove = L.set.maxSpeed * elapsed, maxRotation = L.set.maxRotation * elapsed / period;
      Pose target;
      int index = 0;
      bool done = false;
      if (L.stopRequested()) break;
      {
        std::lock_guard<std::mutex> lock(sh.mutex);
        if (sh.abort) break;
        target = sh.command;
        index = sh.commandIndex;
        done = sh.controllerDone;
      }
      // Paused: the robot holds its pose (the next tick's motion is limited from here); a run whose
      // commands ended meanwhile ends here, the robot where it is.
      if (L.paused()) {
        if (done) break;
        continue;
      }
      const Pose tried = limitedPose(pose, target, maxMove, maxRotation);
      const double move = (tried.position - pose.position).norm();
      const double rotation = pose.orientation.angularDistance(tried.orientation);
      // At the last command (the simulation leads by a few commands at most: bounded in any case).
      if (done && ((move <= 1e-15 && rotation <= 1e-12) || ++ticksAfterDone > 100 * ticks)) break;
      L.plant->setRobotPose(tried);
      auto ps = L.plant->step();
      if (!ps) {  // rolled back, the plant's robot pose included
        ++L.rep.plantFailures;
        if (++failuresInARow > kMaxPlantFailures) {
          failure = "plant, tick " + std::to_string(t) + ": " + ps.error();
          break;
        }
        continue;
      }
      failuresInARow = 0;
      pose = tried;
      ClosedLoopSample s;
      s.command = std::max(index, 0);
      s.time = std::chrono::duration<double>(now - start).count();
      s.robotMove = move;
      s.robotRotation = rotation;
      s.robotPeriod = elapsed;
      L.record(s, *ps);
      const std::vector<Vec3>& m = L.observe(delay);
      {
        std::lock_guard<std::mutex> lock(sh.mutex);
        sh.observations = m;
        sh.observationTick = t;
        sh.robot = pose;
      }
      sh.changed.notify_all();
    }
  } catch (const std::exception& e) {
    failure = std::string("robot thread: ") + e.what();
  }
  {
    std::lock_guard<std::mutex> lock(sh.mutex);
    sh.robotDone = true;
    sh.robotFailure = failure;
  }
  sh.changed.notify_all();
}

Status runThreaded(Loop& L) {
  const Scenario& scenario = L.scenario;
  ClosedLoopReport& rep = L.rep;
  Shared sh;
  sh.command = L.ctlScene->robotPose();
  sh.robot = L.plant->robotPose();
  sh.observations = L.observe(scenario.plant.markerLatency * scenario.robotTicks);
  L.ctlScene->setObservations(sh.observations);
  if (Status st = L.prime(); !st) return st;
  const double period = L.set.period;
  // The simulation may lead the robot by scenario.maxLead commands' motion at most, the command about
  // to be computed included: before it, the robot must be within maxLead − 1 commands of the last one
  // (a micrometre and a microradian of slack, for a robot that has just arrived).
  const int waitLead = scenario.maxLead - 1;
  const double maxLead = waitLead * L.set.maxSpeed * period + 1e-6, maxLeadRotation = waitLead * L.set.maxRotation + 1e-6;
  PhaseSamples phases;
  double controllerSeconds = 0;
  ControllerStatus status = ControllerStatus::progressing;
  std::string failure;
  int commands = 0;
  const auto wall0 = Clock::now();
  std::thread robot(robotThread, std::ref(L), std::ref(sh));
  // Joins the robot thread on every way out of this function; without a normal finish, it stops at once.
  struct Joiner {
    std::thread& thread;
    Shared& shared;
    // No more commands: the robot finishes its motion towards the last one (finished) or stops at once.
    void join(bool finished) {
      {
        std::lock_guard<std::mutex> lock(shared.mutex);
        shared.controllerDone = true;
        if (!finished) shared.abort = true;
      }
      shared.changed.notify_all();
      if (thread.joinable()) thread.join();
    }
    ~Joiner() { join(false); }
  } joiner{robot, sh};
  const auto periodTicks = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period));
  auto next = Clock::now();
  int seenTick = -1;
  for (int k = 0; k < scenario.maxCommands && !L.stopRequested(); ++k) {
    if (L.paused()) {
      if (!L.waitWhilePaused()) break;
      next = Clock::now();
    }
    std::this_thread::sleep_until(next);
    next += periodTicks;
    {
      std::unique_lock<std::mutex> lock(sh.mutex);
      const Pose mine = L.ctlScene->robotPose();
      // Wait while the robot lags more than maxLead behind (bounded: a robot thread that has stopped
      // ends the wait).
      sh.changed.wait(lock, [&] {
        return sh.robotDone || ((sh.robot.position - mine.position).norm() <= maxLead &&
                                sh.robot.orientation.angularDistance(mine.orientation) <= maxLeadRotation);
      });
      if (sh.robotDone) {
        failure = sh.robotFailure.empty() ? "the robot thread stopped" : sh.robotFailure;
        break;
      }
      if (sh.observationTick != seenTick) {
        seenTick = sh.observationTick;
        L.ctlScene->setObservations(sh.observations);
      }
    }
    auto r = timedCommand(L, k, controllerSeconds);
    if (!r) return makeError(r.error());
    status = r->status;
    if (stopped(status)) {  // as in the synchronous loop: not executed
      rep.message = r->message;
      break;
    }
    phases.add(r->times);
    ++commands;
    {
      std::lock_guard<std::mutex> lock(sh.mutex);
      sh.command = L.ctlScene->robotPose();
      sh.commandIndex = k;
    }
    if (status == ControllerStatus::reached) {  // the robot thread still moves to it, then stops
      rep.message = r->message;
      break;
    }
  }
  joiner.join(true);
  if (failure.empty() && !sh.robotFailure.empty()) failure = sh.robotFailure;
  conclude(L, status, failure, commands, controllerSeconds, phases, wall0);
  return {};
}

}  // namespace

Result<ClosedLoopReport> runClosedLoop(const Scenario& scenario, JacobianSpace space) {
  return runClosedLoop(scenario, space, ClosedLoopObserver{});
}

Result<ClosedLoopReport> runClosedLoop(const Scenario& scenario, JacobianSpace space, const ClosedLoopObserver& observer) {
  ClosedLoopHooks hooks;
  hooks.sample = observer;
  return runClosedLoop(scenario, space, hooks);
}

Result<ClosedLoopReport> runClosedLoop(const Scenario& scenario, JacobianSpace space, const ClosedLoopHooks& hooks) {
  if (Status st = validate(scenario); !st) return makeError(st.error());
  Loop loop(scenario);
  loop.hooks = hooks;
  if (Status st = loop.create(space); !st) return makeError(st.error());
  Status st = scenario.loop == LoopMode::threaded ? runThreaded(loop) : runSynchronous(loop);
  if (!st) return makeError(st.error());
  loop.finish();
  return std::move(loop.rep);
}

}  // namespace needlesteer::engine
