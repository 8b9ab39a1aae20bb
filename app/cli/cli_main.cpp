// needlesteer-cli: every step of the workflow, headless (scriptable, testable, benchmarkable).
#include <iostream>
#include <string>
#include <vector>

#include "command.hpp"
#include "needlesteer/engine/version.hpp"

namespace nc = needlesteer::cli;

namespace {

void printHelp(const std::vector<nc::Command>& commands) {
  std::cout << "Usage: needlesteer-cli COMMAND [OPTIONS]\n"
               "       needlesteer-cli --version | --help | help COMMAND\n\n"
               "Headless NeedleSteer: inverse-FE guided robotic needle insertion.\n\nCommands:\n";
  for (const auto& c : commands) {
    std::cout << "  " << c.name;
    for (size_t pad = c.name.size(); pad < 18; ++pad) std::cout << ' ';
    std::cout << c.summary << '\n';
  }
  std::cout << "\nExit status: 0 success, 1 failure, 2 bad command line.\n";
}

void printCommandHelp(const nc::Command& c, const nc::ArgParser& parser) {
  std::cout << "Usage: needlesteer-cli " << c.name << (c.usage.empty() ? "" : " " + c.usage) << " [OPTIONS]\n\n"
            << c.summary << "\n\nOptions:\n"
            << parser.optionsHelp() << "  --help                     show this help\n";
}

int usageError(const std::string& message, const std::string& hint) {
  std::cerr << "needlesteer-cli: " << message << "\nTry 'needlesteer-cli " << hint << "'.\n";
  return nc::kExitUsage;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<nc::Command> commands = nc::allCommands();
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    printHelp(commands);
    return nc::kExitUsage;
  }
  const std::string first = args.front();
  if (first == "--help" || first == "-h") {
    printHelp(commands);
    return nc::kExitOk;
  }
  if (first == "--version") {
    std::cout << "needlesteer-cli " << needlesteer::engine::version() << '\n';
    return nc::kExitOk;
  }
  const bool helpFor = first == "help";
  if (helpFor && args.size() == 1) {
    printHelp(commands);
    return nc::kExitOk;
  }
  const std::string name = helpFor ? args[1] : first;
  if (name.rfind("-", 0) == 0) return usageError("unknown option '" + name + "'", "--help");
  for (const auto& c : commands) {
    if (c.name != name) continue;
    nc::ArgParser parser(c.options, c.minPositional, c.maxPositional);
    std::vector<std::string> rest(args.begin() + 1, args.end());
    if (helpFor || (!rest.empty() && rest.front() == "--help")) {
      printCommandHelp(c, parser);
      return nc::kExitOk;
    }
    nc::ParsedArgs parsed;
    if (auto error = parser.parse(rest, parsed)) return usageError(c.name + ": " + *error, "help " + c.name);
    // Any exception that escaped a command is a failure with a message (exit 1), never an abort.
    try {
      return c.run(parsed);
    } catch (const std::exception& e) {
      std::cerr << "needlesteer-cli: " << c.name << ": internal error: " << e.what() << '\n';
    } catch (...) {
      std::cerr << "needlesteer-cli: " << c.name << ": internal error (unknown exception)\n";
    }
    return nc::kExitFailure;
  }
  return usageError("unknown command '" + name + "'", "--help");
}
