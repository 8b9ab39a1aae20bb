#include <iostream>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "needlesteer/engine/paper_setup.hpp"

namespace needlesteer::cli {

Command demoCommand() {
  Command c;
  c.name = "demo";
  c.summary = "the headless demo: describe the built-in demo case (the paper's foam block and needle)";
  c.options = {{"json", false, false, "print one JSON object"}};
  c.run = [](const ParsedArgs& args) {
    namespace paper = engine::paper;
    nlohmann::json j;
    j["foam_size_mm"] = {paper::kFoamSize.x() * 1e3, paper::kFoamSize.y() * 1e3, paper::kFoamSize.z() * 1e3};
    j["foam_young_modulus_pa"] = paper::kFoamYoungModulus;
    j["foam_poisson_ratio"] = paper::kFoamPoissonRatio;
    j["needle_length_mm"] = paper::kNeedleLength * 1e3;
    j["needle_outer_diameter_mm"] = paper::kNeedleOuterDiameter * 1e3;
    j["insertion_depth_mm"] = paper::kInsertionDepth * 1e3;
    if (args.has("json")) {
      std::cout << j.dump(2) << '\n';
    } else {
      std::cout << "NeedleSteer demo case (paper §V–VI):\n" << j.dump(2) << '\n';
    }
    return kExitOk;
  };
  return c;
}

}  // namespace needlesteer::cli
