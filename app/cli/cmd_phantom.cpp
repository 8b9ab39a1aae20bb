// needlesteer-cli phantom --out DIR: write the demo phantom (synthetic CT of the paper's foam, or of another
// size, marker grid, thread, pose or voxel size) and its truth.
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "needlesteer/io/imaging/phantom.hpp"

namespace needlesteer::cli {

namespace {

// `text` split at any of `separators` into exactly `count` finite numbers ("100x50x15", "15,10,0"), or none.
std::optional<std::vector<double>> numbers(const std::string& text, const std::string& separators,
                                           std::size_t count) {
  std::vector<double> out;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = text.find_first_of(separators, begin);
    const std::string part = text.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != part.size() || !std::isfinite(x)) return std::nullopt;
    out.push_back(x);
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  if (out.size() != count) return std::nullopt;
  return out;
}

// The option a problem of the phantom's settings is about, as its help names it.
std::string optionFor(io::PhantomSetting setting) {
  switch (setting) {
    case io::PhantomSetting::FoamSize:
      return "--size LxWxH";
    case io::PhantomSetting::Markers:
      return "--markers COLSxROWS";
    case io::PhantomSetting::Thread:
      return "--thread DEPTH,OFFSET";
    case io::PhantomSetting::Pose:
      return "--pose RX,RY,RZ";
    case io::PhantomSetting::VoxelSize:
    case io::PhantomSetting::Margin:
      return "--spacing MM";
    case io::PhantomSetting::ImageSize:
      return "--size/--spacing";
  }
  return "phantom";
}

// Reads --size, --markers, --thread, --pose and --spacing into `o` and checks the whole of `o`
// (io::checkPhantomOptions), or returns the usage message naming the option at fault.
std::optional<std::string> readGeometry(const ParsedArgs& args, io::PhantomOptions& o) {
  if (const auto s = args.value("size")) {
    const auto v = numbers(*s, "xX", 3);
    if (!v) return "--size needs LxWxH in mm (e.g. 100x50x15), got '" + *s + "'";
    o.foamSize = {(*v)[0], (*v)[1], (*v)[2]};
    // The paper's thread in proportion: 2/3 of the length deep, bending by 1/6 of the width (80 and 10 mm of
    // its 120 × 60 mm foam), so that --size alone gives a thread that fits.
    o.threadDepth = 2.0 * o.foamSize[0] / 3.0;
    o.threadOffset = o.foamSize[1] / 6.0;
  }
  if (const auto s = args.value("markers")) {
    const auto v = numbers(*s, "xX", 2);
    const bool whole = v && std::trunc((*v)[0]) == (*v)[0] && std::trunc((*v)[1]) == (*v)[1] &&
                       std::abs((*v)[0]) <= 1e6 && std::abs((*v)[1]) <= 1e6;
    if (!whole) return "--markers needs COLSxROWS, two whole numbers (e.g. 4x3), got '" + *s + "'";
    o.markerColumns = static_cast<int>((*v)[0]);
    o.markerRows = static_cast<int>((*v)[1]);
  }
  if (const auto s = args.value("thread")) {
    const auto v = numbers(*s, ",", 2);
    if (!v) return "--thread needs DEPTH,OFFSET in mm (e.g. 80,10), got '" + *s + "'";
    o.threadDepth = (*v)[0];
    o.threadOffset = (*v)[1];
  }
  if (const auto s = args.value("pose")) {
    const auto v = numbers(*s, ",", 3);
    if (!v) return "--pose needs RX,RY,RZ in degrees (e.g. 15,10,0), got '" + *s + "'";
    o.pose = {(*v)[0], (*v)[1], (*v)[2]};
  }
  if (const auto s = args.value("spacing")) {
    const auto v = numbers(*s, "", 1);
    if (!v) return "--spacing needs a voxel size in mm (e.g. 0.5), got '" + *s + "'";
    o.voxelSize = (*v)[0];
  }
  if (const auto problem = io::checkPhantomOptions(o))
    return optionFor(problem->setting) + ": " + problem->message;
  return std::nullopt;
}

}  // namespace

