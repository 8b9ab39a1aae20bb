#pragma once
// Versions of the third-party libraries NeedleSteer was built against, read from the libraries
// themselves at run time where they offer it (shown by `needlesteer-cli --version` and the About box).
#include <string>
#include <vector>

namespace needlesteer::io {

struct LibraryVersion {
  std::string name;
  std::string version;
};

std::vector<LibraryVersion> libraryVersions();

}  // namespace needlesteer::io
