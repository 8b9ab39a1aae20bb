#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "needlesteer/engine/forward_benchmark.hpp"
#include "needlesteer/engine/tissue_system.hpp"

namespace needlesteer::cli {

namespace {

const char* modeName(engine::TissueSolverMode m) {
  switch (m) {
    case engine::TissueSolverMode::exact: return "exact";
    case engine::TissueSolverMode::warped: return "warped";
    case engine::TissueSolverMode::pcg: return "pcg";
  }
  return "?";
}

nlohmann::json toJson(const engine::PhaseStatistics& s) {
  return {{"median", s.median}, {"min", s.min}, {"max", s.max}};
}

void printTable(const engine::ForwardBenchmarkResult& r) {
  const double total = r.total.median;
  std::printf("\nforward step, tissue solver '%s': %d tetrahedra, %d beams, needle in %.1f mm, %d coupling points, "
              "%d markers, %d constraint rows, %d steps\n",
              modeName(r.mode), r.tetrahedra, r.beams,
              r.insertionDepth * 1e3, r.couplingPoints, r.markers, r.constraintRows, r.steps);
  std::printf("  %-8s %9s %9s %9s %7s\n", "phase", "min(ms)", "med(ms)", "max(ms)", "time%");
  auto row = [total](const char* name, const engine::PhaseStatistics& s) {
    std::printf("  %-8s %9.3f %9.3f %9.3f %6.1f%%\n", name, s.min, s.median, s.max, 100.0 * s.median / total);
  };
  row("FM", r.freeMotion);
  row("CD", r.constraintDefinition);
  row("CC", r.compliance);
  row("SC", r.constraintSolve);
  row("CM", r.correctiveMotion);
  std::printf("  %-8s %9.3f %9.3f %9.3f  (%.0f steps/s)\n", "total", r.total.min, r.total.median, r.total.max,
              1000.0 / r.total.median);
  if (r.newtonIterations > 1)
    std::printf("  Newton steps (at most %d iterations, the needle's full tangent, and the tissue's with the exact "
                "solver): iterations per step median %.0f, max %.0f; "
                "the phases above are summed over a step's iterations\n",
                r.newtonIterations, r.iterations.median, r.iterations.max);
}

nlohmann::json toJson(const engine::ForwardBenchmarkResult& r) {
  return {{"phase_ms",
           {{"fm", toJson(r.freeMotion)},
            {"cd", toJson(r.constraintDefinition)},
            {"cc", toJson(r.compliance)},
            {"sc", toJson(r.constraintSolve)},
            {"cm", toJson(r.correctiveMotion)},
            {"total", toJson(r.total)}}},
          {"steps_per_second", 1000.0 / r.total.median},
          {"newton_iterations", r.newtonIterations},
          {"iterations_per_step", toJson(r.iterations)},
          {"tetrahedra", r.tetrahedra},
          {"beams", r.beams},
          {"constraint_rows", r.constraintRows},
          {"coupling_points", r.couplingPoints},
          {"markers", r.markers},
          {"insertion_depth_mm", r.insertionDepth * 1e3},
          {"steps", r.steps}};
}

// bench --scenario / --case: the closed loop on one scenario (or a case's), once per Jacobian space, side by side.
int runScenarioBench(const ParsedArgs& args) {
  int commands = 150;
  const std::string text = args.value("commands").value_or("150");
  try {
    std::size_t used = 0;
    commands = std::stoi(text, &used);
    if (used != text.size()) commands = 0;
  } catch (const std::exception&) {
    commands = 0;
  }
  if (commands < 1) {
    std::cerr << "needlesteer-cli bench: --commands must be a positive integer, got '" << text << "'\n";
    return kExitUsage;
  }
  auto loaded = loadCommandScenario(args);
  if (!loaded) {
    std::cerr << "needlesteer-cli bench: " << loaded.error() << '\n';
    return kExitFailure;
  }
  engine::Scenario* scenario = &loaded->scenario;
  scenario->maxCommands = commands;
  auto constraint = engine::runClosedLoop(*scenario, engine::JacobianSpace::constraint);
  if (!constraint) {
    std::cerr << "needlesteer-cli bench: constraint space: " << constraint.error() << '\n';
    return kExitFailure;
  }
  auto motion = engine::runClosedLoop(*scenario, engine::JacobianSpace::motion);
  if (!motion) {
    std::cerr << "needlesteer-cli bench: motion space: " << motion.error() << '\n';
    return kExitFailure;
  }
  const auto& r = *constraint;
  const double speedup = motion->commandsPerSecond > 0 ? r.commandsPerSecond / motion->commandsPerSecond : 0.0;
  if (args.has("json")) {
    nlohmann::json out = {
        {"scenario", scenario->name},
        {"commands", r.commands},
        {"status", r.status},
        {"commands_per_second", r.commandsPerSecond},
        {"phase_ms", {{"fm", r.fm}, {"cd", r.cd}, {"cc", r.cc}, {"sc", r.sc}, {"total", r.total}}},
        {"motion_space_commands", motion->commands},
        {"motion_space_commands_per_second", motion->commandsPerSecond},
        {"motion_space_phase_ms",
         {{"fm", motion->fm}, {"cd", motion->cd}, {"cc", motion->cc}, {"sc", motion->sc}, {"total", motion->total}}},
        {"constraint_space_speedup", speedup},
        // The warped solver's cache of rest columns at the end of the constraint-space run (bounded by
        // TissueSystem::restCacheBudget).
        {"warped_cache_mb", {{"plant", double(r.plantCacheBytes) / (1 << 20)},
                             {"controller", double(r.controllerCacheBytes) / (1 << 20)},
                             {"budget_each", double(engine::TissueSystem::kDefaultRestCacheBudget) / (1 << 20)}}}};
    if (loaded->fromCase) {
      out["case"] = loaded->fromCase->path;
      out["model"] = {{"tets", loaded->fromCase->tets},
                      {"nodes", loaded->fromCase->nodes},
                      {"markers", loaded->fromCase->markers},
                      {"supports", loaded->fromCase->supports}};
    }
    std::cout << jsonText(out, 2) << '\n';
  } else {
    if (loaded->fromCase) {
      std::printf("closed loop, case %s (%d tetrahedra on %d nodes, %d markers), up to %d commands\n",
                  loaded->fromCase->path.c_str(), loaded->fromCase->tets, loaded->fromCase->nodes,
                  loaded->fromCase->markers, commands);
    } else {
      std::printf("closed loop, scenario %s, up to %d commands\n", scenario->name.c_str(), commands);
    }
    std::printf("  constraint space: %d commands (%s), %.0f commands/s, median ms: FM %.3f CD %.3f CC %.3f SC %.3f "
                "total %.3f\n",
                r.commands, r.status.c_str(), r.commandsPerSecond, r.fm, r.cd, r.cc, r.sc, r.total);
    std::printf("  motion space:     %d commands (%s), %.0f commands/s, median ms: FM %.3f CD %.3f CC %.3f SC %.3f "
                "total %.3f\n",
                motion->commands, motion->status.c_str(), motion->commandsPerSecond, motion->fm, motion->cd, motion->cc,
                motion->sc, motion->total);
    std::printf("  constraint-space speedup: %.2f\n", speedup);
  }
  return kExitOk;
}

}  // namespace

Command benchCommand() {
  Command c;
  c.name = "bench";
  c.summary = "time the forward step on the paper's scene, per phase (FM, CD, CC, SC as the paper's Fig. 14)";
  c.options = {{"mode", true, false, "tissue solver: exact, warped, pcg or both (exact and warped; default)", "MODE"},
               {"steps", true, false, "timed steps after the 80 mm insertion (default 200)", "N"},
               {"scenario", true, false,
                "instead: the closed loop on 'paper' or a scenario file, constraint- against motion-space Jacobian",
                "NAME|FILE"},
               {"case", true, false,
                "instead: the same closed-loop benchmark on a planned case's own model (needlesteer-cli plan)", "CASE"},
               {"commands", true, false, "with --scenario or --case: commands per run (default 150)", "N"},
               {"newton", true, false,
                "also time converged steps (Newton, at most N iterations, full tangents) after the one-step ones, "
                "with their iterations per step and what the convergence costs",
                "N"},
               {"json", false, false, "print one JSON object"}};
  c.run = [](const ParsedArgs& args) {
    if (args.has("scenario") && args.has("case")) {
      std::cerr << "needlesteer-cli bench: --case and --scenario exclude each other\n";
      return kExitUsage;
    }
    if (args.has("scenario") || args.has("case")) {
      if (args.has("mode") || args.has("steps") || args.has("newton")) {
        std::cerr << "needlesteer-cli bench: --scenario and --case do not take --mode, --steps or --newton (use "
                     "--commands, and solver.newton_iterations in the scenario)\n";
        return kExitUsage;
      }
      return runScenarioBench(args);
    }
    if (args.has("commands")) {
      std::cerr << "needlesteer-cli bench: --commands needs --scenario or --case\n";
      return kExitUsage;
    }
    const std::string mode = args.value("mode").value_or("both");
    if (mode != "exact" && mode != "warped" && mode != "pcg" && mode != "both") {
      std::cerr << "needlesteer-cli bench: --mode must be exact, warped, pcg or both, not '" << mode << "'\n";
      return kExitUsage;
    }
    int steps = 200;
    try {
      steps = std::stoi(args.value("steps").value_or("200"));
    } catch (const std::exception&) {
      steps = 0;
    }
    if (steps < 1) {
      std::cerr << "needlesteer-cli bench: --steps must be a positive integer\n";
      return kExitUsage;
    }
    int newton = 1;
    if (auto n = args.value("newton")) {
      const auto parsed = integerIn(*n, 2, 1000000);
      if (!parsed) {
        std::cerr << "needlesteer-cli bench: --newton must be an integer >= 2, got '" << *n << "'\n";
        return kExitUsage;
      }
      newton = *parsed;
    }
    std::vector<engine::TissueSolverMode> modes;
    if (mode == "exact" || mode == "both") modes.push_back(engine::TissueSolverMode::exact);
    if (mode == "warped" || mode == "both") modes.push_back(engine::TissueSolverMode::warped);
    if (mode == "pcg") modes.push_back(engine::TissueSolverMode::pcg);
    nlohmann::json out;
    for (auto m : modes) {
      const char* name = modeName(m);
      int shown = -1;
      auto progress = [&](double f) {
        const int pct = int(f * 100);
        if (pct / 10 != shown / 10) {
          std::fprintf(stderr, "\rbench %s: inserting the needle %3d%%", name, pct);
          shown = pct;
        }
        return true;
      };
      auto r = engine::runForwardBenchmark(m, steps, progress);
      std::fprintf(stderr, "\n");
      if (!r) {
        std::cerr << "needlesteer-cli bench: " << r.error() << '\n';
        return kExitFailure;
      }
      if (args.has("json")) out[name] = toJson(*r);
      else printTable(*r);
      if (newton < 2) continue;
      // The same steps converged, right after in the same process: the cost of convergence as a ratio.
      engine::ForwardBenchmarkNewton converged;
      converged.newton.maxIterations = newton;
      shown = -1;
      auto c = engine::runForwardBenchmark(m, steps, progress, converged);
      std::fprintf(stderr, "\n");
      if (!c) {
        std::cerr << "needlesteer-cli bench: converged steps: " << c.error() << '\n';
        return kExitFailure;
      }
      const double cost = c->total.median / r->total.median;
      if (args.has("json")) {
        out[std::string(name) + "_newton"] = toJson(*c);
        out[std::string(name) + "_newton"]["cost_per_step"] = cost;
      } else {
        printTable(*c);
        std::printf("  convergence costs %.2f times the one-step scheme's median step\n", cost);
      }
    }
    if (args.has("json")) std::cout << jsonText(out, 2) << '\n';
    return kExitOk;
  };
  return c;
}

}  // namespace needlesteer::cli
