// needlesteer-cli segment PATH --out DIR: foam, thread centerline, markers and obstacles of a CT of the phantom.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "needlesteer/io/imaging/image_import.hpp"
#include "needlesteer/io/imaging/segmentation.hpp"

namespace needlesteer::cli {

namespace {

nlohmann::json geometryJson(const io::Segmentation& s, const std::string& source) {
  nlohmann::json j;
  j["source"] = source;
  j["units"] = "mm";
  j["frame"] = "LPS";
  j["labels"] = {{"air", io::kLabelAir},
                 {"foam", io::kLabelFoam},
                 {"thread", io::kLabelThread},
                 {"marker", io::kLabelMarker},
                 {"obstacle", io::kLabelObstacle}};
  j["foam"] = {{"voxels", s.foam.voxels},     {"volume_mm3", s.foam.volume}, {"bounds_min", s.foam.boundsMin},
               {"bounds_max", s.foam.boundsMax}, {"hu", s.foam.meanHu},      {"air_hu", s.foam.airHu}};
  j["centerline"] = s.centerline;
  j["centerline_length_mm"] = s.centerlineLength;
  j["markers"] = nlohmann::json::array();
  for (const auto& m : s.markers) {
    j["markers"].push_back({{"centroid", m.centroid}, {"voxels", m.voxels}, {"volume_mm3", m.volume}});
  }
  j["obstacles"] = nlohmann::json::array();
  for (const auto& o : s.obstacles) {
    j["obstacles"].push_back({{"centroid", o.centroid},
                              {"bounds_min", o.boundsMin},
                              {"bounds_max", o.boundsMax},
                              {"voxels", o.voxels},
                              {"volume_mm3", o.volume}});
  }
  j["warnings"] = s.warnings;
  return j;
}

}  // namespace

Command segmentCommand() {
  Command c;
  c.name = "segment";
  c.summary = "segment a CT of the phantom: foam, thread centerline, markers and obstacles";
  c.usage = "PATH";
  c.options = {{"out", true, false, "the folder to write labels.nrrd and geometry.json into", "DIR"},
               {"series", true, false, "the series to read when a DICOM folder holds several", "UID"},
               {"json", false, false, "print one JSON object"}};
  c.minPositional = 1;
  c.maxPositional = 1;
  c.run = [](const ParsedArgs& args) {
    const auto out = args.value("out");
    if (!out || out->empty()) return usageError("segment", "--out DIR is required");
    const std::string path = args.positional().front();
    io::ImportOptions options;
    options.seriesUid = args.value("series").value_or("");
    auto volume = io::importImage(path, options);
    if (!volume) return commandFailure("segment", volume.error());
    auto seg = io::segment(*volume);
    if (!seg) return commandFailure("segment", path + ": " + seg.error());
    std::error_code ec;
    std::filesystem::create_directories(*out, ec);
    if (ec) return commandFailure("segment", "cannot create '" + *out + "': " + ec.message());
    const std::string labelsPath = (std::filesystem::path(*out) / "labels.nrrd").string();
    if (auto st = io::writeVolume(io::labelsAsVolume(seg->labels), labelsPath); !st) return commandFailure("segment", st.error());
    const std::string geometryPath = (std::filesystem::path(*out) / "geometry.json").string();
    nlohmann::json geometry = geometryJson(*seg, path);
    {
      std::ofstream f(geometryPath);
      f << jsonText(geometry, 2) << '\n';
      if (!f) return commandFailure("segment", "cannot write '" + geometryPath + "'");
    }
    if (args.has("json")) {
      nlohmann::json j;
      j["files"] = {{"labels", labelsPath}, {"geometry", geometryPath}};
      j["foam_volume_mm3"] = seg->foam.volume;
      j["centerline_points"] = seg->centerline.size();
      j["centerline_length_mm"] = seg->centerlineLength;
      j["markers"] = seg->markers.size();
      j["obstacles"] = seg->obstacles.size();
      j["voxels"] = {{"foam", seg->labels.count(io::kLabelFoam)},
                     {"thread", seg->labels.count(io::kLabelThread)},
                     {"marker", seg->labels.count(io::kLabelMarker)},
                     {"obstacle", seg->labels.count(io::kLabelObstacle)}};
      j["warnings"] = seg->warnings;
      std::cout << jsonText(j, 2) << '\n';
    } else {
      std::cout << "Segmented " << path << ":\n"
                << "  foam        " << seg->foam.volume << " mm³\n"
                << "  thread      " << seg->centerline.size() << " centerline points, " << seg->centerlineLength
                << " mm\n"
                << "  markers     " << seg->markers.size() << '\n'
                << "  obstacles   " << seg->obstacles.size() << '\n'
                << "  labels      " << labelsPath << '\n'
                << "  geometry    " << geometryPath << '\n';
      for (const auto& w : seg->warnings) std::cout << "  warning: " << w << '\n';
    }
    return kExitOk;
  };
  return c;
}

}  // namespace needlesteer::cli
