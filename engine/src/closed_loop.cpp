#include "needlesteer/engine/closed_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <random>
#include <sstream>

#include "needlesteer/engine/paper_scene.hpp"

namespace needlesteer::engine {

namespace {

Eigen::Matrix3Xd restPositions(const TetMesh& mesh) {
  Eigen::Matrix3Xd x(3, mesh.nodeCount());
  for (int i = 0; i < mesh.nodeCount(); ++i) x.col(i) = mesh.nodes[static_cast<size_t>(i)];
  return x;
}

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
  Pose p = to;
  const Vec3 d = to.position - from.position;
  if (d.norm() > maxMove) p.position = from.position + d * (maxMove / d.norm());
  const double angle = from.orientation.angularDistance(to.orientation);
  if (angle > maxRotation) p.orientation = from.orientation.slerp(maxRotation / angle, to.orientation);
  return p;
}

}  // namespace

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
  if (key.rfind("controller.", 0) == 0) {
    return withFullKey(applyOverride(s.controller, key.substr(11), value), key.substr(11), key);
  }
  if (key == "name") {
    s.name = value;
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
  return d;
}

Result<ClosedLoopReport> runClosedLoop(const Scenario& scenario, JacobianSpace space) {
  if (Status st = validate(scenario); !st) return makeError(st.error());
  using Clock = std::chrono::steady_clock;
  const SceneDescription plantDesc = sceneDescription(scenario.plant);
  const SceneDescription ctlDesc = sceneDescription(scenario.controller);
  auto plantTraj = Trajectory::embed(scenario.trajectory, plantDesc.mesh.tets, restPositions(plantDesc.mesh));
  if (!plantTraj) return makeError("plant trajectory: " + plantTraj.error());
  auto ctlTraj = Trajectory::embed(scenario.trajectory, ctlDesc.mesh.tets, restPositions(ctlDesc.mesh));
  if (!ctlTraj) return makeError("controller trajectory: " + ctlTraj.error());
  auto plant = Scene::create(plantDesc);
  if (!plant) return makeError("plant: " + plant.error());
  auto ctlScene = Scene::create(ctlDesc);
  if (!ctlScene) return makeError("controller: " + ctlScene.error());

  // The plant's markers (model points in its deformed mesh), with noise and latency.
  std::mt19937 rng(scenario.plant.markerSeed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double sigma = scenario.plant.markerNoise;
  auto observe = [&]() {
    std::vector<Vec3> m;
    for (const auto& p : plant->observations().modelPoints()) {
      Vec3 v = p.position(plant->tissue().positions());
      if (sigma > 0) v += sigma * Vec3(noise(rng), noise(rng), noise(rng));
      m.push_back(v);
    }
    return m;
  };
  std::deque<std::vector<Vec3>> pending;
  auto send = [&]() {
    pending.push_back(observe());
    while (static_cast<int>(pending.size()) > scenario.plant.markerLatency + 1) pending.pop_front();
    ctlScene->setObservations(pending.front());
  };
  send();
  // The plant's foam held at its markers' rest positions (see ModelParameters::holdMarkers).
  if (scenario.plant.holdMarkers) {
    std::vector<Vec3> rest;
    for (const auto& p : plant->observations().modelPoints()) rest.push_back(p.position(plant->tissue().positions()));
    plant->setObservations(rest);
  }

  InverseControllerSettings set;
  set.eta = scenario.eta;
  set.maxSpeed = scenario.maxSpeed;
  set.space = space;
  auto ctl = InverseController::create(*ctlScene, *ctlTraj, set);
  if (!ctl) return makeError("controller: " + ctl.error());

  ClosedLoopReport rep;
  rep.space = space;
  rep.obstacleClearance = std::numeric_limits<double>::infinity();
  std::vector<double> fm, cd, cc, sc, total;
  double controllerSeconds = 0;
  int inside = 0;
  Pose plantPose = plant->robotPose();
  ControllerStatus status = ControllerStatus::progressing;
  constexpr int kMaxPlantFailures = 20;
  int plantFailuresInARow = 0;
  std::string plantFailed;
  for (int k = 0; k < scenario.maxCommands; ++k) {
    const auto t0 = Clock::now();
    auto r = ctl->command();
    controllerSeconds += std::chrono::duration<double>(Clock::now() - t0).count();
    if (!r) return makeError("controller, command " + std::to_string(k) + ": " + r.error());
    status = r->status;
    if (status != ControllerStatus::progressing) {
      rep.message = r->message;
      break;
    }
    fm.push_back(r->times.fm);
    cd.push_back(r->times.cd);
    cc.push_back(r->times.cc);
    sc.push_back(r->times.sc);
    total.push_back(r->times.total);
    // The plant's robot follows X, within the same velocity limit.
    // A plant step that fails is rolled back (the plant's robot stays) and retried towards the next
    // pose; many failures in a row end the run.
    const Pose tried = limitedPose(plantPose, ctlScene->robotPose(), set.maxSpeed * set.period, set.maxRotation);
    plant->setRobotPose(tried);
    auto ps = plant->step();
    if (!ps) {
      ++rep.plantFailures;
      plant->setRobotPose(plantPose);
      if (++plantFailuresInARow > kMaxPlantFailures) {
        plantFailed = "plant, command " + std::to_string(k) + ": " + ps.error();
        break;
      }
      continue;
    }
    plantFailuresInARow = 0;
    plantPose = tried;
    send();

    ClosedLoopSample s;
    s.command = k;
    s.command6 = r->command;
    s.status = r->status;
    s.plantTip = plant->needle().tipPosition();
    const auto proj = plantTraj->project(s.plantTip, plant->tissue().positions());
    s.depth = proj.arcLength;
    s.tipError = proj.distance;
    s.inserted = plant->insertion().punctured();
    s.controllerForce = ctlScene->lambda().norm();
    s.plantForce = plant->lambda().norm();
    s.contactForce = ps->contactForce;
    s.plantRows = ps->constraintRows;
    rep.finite = rep.finite && s.plantTip.allFinite() && r->command.allFinite() && std::isfinite(s.plantForce);
    if (s.inserted) {
      rep.meanError += s.tipError;
      rep.maxError = std::max(rep.maxError, s.tipError);
      ++inside;
    }
    if (scenario.hasObstacle) {
      const Vec3 d = s.plantTip - scenario.obstacle.center;
      rep.obstacleClearance = std::min(rep.obstacleClearance, std::hypot(d.x(), d.y()) - scenario.obstacle.radius);
    }
    rep.finalDepth = s.depth;
    rep.samples.push_back(s);
  }
  rep.commands = static_cast<int>(rep.samples.size());
  rep.meanError /= std::max(inside, 1);
  rep.status = plantFailed.empty() ? toString(status) : "plant_failed";
  if (!plantFailed.empty()) rep.message = plantFailed;
  if (status == ControllerStatus::progressing && rep.message.empty()) rep.message = "max_commands reached";
  rep.commandsPerSecond = controllerSeconds > 0 ? rep.commands / controllerSeconds : 0.0;
  rep.fm = median(fm);
  rep.cd = median(cd);
  rep.cc = median(cc);
  rep.sc = median(sc);
  rep.total = median(total);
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
  return rep;
}

}  // namespace needlesteer::engine
