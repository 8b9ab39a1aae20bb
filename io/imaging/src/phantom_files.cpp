// The demo phantom's files (phantom.hpp): its ground truth as JSON, written and read back, and the phantom
// written as NRRD and as a DICOM series beside it.
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "needlesteer/io/imaging/image_import.hpp"
#include "needlesteer/io/imaging/phantom.hpp"

namespace fs = std::filesystem;

namespace needlesteer::io {

namespace {

using P3 = std::array<double, 3>;

nlohmann::json toJson(const P3& p) { return nlohmann::json::array({p[0], p[1], p[2]}); }

bool fromJson(const nlohmann::json& j, P3& p) {
  if (!j.is_array() || j.size() != 3) return false;
  for (int c = 0; c < 3; ++c) {
    if (!j[c].is_number()) return false;
    p[c] = j[c].get<double>();
  }
  return true;
}

// The foam's size, centre and pose from a ground truth (t.foamMin/Max already read), or the name of what
// is malformed. A version-1 file has none of them: it was always the paper's foam at pose 0.
std::optional<std::string> readFoamPose(const nlohmann::json& j, PhantomTruth& t) {
  const auto& foam = j.at("foam");
  for (int c = 0; c < 3; ++c) {
    t.foamSize[c] = t.foamMax[c] - t.foamMin[c];
    t.foamCentre[c] = (t.foamMin[c] + t.foamMax[c]) / 2;
  }
  if (foam.contains("size") && !fromJson(foam.at("size"), t.foamSize)) return "foam.size";
  if (foam.contains("centre") && !fromJson(foam.at("centre"), t.foamCentre)) return "foam.centre";
  if (!j.contains("pose")) return std::nullopt;
  const auto& pose = j.at("pose");
  if (!fromJson(pose.at("angles_deg"), t.poseDegrees)) return "pose.angles_deg";
  const auto& rows = pose.at("rotation");
  if (!rows.is_array() || rows.size() != 3) return "pose.rotation";
  for (int r = 0; r < 3; ++r) {
    P3 row;
    if (!fromJson(rows[r], row)) return "pose.rotation";
    for (int c = 0; c < 3; ++c) t.foamRotation[3 * r + c] = row[c];
  }
  return std::nullopt;
}

}  // namespace

std::string phantomTruthJson(const Phantom& phantom) {
  const PhantomTruth& t = phantom.truth;
  const Volume& v = phantom.volume;
  nlohmann::json j;
  j["format"] = "needlesteer-phantom-ground-truth";
  j["version"] = 2;  // 2: the foam's size, pose and marker grid (version 1 was always the paper's, pose 0)
  j["units"] = "mm";
  j["frame"] = "LPS";
  j["seed"] = t.seed;
  nlohmann::json corners = nlohmann::json::array();
  for (const auto& p : foamCorners(t)) corners.push_back(toJson(p));
  j["foam"] = {{"min", toJson(t.foamMin)},   {"max", toJson(t.foamMax)},       {"hu", t.foamHu},
               {"size", toJson(t.foamSize)}, {"centre", toJson(t.foamCentre)}, {"corners", corners}};
  const auto& r = t.foamRotation;
  j["pose"] = {{"angles_deg", toJson(t.poseDegrees)},
               {"rotation", {{r[0], r[1], r[2]}, {r[3], r[4], r[5]}, {r[6], r[7], r[8]}}},
               {"convention",
                "p_scanner = foam.centre + rotation (p_foam - foam.centre); rotation = Rz(rz) Ry(ry) Rx(rx), "
                "right-handed about the scanner's x, y, z axes; the foam's frame spans 0..foam.size; "
                "foam.min/max bound the foam in the scanner's frame; every other point is in the scanner's "
                "frame"}};
  nlohmann::json line = nlohmann::json::array();
  for (const auto& p : t.threadCenterline) line.push_back(toJson(p));
  j["thread"] = {{"diameter", t.threadDiameter},
                 {"length", t.threadLength},
                 {"offset", t.threadOffset},
                 {"hu", t.threadHu},
                 {"entry", toJson(t.threadCenterline.front())},
                 {"end", toJson(t.threadCenterline.back())},
                 {"centerline", line}};
  nlohmann::json markers = nlohmann::json::array();
  for (const auto& p : t.markerCentres) markers.push_back(toJson(p));
  j["markers"] = {{"diameter", t.markerDiameter},
                  {"hu", t.markerHu},
                  {"grid", {t.markerColumns, t.markerRows}},
                  {"centres", markers}};
  if (t.obstacle) {
    j["obstacle"] = {{"shape", "cylinder"},
                     {"centre", toJson(t.obstacle->centre)},
                     {"axis", toJson(t.obstacle->axis)},
                     {"radius", t.obstacle->radius},
                     {"height", t.obstacle->height},
                     {"hu", t.obstacle->hu}};
  } else {
    j["obstacle"] = nullptr;
  }
  j["air_hu"] = t.airHu;
  j["noise_sigma_hu"] = t.noiseSigma;
  j["scanner_range_hu"] = {t.minHu, t.maxHu};
  j["volume"] = {{"size", {v.size[0], v.size[1], v.size[2]}},
                 {"spacing", toJson(v.spacing)},
                 {"origin", toJson(v.origin)},
                 {"direction", v.direction}};
  return j.dump(2) + "\n";
}

engine::Result<PhantomTruth> readPhantomTruth(const std::string& path) {
  std::ifstream in(path);
  if (!in) return engine::makeError("cannot open '" + path + "': no such file, or it cannot be read");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    return engine::makeError("cannot read '" + path + "': not valid JSON (" + e.what() + ")");
  }
  const auto bad = [&](const std::string& what) {
    return engine::makeError("cannot read '" + path + "': " + what + " is missing or malformed");
  };
  if (!j.is_object() || j.value("format", "") != "needlesteer-phantom-ground-truth") {
    return engine::makeError("cannot read '" + path + "': not a NeedleSteer phantom ground truth");
  }
  PhantomTruth t;
  try {
    if (!fromJson(j.at("foam").at("min"), t.foamMin) || !fromJson(j.at("foam").at("max"), t.foamMax)) {
      return bad("foam.min/max");
    }
    t.foamHu = j.at("foam").at("hu").get<double>();
    if (auto problem = readFoamPose(j, t)) return bad(*problem);
    const auto& th = j.at("thread");
    t.threadDiameter = th.at("diameter").get<double>();
    t.threadLength = th.at("length").get<double>();
    t.threadHu = th.at("hu").get<double>();
    if (th.contains("offset"))
      t.threadOffset = th.at("offset").get<double>();  // version 1: the paper's 10 mm
    for (const auto& p : th.at("centerline")) {
      P3 q;
      if (!fromJson(p, q)) return bad("thread.centerline");
      t.threadCenterline.push_back(q);
    }
    const auto& mk = j.at("markers");
    t.markerDiameter = mk.at("diameter").get<double>();
    t.markerHu = mk.at("hu").get<double>();
    if (mk.contains("grid")) {  // absent in version 1: always the paper's 5 × 5 (the defaults)
      t.markerColumns = mk.at("grid").at(0).get<int>();
      t.markerRows = mk.at("grid").at(1).get<int>();
    }
    for (const auto& p : mk.at("centres")) {
      P3 q;
      if (!fromJson(p, q)) return bad("markers.centres");
      t.markerCentres.push_back(q);
    }
    if (!j.at("obstacle").is_null()) {
      const auto& ob = j.at("obstacle");
      PhantomObstacle o;
      if (!fromJson(ob.at("centre"), o.centre) || !fromJson(ob.at("axis"), o.axis)) return bad("obstacle");
      o.radius = ob.at("radius").get<double>();
      o.height = ob.at("height").get<double>();
      o.hu = ob.at("hu").get<double>();
      t.obstacle = o;
    }
    t.airHu = j.at("air_hu").get<double>();
    t.noiseSigma = j.at("noise_sigma_hu").get<double>();
    t.minHu = j.at("scanner_range_hu").at(0).get<double>();
    t.maxHu = j.at("scanner_range_hu").at(1).get<double>();
    t.seed = j.at("seed").get<std::uint64_t>();
  } catch (const nlohmann::json::exception& e) {
    return engine::makeError("cannot read '" + path + "': " + e.what());
  }
  if (t.threadCenterline.size() < 2) return bad("thread.centerline");
  return t;
}

