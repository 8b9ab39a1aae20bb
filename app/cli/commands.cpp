#include "command.hpp"

namespace needlesteer::cli {

std::vector<Command> allCommands() {
  return {versionCommand(), demoCommand(),    solveCommand(), importCommand(),
          phantomCommand(), segmentCommand(), benchCommand(), insertCommand()};
}

}  // namespace needlesteer::cli
