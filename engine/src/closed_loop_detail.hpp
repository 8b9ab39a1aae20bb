#pragma once
// What the two loop modes of runClosedLoop (closed_loop.cpp) share: the two simulations of one run with
// their observations and metrics (Loop), and the helpers of both loops.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "needlesteer/engine/closed_loop.hpp"

namespace needlesteer::engine::detail {

// closed_loop_common.cpp
double median(std::vector<double> v);
Pose limitedPose(const Pose& from, const Pose& to, double maxMove, double maxRotation);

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
    rep.plantCacheBytes = plant->tissue().restCacheBytes();
    rep.controllerCacheBytes = ctlScene->tissue().restCacheBytes();
    // A tip inside the foam that never punctured it went through the surface without the contact (a
    // surface the contact did not catch): no insertion was simulated, whatever the controller concluded.
    // A tip still pressing the surface (its contact active) is not inside, however deep the dimple.
    if (inside == 0 && rep.status != "cancelled" && plant->insertion().contactForce() <= 0 &&
        locatePoint(plantDesc.mesh.tets, plant->tissue().positions(), plant->needle().tipPosition(), 1e-9)) {
      rep.status = "failed";
      rep.message = "the needle's tip is inside the foam but never punctured its surface (the tip-surface contact "
                    "was not made): no insertion was simulated";
    }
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

// closed_loop_common.cpp
Result<CommandReport> timedCommand(Loop& L, int k, double& controllerSeconds);
void conclude(Loop& L, ControllerStatus status, const std::string& failure, int commands, double controllerSeconds,
              const PhaseSamples& phases, Clock::time_point wall0);

// The two loop modes (closed_loop_synchronous.cpp, closed_loop_threaded.cpp); the Loop has been created.
Status runSynchronous(Loop& L);
Status runThreaded(Loop& L);

}  // namespace needlesteer::engine::detail
