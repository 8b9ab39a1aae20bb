// needlesteer-cli insert: the closed loop of the paper's Fig. 11 (engine/closed_loop.hpp) on a scenario or
// on a planned case (its own model: io/files/case_scenario.hpp).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "needlesteer/ui/plots/closed_loop_figures.hpp"
#include "needlesteer/ui/plots/figure_png.hpp"
#include "needlesteer/io/files/case_file.hpp"
#include "needlesteer/io/files/case_scenario.hpp"
#include "needlesteer/io/files/scenario_file.hpp"

namespace needlesteer::cli {

namespace {

nlohmann::json metrics(const engine::ClosedLoopReport& r, const engine::Scenario& s) {
  return {{"scenario", s.name},
          {"mean_error_mm", r.meanError * 1e3},
          {"max_error_mm", r.maxError * 1e3},
          {"final_depth_mm", r.finalDepth * 1e3},
          {"shaft_mean_error_mm", r.shaftMeanError * 1e3},
          {"shaft_max_error_mm", r.shaftMaxError * 1e3},
          {"shaft_nodes", r.shaftNodes},
          {"obstacle_clearance_mm", r.obstacleClearance * 1e3},
          {"commands", r.commands},
          {"commands_per_second", r.commandsPerSecond},
          {"plant_failures", r.plantFailures},
          {"status", r.status},
          {"message", r.message},
          {"finite", r.finite},
          {"jacobian_space", engine::toString(r.space)},
          {"loop", engine::toString(r.loop)},
          {"phase_ms", {{"fm", r.fm}, {"cd", r.cd}, {"cc", r.cc}, {"sc", r.sc}, {"total", r.total}}},
          {"plant", {{"tissue_E", s.plant.tissueE}, {"tissue_nu", s.plant.tissueNu}, {"mu_n", s.plant.muN},
                     {"d_n", s.plant.dN}, {"needle_E", s.plant.needleE}, {"markers_noise", s.plant.markerNoise}}},
          {"controller", {{"tissue_E", s.controller.tissueE}, {"tissue_nu", s.controller.tissueNu},
                          {"mu_n", s.controller.muN}, {"d_n", s.controller.dN}, {"needle_E", s.controller.needleE}}}};
}

// The report of a run on a case names the case and the size of its model.
void addCase(nlohmann::json& j, const CommandScenario& s) {
  if (!s.fromCase) return;
  j["case"] = s.fromCase->path;
  j["model"] = {{"tets", s.fromCase->tets},
                {"nodes", s.fromCase->nodes},
                {"markers", s.fromCase->markers},
                {"supports", s.fromCase->supports}};
  if (s.fromCase->plantCase.empty()) return;
  j["plant_case"] = s.fromCase->plantCase;
  j["plant_model"] = {{"tets", s.fromCase->plantTets}, {"nodes", s.fromCase->plantNodes}};
}

bool writeTimeSeries(const engine::ClosedLoopReport& r, const std::filesystem::path& file) {
  std::ofstream out(file);
  if (!out) return false;
  out << "command,depth_mm,tip_error_mm,inserted,dx_mm,dy_mm,dz_mm,rx_rad,ry_rad,rz_rad,controller_force_n,"
         "plant_force_n,contact_force_n,tip_x_mm,tip_y_mm,tip_z_mm,status\n";
  for (const auto& q : r.samples) {
    char line[512];
    std::snprintf(line, sizeof line, "%d,%.6f,%.6f,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6f,%.6f,%.6f,%s\n",
                  q.command, q.depth * 1e3, q.tipError * 1e3, q.inserted ? 1 : 0, q.command6[0] * 1e3,
                  q.command6[1] * 1e3, q.command6[2] * 1e3, q.command6[3], q.command6[4], q.command6[5],
                  q.controllerForce, q.plantForce, q.contactForce, q.plantTip.x() * 1e3, q.plantTip.y() * 1e3,
                  q.plantTip.z() * 1e3, engine::toString(q.status));
    out << line;
  }
  return static_cast<bool>(out);
}

}  // namespace

engine::Result<CommandScenario> loadCommandScenario(const ParsedArgs& args) {
  CommandScenario out;
  if (const auto path = args.value("case")) {
    auto c = io::openCase(*path);
    if (!c) return engine::makeError(c.error());
    auto s = io::caseScenario(*c);
    if (!s) return engine::makeError(*path + ": " + s.error());
    out.scenario = std::move(s).value();
    CommandScenario::CaseModelCounts counts;
    counts.path = *path;
    if (const auto plantPath = args.value("plant-case")) {
      auto pc = io::openCase(*plantPath);
      if (!pc) return engine::makeError(pc.error());
      if (auto st = io::setPlantCase(out.scenario, *pc); !st) return engine::makeError(*plantPath + ": " + st.error());
      counts.plantCase = *plantPath;
      counts.plantTets = out.scenario.plant.geometry->mesh.tetCount();
      counts.plantNodes = out.scenario.plant.geometry->mesh.nodeCount();
    }
    if (const auto& g = out.scenario.controller.geometry) {
      counts.tets = g->mesh.tetCount();
      counts.nodes = g->mesh.nodeCount();
      counts.markers = static_cast<int>(g->markers.size());
      counts.supports = static_cast<int>(g->supports.size());
    }
    out.fromCase = counts;
    return out;
  }
  auto s = io::loadScenario(args.value("scenario").value_or("paper"));
  if (!s) return engine::makeError(s.error());
  out.scenario = std::move(s).value();
  return out;
}

Command insertCommand() {
  Command c;
  c.name = "insert";
  c.summary = "closed-loop insertion (paper Fig. 11): the inverse controller drives an independent plant simulation";
  c.options = {{"scenario", true, false, "'paper' (built in, the default) or a scenario file (docs/scenario-format.md)", "NAME|FILE"},
               {"case", true, false,
                "instead of --scenario: a planned case (needlesteer-cli plan, or the GUI's), run on its own mesh, "
                "supports, markers, needle and trajectory",
                "CASE"},
               {"plant-case", true, false,
                "with --case: the plant on this case's model (the same scan planned with another mesh), the "
                "controller on --case's: a plant that is not the controller's twin",
                "CASE"},
               {"plant", true, true, "set a plant parameter, e.g. tissue.E=1300", "KEY=VALUE"},
               {"controller", true, true, "set a controller parameter, e.g. tissue.E=1040", "KEY=VALUE"},
               {"set", true, true, "set a scenario key, e.g. loop.mode=threaded, max_commands=500 (model keys apply to both)", "KEY=VALUE"},
               {"jacobian", true, false, "constraint (default) or motion", "SPACE"},
               {"out", true, false, "folder for report.json, timeseries.csv, error_depth.png and paths.png (created if needed)", "DIR"},
               {"json", false, false, "print one JSON object"}};
  c.run = [](const ParsedArgs& args) {
    if (args.has("case") && args.has("scenario")) return usageError("insert", "--case and --scenario exclude each other");
    if (args.has("case") && args.value("case")->empty()) return usageError("insert", "--case needs a case folder");
    if (args.has("plant-case") && !args.has("case")) return usageError("insert", "--plant-case needs --case");
    auto loaded = loadCommandScenario(args);
    if (!loaded) return commandFailure("insert", loaded.error());
    engine::Scenario* scenario = &loaded->scenario;
    // --set takes the scenario's keys as they are; --plant and --controller one simulation's.
    for (const auto& [option, prefix] : {std::pair{"set", ""}, {"plant", "plant."}, {"controller", "controller."}}) {
      for (const auto& kv : args.values(option)) {
        const auto eq = kv.find('=');
        if (eq == std::string::npos || eq == 0) return usageError("insert", "--" + std::string(option) + " needs KEY=VALUE, got '" + kv + "'");
        const std::string key = prefix + kv.substr(0, eq);
        if (auto st = engine::applyOverride(*scenario, key, kv.substr(eq + 1)); !st) return usageError("insert", st.error());
      }
    }
    engine::JacobianSpace space = engine::JacobianSpace::constraint;
    const std::string j = args.value("jacobian").value_or("constraint");
    if (j == "motion") space = engine::JacobianSpace::motion;
    else if (j != "constraint") return usageError("insert", "--jacobian must be constraint or motion, got '" + j + "'");
    const auto out = args.value("out");
    auto r = engine::runClosedLoop(*scenario, space);
    if (!r) {
      std::cerr << "needlesteer-cli: insert: " << r.error() << '\n';
      return kExitFailure;
    }
    nlohmann::json m = metrics(*r, *scenario);
    addCase(m, *loaded);
    if (out && !out->empty()) {
      std::error_code ec;
      std::filesystem::create_directories(*out, ec);
      std::ofstream rep(std::filesystem::path(*out) / "report.json");
      if (ec || !rep) {
        std::cerr << "needlesteer-cli: insert: cannot write into '" << *out << "'\n";
        return kExitFailure;
      }
      rep << jsonText(m, 2) << '\n';
      if (!writeTimeSeries(*r, std::filesystem::path(*out) / "timeseries.csv")) {
        std::cerr << "needlesteer-cli: insert: cannot write timeseries.csv into '" << *out << "'\n";
        return kExitFailure;
      }
      const std::filesystem::path dir(*out);
      if (auto st = ui::plots::writeFigurePng(ui::plots::errorDepthFigure(*r), (dir / "error_depth.png").string()); !st) {
        return commandFailure("insert", st.error());
      }
      if (auto st = ui::plots::writeFigurePng(ui::plots::pathsFigure(ui::plots::pathsPlotData(*r, *scenario)), (dir / "paths.png").string());
          !st) {
        return commandFailure("insert", st.error());
      }
    }
    if (args.has("json")) {
      std::cout << jsonText(m, 2) << '\n';
    } else {
      if (loaded->fromCase) {
        const auto& k = *loaded->fromCase;
        std::printf("case %s (%d tetrahedra on %d nodes, %d markers, %d supports): %s after %d commands (%s)\n",
                    k.path.c_str(), k.tets, k.nodes, k.markers, k.supports, r->status.c_str(), r->commands,
                    r->message.c_str());
      } else {
        std::printf("scenario %s: %s after %d commands (%s)\n", scenario->name.c_str(), r->status.c_str(), r->commands,
                    r->message.c_str());
      }
      std::printf("  tip error in the plant: mean %.3f mm, max %.3f mm; depth %.2f mm\n", r->meanError * 1e3,
                  r->maxError * 1e3, r->finalDepth * 1e3);
      std::printf("  shaft error: mean %.3f mm, max %.3f mm (%d nodes)\n", r->shaftMeanError * 1e3,
                  r->shaftMaxError * 1e3, r->shaftNodes);
      std::printf("  %.0f commands/s (%s-space Jacobian), median ms: FM %.3f CD %.3f CC %.3f SC %.3f total %.3f\n",
                  r->commandsPerSecond, engine::toString(r->space), r->fm, r->cd, r->cc, r->sc, r->total);
    }
    return kExitOk;
  };
  return c;
}

}  // namespace needlesteer::cli
