// The JSON value readers of scene_file_json.hpp: type and range checks of single values, whose errors
// name the JSON path of the bad value.
#include "scene_file_json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "needlesteer/io/common/file_text.hpp"
#include "needlesteer/io/meshing/tet_mesh_file.hpp"

namespace needlesteer::io::scene_json {

using detail::formatNumber;

[[noreturn]] void fail(const std::string& path, const std::string& message) { throw BadValue{path, message}; }

// What a value is, for "got ..." in messages.
std::string describe(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return j.get<bool>() ? "true" : "false";
    case json::value_t::string: return "string " + j.dump();
    case json::value_t::array: return "an array";
    case json::value_t::object: return "an object";
    case json::value_t::number_float: return formatNumber(j.get<double>());
    default: return j.dump();
  }
}

std::string pointerToken(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

std::string child(const std::string& path, const std::string& key) { return path + "/" + pointerToken(key); }
std::string child(const std::string& path, size_t index) { return path + "/" + std::to_string(index); }

// Levenshtein distance, for "did you mean" on a mistyped key.
size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

double number(const json& j, const std::string& path) {
  if (!j.is_number()) fail(path, "must be a number, got " + describe(j));
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(path, "must be a finite number, got " + formatNumber(v));
  return v;
}

double number(const json& j, const std::string& path, Bound bound) {
  const double v = number(j, path);
  if (bound == Bound::Positive && !(v > 0)) fail(path, "must be > 0, got " + formatNumber(v));
  if (bound == Bound::NonNegative && !(v >= 0)) fail(path, "must be >= 0, got " + formatNumber(v));
  return v;
}

double optionalNumber(const Object& o, const char* key, double fallback, Bound bound) {
  return o.has(key) ? number(o[key], o.path(key), bound) : fallback;
}

int integer(const json& j, const std::string& path, int min) {
  if (!j.is_number_integer()) fail(path, "must be an integer, got " + describe(j));
  if (j.is_number_unsigned() && j.get<unsigned long long>() > static_cast<unsigned long long>(INT32_MAX))
    fail(path, "is too large, got " + j.dump());
  const auto v = j.get<long long>();
  if (v < min) fail(path, "must be >= " + std::to_string(min) + ", got " + std::to_string(v));
  if (v > INT32_MAX) fail(path, "is too large, got " + std::to_string(v));
  return static_cast<int>(v);
}

int indexIn(const json& j, const std::string& path, int count, const std::string& what) {
  const int i = integer(j, path, 0);
  if (i >= count)
    fail(path, what + " " + std::to_string(i) + " is out of range [0, " + std::to_string(count) + ")");
  return i;
}

bool boolean(const json& j, const std::string& path) {
  if (!j.is_boolean()) fail(path, "must be true or false, got " + describe(j));
  return j.get<bool>();
}

const json& array(const json& j, const std::string& path) {
  if (!j.is_array()) fail(path, "must be an array, got " + describe(j));
  return j;
}

Vec3 vec3(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3) fail(path, "must be an array of 3 numbers, got " + describe(j));
  return {number(j[0], child(path, 0)), number(j[1], child(path, 1)), number(j[2], child(path, 2))};
}

Vec3 direction(const json& j, const std::string& path) {
  const Vec3 d = vec3(j, path);
  if (!(d.norm() > 1e-12)) fail(path, "must be a non-zero direction");
  return d.normalized();
}

// [w, x, y, z], normalised; a norm far from 1 is a mistake rather than rounding.
Quat quaternion(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 4) fail(path, "must be a quaternion [w, x, y, z], got " + describe(j));
  Quat q(number(j[0], child(path, 0)), number(j[1], child(path, 1)), number(j[2], child(path, 2)),
         number(j[3], child(path, 3)));
  if (std::abs(q.norm() - 1.0) > 1e-3) fail(path, "must be a unit quaternion, its norm is " + formatNumber(q.norm()));
  return q.normalized();
}

// The rotation that takes the local x axis (the needle's) onto d.
Quat alongDirection(const Vec3& d) { return Quat::FromTwoVectors(Vec3::UnitX(), d).normalized(); }

// "orientation" or "direction" of an object, else `fallback`.
Quat orientationOf(const Object& o, const Quat& fallback) {
  if (o.has("orientation") && o.has("direction"))
    fail(o.path("direction"), "give either \"orientation\" or \"direction\", not both");
  if (o.has("orientation")) return quaternion(o["orientation"], o.path("orientation"));
  if (o.has("direction")) return alongDirection(direction(o["direction"], o.path("direction")));
  return fallback;
}

engine::TetMesh meshFromFile(const Object& o, const std::string& baseDir, std::string* resolved) {
  const json& f = o["file"];
  if (!f.is_string() || f.get<std::string>().empty())
    fail(o.path("file"), "must be a file name, got " + describe(f));
  std::filesystem::path p(f.get<std::string>());
  if (p.is_relative() && !baseDir.empty()) p = std::filesystem::path(baseDir) / p;
  const double scale = optionalNumber(o, "scale", 1.0, Bound::Positive);
  const std::string ext = detail::lowerExtension(p.string());
  if (ext != ".msh" && ext != ".vtu")
    fail(o.path("file"), "unknown mesh file type '" + ext + "' (supported: .msh, .vtu)");
  std::string regionArray;
  if (o.has("region_array")) {
    const json& r = o["region_array"];
    if (ext != ".vtu") fail(o.path("region_array"), "is only used by .vtu files");
    if (!r.is_string() || r.get<std::string>().empty())
      fail(o.path("region_array"), "must be a cell array name, got " + describe(r));
    regionArray = r.get<std::string>();
  }
  auto m = ext == ".msh" ? readGmshTetMesh(p.string(), scale) : readVtuTetMesh(p.string(), scale, regionArray);
  if (!m) fail(o.path("file"), m.error());
  if (resolved) *resolved = p.string();
  return std::move(*m);
}

}  // namespace needlesteer::io::scene_json
