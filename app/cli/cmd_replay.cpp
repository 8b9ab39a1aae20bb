// needlesteer-cli replay FILE: what a recorded guidance session holds (docs/recording-format.md), and
// its export to CSV.
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "needlesteer/io/recording/recording_reader.hpp"

namespace needlesteer::cli {

Command replayCommand() {
  Command c;
  c.name = "replay";
  c.summary =
      "summarise a recorded session (duration, frames, commands, final error, status) and export it as CSV";
  c.usage = "FILE";
  c.options = {{"csv", true, false, "write one CSV file per table into this folder (mm, rad, s)", "FOLDER"},
               {"json", false, false, "print one JSON object"}};
  c.minPositional = 1;
  c.maxPositional = 1;
  c.run = [](const ParsedArgs& args) {
    const std::string path = args.positional().front();
    auto reader = io::RecordingReader::open(path);
    if (!reader) return commandFailure("replay", reader.error());
    auto summary = reader->summary();
    if (!summary) return commandFailure("replay", summary.error());
    std::vector<std::string> csvFiles;
    if (auto folder = args.value("csv")) {
      if (folder->empty()) return usageError("replay", "--csv needs a folder");
      auto files = reader->exportCsv(*folder);
      if (!files) return commandFailure("replay", files.error());
      csvFiles = *files;
    }
    const io::RecordingSummary& s = *summary;
    auto mm = [](const std::optional<double>& v) {
      return v ? nlohmann::json(*v * 1e3) : nlohmann::json(nullptr);
    };
    if (args.has("json")) {
      nlohmann::json j;
      j["path"] = path;
      j["schema_version"] = s.schemaVersion;
      j["started_utc"] = s.startedUtc;
      j["duration_s"] = s.duration;
      j["frames"] = s.frames;
      j["commands"] = s.commands;
      j["robot_poses"] = s.poses;
      j["observations"] = s.observations;
      j["controller_states"] = s.controllerStates;
      j["simulation_states"] = s.simulationStates;
      j["events"] = s.events;
      j["final_error_mm"] = mm(s.finalError);
      j["final_depth_mm"] = mm(s.finalDepth);
      j["status"] = s.status;
      j["dropped"] = s.dropped;
      j["csv"] = csvFiles;
      std::cout << jsonText(j, 2) << '\n';
      return kExitOk;
    }
    std::cout << path << " (recording schema " << s.schemaVersion << ", started " << s.startedUtc << ")\n"
              << std::setprecision(6) << "  duration     " << s.duration << " s\n"
              << "  commands     " << s.commands << "\n  frames       " << s.frames << "\n  observations "
              << s.observations << "\n  states       " << s.controllerStates << " controller, "
              << s.simulationStates << " simulation\n  events       " << s.events << '\n';
    if (s.finalError) std::cout << "  final error  " << *s.finalError * 1e3 << " mm\n";
    std::cout << "  status       " << s.status << '\n';
    for (const auto& f : csvFiles) std::cout << "  wrote " << f << '\n';
    return kExitOk;
  };
  return c;
}

}  // namespace needlesteer::cli