Command phantomCommand() {
  Command c;
  c.name = "phantom";
  c.summary = "write the demo phantom: a synthetic CT of the foam, thread and markers, with its ground truth";
  c.options = {
      {"out", true, false, "the folder to write into (created if needed)", "DIR"},
      {"format", true, false, "dicom, nrrd or both (default both)", "FORMAT"},
      {"seed", true, false, "noise seed (default 1): the same seed gives the same images", "N"},
      {"no-obstacle", false, false, "leave the obstacle out"},
      {"size", true, false, "the foam's length x width x thickness, each 5 … 400 mm (default 120x60x10)",
       "LxWxH"},
      {"markers", true, false,
       "the marker grid on the top face, 3 … 100 beads at least 4 mm apart (default 5x5)", "COLSxROWS"},
      {"thread", true, false,
       "the thread's depth (its length; it ends ≥ 5 mm before the far face) and lateral offset, mm: "
       "|OFFSET| ≤ DEPTH/2, ≥ 3 with the obstacle, ≥ 5 mm from the sides (default 80,10; with --size 2/3 of "
       "the length, 1/6 of the width)",
       "DEPTH,OFFSET"},
      {"pose", true, false,
       "the foam turned on the table about its centre by R = Rz·Ry·Rx, degrees about the scanner's x, y, z, "
       "each -180 … 180 (default 0,0,0)",
       "RX,RY,RZ"},
      {"spacing", true, false, "voxel size, 0.1 … 2 mm (default 0.5); at most 50 million voxels in all",
       "MM"},
      {"json", false, false, "print one JSON object"}};
  c.run = [](const ParsedArgs& args) {
    const auto out = args.value("out");
    if (!out || out->empty()) return usageError("phantom", "--out DIR is required");
    io::PhantomFormat format = io::PhantomFormat::Both;
    const std::string f = args.value("format").value_or("both");
    if (f == "dicom") {
      format = io::PhantomFormat::Dicom;
    } else if (f == "nrrd") {
      format = io::PhantomFormat::Nrrd;
    } else if (f != "both") {
      return usageError("phantom", "--format must be dicom, nrrd or both, got '" + f + "'");
    }
    io::PhantomOptions options;
    if (const auto s = args.value("seed")) {
      std::size_t used = 0;
      unsigned long long seed = 0;
      try {
        seed = std::stoull(*s, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != s->size() || s->front() == '-') {
        return usageError("phantom", "--seed needs a non-negative integer, got '" + *s + "'");
      }
      options.seed = seed;
    }
    options.obstacle = !args.has("no-obstacle");
    // Checked before anything is allocated: a wrong size or spacing is refused with the image's estimate.
    if (const auto wrong = readGeometry(args, options)) return usageError("phantom", *wrong);
    const io::Phantom phantom = io::makePhantom(options);
    auto files = io::writePhantom(phantom, *out, format);
    if (!files) {
      std::cerr << "needlesteer-cli: phantom: " << files.error() << '\n';
      return kExitFailure;
    }
    const io::Volume& v = phantom.volume;
    const auto [lo, hi] = v.valueRange();
    nlohmann::json j;
    j["out"] = *out;
    j["files"] = {{"nrrd", files->nrrd},
                  {"dicom", files->dicomFolder},
                  {"dicom_files", files->dicomFiles},
                  {"ground_truth", files->groundTruth}};
    j["size"] = v.size;
    j["spacing_mm"] = v.spacing;
    j["origin_mm"] = v.origin;
    j["value_range"] = {lo, hi};
    j["seed"] = options.seed;
    const io::PhantomTruth& t = phantom.truth;
    j["foam_mm"] = t.foamSize;
    j["pose_deg"] = t.poseDegrees;
    j["thread_length_mm"] = t.threadLength;
    j["thread_offset_mm"] = t.threadOffset;
    j["markers"] = t.markerCentres.size();
    j["marker_grid"] = {t.markerColumns, t.markerRows};
    j["obstacle"] = phantom.truth.obstacle.has_value();
    if (args.has("json")) {
      std::cout << jsonText(j, 2) << '\n';
    } else {
      std::cout << "Demo phantom (seed " << options.seed << "): " << v.size[0] << " × " << v.size[1] << " × "
                << v.size[2] << " voxels of " << v.spacing[0] << " mm, values " << lo << " … " << hi
                << " HU\n";
      std::cout << "  foam " << t.foamSize[0] << " × " << t.foamSize[1] << " × " << t.foamSize[2] << " mm, "
                << t.markerColumns << " × " << t.markerRows << " markers, thread " << t.threadLength
                << " mm (offset " << t.threadOffset << " mm), pose " << t.poseDegrees[0] << ", "
                << t.poseDegrees[1] << ", " << t.poseDegrees[2] << "°\n";
      if (!files->nrrd.empty()) std::cout << "  NRRD          " << files->nrrd << '\n';
      if (!files->dicomFolder.empty()) {
        std::cout << "  DICOM series  " << files->dicomFolder << " (" << files->dicomFiles << " files)\n";
      }
      std::cout << "  ground truth  " << files->groundTruth << '\n';
    }
    return kExitOk;
  };
  return c;
}

}  // namespace needlesteer::cli
