#include <iostream>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "needlesteer/engine/version.hpp"
#include "needlesteer/io/common/library_versions.hpp"

namespace needlesteer::cli {

Command versionCommand() {
  Command c;
  c.name = "version";
  c.summary = "print the version of NeedleSteer and of the libraries it was built with";
  c.options = {{"json", false, false, "print one JSON object"}};
  c.run = [](const ParsedArgs& args) {
    const auto libs = io::libraryVersions();
    if (args.has("json")) {
      nlohmann::json j;
      j["needlesteer"] = std::string(engine::version());
      for (const auto& lib : libs) j["libraries"][lib.name] = lib.version;
      std::cout << jsonText(j, 2) << '\n';
    } else {
      std::cout << "needlesteer-cli " << engine::version() << '\n';
      for (const auto& lib : libs) std::cout << "  " << lib.name << ' ' << lib.version << '\n';
    }
    return kExitOk;
  };
  return c;
}

}  // namespace needlesteer::cli
