#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "needlesteer/engine/closed_loop.hpp"
#include "needlesteer/engine/paper_setup.hpp"

namespace needlesteer::cli {

Command demoCommand() {
  Command c;
  c.name = "demo";
  c.summary = "the headless demo: the inverse controller steers the needle along the paper's curved path";
  c.options = {{"json", false, false, "print one JSON object"},
               {"exact", false, false, "use the exact tissue solver (slower) instead of the warped one"}};
  c.run = [](const ParsedArgs& args) {
    namespace paper = engine::paper;
    const bool json = args.has("json");
    engine::Scenario scenario = engine::paperScenario();
    if (args.has("exact")) scenario.plant.solver = scenario.controller.solver = engine::TissueSolverMode::exact;
    if (!json) {
      std::printf("NeedleSteer demo: the paper's set-up (§V–VI). Foam %.0f × %.0f × %.0f mm, E = %.0f Pa, ν = %.2f,\n"
                  "fixed at its four corners; a 21-gauge needle, %.0f mm, driven by the inverse FE controller along a\n"
                  "curved path that ends 10 mm off the straight line at 80 mm depth and avoids an obstacle.\n"
                  "The controller's simulation commands an independent plant simulation (the 'patient').\n",
                  paper::kFoamSize.x() * 1e3, paper::kFoamSize.y() * 1e3, paper::kFoamSize.z() * 1e3,
                  paper::kFoamYoungModulus, paper::kFoamPoissonRatio, paper::kNeedleLength * 1e3);
      std::fflush(stdout);
    }
    auto r = engine::runClosedLoop(scenario);
    if (!r) {
      std::cerr << "needlesteer-cli demo: " << r.error() << '\n';
      return kExitFailure;
    }
    nlohmann::json j;
    j["status"] = r->status;
    j["mean_error_mm"] = r->meanError * 1e3;
    j["max_error_mm"] = r->maxError * 1e3;
    j["final_depth_mm"] = r->finalDepth * 1e3;
    j["shaft_mean_error_mm"] = r->shaftMeanError * 1e3;
    j["obstacle_clearance_mm"] = r->obstacleClearance * 1e3;
    j["commands"] = r->commands;
    j["commands_per_second"] = r->commandsPerSecond;
    j["tissue_solver"] = args.has("exact") ? "exact" : "warped";
    if (json) {
      std::cout << jsonText(j, 2) << '\n';
    } else {
      std::printf("status: %s after %d commands (%.0f commands per second)\n", r->status.c_str(), r->commands,
                  r->commandsPerSecond);
      std::printf("needle tip to the deformed path: mean %.3f mm, max %.3f mm; depth %.1f mm; obstacle clearance %.1f mm\n",
                  r->meanError * 1e3, r->maxError * 1e3, r->finalDepth * 1e3, r->obstacleClearance * 1e3);
      std::printf("More: needlesteer-cli insert --scenario paper --out DIR (report and time series).\n");
    }
    return r->status == "reached" ? kExitOk : kExitFailure;
  };
  return c;
}

}  // namespace needlesteer::cli
