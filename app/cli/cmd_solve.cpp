// needlesteer-cli solve: runs a scene file (docs/scene-format.md) and prints the final positions of its
// named points, the constraint forces of the last step, the puncture state and per-phase timings.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "command.hpp"
#include "needlesteer/io/files/scene_file.hpp"

namespace needlesteer::cli {

namespace {

namespace ne = needlesteer::engine;
namespace nio = needlesteer::io;

const char* lawName(ne::ConstraintLaw law) {
  switch (law) {
    case ne::ConstraintLaw::Bilateral: return "bilateral";
    case ne::ConstraintLaw::Unilateral: return "unilateral";
    case ne::ConstraintLaw::UnilateralFriction: return "unilateral_friction";
    case ne::ConstraintLaw::Sliding: return "sliding";
    case ne::ConstraintLaw::ShaftFriction: return "shaft_friction";
  }
  return "unknown";
}

// Which constraint of §III-C a block is: the scene writes the robot base first, then the insertion's
// blocks (tip contact before puncture, sliding points after), then the observations.
const char* roleName(const ne::Scene& scene, const ne::ConstraintBlock& b) {
  if (b.firstRow == scene.baseRow()) return "robot_base";
  switch (b.law) {
    case ne::ConstraintLaw::Sliding: return "coupling_point";
    case ne::ConstraintLaw::ShaftFriction: return "coupling_point";
    case ne::ConstraintLaw::Unilateral:
    case ne::ConstraintLaw::UnilateralFriction: return "tip_contact";
    case ne::ConstraintLaw::Bilateral: return "observation";
  }
  return "unknown";
}

// The robot base's last three rows are rotations: their λ are moments.
const char* rowUnit(const ne::Scene& scene, const ne::ConstraintBlock& b, int r) {
  return b.firstRow == scene.baseRow() && r >= 3 ? "N·m" : "N";
}

struct PhaseStats {
  double median = 0, max = 0;
};

PhaseStats stats(std::vector<double> v) {
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  const double median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  return {median, v.back()};
}

std::string format(const char* fmt, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, a);
  return buf;
}

int runSolve(const ParsedArgs& args) {
  const std::string path = args.positional().front();
  auto file = nio::loadSceneFile(path);
  if (!file) return commandFailure("solve", file.error());
  int steps = file->steps;
  if (auto s = args.value("steps")) {
    const bool digits = !s->empty() && s->size() <= 9 && std::all_of(s->begin(), s->end(), [](char c) {
      return c >= '0' && c <= '9';
    });
    if (!digits) {
      std::cerr << "needlesteer-cli: solve: --steps needs a non-negative integer, got '" << *s
                << "'\nTry 'needlesteer-cli help solve'.\n";
      return kExitUsage;
    }
    steps = std::stoi(*s);
    if (steps > nio::kMaxSceneSteps) {
      std::cerr << "needlesteer-cli: solve: --steps must be at most " << nio::kMaxSceneSteps << ", got " << steps
                << "\nTry 'needlesteer-cli help solve'.\n";
      return kExitUsage;
    }
  }
  auto scene = nio::createScene(*file);
  if (!scene) return commandFailure("solve", scene.error());

  const char* phaseNames[] = {"fm", "cd", "cc", "sc", "total"};
  std::vector<double> times[5];
  ne::StepReport last;
  for (int k = 1; k <= steps; ++k) {
    scene->setRobotPose(file->robotPoseAt(k));
    auto r = scene->step();
    if (!r) return commandFailure("solve", path + ": step " + std::to_string(k) + " of " + std::to_string(steps) + ": " + r.error());
    last = *r;
    const ne::PhaseTimes& t = r->times;
    const double values[5] = {t.freeMotion, t.constraintDefinition, t.compliance, t.constraintSolve, t.total()};
    for (int p = 0; p < 5; ++p) times[p].push_back(values[p]);
  }

  const auto& blocks = scene->rows().blocks();
  const Eigen::VectorXd& lambda = scene->lambda();
  const bool punctured = scene->insertion().punctured();
  const int coupling = static_cast<int>(scene->insertion().couplingPoints().size());

  if (args.has("json")) {
    nlohmann::json j;
    j["scene"] = path;
    j["steps"] = steps;
    j["units"] = {{"position", "m"}, {"force", "N"}, {"moment", "N·m"}, {"time", "ms"}};
    nlohmann::json points = nlohmann::json::object();
    for (const auto& p : file->report) {
      const ne::Vec3 x = nio::reportPosition(*scene, *file, p);
      points[p.name] = {{"position_m", {x.x(), x.y(), x.z()}}};
    }
    j["points"] = points;
    j["punctured"] = punctured;
    j["coupling_points"] = coupling;
    j["contact_force_n"] = scene->insertion().contactForce();
    nlohmann::json constraints = nlohmann::json::array();
    for (const auto& b : blocks) {
      nlohmann::json c;
      c["role"] = roleName(*scene, b);
      c["law"] = lawName(b.law);
      c["first_row"] = b.firstRow;
      c["rows"] = b.rows;
      c["friction"] = b.friction;
      nlohmann::json l = nlohmann::json::array(), units = nlohmann::json::array();
      for (int r = 0; r < b.rows; ++r) {
        const int row = b.firstRow + r;
        l.push_back(row < lambda.size() ? lambda[row] : 0.0);
        units.push_back(rowUnit(*scene, b, r));
      }
      c["lambda"] = l;
      c["lambda_units"] = units;
      constraints.push_back(c);
    }
    j["constraints"] = constraints;
    j["solve"] = {{"iterations", last.solve.iterations}, {"residual", last.solve.residual},
                  {"converged", last.solve.converged}};
    // The last step's equilibrium iterations (SceneDescription::newton; 1 for the one-step scheme).
    j["newton"] = {{"iterations", last.iterations}, {"substeps", last.substeps}, {"residual_n", last.residual},
                   {"last_move_m", last.increment}, {"converged", last.converged}};
    nlohmann::json timings;
    for (int p = 0; p < 5; ++p) {
      const PhaseStats s = stats(times[p]);
      timings[phaseNames[p]] = {{"median", s.median}, {"max", s.max}};
    }
    j["timings_ms"] = timings;
    std::cout << jsonText(j, 2) << '\n';
    return kExitOk;
  }

  const auto& d = file->description;
  std::cout << "Scene " << path << ": " << steps << " steps, " << d.mesh.tetCount() << " tetrahedra, "
            << d.needle.beamCount << " beams\n\nFinal positions [mm]:\n";
  for (const auto& p : file->report) {
    const ne::Vec3 x = nio::reportPosition(*scene, *file, p) * 1e3;
    std::string name = p.name;
    name.resize(std::max<size_t>(name.size(), 16), ' ');
    std::cout << "  " << name << format("%12.4f", x.x()) << format("%12.4f", x.y()) << format("%12.4f", x.z()) << '\n';
  }
  std::cout << "\nPunctured: " << (punctured ? "yes" : "no") << ", coupling points: " << coupling
            << ", tip contact force: " << format("%.6g", scene->insertion().contactForce()) << " N\n";
  std::cout << "\nConstraint forces of the last step (lambda; N, N·m on the robot base's rotation rows):\n";
  for (const auto& b : blocks) {
    std::string role = roleName(*scene, b);
    role.resize(std::max<size_t>(role.size(), 15), ' ');
    std::string law = lawName(b.law);
    law.resize(std::max<size_t>(law.size(), 20), ' ');
    std::cout << "  " << role << law << "rows " << b.firstRow << "-" << b.firstRow + b.rows - 1 << ":";
    for (int r = 0; r < b.rows; ++r) {
      const int row = b.firstRow + r;
      std::cout << format(" %.6g", row < lambda.size() ? lambda[row] : 0.0);
    }
    std::cout << '\n';
  }
  std::cout << "Last solve: " << last.solve.iterations << " iterations, residual "
            << format("%.3g", last.solve.residual) << (last.solve.converged ? ", converged" : ", not converged")
            << "\n\nTimings per step [ms]    median       max\n";
  for (int p = 0; p < 5; ++p) {
    const PhaseStats s = stats(times[p]);
    std::string name = phaseNames[p];
    name.resize(22, ' ');
    std::cout << "  " << name << format("%9.3f", s.median) << format("%10.3f", s.max) << '\n';
  }
  return kExitOk;
}

}  // namespace

Command solveCommand() {
  Command c;
  c.name = "solve";
  c.summary = "run a scene file (docs/scene-format.md): final point positions, constraint forces, timings";
  c.usage = "SCENE.json";
  c.options = {{"steps", true, false, "number of steps (default: the file's \"steps\")", "N"},
               {"json", false, false, "print one JSON object (positions in m, times in ms)"}};
  c.minPositional = 1;
  c.maxPositional = 1;
  c.run = runSolve;
  return c;
}

}  // namespace needlesteer::cli
