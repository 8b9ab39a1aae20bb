#include "needlesteer/io/files/scenario_file.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "json_duplicate_keys.hpp"
#include "scenario_file_geometry.hpp"
#include "scene_file_json.hpp"

namespace needlesteer::io {

namespace {

using engine::makeError;
using nlohmann::json;

// A JSON value as the text applyOverride reads: numbers, "a,b,c" for a number array, "x,y,z;x,y,z"
// for an array of arrays, strings as they are, booleans as true/false.
engine::Result<std::string> toText(const json& v, const std::string& key) {
  std::ostringstream s;
  s.precision(17);
  if (v.is_number()) {
    s << v.get<double>();
    return s.str();
  }
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return std::string(v.get<bool>() ? "true" : "false");
  if (v.is_array()) {
    std::string out;
    for (size_t i = 0; i < v.size(); ++i) {
      if (v[i].is_array()) {
        auto inner = toText(v[i], key);
        if (!inner) return inner;
        out += (i ? ";" : "") + *inner;
      } else if (v[i].is_number()) {
        s.str("");
        s << v[i].get<double>();
        out += (i ? "," : "") + s.str();
      } else {
        return makeError(key + ": array items must be numbers or arrays of numbers");
      }
    }
    return out;
  }
  return makeError(key + ": unexpected value " + v.dump());
}

// The JSON type each key needs (a string "1300" for tissue.E is a mistake in a file, not a number).
enum class Kind { number, string, boolean, array };

Kind kindOf(const std::string& fullKey) {
  std::string key = fullKey;
  for (const char* side : {"plant.", "controller."}) {
    if (key.rfind(side, 0) == 0) key = key.substr(std::string(side).size());
  }
  if (key == "name" || key == "solver.tissue" || key == "contact.normal" || key == "axial_law" || key == "loop.mode" || key == "jacobian_markers" ||
      key == "solver.needle_tangent" || key == "solver.tissue_tangent")
    return Kind::string;
  if (key == "markers.hold") return Kind::boolean;
  if (key == "tissue.cells" || key == "trajectory.points" || key == "trajectory.paper") return Kind::array;
  return Kind::number;
}

engine::Status checkKind(const json& v, const std::string& key, const std::string& name) {
  static const char* names[] = {"a number", "a string", "true or false", "an array"};
  const Kind k = kindOf(key);
  const bool ok = (k == Kind::number && v.is_number()) || (k == Kind::string && v.is_string()) ||
                  (k == Kind::boolean && v.is_boolean()) || (k == Kind::array && v.is_array());
  if (ok) return {};
  return makeError(name + ": " + key + ": expected " + names[static_cast<int>(k)] + ", got " + v.dump());
}

// "model" holds the keys of one simulation only (applied to both); scenario keys there are mistakes.
engine::Status checkModelKeys(const json& obj, const std::string& prefix, const std::string& name) {
  static const char* keys[] = {"tissue.E", "tissue.nu", "tissue.cells", "solver.tissue", "solver.step_length", "solver.max_step_move",
                               "solver.fast_step_limit", "solver.newton_iterations", "solver.newton_tolerance",
                               "solver.needle_tangent", "solver.tissue_tangent", "contact.normal", "axial_law", "mu_n", "d_n",
                               "needle.E", "markers.noise", "markers.latency", "markers.seed", "markers.hold"};
  for (const auto& [k, v] : obj.items()) {
    const std::string key = prefix.empty() ? k : prefix + "." + k;
    if (v.is_object()) {
      if (engine::Status st = checkModelKeys(v, key, name); !st) return st;
      continue;
    }
    if (std::find(std::begin(keys), std::end(keys), key) == std::end(keys)) {
      std::string list;
      for (const char* m : keys) list += (list.empty() ? "" : ", ") + std::string(m);
      return makeError(name + ": model." + key + ": not a model key (model keys: " + list + ")");
    }
  }
  return {};
}

engine::Status apply(const json& obj, const std::string& prefix, engine::Scenario& s, const std::string& name) {
  for (const auto& [k, v] : obj.items()) {
    const std::string key = prefix.empty() ? k : prefix + "." + k;
    // Objects nest, except obstacle (an object of its own) and trajectory.points (an array).
    if (v.is_object() && key != "obstacle") {
      if (engine::Status st = apply(v, key, s, name); !st) return st;
      continue;
    }
    std::string text;
    if (key == "obstacle" && v.is_object()) {
      if (!v.contains("center") || !v.contains("radius") || v.size() != 2)
        return makeError(name + ": obstacle: expected {\"center\": [x, y, z], \"radius\": r}");
      auto c = toText(v["center"], key);
      auto r = toText(v["radius"], key);
      if (!c || !r) return makeError(name + ": obstacle: bad center or radius");
      text = *c + "," + *r;
    } else if (key == "obstacle" && v.is_null()) {
      text = "none";
    } else {
      if (engine::Status st = checkKind(v, key, name); !st) return st;
      auto t = toText(v, key);
      if (!t) return makeError(name + ": " + t.error());
      text = *t;
    }
    if (engine::Status st = engine::applyOverride(s, key, text); !st) return makeError(name + ": " + st.error());
  }
  return {};
}

const char* solverName(engine::TissueSolverMode mode) {
  switch (mode) {
    case engine::TissueSolverMode::exact: return "exact";
    case engine::TissueSolverMode::warped: return "warped";
    case engine::TissueSolverMode::pcg: return "pcg";  // not a file value: parsing it back names the key
  }
  return "warped";
}

nlohmann::ordered_json vec3(const engine::Vec3& v) { return {v.x(), v.y(), v.z()}; }

// The model keys of one simulation, nested as the file nests them (its geometry apart).
nlohmann::ordered_json modelJson(const engine::ModelParameters& m) {
  nlohmann::ordered_json j;
  j["tissue"]["E"] = m.tissueE;
  j["tissue"]["nu"] = m.tissueNu;
  j["tissue"]["cells"] = {m.cells[0], m.cells[1], m.cells[2]};
  j["solver"]["tissue"] = solverName(m.solver);
  j["solver"]["step_length"] = m.stepLength;
  j["solver"]["max_step_move"] = m.maxStepMove;
  j["solver"]["fast_step_limit"] = m.fastStepLimit;
  j["solver"]["newton_iterations"] = m.newtonIterations;
  j["solver"]["newton_tolerance"] = m.newtonTolerance;
  j["solver"]["needle_tangent"] = m.needleTangent == engine::BeamTangent::full ? "full" : "material";
  j["solver"]["tissue_tangent"] = m.tissueTangent == engine::TissueTangent::full ? "full" : "material";
  j["contact"]["normal"] = m.smoothContactNormal ? "smooth" : "facet";
  j["axial_law"] = m.axialLaw == engine::InsertionParameters::AxialLaw::coulomb ? "coulomb" : "paper";
  j["mu_n"] = m.muN;
  j["d_n"] = m.dN;
  j["needle"]["E"] = m.needleE;
  j["markers"]["noise"] = m.markerNoise;
  j["markers"]["latency"] = m.markerLatency;
  j["markers"]["seed"] = m.markerSeed;
  j["markers"]["hold"] = m.holdMarkers;
  return j;
}

// The whole scenario; a geometry's long arrays are placeholders of `large` when it is given.
nlohmann::ordered_json scenarioJson(const engine::Scenario& s, scenario_geometry::LargeArrays* large) {
  // nlohmann writes a double in its shortest round-trip form and parses it back exactly.
  nlohmann::ordered_json j;
  j["name"] = s.name;
  // One geometry shared by both simulations is written once, as the file gives it (and reads back shared).
  const bool shared = s.plant.geometry && s.plant.geometry == s.controller.geometry;
  if (shared) j["model"]["geometry"] = scenario_geometry::toJson(*s.plant.geometry, large);
  j["plant"] = modelJson(s.plant);
  if (s.plant.geometry && !shared) j["plant"]["geometry"] = scenario_geometry::toJson(*s.plant.geometry, large);
  j["controller"] = modelJson(s.controller);
  j["controller"]["eta"] = s.eta;
  j["controller"]["max_speed"] = s.maxSpeed;
  j["controller"]["jacobian_markers"] = engine::toString(s.jacobianMarkers);
  if (s.controller.geometry && !shared)
    j["controller"]["geometry"] = scenario_geometry::toJson(*s.controller.geometry, large);
  nlohmann::ordered_json points = nlohmann::ordered_json::array();
  for (const engine::Vec3& p : s.trajectory) points.push_back(vec3(p));
  j["trajectory"]["points"] = points;
  if (s.hasObstacle) {
    j["obstacle"]["center"] = vec3(s.obstacle.center);
    j["obstacle"]["radius"] = s.obstacle.radius;
  } else {
    j["obstacle"] = nullptr;
  }
  j["max_commands"] = s.maxCommands;
  j["loop"]["mode"] = engine::toString(s.loop);
  j["loop"]["robot_ticks"] = s.robotTicks;
  j["loop"]["max_lead"] = s.maxLead;
  return j;
}

std::string dump(const nlohmann::ordered_json& j) {
  // A name that is not valid UTF-8 gets U+FFFD for its bad bytes rather than an exception.
  return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

}  // namespace

std::string toScenarioJson(const engine::Scenario& s) {
  scenario_geometry::LargeArrays large;
  const std::string text = dump(scenarioJson(s, &large));
  if (large.empty()) return text;
  if (auto spliced = large.splice(text)) return *spliced;
  return dump(scenarioJson(s, nullptr));  // a name or source holding a placeholder's text: every array in full
}

namespace {

// Deeper than any scenario (a mesh's node is 6 levels down): refused before the dotted keys are
// flattened, whose recursion and key strings would grow with the depth.
constexpr int kMaxDepth = 64;

// Whether the text nests arrays and objects deeper than kMaxDepth (strings skipped).
bool nestsTooDeep(const std::string& text) {
  int depth = 0;
  bool inString = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (inString) {
      if (c == '\\') ++i;
      else if (c == '"') inString = false;
    } else if (c == '"') {
      inString = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxDepth) return true;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return false;
}

engine::Result<json> parseJson(const std::string& text, const std::string& name) {
  if (nestsTooDeep(text))
    return makeError(name + ": arrays and objects nest more than " + std::to_string(kMaxDepth) + " levels deep");
  try {
    DuplicateKeyCheck duplicates;
    json j = json::parse(text, std::ref(duplicates), true, false);
    if (duplicates.duplicate) return makeError(name + ": " + *duplicates.duplicate + ": key given more than once");
    return j;
  } catch (const json::parse_error& e) {
    return makeError(name + ": malformed JSON: " + e.what());
  } catch (const json::exception& e) {
    // 406: a number beyond the range of a double (1e999).
    return makeError(name + ": malformed JSON: " + e.what());
  }
}

using Geometry = std::shared_ptr<const engine::ModelGeometry>;

// The "geometry" object of "model", "plant" or "controller", taken out of `j`: nullopt when there is
// none, a null pointer for "geometry": null (the paper's box).
engine::Result<std::optional<Geometry>> takeGeometry(json& j, const char* side, const std::string& name,
                                                     const std::string& baseDir) {
  if (!j.contains(side) || !j[side].is_object() || !j[side].contains("geometry")) return std::optional<Geometry>{};
  const json g = std::move(j[side]["geometry"]);
  j[side].erase("geometry");
  if (g.is_null()) return std::optional<Geometry>{Geometry{}};
  const std::string path = std::string("/") + side + "/geometry";
  try {
    return std::optional<Geometry>{scenario_geometry::read(g, path, baseDir, name)};
  } catch (const scene_json::BadValue& e) {
    return makeError(name + ": " + (e.path.empty() ? std::string() : e.path + ": ") + e.message);
  } catch (const std::exception& e) {
    return makeError(name + ": " + path + ": " + e.what());
  }
}

// The scenario of a parsed file (see parseScenarioJson).
engine::Result<engine::Scenario> scenarioFromJson(json j, const std::string& name, const std::string& baseDir) {
  if (!j.is_object()) return makeError(name + ": a scenario is a JSON object");
  if (j.contains("geometry"))
    return makeError(name + ": geometry: belongs in \"model\" (both simulations), \"plant\" or \"controller\"");
  // The geometries first (each a whole object, not dotted keys); the rest as before.
  std::optional<Geometry> geometry[3];
  const char* sides[3] = {"model", "plant", "controller"};
  for (int i = 0; i < 3; ++i) {
    auto g = takeGeometry(j, sides[i], name, baseDir);
    if (!g) return makeError(g.error());
    geometry[i] = std::move(*g);
  }
  engine::Scenario s = engine::paperScenario();
  if (j.contains("model")) {
    if (!j["model"].is_object()) return makeError(name + ": model must be an object");
    if (engine::Status st = checkModelKeys(j["model"], "", name); !st) return makeError(st.error());
    if (engine::Status st = apply(j["model"], "", s, name); !st) return makeError(st.error());
    j.erase("model");
  }
  if (engine::Status st = apply(j, "", s, name); !st) return makeError(st.error());
  // "model" first, then each side's own.
  if (geometry[0]) s.plant.geometry = s.controller.geometry = *geometry[0];
  if (geometry[1]) s.plant.geometry = *geometry[1];
  if (geometry[2]) s.controller.geometry = *geometry[2];
  if (engine::Status st = engine::validate(s); !st) return makeError(name + ": " + st.error());
  return s;
}

}  // namespace

engine::Result<engine::Scenario> parseScenarioJson(const std::string& text, const std::string& name,
                                                   const std::string& baseDir) {
  auto j = parseJson(text, name);
  if (!j) return makeError(j.error());
  return scenarioFromJson(std::move(*j), name, baseDir);
}

engine::Result<engine::Scenario> parseRecordedScenarioJson(const std::string& text, const std::string& name) {
  auto parsed = parseJson(text, name);
  if (!parsed) return makeError(parsed.error());
  json& j = *parsed;
  if (j.is_object()) {
    for (const char* side : {"plant", "controller"}) {
      if (!j.contains(side) || !j[side].is_object()) continue;
      json& m = j[side];
      if (!m.contains("solver") || !m["solver"].is_object()) m["solver"] = json::object();
      if (!m["solver"].contains("step_length")) m["solver"]["step_length"] = 1.0;
      if (!m["solver"].contains("max_step_move")) m["solver"]["max_step_move"] = 0.0;  // before 2026-12-13: no cut
    }
    // Before loop.max_lead (2026-12-13) the simulation could lead the robot by three commands.
    if (j.contains("loop") && j["loop"].is_object() && !j["loop"].contains("max_lead")) j["loop"]["max_lead"] = 3;
    if (j.contains("controller") && j["controller"].is_object() && !j["controller"].contains("jacobian_markers"))
      j["controller"]["jacobian_markers"] = "held";
    // No "geometry" (every recording before it existed): the paper's box, which was all there was.
  }
  return scenarioFromJson(std::move(j), name, "");
}

engine::Result<engine::Scenario> readScenarioFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return makeError(path + ": cannot open the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseScenarioJson(ss.str(), path, std::filesystem::path(path).parent_path().string());
}

engine::Result<engine::Scenario> loadScenario(const std::string& nameOrPath) {
  if (nameOrPath == "paper") return engine::paperScenario();
  return readScenarioFile(nameOrPath);
}

}  // namespace needlesteer::io
