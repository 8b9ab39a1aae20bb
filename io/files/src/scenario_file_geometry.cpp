// The "geometry" object of a scenario file (scenario_file_geometry.hpp): its reader, whose errors name the
// JSON path of the bad value, and its inline writer.
#include "scenario_file_geometry.hpp"

#include <algorithm>
#include <utility>

#include "needlesteer/io/common/file_text.hpp"
#include "needlesteer/io/meshing/tet_mesh_file.hpp"
#include "scene_file_json.hpp"

namespace needlesteer::io::scenario_geometry {

namespace {

using engine::ModelGeometry;
using engine::SupportSelector;
using engine::TetMesh;
using engine::Vec3;
using json = nlohmann::json;
using ojson = nlohmann::ordered_json;
using detail::formatNumber;
using scene_json::array;
using scene_json::boolean;
using scene_json::Bound;
using scene_json::child;
using scene_json::describe;
using scene_json::direction;
using scene_json::fail;
using scene_json::indexIn;
using scene_json::integer;
using scene_json::meshFromFile;
using scene_json::Object;
using scene_json::optionalNumber;
using scene_json::vec3;

// --- reading -----------------------------------------------------------------------------------------

void checkSize(std::size_t nodes, std::size_t tets, const std::string& path, const std::string& what) {
  if (tets > kMaxTets)
    fail(path, what + "has " + std::to_string(tets) + " tetrahedra, more than the " +
                   std::to_string(kMaxTets) + " a scenario may hold");
  if (nodes > kMaxNodes)
    fail(path, what + "has " + std::to_string(nodes) + " nodes, more than the " + std::to_string(kMaxNodes) +
                   " a scenario may hold");
}

TetMesh inlineMesh(const Object& o) {
  TetMesh m;
  if (!o.has("tets")) fail(o.path("tets"), "is required with \"nodes\"");
  const json& nodes = array(o["nodes"], o.path("nodes"));
  const json& tets = array(o["tets"], o.path("tets"));
  // Sizes first: a mesh too large is refused before its values are read.
  checkSize(nodes.size(), 0, o.path("nodes"), "");
  checkSize(0, tets.size(), o.path("tets"), "");
  m.nodes.reserve(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) m.nodes.push_back(vec3(nodes[i], child(o.path("nodes"), i)));
  m.tets.reserve(tets.size());
  for (std::size_t e = 0; e < tets.size(); ++e) {
    const std::string p = child(o.path("tets"), e);
    if (!tets[e].is_array() || tets[e].size() != 4)
      fail(p, "must be an array of 4 node indices, got " + describe(tets[e]));
    std::array<int, 4> t{};
    for (std::size_t a = 0; a < 4; ++a) t[a] = indexIn(tets[e][a], child(p, a), m.nodeCount(), "node");
    m.tets.push_back(t);
  }
  if (o.has("regions")) {
    const json& regions = array(o["regions"], o.path("regions"));
    if (regions.size() != m.tets.size())
      fail(o.path("regions"), "has " + std::to_string(regions.size()) + " entries for " +
                                  std::to_string(m.tets.size()) + " tetrahedra");
    m.regions.reserve(regions.size());
    for (std::size_t e = 0; e < regions.size(); ++e)
      m.regions.push_back(integer(regions[e], child(o.path("regions"), e), 0));
  }
  if (engine::Status st = m.validate(); !st) fail(o.path(), st.error());
  return m;
}

TetMesh fileMesh(const Object& o, const std::string& baseDir, std::string& source) {
  std::string path;
  TetMesh m = meshFromFile(o, baseDir, &path);
  checkSize(m.nodes.size(), m.tets.size(), o.path("file"), path + ": ");
  source = path;
  return m;
}

TetMesh mesh(const json& j, const std::string& path, const std::string& baseDir, std::string& source) {
  const Object o(j, path, {"file", "scale", "region_array", "nodes", "tets", "regions"});
  if (o.has("file") == o.has("nodes"))
    fail(path,
         "give either \"file\" (a .msh or .vtu mesh file) or \"nodes\" with \"tets\" (inline, in metres)");
  auto only = [&](const char* key, const char* variant) {
    if (o.has(key) && !o.has(variant))
      fail(o.path(key), std::string("is only allowed with \"") + variant + "\"");
  };
  only("tets", "nodes");
  only("regions", "nodes");
  only("scale", "file");
  only("region_array", "file");
  return o.has("file") ? fileMesh(o, baseDir, source) : inlineMesh(o);
}

void needle(const json& j, const std::string& path, ModelGeometry& g) {
  const Object o(j, path, {"length", "outer_diameter", "inner_diameter", "beams", "tip", "direction"});
  g.needle.length = optionalNumber(o, "length", g.needle.length, Bound::Positive);
  g.needle.outerDiameter = optionalNumber(o, "outer_diameter", g.needle.outerDiameter, Bound::Positive);
  g.needle.innerDiameter = optionalNumber(o, "inner_diameter", g.needle.innerDiameter, Bound::NonNegative);
  if (o.has("beams")) g.needle.beamCount = integer(o["beams"], o.path("beams"), 1);
  if (!(g.needle.innerDiameter < g.needle.outerDiameter))
    fail(o.has("inner_diameter") ? o.path("inner_diameter") : o.path("outer_diameter"),
         "the inner diameter " + formatNumber(g.needle.innerDiameter) + " m must be smaller than the outer " +
             formatNumber(g.needle.outerDiameter) + " m");
  if (!o.has("tip")) fail(o.path("tip"), "is required: where the needle's tip starts [m], outside the mesh");
  if (!o.has("direction"))
    fail(o.path("direction"), "is required: where the needle points (its first segment's direction)");
  const Vec3 tip = vec3(o["tip"], o.path("tip"));
  const Vec3 d = direction(o["direction"], o.path("direction"));
  g.needleBase = engine::needleStartPose(tip, d, g.needle.length, 0.0);
}

// The JSON path of what makeModelGeometry refused, from the culprit its message names first.
std::string culpritPath(const std::string& message, const std::string& path) {
  auto starts = [&](const char* s) { return message.rfind(s, 0) == 0; };
  if (starts("marker M")) {
    std::size_t end = 8;
    while (end < message.size() && message[end] >= '0' && message[end] <= '9') ++end;
    if (end > 8 && end - 8 < 10)
      return child(child(path, "markers"), static_cast<std::size_t>(std::stoul(message.substr(8, end - 8))));
    return child(path, "markers");
  }
  if (starts("the model has")) return child(path, "markers");
  if (starts("the needle's tip")) return child(child(path, "needle"), "tip");
  if (starts("the needle")) return child(path, "needle");
  if (starts("the supports") || starts("the foam has no supports") || starts("support node"))
    return child(path, "supports");
  if (starts("the mesh")) return child(path, "mesh");
  return path;
}

// --- writing -----------------------------------------------------------------------------------------

// An array of `count` rows, one a line at `indent` + 2, its closing bracket at `indent`.
void appendRows(std::string& out, const std::string& indent, std::size_t count,
                const std::function<ojson(std::size_t)>& row) {
  if (count == 0) {
    out += "[]";
    return;
  }
  out += "[\n";
  for (std::size_t i = 0; i < count; ++i) {
    out += indent + "  ";
    out += row(i).dump();
    out += i + 1 < count ? ",\n" : "\n";
  }
  out += indent + "]";
}

// Twenty integers a line.
void appendIntegers(std::string& out, const std::string& indent, const std::vector<int>& values) {
  if (values.empty()) {
    out += "[]";
    return;
  }
  out += "[\n";
  constexpr std::size_t perLine = 20;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i % perLine == 0) out += indent + "  ";
    out += std::to_string(values[i]);
    out += i + 1 == values.size() ? "\n" : (i % perLine == perLine - 1 ? ",\n" : ",");
  }
  out += indent + "]";
}

