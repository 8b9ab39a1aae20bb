#include "command.hpp"

namespace needlesteer::cli {

std::vector<Command> allCommands() {
  return {versionCommand(), demoCommand(),    solveCommand(), importCommand(),
          phantomCommand(), segmentCommand(), meshCommand(),
          benchCommand(),   insertCommand(),  sweepCommand()};
}

}  // namespace needlesteer::cli
