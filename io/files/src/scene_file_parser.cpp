// The scene document (docs/scene-format.md): its JSON text checked (malformed JSON, duplicate keys) and
// read into a SceneFile, section by section, with the JSON path of every bad value.
#include "needlesteer/io/files/scene_file.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string_view>

#include "needlesteer/engine/mesh_queries.hpp"
#include "needlesteer/engine/paper_scene.hpp"
#include "needlesteer/io/common/file_text.hpp"
#include "needlesteer/io/meshing/tet_mesh_file.hpp"
#include "json_duplicate_keys.hpp"
#include "scene_file_json.hpp"

namespace needlesteer::io {

namespace {

using engine::makeError;
using engine::Result;
using engine::Status;
using engine::TetMesh;
using engine::Vec3;
using json = nlohmann::json;
using detail::formatNumber;
// The value readers (scene_file_json.hpp).
using scene_json::array;
using scene_json::BadValue;
using scene_json::boolean;
using scene_json::Bound;
using scene_json::child;
using scene_json::describe;
using scene_json::direction;
using scene_json::fail;
using scene_json::indexIn;
using scene_json::integer;
using scene_json::number;
using scene_json::Object;
using scene_json::optionalNumber;
using scene_json::orientationOf;
using scene_json::pointerToken;
using scene_json::vec3;

// ---------------------------------------------------------------------------------------------------
// The scene document.

std::string lineColumn(const std::string& text, size_t byte) {
  // nlohmann's byte is the 1-based position of the last character read.
  const size_t end = std::min(byte > 0 ? byte - 1 : 0, text.size());
  size_t line = 1, column = 1;
  for (size_t i = 0; i < end; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// nlohmann's what() is "[json.exception.parse_error.101] parse error at line L, column C: why".
std::string parseErrorReason(const std::string& what) {
  const size_t column = what.find("column ");
  if (column != std::string::npos) {
    const size_t colon = what.find(": ", column);
    if (colon != std::string::npos) return what.substr(colon + 2);
  }
  const size_t bracket = what.find("] ");
  return bracket == std::string::npos ? what : what.substr(bracket + 2);
}

class SceneParser {
 public:
  explicit SceneParser(std::string baseDir) : baseDir_(std::move(baseDir)) {}

  SceneFile parse(const json& root) {
    const Object o(root, "",
                   {"format", "version", "description", "steps", "mesh", "materials", "fixed_nodes", "needle",
                    "insertion", "regularisation", "solver", "observations", "loads", "robot", "report"});
    if (o.has("format")) {
      const json& f = o["format"];
      if (!f.is_string() || f.get<std::string>() != "needlesteer-scene")
        fail(o.path("format"), "must be \"needlesteer-scene\", got " + describe(f));
    }
    if (o.has("version") && integer(o["version"], o.path("version"), 0) != 1)
      fail(o.path("version"), "unsupported version " + o["version"].dump() + " (this program reads version 1)");
    if (o.has("description") && !o["description"].is_string())
      fail(o.path("description"), "must be a string, got " + describe(o["description"]));

    SceneFile f;
    auto& d = f.description;
    if (!o.has("mesh")) fail("/mesh", "is required (inline nodes and tets, a file, or a box)");
    d.mesh = mesh(o["mesh"], o.path("mesh"));
    d.materials = o.has("materials") ? materials(o["materials"], o.path("materials"), d.mesh)
                                     : defaultMaterials(d.mesh);
    if (o.has("fixed_nodes")) d.fixedNodes = fixedNodes(o["fixed_nodes"], o.path("fixed_nodes"), d.mesh);
    checkUnusedNodes(d.mesh, d.fixedNodes);
    if (o.has("needle")) needle(o["needle"], o.path("needle"), d);
    if (o.has("insertion")) d.insertion = insertion(o["insertion"], o.path("insertion"));
    if (o.has("regularisation")) regularisation(o["regularisation"], o.path("regularisation"), d);
    if (o.has("solver")) solver(o["solver"], o.path("solver"), d);
    if (o.has("observations")) observations(o["observations"], o.path("observations"), f);
    if (o.has("loads")) loads(o["loads"], o.path("loads"), f);
    if (o.has("robot")) robot(o["robot"], o.path("robot"), f);
    f.steps = o.has("steps") ? integer(o["steps"], o.path("steps"), 0)
                             : (f.robotSchedule.empty() ? 1 : f.robotSchedule.back().step);
    if (f.steps > kMaxSceneSteps)
      fail(o.has("steps") ? o.path("steps") : o.path("robot"),
           "at most " + std::to_string(kMaxSceneSteps) + " steps, got " + std::to_string(f.steps));
    f.report = o.has("report") ? report(o["report"], o.path("report"), f)
                               : std::vector<ReportPoint>{{ReportPoint::Kind::NeedleTip, 0, "needle_tip"}};
    return f;
  }

 private:
  // --- mesh -----------------------------------------------------------------------------------------
  TetMesh mesh(const json& j, const std::string& path) {
    const Object o(j, path, {"nodes", "tets", "regions", "file", "scale", "region_array", "box"});
    const int variants = int(o.has("nodes")) + int(o.has("file")) + int(o.has("box"));
    if (variants != 1) fail(path, "give exactly one of \"nodes\" (with \"tets\"), \"file\" or \"box\"");
    auto only = [&](const char* key, const char* variant) {
      if (o.has(key) && !o.has(variant))
        fail(o.path(key), std::string("is only allowed with \"") + variant + "\"");
    };
    only("tets", "nodes");
    only("regions", "nodes");
    only("scale", "file");
    only("region_array", "file");
    if (o.has("nodes")) return inlineMesh(o);
    if (o.has("box")) return boxMesh(o["box"], o.path("box"));
    return scene_json::meshFromFile(o, baseDir_);
  }

  TetMesh inlineMesh(const Object& o) {
    TetMesh m;
    if (!o.has("tets")) fail(o.path("tets"), "is required with \"nodes\"");
    const json& nodes = array(o["nodes"], o.path("nodes"));
    for (size_t i = 0; i < nodes.size(); ++i) m.nodes.push_back(vec3(nodes[i], child(o.path("nodes"), i)));
    const json& tets = array(o["tets"], o.path("tets"));
    for (size_t e = 0; e < tets.size(); ++e) {
      const std::string p = child(o.path("tets"), e);
      if (!tets[e].is_array() || tets[e].size() != 4) fail(p, "must be an array of 4 node indices, got " + describe(tets[e]));
      std::array<int, 4> t{};
      for (size_t a = 0; a < 4; ++a) t[a] = indexIn(tets[e][a], child(p, a), m.nodeCount(), "node");
      m.tets.push_back(t);
    }
    if (o.has("regions")) {
      const json& regions = array(o["regions"], o.path("regions"));
      if (regions.size() != m.tets.size())
        fail(o.path("regions"), "has " + std::to_string(regions.size()) + " entries for " +
                                    std::to_string(m.tets.size()) + " tetrahedra");
      for (size_t e = 0; e < regions.size(); ++e) m.regions.push_back(integer(regions[e], child(o.path("regions"), e), 0));
    }
    if (Status st = m.validate(); !st) fail(o.path(), st.error());
    return m;
  }

  TetMesh boxMesh(const json& j, const std::string& path) {
    const Object o(j, path, {"size", "cells", "origin"});
    if (!o.has("size")) fail(o.path("size"), "is required");
    const Vec3 size = vec3(o["size"], o.path("size"));
    for (int c = 0; c < 3; ++c)
      if (!(size[c] > 0)) fail(child(o.path("size"), static_cast<size_t>(c)), "must be > 0, got " + formatNumber(size[c]));
    std::array<int, 3> cells{1, 1, 1};
    if (o.has("cells")) {
      const json& c = o["cells"];
      if (!c.is_array() || c.size() != 3) fail(o.path("cells"), "must be an array of 3 integers, got " + describe(c));
      for (size_t k = 0; k < 3; ++k) cells[k] = integer(c[k], child(o.path("cells"), k), 1);
      const double total = double(cells[0]) * cells[1] * cells[2];
      if (total > 1e7) fail(o.path("cells"), "asks for " + formatNumber(6 * total) + " tetrahedra, too many");
    }
    const Vec3 origin = o.has("origin") ? vec3(o["origin"], o.path("origin")) : Vec3::Zero();
    TetMesh m = engine::makeBoxTetMesh(size, cells, origin);
    if (Status st = m.validate(); !st) fail(path, st.error());
    return m;
  }

  static int regionCount(const TetMesh& m) {
    int n = 1;
    for (int e = 0; e < m.tetCount(); ++e) n = std::max(n, m.region(e) + 1);
    return n;
  }

  static std::vector<engine::ElasticMaterial> defaultMaterials(const TetMesh& m) {
    return std::vector<engine::ElasticMaterial>(static_cast<size_t>(regionCount(m)), engine::ElasticMaterial{1300.0, 0.45});
  }

  std::vector<engine::ElasticMaterial> materials(const json& j, const std::string& path, const TetMesh& m) {
    array(j, path);
    std::vector<engine::ElasticMaterial> out;
    for (size_t r = 0; r < j.size(); ++r) {
      const Object o(j[r], child(path, r), {"young_modulus", "poisson_ratio"});
      engine::ElasticMaterial mat{1300.0, 0.45};
      mat.youngModulus = optionalNumber(o, "young_modulus", mat.youngModulus, Bound::Positive);
      mat.poissonRatio = optionalNumber(o, "poisson_ratio", mat.poissonRatio, Bound::Any);
      if (!(mat.poissonRatio > -1.0 && mat.poissonRatio < 0.5))
        fail(o.path("poisson_ratio"), "must lie in (-1, 0.5), got " + formatNumber(mat.poissonRatio));
      out.push_back(mat);
    }
    const int needed = regionCount(m);
    if (static_cast<int>(out.size()) < needed)
      fail(path, "has " + std::to_string(out.size()) + " material(s) but the mesh has " + std::to_string(needed) +
                     " regions (one material per region, in region order)");
    return out;
  }

  std::vector<int> fixedNodes(const json& j, const std::string& path, const TetMesh& m) {
    if (j.is_string()) {
      if (j.get<std::string>() != "box_corners")
        fail(path, "must be a list of node indices or \"box_corners\", got " + describe(j));
      return engine::boxCornerNodes(m);
    }
    if (!j.is_array()) fail(path, "must be a list of node indices or \"box_corners\", got " + describe(j));
    std::vector<int> out;
    for (size_t i = 0; i < j.size(); ++i) out.push_back(indexIn(j[i], child(path, i), m.nodeCount(), "node"));
    return out;
  }

  // A free node without element has no stiffness: the tissue matrix would be singular.
  static void checkUnusedNodes(const TetMesh& m, const std::vector<int>& fixed) {
    std::vector<char> used(static_cast<size_t>(m.nodeCount()), 0);
    for (const auto& t : m.tets)
      for (int n : t) used[static_cast<size_t>(n)] = 1;
    for (int n : fixed) used[static_cast<size_t>(n)] = 1;
    for (int n = 0; n < m.nodeCount(); ++n)
      if (!used[static_cast<size_t>(n)])
        fail("/mesh", "node " + std::to_string(n) + " belongs to no tetrahedron and is not fixed (it would have no stiffness)");
  }

  // --- needle ---------------------------------------------------------------------------------------
  void needle(const json& j, const std::string& path, engine::SceneDescription& d) {
    const Object o(j, path,
                   {"length", "outer_diameter", "inner_diameter", "young_modulus", "poisson_ratio", "beams", "base"});
    auto& n = d.needle;
    n.length = optionalNumber(o, "length", n.length, Bound::Positive);
    n.outerDiameter = optionalNumber(o, "outer_diameter", n.outerDiameter, Bound::Positive);
    n.innerDiameter = optionalNumber(o, "inner_diameter", n.innerDiameter, Bound::NonNegative);
    if (!(n.innerDiameter < n.outerDiameter))
      fail(o.has("inner_diameter") ? o.path("inner_diameter") : o.path("outer_diameter"),
           "inner diameter " + formatNumber(n.innerDiameter) + " m must be smaller than the outer diameter " +
               formatNumber(n.outerDiameter) + " m");
    n.youngModulus = optionalNumber(o, "young_modulus", n.youngModulus, Bound::Positive);
    n.poissonRatio = optionalNumber(o, "poisson_ratio", n.poissonRatio, Bound::Any);
    if (!(n.poissonRatio > -1.0 && n.poissonRatio < 0.5))
      fail(o.path("poisson_ratio"), "must lie in (-1, 0.5), got " + formatNumber(n.poissonRatio));
    if (o.has("beams")) n.beamCount = integer(o["beams"], o.path("beams"), 1);
    if (n.beamCount > 100000) fail(o.path("beams"), "is too large, got " + std::to_string(n.beamCount));
    if (Status st = n.validate(); !st) fail(path, st.error());
    if (o.has("base")) {
      const Object b(o["base"], o.path("base"), {"position", "orientation", "direction"});
      if (b.has("position")) d.needleBase.position = vec3(b["position"], b.path("position"));
      d.needleBase.orientation = orientationOf(b, d.needleBase.orientation);
    }
  }

  static engine::InsertionParameters insertion(const json& j, const std::string& path) {
    const Object o(j, path,
                   {"puncture_force", "surface_friction", "axial_resistance", "axial_law", "shaft_friction", "spacing",
                    "contact_distance"});
    engine::InsertionParameters p;
    p.punctureForce = optionalNumber(o, "puncture_force", p.punctureForce, Bound::Positive);
    p.surfaceFriction = optionalNumber(o, "surface_friction", p.surfaceFriction, Bound::NonNegative);
    p.axialResistance = optionalNumber(o, "axial_resistance", p.axialResistance, Bound::NonNegative);
    if (p.axialResistance > 1.0) fail(o.path("axial_resistance"), "must lie in [0, 1], got " + formatNumber(p.axialResistance));
    p.shaftFriction = optionalNumber(o, "shaft_friction", p.shaftFriction, Bound::NonNegative);
    if (o.has("axial_law")) {
      const json& l = o["axial_law"];
      if (l == "paper") p.axialLaw = engine::InsertionParameters::AxialLaw::paper;
      else if (l == "coulomb") p.axialLaw = engine::InsertionParameters::AxialLaw::coulomb;
      else fail(o.path("axial_law"), "must be \"paper\" or \"coulomb\", got " + describe(l));
    }
    p.spacing = optionalNumber(o, "spacing", p.spacing, Bound::Positive);
    p.contactDistance = optionalNumber(o, "contact_distance", p.contactDistance, Bound::Positive);
    if (Status st = p.validate(); !st) fail(path, st.error());
    return p;
  }

  static void regularisation(const json& j, const std::string& path, engine::SceneDescription& d) {
    const Object o(j, path, {"k_n", "k_v"});
    d.needleRegularisation = optionalNumber(o, "k_n", d.needleRegularisation, Bound::Positive);
    d.tissueRegularisation = optionalNumber(o, "k_v", d.tissueRegularisation, Bound::NonNegative);
  }

  static void solver(const json& j, const std::string& path, engine::SceneDescription& d) {
    const Object o(j, path,
                   {"max_iterations", "tolerance", "warm_start", "direct_linear", "eliminate_bilateral", "regularisation",
                    "block_regularisation", "symmetry_tolerance", "tissue_solver", "newton_iterations",
                    "newton_displacement_tolerance", "newton_force_tolerance", "newton_max_subdivisions", "needle_tangent",
                    "tissue_tangent"});
    engine::NewtonSettings& n = d.newton;
    if (o.has("newton_iterations")) n.maxIterations = integer(o["newton_iterations"], o.path("newton_iterations"), 1);
    n.displacementTolerance =
        optionalNumber(o, "newton_displacement_tolerance", n.displacementTolerance, Bound::Positive);
    n.forceTolerance = optionalNumber(o, "newton_force_tolerance", n.forceTolerance, Bound::Positive);
    if (o.has("newton_max_subdivisions"))
      n.maxSubdivisions = integer(o["newton_max_subdivisions"], o.path("newton_max_subdivisions"), 0);
    if (o.has("needle_tangent")) {
      const json& t = o["needle_tangent"];
      if (t == "material") d.needleTangent = engine::BeamTangent::material;
      else if (t == "full") d.needleTangent = engine::BeamTangent::full;
      else fail(o.path("needle_tangent"), "must be \"material\" or \"full\", got " + describe(t));
    }
    if (o.has("tissue_tangent")) {
      const json& t = o["tissue_tangent"];
      if (t == "material") d.tissueTangent = engine::TissueTangent::material;
      else if (t == "full") d.tissueTangent = engine::TissueTangent::full;
      else fail(o.path("tissue_tangent"), "must be \"material\" or \"full\", got " + describe(t));
    }
    if (o.has("tissue_solver")) {
      const json& m = o["tissue_solver"];
      if (m == "exact") d.tissueSolver = engine::TissueSolverMode::exact;
      else if (m == "warped") d.tissueSolver = engine::TissueSolverMode::warped;
      else if (m == "pcg") d.tissueSolver = engine::TissueSolverMode::pcg;
      else fail(o.path("tissue_solver"), "must be \"exact\", \"warped\" or \"pcg\", got " + describe(m));
    }
    engine::GaussSeidelSettings& s = d.solver;
    if (o.has("max_iterations")) s.maxIterations = integer(o["max_iterations"], o.path("max_iterations"), 1);
    s.tolerance = optionalNumber(o, "tolerance", s.tolerance, Bound::Positive);
    if (o.has("warm_start")) s.warmStart = boolean(o["warm_start"], o.path("warm_start"));
    if (o.has("direct_linear")) s.directLinear = boolean(o["direct_linear"], o.path("direct_linear"));
    if (o.has("eliminate_bilateral"))
      s.eliminateBilateral = boolean(o["eliminate_bilateral"], o.path("eliminate_bilateral"));
    s.regularisation = optionalNumber(o, "regularisation", s.regularisation, Bound::NonNegative);
    s.blockRegularisation = optionalNumber(o, "block_regularisation", s.blockRegularisation, Bound::NonNegative);
    s.symmetryTolerance = optionalNumber(o, "symmetry_tolerance", s.symmetryTolerance, Bound::NonNegative);
  }

  // --- observations, loads, robot, report -----------------------------------------------------------
  static void observations(const json& j, const std::string& path, SceneFile& f) {
    const Object o(j, path, {"markers", "observed", "bind_distance"});
    auto& d = f.description;
    d.observationBindDistance = optionalNumber(o, "bind_distance", d.observationBindDistance, Bound::Positive);
    if (o.has("markers")) {
      const json& m = array(o["markers"], o.path("markers"));
      Eigen::Matrix3Xd rest(3, d.mesh.nodeCount());
      for (int i = 0; i < d.mesh.nodeCount(); ++i) rest.col(i) = d.mesh.nodes[static_cast<size_t>(i)];
      for (size_t i = 0; i < m.size(); ++i) {
        const std::string p = child(o.path("markers"), i);
        const Vec3 x = vec3(m[i], p);
        auto e = engine::locatePoint(d.mesh.tets, rest, x, 1e-9);
        if (!e)
          fail(p, "the point (" + formatNumber(x.x()) + ", " + formatNumber(x.y()) + ", " + formatNumber(x.z()) +
                      ") m lies outside the mesh");
        d.markers.push_back(*e);
      }
    }
    if (o.has("observed")) {
      const json& m = array(o["observed"], o.path("observed"));
      for (size_t i = 0; i < m.size(); ++i) f.observations.push_back(vec3(m[i], child(o.path("observed"), i)));
    }
  }

  static void loads(const json& j, const std::string& path, SceneFile& f) {
    const Object o(j, path, {"tissue", "needle"});
    const auto& d = f.description;
    if (o.has("tissue")) {
      const json& list = array(o["tissue"], o.path("tissue"));
      f.tissueLoads = Eigen::VectorXd::Zero(3 * d.mesh.nodeCount());
      for (size_t i = 0; i < list.size(); ++i) {
        const Object l(list[i], child(o.path("tissue"), i), {"node", "force"});
        if (!l.has("node")) fail(l.path("node"), "is required");
        const int node = indexIn(l["node"], l.path("node"), d.mesh.nodeCount(), "tissue node");
        if (l.has("force")) f.tissueLoads.segment<3>(3 * node) += vec3(l["force"], l.path("force"));
      }
    }
    if (o.has("needle")) {
      const json& list = array(o["needle"], o.path("needle"));
      const int nodes = d.needle.beamCount + 1;
      f.needleLoads = Eigen::VectorXd::Zero(6 * nodes);
      for (size_t i = 0; i < list.size(); ++i) {
        const Object l(list[i], child(o.path("needle"), i), {"node", "force", "moment"});
        if (!l.has("node")) fail(l.path("node"), "is required");
        const int node = needleNode(l["node"], l.path("node"), nodes);
        if (l.has("force")) f.needleLoads.segment<3>(6 * node) += vec3(l["force"], l.path("force"));
        if (l.has("moment")) f.needleLoads.segment<3>(6 * node + 3) += vec3(l["moment"], l.path("moment"));
      }
    }
  }

  static int needleNode(const json& j, const std::string& path, int nodes) {
    if (j.is_string()) {
      if (j.get<std::string>() == "tip") return nodes - 1;
      if (j.get<std::string>() == "base") return 0;
      fail(path, "must be a needle node index, \"base\" or \"tip\", got " + describe(j));
    }
    return indexIn(j, path, nodes, "needle node");
  }

  static void robot(const json& j, const std::string& path, SceneFile& f) {
    const Object o(j, path, {"keyframes", "push"});
    if (o.has("keyframes") && o.has("push")) fail(path, "give either \"keyframes\" or \"push\", not both");
    const engine::Pose& base = f.description.needleBase;
    if (o.has("push")) {
      const Object p(o["push"], o.path("push"), {"direction", "speed_m_per_step"});
      RobotPush push;
      push.direction = p.has("direction") ? direction(p["direction"], p.path("direction"))
                                          : (base.orientation * Vec3::UnitX()).normalized();
      if (!p.has("speed_m_per_step")) fail(p.path("speed_m_per_step"), "is required");
      push.speedPerStep = number(p["speed_m_per_step"], p.path("speed_m_per_step"), Bound::Any);
      f.push = push;
    }
    if (o.has("keyframes")) {
      const json& list = array(o["keyframes"], o.path("keyframes"));
      if (list.empty()) fail(o.path("keyframes"), "must hold at least one keyframe");
      for (size_t i = 0; i < list.size(); ++i) {
        const Object k(list[i], child(o.path("keyframes"), i), {"step", "position", "orientation", "direction"});
        if (!k.has("step")) fail(k.path("step"), "is required");
        if (!k.has("position")) fail(k.path("position"), "is required");
        ScheduledPose s;
        s.step = integer(k["step"], k.path("step"), 1);
        if (!f.robotSchedule.empty() && s.step <= f.robotSchedule.back().step)
          fail(k.path("step"), "must be greater than the previous keyframe's step " +
                                   std::to_string(f.robotSchedule.back().step) + ", got " + std::to_string(s.step));
        s.pose.position = vec3(k["position"], k.path("position"));
        s.pose.orientation = orientationOf(k, base.orientation);
        f.robotSchedule.push_back(s);
      }
    }
  }

  static std::vector<ReportPoint> report(const json& j, const std::string& path, const SceneFile& f) {
    array(j, path);
    std::vector<ReportPoint> out;
    const int needleNodes = f.description.needle.beamCount + 1;
    for (size_t i = 0; i < j.size(); ++i) {
      const std::string p = child(path, i);
      if (!j[i].is_string()) fail(p, "must be a point name such as \"needle_tip\", got " + describe(j[i]));
      const std::string name = j[i].get<std::string>();
      ReportPoint r{ReportPoint::Kind::NeedleTip, needleNodes - 1, name};
      if (name != "needle_tip") {
        const size_t colon = name.find(':');
        const std::string kind = name.substr(0, colon);
        int count = 0;
        if (kind == "needle_node") {
          r.kind = ReportPoint::Kind::NeedleNode;
          count = needleNodes;
        } else if (kind == "tissue_node") {
          r.kind = ReportPoint::Kind::TissueNode;
          count = f.description.mesh.nodeCount();
        } else if (kind == "marker") {
          r.kind = ReportPoint::Kind::Marker;
          count = static_cast<int>(f.description.markers.size());
        } else {
          fail(p, "unknown point \"" + name + "\" (use needle_tip, needle_node:K, tissue_node:K or marker:K)");
        }
        const std::string number = colon == std::string::npos ? "" : name.substr(colon + 1);
        if (number.empty() || number.size() > 9 || !std::all_of(number.begin(), number.end(), [](char c) { return c >= '0' && c <= '9'; }))
          fail(p, "\"" + name + "\" needs an index: " + kind + ":K");
        r.index = std::stoi(number);
        if (r.index >= count)
          fail(p, "\"" + name + "\": index " + std::to_string(r.index) + " is out of range [0, " +
                      std::to_string(count) + ")");
      }
      out.push_back(r);
    }
    return out;
  }

  std::string baseDir_;
};

}  // namespace

Result<SceneFile> parseSceneJson(const std::string& text, const std::string& baseDir, const std::string& sourceName) {
  json root;
  DuplicateKeyCheck duplicates;
  try {
    root = json::parse(text, std::ref(duplicates), true, false);
  } catch (const json::parse_error& e) {
    return makeError(sourceName + ": " + lineColumn(text, e.byte) + ": malformed JSON: " + parseErrorReason(e.what()));
  } catch (const json::out_of_range& e) {
    // 406: a number literal beyond the range of a double (1e999), which would read as infinity.
    const std::string_view what = e.what();
    std::string_view literal = what;
    if (const size_t open = what.find('\''); open != std::string_view::npos) {
      literal = what.substr(open + 1);
      literal = literal.substr(0, literal.find('\''));
    }
    return makeError(sourceName + ": " + duplicates.currentPath() + ": must be a finite number, got " + std::string(literal) +
                     " (beyond the range of a double)");
  } catch (const std::exception& e) {
    return makeError(sourceName + ": malformed JSON: " + e.what());
  }
  if (duplicates.duplicate) return makeError(sourceName + ": " + *duplicates.duplicate + ": key given more than once");
  try {
    SceneFile f = SceneParser(baseDir).parse(root);
    f.sourceName = sourceName;
    return f;
  } catch (const BadValue& e) {
    return makeError(sourceName + ": " + (e.path.empty() ? std::string() : e.path + ": ") + e.message);
  } catch (const std::exception& e) {
    return makeError(sourceName + ": " + e.what());
  }
}

}  // namespace needlesteer::io
