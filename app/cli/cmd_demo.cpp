#include <algorithm>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "needlesteer/engine/forward_benchmark.hpp"
#include "needlesteer/engine/paper_setup.hpp"

namespace needlesteer::cli {

Command demoCommand() {
  Command c;
  c.name = "demo";
  c.summary = "the headless demo: insert the needle 80 mm into the paper's foam block and report";
  c.options = {{"json", false, false, "print one JSON object"},
               {"exact", false, false, "use the exact tissue solver (slower) instead of the warped one"}};
  c.run = [](const ParsedArgs& args) {
    namespace paper = engine::paper;
    const bool json = args.has("json");
    if (!json)
      std::printf("NeedleSteer demo: the paper's set-up (§V–VI). Foam %.0f × %.0f × %.0f mm, E = %.0f Pa, ν = %.2f,\n"
                  "fixed at its four corners; 21-gauge needle %.0f mm pushed 80 mm into it at 25 mm/s.\n",
                  paper::kFoamSize.x() * 1e3, paper::kFoamSize.y() * 1e3, paper::kFoamSize.z() * 1e3,
                  paper::kFoamYoungModulus, paper::kFoamPoissonRatio, paper::kNeedleLength * 1e3);
    int shown = -1;
    auto progress = [&](double f) {
      const int pct = int(f * 100);
      if (!json && pct / 5 != shown / 5) {
        std::fprintf(stderr, "\rinserting: %3d%%", pct);
        shown = pct;
      }
      return true;
    };
    const auto mode = args.has("exact") ? engine::TissueSolverMode::exact : engine::TissueSolverMode::warped;
    auto scene = engine::makeInsertedPaperScene(mode, progress);
    if (!json) std::fprintf(stderr, "\n");
    if (!scene) {
      std::cerr << "needlesteer-cli demo: " << scene.error() << '\n';
      return kExitFailure;
    }
    const auto stress = scene->tissue().field().vonMisesStress(scene->tissue().positions());
    const engine::Vec3 tip = scene->needle().tipPosition();
    nlohmann::json j;
    j["tissue_solver"] = mode == engine::TissueSolverMode::exact ? "exact" : "warped";
    j["tetrahedra"] = scene->tissue().field().elementCount();
    j["needle_beams"] = scene->needle().beamCount();
    j["punctured"] = scene->insertion().punctured();
    j["coupling_points"] = scene->insertion().couplingPoints().size();
    j["tip_mm"] = {tip.x() * 1e3, tip.y() * 1e3, tip.z() * 1e3};
    j["max_von_mises_kpa"] = *std::max_element(stress.begin(), stress.end()) * 1e-3;
    if (json) {
      std::cout << j.dump(2) << '\n';
    } else {
      std::printf("punctured: %s, %zu sliding constraints along the shaft\n", scene->insertion().punctured() ? "yes" : "no",
                  scene->insertion().couplingPoints().size());
      std::printf("needle tip at (%.2f, %.2f, %.2f) mm; largest von Mises stress in the foam %.2f kPa\n",
                  tip.x() * 1e3, tip.y() * 1e3, tip.z() * 1e3, j["max_von_mises_kpa"].get<double>());
    }
    return kExitOk;
  };
  return c;
}

}  // namespace needlesteer::cli
