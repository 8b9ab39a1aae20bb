// needlesteer-cli phantom --out DIR: write the demo phantom (synthetic CT of the paper's foam) and its truth.
#include <iostream>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "needlesteer/io/imaging/phantom.hpp"

namespace needlesteer::cli {

namespace {

}  // namespace

Command phantomCommand() {
  Command c;
  c.name = "phantom";
  c.summary = "write the demo phantom: a synthetic CT of the foam, thread and markers, with its ground truth";
  c.options = {{"out", true, false, "the folder to write into (created if needed)", "DIR"},
               {"format", true, false, "dicom, nrrd or both (default both)", "FORMAT"},
               {"seed", true, false, "noise seed (default 1): the same seed gives the same images", "N"},
               {"no-obstacle", false, false, "leave the obstacle out"},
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
    j["foam_mm"] = {phantom.truth.foamMax[0] - phantom.truth.foamMin[0],
                    phantom.truth.foamMax[1] - phantom.truth.foamMin[1],
                    phantom.truth.foamMax[2] - phantom.truth.foamMin[2]};
    j["thread_length_mm"] = phantom.truth.threadLength;
    j["markers"] = phantom.truth.markerCentres.size();
    j["obstacle"] = phantom.truth.obstacle.has_value();
    if (args.has("json")) {
      std::cout << j.dump(2) << '\n';
    } else {
      std::cout << "Demo phantom (seed " << options.seed << "): " << v.size[0] << " × " << v.size[1] << " × "
                << v.size[2] << " voxels of " << v.spacing[0] << " mm, values " << lo << " … " << hi
                << " HU\n";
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
