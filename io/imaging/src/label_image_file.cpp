#include "needlesteer/io/imaging/label_image_file.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

namespace needlesteer::io {

namespace {

using engine::makeError;

bool isLabel(Voxel v) { return v >= kLabelAir && v <= kLabelObstacle; }
bool isTissue(std::uint8_t l) { return l == kLabelFoam || l == kLabelThread || l == kLabelObstacle; }

engine::Result<std::array<double, 3>> point(const nlohmann::json& v, const std::string& what) {
  if (!v.is_array() || v.size() != 3) return makeError(what + ": expected [x, y, z] in mm");
  std::array<double, 3> p{};
  for (std::size_t i = 0; i < 3; ++i) {
    if (!v[i].is_number()) return makeError(what + ": expected [x, y, z] in mm");
    p[i] = v[i].get<double>();
    if (!std::isfinite(p[i])) return makeError(what + ": not a finite number");
  }
  return p;
}

}  // namespace

bool isLabelVolume(const Volume& v) {
  if (v.voxels.empty()) return false;
  bool tissue = false;
  for (Voxel x : v.voxels) {
    if (!isLabel(x)) return false;
    tissue = tissue || isTissue(static_cast<std::uint8_t>(x));
  }
  return tissue;
}

engine::Result<LabelImage> labelImageFromVolume(const Volume& v) {
  if (v.voxels.empty()) return makeError("the label image is empty");
  LabelImage im;
  im.size = v.size;
  im.spacing = v.spacing;
  im.origin = v.origin;
  im.direction = v.direction;
  im.labels.resize(v.voxels.size());
  for (std::size_t i = 0; i < v.voxels.size(); ++i) {
    if (!isLabel(v.voxels[i])) {
      const std::size_t nx = static_cast<std::size_t>(v.size[0]), ny = static_cast<std::size_t>(v.size[1]);
      return makeError("not a label image: voxel (" + std::to_string(i % nx) + ", " + std::to_string(i / nx % ny) +
                       ", " + std::to_string(i / (nx * ny)) + ") holds " + std::to_string(v.voxels[i]) +
                       ", not a label 0 … 4");
    }
    im.labels[i] = static_cast<std::uint8_t>(v.voxels[i]);
  }
  return im;
}

engine::Result<SegmentationGeometry> readSegmentationGeometry(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return makeError(path + ": cannot open the file");
  std::stringstream ss;
  ss << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ss.str());
  } catch (const nlohmann::json::parse_error& e) {
    return makeError(path + ": malformed JSON: " + e.what());
  }
  if (!j.is_object()) return makeError(path + ": expected a JSON object");
  if (j.value("units", "") != "mm" || j.value("frame", "") != "LPS") {
    return makeError(path + ": expected \"units\": \"mm\" and \"frame\": \"LPS\" (the geometry `segment` writes)");
  }
  SegmentationGeometry g;
  if (!j.contains("foam") || !j["foam"].is_object()) return makeError(path + ": no \"foam\" object");
  auto lo = point(j["foam"].value("bounds_min", nlohmann::json()), path + ": foam.bounds_min");
  auto hi = point(j["foam"].value("bounds_max", nlohmann::json()), path + ": foam.bounds_max");
  if (!lo) return makeError(lo.error());
  if (!hi) return makeError(hi.error());
  g.foamBoundsMin = *lo;
  g.foamBoundsMax = *hi;
  const nlohmann::json centerline = j.value("centerline", nlohmann::json::array());
  if (!centerline.is_array()) return makeError(path + ": centerline: expected an array of points");
  for (std::size_t i = 0; i < centerline.size(); ++i) {
    auto p = point(centerline[i], path + ": centerline[" + std::to_string(i) + "]");
    if (!p) return makeError(p.error());
    g.centerline.push_back(*p);
  }
  const nlohmann::json markers = j.value("markers", nlohmann::json::array());
  if (!markers.is_array()) return makeError(path + ": markers: expected an array");
  for (std::size_t i = 0; i < markers.size(); ++i) {
    const std::string what = path + ": markers[" + std::to_string(i) + "].centroid";
    if (!markers[i].is_object() || !markers[i].contains("centroid")) return makeError(what + ": missing");
    auto p = point(markers[i]["centroid"], what);
    if (!p) return makeError(p.error());
    g.markers.push_back(*p);
  }
  return g;
}

engine::Result<std::array<std::array<double, 3>, 2>> tissueBounds(const LabelImage& im) {
  std::array<int, 3> lo{im.size}, hi{-1, -1, -1};
  std::size_t v = 0;
  for (int k = 0; k < im.size[2]; ++k)
    for (int j = 0; j < im.size[1]; ++j)
      for (int i = 0; i < im.size[0]; ++i, ++v) {
        if (v >= im.labels.size() || !isTissue(im.labels[v])) continue;
        lo = {std::min(lo[0], i), std::min(lo[1], j), std::min(lo[2], k)};
        hi = {std::max(hi[0], i), std::max(hi[1], j), std::max(hi[2], k)};
      }
  if (hi[0] < 0) return makeError("the label image holds no foam");
  // The 8 corners of the voxels' faces, through the image's direction.
  std::array<std::array<double, 3>, 2> b;
  b[0].fill(std::numeric_limits<double>::infinity());
  b[1].fill(-std::numeric_limits<double>::infinity());
  for (int c = 0; c < 8; ++c) {
    const std::array<double, 3> idx{(c & 1 ? hi[0] + 0.5 : lo[0] - 0.5), (c & 2 ? hi[1] + 0.5 : lo[1] - 0.5),
                                    (c & 4 ? hi[2] + 0.5 : lo[2] - 0.5)};
    for (std::size_t r = 0; r < 3; ++r) {
      double x = im.origin[r];
      for (std::size_t a = 0; a < 3; ++a) x += im.direction[3 * r + a] * im.spacing[a] * idx[a];
      b[0][r] = std::min(b[0][r], x);
      b[1][r] = std::max(b[1][r], x);
    }
  }
  return b;
}

}  // namespace needlesteer::io
