#pragma once
// Reading the values of a JSON document with errors that name the JSON path of the bad value: the
// building blocks of the scene file's parser (scene_file_parser.cpp), defined in scene_file_json.cpp.
#include <cstddef>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>

#include "needlesteer/engine/result.hpp"
#include "needlesteer/engine/tet_mesh.hpp"
#include "needlesteer/engine/types.hpp"

namespace needlesteer::io::scene_json {

using engine::Quat;
using engine::Vec3;
using json = nlohmann::json;

// ---------------------------------------------------------------------------------------------------
// Errors inside the parser are thrown as BadValue and turned into a Result at the API boundary.

struct BadValue {
  std::string path;  // JSON pointer, "" for the document
  std::string message;
};

[[noreturn]] void fail(const std::string& path, const std::string& message);

// What a value is, for "got ..." in messages.
std::string describe(const json& j);

// A key as a JSON pointer token, and the path of an object's member or an array's element.
std::string pointerToken(const std::string& key);
std::string child(const std::string& path, const std::string& key);
std::string child(const std::string& path, size_t index);

// Levenshtein distance, for "did you mean" on a mistyped key.
size_t editDistance(const std::string& a, const std::string& b);

// An object whose keys must all be in `allowed`: a typo is an error, not a silently ignored key.
class Object {
 public:
  Object(const json& j, std::string path, std::initializer_list<const char*> allowed) : j_(j), path_(std::move(path)) {
    if (!j.is_object()) fail(path_, "must be an object, got " + describe(j));
    for (const auto& [key, value] : j.items()) {
      bool known = false;
      for (const char* a : allowed) known = known || key == a;
      if (!known) {
        std::string list, closest;
        size_t best = 3;  // suggest a key at most two edits away
        for (const char* a : allowed) {
          list += std::string(list.empty() ? "" : ", ") + a;
          if (key.size() > 64) continue;  // no key of the format is that long
          if (const size_t d = editDistance(key, a); d < best) {
            best = d;
            closest = a;
          }
        }
        const std::string hint = closest.empty() ? "" : "did you mean \"" + closest + "\"? ";
        fail(child(path_, engine::shownInMessage(key)), "unknown key (" + hint + "allowed here: " + list + ")");
      }
    }
  }
  bool has(const char* key) const { return j_.contains(key); }
  const json& operator[](const char* key) const { return j_.at(key); }
  std::string path(const char* key) const { return child(path_, key); }
  const std::string& path() const { return path_; }

 private:
  const json& j_;
  std::string path_;
};

// The checked values: each fails with the path of `j` when it is not of the kind (or in the range) asked.
double number(const json& j, const std::string& path);

enum class Bound { Positive, NonNegative, Any };

double number(const json& j, const std::string& path, Bound bound);
double optionalNumber(const Object& o, const char* key, double fallback, Bound bound);
int integer(const json& j, const std::string& path, int min);
int indexIn(const json& j, const std::string& path, int count, const std::string& what);
bool boolean(const json& j, const std::string& path);
const json& array(const json& j, const std::string& path);
Vec3 vec3(const json& j, const std::string& path);
Vec3 direction(const json& j, const std::string& path);
// [w, x, y, z], normalised; a norm far from 1 is a mistake rather than rounding.
Quat quaternion(const json& j, const std::string& path);
// The rotation that takes the local x axis (the needle's) onto d.
Quat alongDirection(const Vec3& d);
// "orientation" or "direction" of an object, else `fallback`.
Quat orientationOf(const Object& o, const Quat& fallback);

// The mesh file an object names: "file" (.msh or .vtu; relative to `baseDir` unless "" or absolute), an
// optional "scale" to metres and, for .vtu, "region_array". The path read goes to `*resolved` when given.
// Scene files and scenario files' geometries take their meshes this way.
engine::TetMesh meshFromFile(const Object& o, const std::string& baseDir, std::string* resolved = nullptr);

}  // namespace needlesteer::io::scene_json
