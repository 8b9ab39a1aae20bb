#pragma once
// Which nodes of a tissue mesh are fixed (the foam's clamping), as geometric selectors kept in cases and
// scenarios; resolved on a mesh by selectSupports (model_geometry.hpp). Light on purpose: the case file
// includes it.
#include <optional>
#include <string>
#include <vector>

#include "needlesteer/engine/types.hpp"

namespace needlesteer::engine {

// Which nodes are fixed. A selector is resolved on a mesh by selectSupports.
struct SupportSelector {
  enum class Kind {
    cornerEdges,  // the four edges of the oriented box that run along its thickness: the paper's clamping
    faces,        // the faces of the oriented box named in `faces`
    nearPlane,    // |normal · (x − point)| ≤ tolerance
    insideBox,    // boxMin ≤ x ≤ boxMax, coordinate by coordinate
    indices,      // `indices`, as given
  };
  Kind kind = Kind::cornerEdges;
  // faces: "length-", "length+", "width-", "width+", "thickness-", "thickness+" (the − end of an axis is
  // where the coordinate along it is smallest).
  std::vector<std::string> faces;
  Vec3 point = Vec3::Zero(), normal = Vec3::UnitZ();  // nearPlane [m]
  Vec3 boxMin = Vec3::Zero(), boxMax = Vec3::Zero();  // insideBox [m]
  std::vector<int> indices;
  // [m] distance within which a node belongs to an edge, a face or a plane; 0: 0.3 times the mesh's short
  // edges (the 0.1 quantile of its edge lengths, shortEdgeLength), which takes the nodes of a structured
  // mesh's face and not the next layer (3.3 mm away in the paper's box: 1.0 mm), and the nodes of an
  // unstructured mesh that lie on its faces; for corner edges it grows until each of the four edges holds
  // 3 nodes (an unstructured mesh rounds them), at most to a quarter of the foam's width.
  double tolerance = 0.0;
  bool operator==(const SupportSelector&) const = default;
};
const char* toString(SupportSelector::Kind kind);
// The kind named as toString writes it, or none.
std::optional<SupportSelector::Kind> supportKindFromString(const std::string& name);

}  // namespace needlesteer::engine
