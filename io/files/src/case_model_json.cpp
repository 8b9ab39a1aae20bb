#include "case_model_json.hpp"

#include <cmath>
#include <limits>

#include "scenario_file_geometry.hpp"
#include "scene_file_json.hpp"

namespace needlesteer::io {

using nlohmann::json;

namespace {

struct Bad {
  std::string where, why;
};

double num(const json& j, const char* key, const std::string& where, double fallback) {
  if (!j.contains(key)) return fallback;
  const json& v = j[key];
  if (!v.is_number() || !std::isfinite(v.get<double>())) throw Bad{where + "/" + key, "must be a finite number"};
  return v.get<double>();
}

}  // namespace

json caseModelJson(const CaseModel& m) {
  return {{"supports", json::parse(scenario_geometry::supportsJson(m.supports).dump())},
          {"needle",
           {{"length_mm", m.needleLengthMm},
            {"outer_diameter_mm", m.needleOuterDiameterMm},
            {"inner_diameter_mm", m.needleInnerDiameterMm},
            {"stand_off_mm", m.standOffMm}}}};
}

engine::Result<CaseModel> parseCaseModelJson(const json& j, const std::string& where) {
  try {
    if (!j.is_object()) throw Bad{where, "must be an object"};
    CaseModel m;
    if (j.contains("supports")) {
      try {  // node indices are checked against the mesh when the model is built
        m.supports = scenario_geometry::readSupports(j["supports"], where + "/supports", std::numeric_limits<int>::max());
      } catch (const scene_json::BadValue& b) {
        throw Bad{b.path, b.message};
      }
    }
    if (j.contains("needle")) {
      const json& n = j["needle"];
      const std::string w = where + "/needle";
      if (!n.is_object()) throw Bad{w, "must be an object"};
      m.needleLengthMm = num(n, "length_mm", w, m.needleLengthMm);
      m.needleOuterDiameterMm = num(n, "outer_diameter_mm", w, m.needleOuterDiameterMm);
      m.needleInnerDiameterMm = num(n, "inner_diameter_mm", w, m.needleInnerDiameterMm);
      m.standOffMm = num(n, "stand_off_mm", w, m.standOffMm);
      if (!(m.needleLengthMm > 0)) throw Bad{w + "/length_mm", "must be > 0"};
      if (!(m.needleOuterDiameterMm > m.needleInnerDiameterMm) || m.needleInnerDiameterMm < 0)
        throw Bad{w, "the outer diameter must be larger than the inner one, which must be >= 0"};
      if (m.standOffMm < 0) throw Bad{w + "/stand_off_mm", "must be >= 0"};
    }
    return m;
  } catch (const Bad& b) {
    return engine::makeError(b.where + ": " + b.why);
  }
}

}  // namespace needlesteer::io
