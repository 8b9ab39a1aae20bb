#pragma once
// One needlesteer-cli subcommand: its name, help, options and the function that runs it.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "arg_parser.hpp"
#include "needlesteer/engine/closed_loop.hpp"
#include "needlesteer/engine/result.hpp"

namespace needlesteer::cli {

// Exit codes: 0 success, 1 the command ran and failed (bad input file, diverged simulation...),
// 2 the command line itself is wrong.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

struct Command {
  std::string name;
  std::string summary;
  std::string usage;  // the arguments after the command name
  std::vector<OptionSpec> options;
  int minPositional = 0;
  int maxPositional = 0;
  std::function<int(const ParsedArgs&)> run;
};

// The messages of a subcommand, on stderr as "needlesteer-cli: NAME: message": a wrong command line
// (with a pointer to the command's help; returns kExitUsage) or a failure (returns kExitFailure).
int usageError(const std::string& command, const std::string& message);
int commandFailure(const std::string& command, const std::string& message);

// A JSON document as text, with any byte that is not UTF-8 (a name given on the command line, a file's text)
// replaced by U+FFFD: nlohmann's dump() throws on those, which aborted the program and lost its output.
template <class Json>
std::string jsonText(const Json& j, int indent = 2) {
  return j.dump(indent, ' ', false, Json::error_handler_t::replace);
}
// The whole of `text` as an integer in [lo, hi], or none.
std::optional<int> integerIn(const std::string& text, int lo, int hi);

// The scenario that insert and bench run: --case CASE (a planned case: io::openCase, then io::caseScenario)
// or --scenario NAME|FILE ('paper' or a scenario file; 'paper' when neither is given). The caller refuses
// both at once. For a case, `fromCase` holds its path and its model's counts.
struct CommandScenario {
  engine::Scenario scenario;
  struct CaseModelCounts {
    std::string path;
    int tets = 0, nodes = 0, markers = 0, supports = 0;  // the controller's model
    std::string plantCase;                               // insert --plant-case: the plant's case ...
    int plantTets = 0, plantNodes = 0;                   // ... and the size of its mesh
  };
  std::optional<CaseModelCounts> fromCase;
};
engine::Result<CommandScenario> loadCommandScenario(const ParsedArgs& args);

// Every subcommand, in the order `--help` lists them. Each is defined in its own cmd_*.cpp.
std::vector<Command> allCommands();

Command versionCommand();
Command demoCommand();
Command solveCommand();
Command importCommand();
Command phantomCommand();
Command segmentCommand();
Command meshCommand();
Command planCommand();
Command benchCommand();
Command insertCommand();
Command sweepCommand();
Command replayCommand();
Command calibrateCameraCommand();
Command robotSimCommand();

}  // namespace needlesteer::cli
