#include "needlesteer/io/files/case_scenario.hpp"
#include "needlesteer/io/meshing/meshing.hpp"

#include <algorithm>
#include <cmath>

namespace needlesteer::io {

engine::Scenario caseScenario(const Case& c) {
  engine::Scenario scenario = engine::paperScenario();
  scenario.name = c.name.empty() ? "case" : c.name;
  scenario.trajectory.clear();
  // The controller's path: the curve about every 5 mm (the paper's scenario uses 17 points on 80 mm).
  const size_t stride = std::max<size_t>(1, static_cast<size_t>(std::lround(5.0 / c.parameters.curveStep)));
  for (size_t i = 0; i < c.trajectory.curve.size(); i += stride) {
    const auto& p = c.trajectory.curve[i];
    scenario.trajectory.emplace_back(p[0] * kMmToM, p[1] * kMmToM, p[2] * kMmToM);
  }
  if ((c.trajectory.curve.size() - 1) % stride != 0) {
    const auto& p = c.trajectory.curve.back();
    scenario.trajectory.emplace_back(p[0] * kMmToM, p[1] * kMmToM, p[2] * kMmToM);
  }
  scenario.hasObstacle = !c.obstacles.empty();
  if (scenario.hasObstacle) {
    const auto& o = c.obstacles.front();
    scenario.obstacle.center = engine::Vec3(o.centre[0], o.centre[1], o.centre[2]) * kMmToM;
    scenario.obstacle.radius = o.radius * kMmToM;
  }
  scenario.maxCommands = c.parameters.maxCommands;
  for (engine::ModelParameters* m : {&scenario.plant, &scenario.controller}) {
    m->tissueE = c.parameters.tissueE;
    m->tissueNu = c.parameters.tissueNu;
    m->muN = c.parameters.muN;
    m->dN = c.parameters.dN;
  }
  return scenario;
}

}  // namespace needlesteer::io
