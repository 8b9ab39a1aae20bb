#pragma once
// The "geometry" object of a scenario file (docs/scenario-format.md, "The model's geometry"): read into an
// engine::ModelGeometry (mesh from a file or inline, supports resolved, markers embedded by
// makeModelGeometry) and written back inline. Internal to scenario_file.cpp; defined in
// scenario_file_geometry.cpp.
#include <cstddef>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "needlesteer/engine/model_geometry.hpp"

namespace needlesteer::io::scenario_geometry {

// The largest mesh a scenario may hold (a file's or an inline one).
inline constexpr std::size_t kMaxTets = 2'000'000;
inline constexpr std::size_t kMaxNodes = 2'000'000;

// The geometry object `j` found at the JSON pointer `path` ("/plant/geometry"). A relative mesh file is
// taken from `baseDir` (the scenario file's folder; "" for the current directory); `scenarioName` names an
// inline mesh's source when the object gives none. Throws scene_json::BadValue with the JSON path of the
// bad value: a bad key or value, an unreadable mesh file, supports that select nothing, and what
// engine::makeModelGeometry refuses (a marker too far from the mesh, a needle tip inside it, ...).
std::shared_ptr<const engine::ModelGeometry> read(const nlohmann::json& j, const std::string& path,
                                                  const std::string& baseDir,
                                                  const std::string& scenarioName);

// The "supports" object (one of corner_edges, faces, near_plane, inside_box, indices, and a tolerance)
// at `path`; node indices must be below `nodeCount`. Throws scene_json::BadValue. The case file keeps its
// supports in the same form (docs/case-format.md).
engine::SupportSelector readSupports(const nlohmann::json& j, const std::string& path, int nodeCount);
nlohmann::ordered_json supportsJson(const engine::SupportSelector& selector);

// The arrays of a written geometry (nodes, tets, regions, support indices, markers) are long: the
// document holds a placeholder string for each, and splice() puts in its text after the document is
// dumped, one row ([x,y,z], [a,b,c,d]) or twenty integers a line instead of one number a line.
class LargeArrays {
 public:
  // Appends the array's text, brackets included, for a placeholder on a line indented by `indent`.
  using Render = std::function<void(std::string& out, const std::string& indent)>;
  // The placeholder value that splice() replaces by the array `render` appends.
  nlohmann::ordered_json defer(Render render);
  bool empty() const { return entries_.empty(); }
  // `dumped` with every placeholder replaced; nullopt when one is not found exactly once (a name or a
  // source that holds a placeholder's text: the caller then writes the arrays in full).
  std::optional<std::string> splice(const std::string& dumped) const;

 private:
  struct Entry {
    std::string quoted;  // the placeholder as the dump writes it, quotes included
    Render render;
  };
  std::vector<Entry> entries_;
};

// The geometry as the object that read() takes back: the mesh inline (nodes, tets, regions in metres),
// the supports as {"indices": [...]}, the markers, their snap distance, the needle's dimensions, tip
// and direction, and the source. With `large`, the long arrays are its placeholders (they refer to `g`,
// which must outlive the splice); without, they are written in full.
nlohmann::ordered_json toJson(const engine::ModelGeometry& g, LargeArrays* large);

}  // namespace needlesteer::io::scenario_geometry