engine::Result<PhantomFiles> writePhantom(const Phantom& phantom, const std::string& dir,
                                          PhantomFormat format) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return engine::makeError("cannot create folder '" + dir + "': " + ec.message());
  PhantomFiles files;
  if (format == PhantomFormat::Nrrd || format == PhantomFormat::Both) {
    files.nrrd = (fs::path(dir) / "phantom.nrrd").string();
    if (auto ok = writeVolume(phantom.volume, files.nrrd); !ok) return engine::makeError(ok.error());
  }
  if (format == PhantomFormat::Dicom || format == PhantomFormat::Both) {
    files.dicomFolder = (fs::path(dir) / "dicom").string();
    // Slices of an earlier, larger phantom would join the series: remove our own files first.
    if (fs::is_directory(files.dicomFolder, ec)) {
      for (const auto& entry : fs::directory_iterator(files.dicomFolder, ec)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind("slice_", 0) == 0 && entry.path().extension() == ".dcm") fs::remove(entry.path(), ec);
      }
    }
    DicomWriteOptions d;
    d.uidSeed = phantom.truth.seed;
    d.modality = "CT";
    d.patientName = phantom.volume.metadata.patientName;
    d.patientId = phantom.volume.metadata.patientId;
    d.studyDescription = phantom.volume.metadata.studyDescription;
    d.seriesDescription = phantom.volume.metadata.seriesDescription;
    d.manufacturer = "NeedleSteer";
    d.studyDate = "20000101";  // fixed: the same seed gives the same files
    d.studyTime = "000000";
    d.filePrefix = "slice";
    if (auto ok = writeDicomSeries(phantom.volume, files.dicomFolder, d); !ok)
      return engine::makeError(ok.error());
    files.dicomFiles = phantom.volume.size[2];
  }
  files.groundTruth = (fs::path(dir) / "ground_truth.json").string();
  std::ofstream out(files.groundTruth, std::ios::binary | std::ios::trunc);
  out << phantomTruthJson(phantom);
  out.close();
  if (!out) return engine::makeError("cannot write '" + files.groundTruth + "'");
  return files;
}

}  // namespace needlesteer::io
