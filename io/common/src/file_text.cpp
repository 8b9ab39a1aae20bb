#include "needlesteer/io/common/file_text.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace needlesteer::io::detail {

using engine::makeError;
using engine::Result;

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

Result<std::string> readText(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return makeError(path + ": no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return makeError(path + ": cannot be opened");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) return makeError(path + ": read error");
  return s.str();
}

std::string formatNumber(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

}  // namespace needlesteer::io::detail
