#include "command.hpp"

#include <iostream>

namespace needlesteer::cli {

int usageError(const std::string& command, const std::string& message) {
  std::cerr << "needlesteer-cli: " << command << ": " << message << "\nTry 'needlesteer-cli help " << command << "'.\n";
  return kExitUsage;
}

int commandFailure(const std::string& command, const std::string& message) {
  std::cerr << "needlesteer-cli: " << command << ": " << message << '\n';
  return kExitFailure;
}

std::optional<int> integerIn(const std::string& text, int lo, int hi) {
  std::size_t used = 0;
  int n = 0;
  try {
    n = std::stoi(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used == 0 || used != text.size() || n < lo || n > hi) return std::nullopt;
  return n;
}

std::vector<Command> allCommands() {
  return {versionCommand(), demoCommand(),    solveCommand(), importCommand(),
          phantomCommand(), segmentCommand(), meshCommand(),    planCommand(),
          benchCommand(),   insertCommand(),  sweepCommand(),
          replayCommand(),  calibrateCameraCommand(), robotSimCommand()};
}

}  // namespace needlesteer::cli