ojson vec3Json(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

SupportSelector readSupports(const json& j, const std::string& path, int nodeCount) {
  const Object o(j, path, {"corner_edges", "faces", "near_plane", "inside_box", "indices", "tolerance"});
  const char* kinds[] = {"corner_edges", "faces", "near_plane", "inside_box", "indices"};
  int given = 0;
  for (const char* k : kinds) given += o.has(k) ? 1 : 0;
  if (given != 1)
    fail(path,
         "give exactly one of \"corner_edges\": true, \"faces\", \"near_plane\", \"inside_box\" or "
         "\"indices\"");
  SupportSelector s;
  s.tolerance = optionalNumber(o, "tolerance", 0.0, Bound::NonNegative);
  if (o.has("tolerance") && (o.has("inside_box") || o.has("indices")))
    fail(o.path("tolerance"), "is only used by corner_edges, faces and near_plane");
  if (o.has("corner_edges")) {
    if (!boolean(o["corner_edges"], o.path("corner_edges")))
      fail(o.path("corner_edges"),
           "must be true (to fix other nodes give \"faces\", \"near_plane\", \"inside_box\" or \"indices\")");
    s.kind = SupportSelector::Kind::cornerEdges;
  } else if (o.has("faces")) {
    s.kind = SupportSelector::Kind::faces;
    const json& faces = array(o["faces"], o.path("faces"));
    if (faces.empty())
      fail(o.path("faces"), "names no face (length-, length+, width-, width+, thickness-, thickness+)");
    for (std::size_t i = 0; i < faces.size(); ++i) {
      if (!faces[i].is_string())
        fail(child(o.path("faces"), i), "must be a face name such as \"length-\", got " + describe(faces[i]));
      s.faces.push_back(faces[i].get<std::string>());
    }
  } else if (o.has("near_plane")) {
    s.kind = SupportSelector::Kind::nearPlane;
    const Object p(o["near_plane"], o.path("near_plane"), {"point", "normal"});
    if (!p.has("point")) fail(p.path("point"), "is required (a point of the plane [m])");
    if (!p.has("normal")) fail(p.path("normal"), "is required (the plane's normal)");
    s.point = vec3(p["point"], p.path("point"));
    s.normal = direction(p["normal"], p.path("normal"));
  } else if (o.has("inside_box")) {
    s.kind = SupportSelector::Kind::insideBox;
    const Object b(o["inside_box"], o.path("inside_box"), {"min", "max"});
    if (!b.has("min")) fail(b.path("min"), "is required (the box's smallest corner [m])");
    if (!b.has("max")) fail(b.path("max"), "is required (the box's largest corner [m])");
    s.boxMin = vec3(b["min"], b.path("min"));
    s.boxMax = vec3(b["max"], b.path("max"));
    for (int c = 0; c < 3; ++c)
      if (s.boxMin[c] > s.boxMax[c])
        fail(b.path("max"), "must be >= min coordinate by coordinate, got " + formatNumber(s.boxMax[c]) +
                                " < " + formatNumber(s.boxMin[c]) + " at index " + std::to_string(c));
  } else {
    s.kind = SupportSelector::Kind::indices;
    const json& indices = array(o["indices"], o.path("indices"));
    s.indices.reserve(indices.size());
    for (std::size_t i = 0; i < indices.size(); ++i)
      s.indices.push_back(indexIn(indices[i], child(o.path("indices"), i), nodeCount, "node"));
  }
  return s;
}

nlohmann::ordered_json supportsJson(const SupportSelector& s) {
  using Kind = SupportSelector::Kind;
  nlohmann::ordered_json j;
  switch (s.kind) {
    case Kind::cornerEdges: j["corner_edges"] = true; break;
    case Kind::faces: j["faces"] = s.faces; break;
    case Kind::nearPlane:
      j["near_plane"] = {{"point", {s.point.x(), s.point.y(), s.point.z()}}, {"normal", {s.normal.x(), s.normal.y(), s.normal.z()}}};
      break;
    case Kind::insideBox:
      j["inside_box"] = {{"min", {s.boxMin.x(), s.boxMin.y(), s.boxMin.z()}}, {"max", {s.boxMax.x(), s.boxMax.y(), s.boxMax.z()}}};
      break;
    case Kind::indices: j["indices"] = s.indices; break;
  }
  if (s.tolerance > 0 && s.kind != Kind::insideBox && s.kind != Kind::indices) j["tolerance"] = s.tolerance;
  return j;
}

std::shared_ptr<const engine::ModelGeometry> read(const json& j, const std::string& path,
                                                  const std::string& baseDir,
                                                  const std::string& scenarioName) {
  const Object o(j, path, {"source", "mesh", "supports", "markers", "marker_snap_distance", "needle"});
  ModelGeometry g;
  if (!o.has("mesh"))
    fail(o.path("mesh"), "is required: {\"file\": ..., \"scale\": ...} or {\"nodes\": ..., \"tets\": ...}");
  std::string source = scenarioName + " " + path;
  g.mesh = mesh(o["mesh"], o.path("mesh"), baseDir, source);
  if (o.has("source")) {
    if (!o["source"].is_string()) fail(o.path("source"), "must be a string, got " + describe(o["source"]));
    source = o["source"].get<std::string>();
  }
  g.source = source;

  const SupportSelector selector =
      o.has("supports") ? readSupports(o["supports"], o.path("supports"), g.mesh.nodeCount()) : SupportSelector{};
  auto fixed = engine::selectSupports(g.mesh, selector);
  if (!fixed) fail(o.path("supports"), fixed.error());
  g.supports = std::move(*fixed);

  if (!o.has("markers"))
    fail(o.path("markers"), "is required: the markers' rest positions [[x, y, z], ...] [m], M0 first");
  const json& markers = array(o["markers"], o.path("markers"));
  for (std::size_t k = 0; k < markers.size(); ++k)
    g.markers.push_back(vec3(markers[k], child(o.path("markers"), k)));
  g.markerSnapDistance = optionalNumber(o, "marker_snap_distance", g.markerSnapDistance, Bound::NonNegative);

  if (!o.has("needle"))
    fail(o.path("needle"), "is required: at least the needle's \"tip\" and \"direction\"");
  needle(o["needle"], o.path("needle"), g);

  auto made = engine::makeModelGeometry(std::move(g));
  if (!made) fail(culpritPath(made.error(), path), made.error());
  return *made;
}

ojson LargeArrays::defer(Render render) {
  const std::string text = "\x01needlesteer:array:" + std::to_string(entries_.size()) + "\x01";
  ojson value = text;
  entries_.push_back({value.dump(), std::move(render)});
  return value;
}

std::optional<std::string> LargeArrays::splice(const std::string& dumped) const {
  std::vector<std::pair<std::size_t, const Entry*>> at;
  for (const Entry& e : entries_) {
    const std::size_t pos = dumped.find(e.quoted);
    if (pos == std::string::npos || dumped.find(e.quoted, pos + 1) != std::string::npos) return std::nullopt;
    at.emplace_back(pos, &e);
  }
  std::sort(at.begin(), at.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::string out;
  out.reserve(dumped.size());
  std::size_t from = 0;
  for (const auto& [pos, e] : at) {
    out.append(dumped, from, pos - from);
    // The indent of the placeholder's line: the array's closing bracket goes there, its rows one level in.
    const std::size_t newline = dumped.rfind('\n', pos);
    const std::size_t lineStart = newline == std::string::npos ? 0 : newline + 1;
    std::size_t spaces = 0;
    while (lineStart + spaces < pos && dumped[lineStart + spaces] == ' ') ++spaces;
    e->render(out, std::string(spaces, ' '));
    from = pos + e->quoted.size();
  }
  out.append(dumped, from, std::string::npos);
  return out;
}

ojson toJson(const engine::ModelGeometry& g, LargeArrays* large) {
  // An array written in full, or its placeholder.
  auto rows = [&](std::size_t count, std::function<ojson(std::size_t)> row) -> ojson {
    if (large)
      return large->defer(
          [count, row](std::string& out, const std::string& indent) { appendRows(out, indent, count, row); });
    ojson a = ojson::array();
    for (std::size_t i = 0; i < count; ++i) a.push_back(row(i));
    return a;
  };
  auto integers = [&](const std::vector<int>& values) -> ojson {
    if (large)
      return large->defer(
          [&values](std::string& out, const std::string& indent) { appendIntegers(out, indent, values); });
    return ojson(values);
  };
  ojson j;
  j["source"] = g.source;
  j["mesh"]["nodes"] = rows(g.mesh.nodes.size(), [&g](std::size_t i) { return vec3Json(g.mesh.nodes[i]); });
  j["mesh"]["tets"] = rows(g.mesh.tets.size(), [&g](std::size_t e) {
    const auto& t = g.mesh.tets[e];
    return ojson{t[0], t[1], t[2], t[3]};
  });
  if (!g.mesh.regions.empty()) j["mesh"]["regions"] = integers(g.mesh.regions);
  j["supports"]["indices"] = integers(g.supports);
  j["markers"] = rows(g.markers.size(), [&g](std::size_t k) { return vec3Json(g.markers[k]); });
  j["marker_snap_distance"] = g.markerSnapDistance;
  j["needle"]["length"] = g.needle.length;
  j["needle"]["outer_diameter"] = g.needle.outerDiameter;
  j["needle"]["inner_diameter"] = g.needle.innerDiameter;
  j["needle"]["beams"] = g.needle.beamCount;
  j["needle"]["tip"] =
      vec3Json(g.needleBase.position + g.needleBase.orientation * Vec3(g.needle.length, 0, 0));
  j["needle"]["direction"] = vec3Json(g.needleBase.orientation * Vec3::UnitX());
  return j;
}

}  // namespace needlesteer::io::scenario_geometry
