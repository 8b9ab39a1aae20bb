// needlesteer-cli sweep: the paper's sensitivity study (§VI-A): the closed loop of engine/closed_loop.hpp
// run once per value of one controller parameter, independent runs in parallel, results in input order.
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "command.hpp"
#include "needlesteer/ui/plots/closed_loop_figures.hpp"
#include "needlesteer/ui/plots/figure_png.hpp"
#include "needlesteer/io/files/scenario_file.hpp"

namespace needlesteer::cli {

namespace {

std::vector<std::string> splitValues(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  if (!list.empty() && list.back() == ',') out.emplace_back();
  return out;
}

struct Run {
  std::string value;
  bool ok = false;
  std::string error;
  engine::ClosedLoopReport report;
};

}  // namespace

Command sweepCommand() {
  Command c;
  c.name = "sweep";
  c.summary = "sensitivity study (paper §VI-A): the closed loop once per value of one controller parameter";
  c.options = {{"scenario", true, false, "'paper' (built in) or a scenario file (docs/scenario-format.md)", "NAME|FILE"},
               {"param", true, false, "controller parameter to vary, a scenario key, e.g. mu_n, tissue.E, d_n", "NAME"},
               {"values", true, false, "comma-separated values, e.g. 0,0.3,0.6,1.0", "V1,V2,..."},
               {"out", true, false, "folder for sweep.csv, sweep.json and sweep.png (created if needed)", "DIR"},
               {"max-commands", true, false, "limit each run to N commands (default: the scenario's)", "N"},
               {"json", false, false, "print one JSON object instead of the table"}};
  c.run = [](const ParsedArgs& args) {
    const auto param = args.value("param");
    if (!param || param->empty()) return usageError("sweep", "--param NAME is required");
    const auto valueList = args.value("values");
    if (!valueList || valueList->empty()) return usageError("sweep", "--values V1,V2,... is required");
    const auto out = args.value("out");
    if (!out || out->empty()) return usageError("sweep", "--out DIR is required");
    int maxCommands = 0;
    if (const auto m = args.value("max-commands")) {
      try {
        std::size_t used = 0;
        maxCommands = std::stoi(*m, &used);
        if (used != m->size()) maxCommands = 0;
      } catch (const std::exception&) {
        maxCommands = 0;
      }
      if (maxCommands < 1) return usageError("sweep", "--max-commands must be a positive integer, got '" + *m + "'");
    }
    const std::string name = args.value("scenario").value_or("paper");
    auto base = io::loadScenario(name);
    if (!base) {
      std::cerr << "needlesteer-cli: sweep: " << base.error() << '\n';
      return kExitFailure;
    }
    if (maxCommands > 0) base->maxCommands = maxCommands;
    const std::vector<std::string> values = splitValues(*valueList);
    // Every value is applied before anything runs: a bad name or value fails at once.
    std::vector<engine::Scenario> scenarios;
    for (const auto& v : values) {
      if (v.empty()) return usageError("sweep", "--values has an empty value in '" + *valueList + "'");
      engine::Scenario s = *base;
      if (auto st = engine::applyOverride(s, "controller." + *param, v); !st) {
        return usageError("sweep", "--param " + *param + " = '" + v + "': " + st.error());
      }
      if (auto st = engine::validate(s); !st) return usageError("sweep", "--param " + *param + " = '" + v + "': " + st.error());
      scenarios.push_back(std::move(s));
    }
    std::error_code ec;
    std::filesystem::create_directories(*out, ec);
    if (ec) {
      std::cerr << "needlesteer-cli: sweep: cannot create '" << *out << "': " << ec.message() << '\n';
      return kExitFailure;
    }

    std::vector<Run> runs(values.size());
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
      for (std::size_t i = next++; i < runs.size(); i = next++) {
        runs[i].value = values[i];
        auto r = engine::runClosedLoop(scenarios[i]);
        if (r) {
          runs[i].ok = true;
          runs[i].report = std::move(*r);
        } else {
          runs[i].error = r.error();
        }
      }
    };
    const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    const std::size_t nThreads = std::min<std::size_t>({2u, hw, runs.size()});
    std::vector<std::thread> threads;
    for (std::size_t t = 0; t < nThreads; ++t) threads.emplace_back(worker);
    for (auto& t : threads) t.join();

    nlohmann::ordered_json j;
    j["scenario"] = base->name;
    j["param"] = *param;
    j["threads"] = nThreads;
    j["runs"] = nlohmann::ordered_json::array();
    std::ofstream csv(std::filesystem::path(*out) / "sweep.csv");
    csv << "value,status,mean_error_mm,max_error_mm,shaft_mean_error_mm,shaft_max_error_mm,final_depth_mm,commands,"
           "commands_per_second,message\n";
    bool allOk = true;
    for (const auto& run : runs) {
      nlohmann::ordered_json e;
      e["value"] = run.value;
      if (!run.ok) {
        allOk = false;
        e["status"] = "failed";
        e["message"] = run.error;
        csv << run.value << ",failed,,,,,,,," << '"' << run.error << '"' << '\n';
      } else {
        const auto& r = run.report;
        e["status"] = r.status;
        e["mean_error_mm"] = r.meanError * 1e3;
        e["max_error_mm"] = r.maxError * 1e3;
        e["shaft_mean_error_mm"] = r.shaftMeanError * 1e3;
        e["shaft_max_error_mm"] = r.shaftMaxError * 1e3;
        e["final_depth_mm"] = r.finalDepth * 1e3;
        e["commands"] = r.commands;
        e["commands_per_second"] = r.commandsPerSecond;
        e["plant_failures"] = r.plantFailures;
        e["message"] = r.message;
        char line[512];
        std::snprintf(line, sizeof line, "%s,%s,%.6f,%.6f,%.6f,%.6f,%.6f,%d,%.3f,", run.value.c_str(), r.status.c_str(),
                      r.meanError * 1e3, r.maxError * 1e3, r.shaftMeanError * 1e3, r.shaftMaxError * 1e3,
                      r.finalDepth * 1e3, r.commands, r.commandsPerSecond);
        std::string msg = r.message;
        std::replace(msg.begin(), msg.end(), '"', '\'');
        csv << line << '"' << msg << '"' << '\n';
      }
      j["runs"].push_back(e);
    }
    // The plot needs numeric values; a non-numeric parameter (solver.tissue) gets the table only.
    std::vector<ui::plots::SweepPoint> points;
    bool numeric = true;
    for (const auto& run : runs) {
      std::size_t used = 0;
      double v = 0.0;
      try {
        v = std::stod(run.value, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != run.value.size()) numeric = false;
      if (run.ok && used != 0) points.push_back({v, run.report.meanError, run.report.maxError, run.report.status});
    }
    const std::string png = (std::filesystem::path(*out) / "sweep.png").string();
    if (numeric) {
      if (auto st = ui::plots::writeFigurePng(ui::plots::sweepFigure(*param, points), png); !st) return commandFailure("sweep", st.error());
      j["plot"] = png;
    } else {
      j["plot"] = nullptr;
    }
    std::ofstream js(std::filesystem::path(*out) / "sweep.json");
    js << jsonText(j, 2) << '\n';
    if (!csv || !js) {
      std::cerr << "needlesteer-cli: sweep: cannot write sweep.csv / sweep.json into '" << *out << "'\n";
      return kExitFailure;
    }
    if (args.has("json")) {
      std::cout << jsonText(j, 2) << '\n';
    } else {
      std::printf("scenario %s, controller %s (%zu runs, %zu in parallel)\n", base->name.c_str(), param->c_str(),
                  runs.size(), nThreads);
      std::printf("  %-10s %-12s %9s %9s %10s %10s %9s %8s %10s\n", "value", "status", "mean(mm)", "max(mm)",
                  "shaft(mm)", "shaftmax", "depth(mm)", "commands", "cmd/s");
      for (const auto& run : runs) {
        if (!run.ok) {
          std::printf("  %-10s %-12s %s\n", run.value.c_str(), "failed", run.error.c_str());
          continue;
        }
        const auto& r = run.report;
        std::printf("  %-10s %-12s %9.3f %9.3f %10.3f %10.3f %9.2f %8d %10.0f\n", run.value.c_str(), r.status.c_str(),
                    r.meanError * 1e3, r.maxError * 1e3, r.shaftMeanError * 1e3, r.shaftMaxError * 1e3,
                    r.finalDepth * 1e3, r.commands, r.commandsPerSecond);
      }
    }
    if (!allOk) {
      std::cerr << "needlesteer-cli: sweep: some runs failed (see sweep.json)\n";
      return kExitFailure;
    }
    return kExitOk;
  };
  return c;
}

}  // namespace needlesteer::cli
