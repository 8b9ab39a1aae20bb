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

std::vector<Command> allCommands() {
  return {versionCommand(), demoCommand(),    solveCommand(), importCommand(),
          phantomCommand(), segmentCommand(), meshCommand(),    planCommand(),
          benchCommand(),   insertCommand(),  sweepCommand(),
          replayCommand(),  calibrateCameraCommand(), robotSimCommand()};
}

}  // namespace needlesteer::cli
