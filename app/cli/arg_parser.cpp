#include "arg_parser.hpp"

#include <sstream>

namespace needlesteer::cli {

std::optional<std::string> ParsedArgs::value(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end() || it->second.empty()) return std::nullopt;
  return it->second.back();
}

std::vector<std::string> ParsedArgs::values(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

ArgParser::ArgParser(std::vector<OptionSpec> options, int minPositional, int maxPositional)
    : options_(std::move(options)), minPositional_(minPositional), maxPositional_(maxPositional) {}

const OptionSpec* ArgParser::find(const std::string& name) const {
  for (const auto& o : options_)
    if (o.name == name) return &o;
  return nullptr;
}

std::optional<std::string> ArgParser::parse(const std::vector<std::string>& args, ParsedArgs& out) const {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.size() > 2 && a.rfind("--", 0) == 0) {
      std::string name = a.substr(2);
      std::optional<std::string> inlineValue;
      if (auto eq = name.find('='); eq != std::string::npos) {
        inlineValue = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      const OptionSpec* spec = find(name);
      if (!spec) return "unknown option '--" + name + "'";
      if (!spec->repeatable && out.has(name)) return "option '--" + name + "' given more than once";
      if (spec->takesValue) {
        if (!inlineValue) {
          if (i + 1 >= args.size()) return "option '--" + name + "' needs a value (" + spec->valueName + ")";
          inlineValue = args[++i];
        }
        out.values_[name].push_back(*inlineValue);
      } else {
        if (inlineValue) return "option '--" + name + "' takes no value";
        out.values_[name];
      }
    } else if (a.size() > 1 && a[0] == '-' && a != "-") {
      return "unknown option '" + a + "'";
    } else {
      out.positional_.push_back(a);
    }
  }
  const int n = static_cast<int>(out.positional_.size());
  if (n < minPositional_) return "missing argument";
  if (n > maxPositional_) return "unexpected argument '" + out.positional_[maxPositional_] + "'";
  return std::nullopt;
}

std::string ArgParser::optionsHelp() const {
  std::ostringstream os;
  for (const auto& o : options_) {
    std::string left = "--" + o.name + (o.takesValue ? " " + o.valueName : "");
    os << "  " << left;
    for (size_t pad = left.size(); pad < 26; ++pad) os << ' ';
    os << ' ' << o.help << (o.repeatable ? " (repeatable)" : "") << '\n';
  }
  return os.str();
}

}  // namespace needlesteer::cli
