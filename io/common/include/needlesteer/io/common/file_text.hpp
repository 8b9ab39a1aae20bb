#pragma once
// Small helpers that the scene file and the mesh file readers share (io internal).
#include <string>

#include "needlesteer/engine/result.hpp"

namespace needlesteer::io::detail {

// The extension of a path in lower case, with its dot (".msh"), "" when it has none.
std::string lowerExtension(const std::string& path);
// The whole content of a regular file, or why it cannot be read (naming the file).
engine::Result<std::string> readText(const std::string& path);
// A number for a message: 10 significant digits, "nan", "inf", "-inf".
std::string formatNumber(double v);

}  // namespace needlesteer::io::detail
