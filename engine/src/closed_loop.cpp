#include "needlesteer/engine/closed_loop.hpp"

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <sstream>
#include <utility>

#include <unistd.h>

#include "closed_loop_detail.hpp"
#include "needlesteer/engine/paper_scene.hpp"

namespace needlesteer::engine {

namespace {

constexpr int kMaxCommands = 1000000;  // max_commands: about 3 hours at the paper's 94 commands a second
constexpr int kMaxLatency = 1000;      // markers.latency [commands]: about 10 s
// The paper's box of tissue.cells: peak memory of one simulation per hexahedral cell (6 tetrahedra),
// measured with `insert` (GNU time's maximum RSS, both simulations the same size): 0.59 GB at
// 40 × 20 × 10 cells, 5.97 GB at 80 × 40 × 20, so about 47 KB per cell and simulation at scale.
constexpr double kBytesPerCell = 47e3;

Error badValue(const std::string& key, const std::string& value, const std::string& why) {
  return makeError("scenario key '" + shownInMessage(key) + "': " + why + ", got '" + shownInMessage(value) + "'");
}

// A key whose value is one of a few names: sets `out` to the named one, or names what it must be.
template <class T>
Status choose(const std::string& key, const std::string& value, T& out,
              std::initializer_list<std::pair<const char*, T>> choices, const char* mustBe) {
  for (const auto& [name, v] : choices) {
    if (value == name) {
      out = v;
      return {};
    }
  }
  return badValue(key, value, mustBe);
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

// The machine's physical memory [bytes]; 0 when unknown.
double physicalMemoryBytes() {
#if defined(_SC_PHYS_PAGES) && defined(_SC_PAGESIZE)
  const long pages = ::sysconf(_SC_PHYS_PAGES), size = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && size > 0) return static_cast<double>(pages) * static_cast<double>(size);
#endif
  return 0;
}

// An integer in [lo, hi]; the message states both.
Result<int> parseInt(const std::string& key, const std::string& value, int lo, int hi) {
  auto v = parseNumber(key, value);
  if (!v) return makeError(v.error());
  if (*v != std::floor(*v) || *v < lo || *v > hi)
    return badValue(key, value, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(*v);
}

// A number in (0, hi] (positive) or [0, hi] (zero allowed), with its unit in the message.
Result<double> parseRange(const std::string& key, const std::string& value, bool zeroAllowed, double hi,
                          const char* unit) {
  auto v = parseNumber(key, value);
  if (!v) return makeError(v.error());
  if (!((zeroAllowed ? *v >= 0 : *v > 0) && *v <= hi)) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "must be in %s0, %g]%s%s", zeroAllowed ? "[" : "(", hi, *unit ? " " : "", unit);
    return badValue(key, value, buf);
  }
  return *v;
}

// An error about a key without its prefix, named with it.
Status withFullKey(Status st, const std::string& inner, const std::string& full) {
  if (st) return st;
  std::string m = st.error();
  const auto at = m.find("'" + inner + "'");
  if (at != std::string::npos) m.replace(at, inner.size() + 2, "'" + full + "'");
  return makeError(m);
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
  if (key == "solver.tissue")
    return choose(key, value, m.solver, {{"warped", TissueSolverMode::warped}, {"exact", TissueSolverMode::exact}},
                  "must be exact or warped");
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
  if (key == "markers.hold")
    return choose(key, value, m.holdMarkers, {{"1", true}, {"true", true}, {"0", false}, {"false", false}},
                  "must be true or false");
  if (key == "markers.latency") {
    auto v = parseInt(key, value, 0, kMaxLatency);
    if (!v) return makeError(v.error());
    m.markerLatency = *v;
    return {};
  }
  if (key == "markers.seed") {
    auto v = parseInt(key, value, 0, 1000000000);
    if (!v) return makeError(v.error());
    m.markerSeed = static_cast<unsigned>(*v);
    return {};
  }
  if (key == "solver.step_length") {
    auto v = parseNumber(key, value);
    if (!v) return makeError(v.error());
    if (!(*v > 0 && *v <= 1)) return badValue(key, value, "must be in (0, 1]");
    m.stepLength = *v;
    return {};
  }
  if (key == "contact.normal")
    return choose(key, value, m.smoothContactNormal, {{"facet", false}, {"smooth", true}}, "must be facet or smooth");
  if (key == "solver.fast_step_limit") {
    auto v = parseRange(key, value, true, 1.0, "m (0: off)");
    if (!v) return makeError(v.error());
    m.fastStepLimit = *v;
    return {};
  }
  if (key == "axial_law")
    return choose(key, value, m.axialLaw,
                  {{"paper", InsertionParameters::AxialLaw::paper}, {"coulomb", InsertionParameters::AxialLaw::coulomb}},
                  "must be paper or coulomb");
  if (key == "solver.newton_iterations") {
    auto v = parseInt(key, value, 1, 1000);
    if (!v) return makeError(v.error());
    m.newtonIterations = *v;
    return {};
  }
  if (key == "solver.needle_tangent")
    return choose(key, value, m.needleTangent, {{"material", BeamTangent::material}, {"full", BeamTangent::full}},
                  "must be material or full");
  if (key == "solver.tissue_tangent")
    return choose(key, value, m.tissueTangent, {{"material", TissueTangent::material}, {"full", TissueTangent::full}},
                  "must be material or full");
  if (key == "solver.newton_tolerance") {
    auto v = parseRange(key, value, false, 1e-2, "m");
    if (!v) return makeError(v.error());
    m.newtonTolerance = *v;
    return {};
  }
  if (key == "solver.max_step_move") {
    auto v = parseRange(key, value, true, 1.0, "m (0: off)");
    if (!v) return makeError(v.error());
    m.maxStepMove = *v;
    return {};
  }
  if (key == "tissue.nu") {
    auto v = parseNumber(key, value);
    if (!v) return makeError(v.error());
    if (!(*v > -1 && *v < 0.5)) return badValue(key, value, "must be in (-1, 0.5)");
    m.tissueNu = *v;
    return {};
  }
  // Ranges a user could mean, far beyond every material and set-up of the field (a soft foam is 1 kPa,
  // steel 200 GPa, a tracker's noise 0.1 mm).
  struct Ranged {
    const char* key;
    double ModelParameters::*field;
    bool zeroAllowed;
    double hi;
    const char* unit;
  };
  static constexpr Ranged kRanged[] = {
      {"tissue.E", &ModelParameters::tissueE, false, 1e9, "Pa"},
      {"needle.E", &ModelParameters::needleE, false, 1e12, "Pa"},
      {"mu_n", &ModelParameters::muN, true, 1.0, ""},
      {"d_n", &ModelParameters::dN, false, 1.0, "m"},
      {"markers.noise", &ModelParameters::markerNoise, true, 0.01, "m"},
  };
  for (const Ranged& r : kRanged) {
    if (key != r.key) continue;
    auto v = parseRange(key, value, r.zeroAllowed, r.hi, r.unit);
    if (!v) return makeError(v.error());
    m.*r.field = *v;
    return {};
  }
  return makeError("unknown scenario key '" + shownInMessage(key) + "'");
}

Status applyOverride(Scenario& s, const std::string& key, const std::string& value) {
  if (key.rfind("plant.", 0) == 0) {
    return withFullKey(applyOverride(s.plant, key.substr(6), value), key.substr(6), key);
  }
  if (key == "controller.eta" || key == "controller.max_speed") {
    const bool eta = key == "controller.eta";
    auto v = eta ? parseRange(key, value, true, 1.0, "") : parseRange(key, value, false, 1.0, "m/s");
    if (!v) return makeError(v.error());
    (eta ? s.eta : s.maxSpeed) = *v;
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
    auto v = parseInt(key, value, 1, 100);
    if (!v) return makeError(v.error());
    s.robotTicks = *v;
    return {};
  }
  if (key == "loop.max_lead") {
    auto v = parseInt(key, value, 1, 10);
    if (!v) return makeError(v.error());
    s.maxLead = *v;
    return {};
  }
  if (key == "max_commands") {
    auto v = parseInt(key, value, 1, kMaxCommands);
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
  if (s.maxCommands < 1 || s.maxCommands > kMaxCommands)
    return makeError("scenario: max_commands must be in [1, " + std::to_string(kMaxCommands) + "]");
  // The paper's box is built from tissue.cells: its memory is estimated before anything is allocated.
  const double physical = physicalMemoryBytes();
  double needed = 0;
  for (const ModelParameters* m : {&s.plant, &s.controller})
    if (!m->geometry) needed += kBytesPerCell * m->cells[0] * m->cells[1] * m->cells[2];
  if (physical > 0 && needed > 0.5 * physical) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "scenario: tissue.cells %d,%d,%d (plant) and %d,%d,%d (controller) need about %.1f GB "
                  "(%.0f KB per cell and simulation), more than half of this machine's %.1f GB",
                  s.plant.cells[0], s.plant.cells[1], s.plant.cells[2], s.controller.cells[0], s.controller.cells[1],
                  s.controller.cells[2], needed / 1e9, kBytesPerCell / 1e3, physical / 1e9);
    return makeError(buf);
  }
  if (s.robotTicks < 1 || s.robotTicks > 100) return makeError("scenario: loop.robot_ticks must be in [1, 100]");
  if (s.maxLead < 1 || s.maxLead > 10) return makeError("scenario: loop.max_lead must be in [1, 10]");
  return {};
}

SceneDescription sceneDescription(const ModelParameters& m) {
  SceneDescription d;
  if (m.geometry) {
    d = geometryScene(*m.geometry);
  } else {
    PaperSceneOptions o;
    o.cells = m.cells;
    d = paperSceneDescription(o);
  }
  d.materials.assign(std::max<std::size_t>(d.materials.size(), 1), ElasticMaterial{m.tissueE, m.tissueNu});
  d.needle.youngModulus = m.needleE;
  d.insertion.axialResistance = m.muN;
  d.insertion.spacing = m.dN;
  d.tissueSolver = m.solver;
  d.stepLength = m.stepLength;
  d.maxStepMove = m.maxStepMove;
  d.fastStepLimit = m.fastStepLimit;
  d.insertion.axialLaw = m.axialLaw;
  d.newton.maxIterations = m.newtonIterations;
  d.newton.displacementTolerance = m.newtonTolerance;
  d.needleTangent = m.needleTangent;
  d.tissueTangent = m.tissueTangent;
  d.insertion.smoothNormal = m.smoothContactNormal;
  return d;
}

// The loops: closed_loop_synchronous.cpp, closed_loop_threaded.cpp.
using detail::Loop;
using detail::runSynchronous;
using detail::runThreaded;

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
