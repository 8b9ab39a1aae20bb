#pragma once
// A small, strict command-line parser for needlesteer-cli: unknown options are errors, not ignored.
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace needlesteer::cli {

struct OptionSpec {
  std::string name;  // without the leading "--"
  bool takesValue = false;
  bool repeatable = false;
  std::string help;
  std::string valueName = "VALUE";
};

class ParsedArgs {
 public:
  bool has(const std::string& name) const { return values_.count(name) > 0; }
  std::optional<std::string> value(const std::string& name) const;
  std::vector<std::string> values(const std::string& name) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  friend class ArgParser;
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positional_;
};

class ArgParser {
 public:
  ArgParser(std::vector<OptionSpec> options, int minPositional, int maxPositional);
  // Fills `out` or returns the message that says what is wrong with the command line.
  std::optional<std::string> parse(const std::vector<std::string>& args, ParsedArgs& out) const;
  std::string optionsHelp() const;

 private:
  const OptionSpec* find(const std::string& name) const;
  std::vector<OptionSpec> options_;
  int minPositional_;
  int maxPositional_;
};

}  // namespace needlesteer::cli
