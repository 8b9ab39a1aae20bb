#include "command.hpp"

namespace needlesteer::cli {

std::vector<Command> allCommands() { return {versionCommand(), demoCommand()}; }

}  // namespace needlesteer::cli
