// needlesteer-cli import PATH: what a CT (or other image) holds, as NeedleSteer reads it.
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "needlesteer/io/imaging/image_import.hpp"

namespace needlesteer::cli {

namespace {

nlohmann::json seriesJson(const io::DicomSeriesInfo& s) {
  return {{"uid", s.seriesUid},
          {"study_uid", s.studyUid},
          {"patient_name", s.patientName},
          {"patient_id", s.patientId},
          {"study_description", s.studyDescription},
          {"study_date", s.studyDate},
          {"series_description", s.seriesDescription},
          {"series_number", s.seriesNumber},
          {"modality", s.modality},
          {"rows", s.rows},
          {"columns", s.columns},
          {"slices", s.sliceCount}};
}

int fail(const std::string& message, bool json, const std::vector<io::DicomSeriesInfo>& series) {
  std::cerr << "needlesteer-cli: import: " << message << '\n';
  if (json) {
    nlohmann::json j;
    j["error"] = message;
    j["series"] = nlohmann::json::array();
    for (const auto& s : series) j["series"].push_back(seriesJson(s));
    std::cout << jsonText(j, 2) << '\n';
  }
  return kExitFailure;
}

}  // namespace

Command importCommand() {
  Command c;
  c.name = "import";
  c.summary = "read a CT (DICOM folder or file, NRRD, MetaImage, NIfTI) and describe its geometry and values";
  c.usage = "PATH";
  c.options = {{"series", true, false, "the series to read when a DICOM folder holds several", "UID"},
               {"recursive", false, false, "look for DICOM files in subfolders too"},
               {"json", false, false, "print one JSON object"}};
  c.minPositional = 1;
  c.maxPositional = 1;
  c.run = [](const ParsedArgs& args) {
    const std::string path = args.positional().front();
    const bool json = args.has("json");
    io::ImportOptions options;
    options.seriesUid = args.value("series").value_or("");
    options.recursive = args.has("recursive");
    auto imported = io::importImageWithReport(path, options);
    if (!imported) {
      // The series a folder holds help to choose one: list them even when the import failed.
      std::vector<io::DicomSeriesInfo> series;
      if (auto scan = io::scanDicomFolder(path, {options.recursive, {}, nullptr})) series = scan->series;
      return fail(imported.error(), json, series);
    }
    const io::Volume& v = imported->volume;
    const io::ImportReport& r = imported->report;
    const auto [lo, hi] = v.valueRange();
    nlohmann::json j;
    j["path"] = path;
    j["format"] = r.format;
    j["size"] = v.size;
    j["spacing_mm"] = v.spacing;
    j["origin_mm"] = v.origin;
    j["direction"] = v.direction;
    j["frame"] = "LPS";
    j["modality"] = v.modality;
    j["value_range"] = {lo, hi};
    j["voxels"] = v.voxelCount();
    j["patient_name"] = v.metadata.patientName;
    j["series_uid"] = v.metadata.seriesUid;
    j["series_description"] = v.metadata.seriesDescription;
    j["files"] = r.files.size();
    j["warnings"] = r.warnings;
    j["gaps"] = nlohmann::json::array();
    for (const auto& g : r.gaps) {
      j["gaps"].push_back({{"slice_before", g.sliceBefore},
                           {"position_before_mm", g.positionBefore},
                           {"position_after_mm", g.positionAfter},
                           {"distance_mm", g.distance},
                           {"nominal_mm", g.nominal},
                           {"missing_slices", g.missingSlices}});
    }
    j["series"] = nlohmann::json::array();
    for (const auto& s : r.seriesFound) j["series"].push_back(seriesJson(s));
    if (json) {
      std::cout << jsonText(j, 2) << '\n';
      return kExitOk;
    }
    std::cout << path << " (" << r.format << (v.modality.empty() ? "" : ", " + v.modality) << ")\n"
              << std::setprecision(6) << "  size      " << v.size[0] << " × " << v.size[1] << " × "
              << v.size[2] << " voxels\n  spacing   " << v.spacing[0] << ", " << v.spacing[1] << ", "
              << v.spacing[2] << " mm\n  origin    " << v.origin[0] << ", " << v.origin[1] << ", "
              << v.origin[2] << " mm (LPS)\n  direction";
    for (int c = 0; c < 3; ++c) {
      std::cout << (c ? " | " : " ") << v.direction[c] << ", " << v.direction[3 + c] << ", "
                << v.direction[6 + c];
    }
    std::cout << "\n  values    " << lo << " … " << hi << '\n';
    if (!v.metadata.seriesUid.empty()) std::cout << "  series    " << v.metadata.seriesUid << '\n';
    if (r.seriesFound.size() > 1) std::cout << "  (the folder holds " << r.seriesFound.size() << " series)\n";
    for (const auto& w : r.warnings) std::cout << "  warning: " << w << '\n';
    return kExitOk;
  };
  return c;
}

}  // namespace needlesteer::cli
