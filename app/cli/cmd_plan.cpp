// needlesteer-cli plan CT --out CASE.nscase: a case planned from a CT in one go (io::planCase): segment,
// mesh, surface, markers, obstacles, the trajectory from the thread, the foam's supports; saved as a case
// folder that the GUI opens and that `insert --case` and `bench --case` run.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "command.hpp"
#include "needlesteer/engine/support_selector.hpp"
#include "needlesteer/io/files/case_file.hpp"
#include "needlesteer/io/files/case_planning.hpp"
#include "needlesteer/io/imaging/image_import.hpp"

namespace needlesteer::cli {

namespace {

std::vector<std::string> splitCommas(const std::string& text) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    out.push_back(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

// corner-edges, faces:FACE,… or indices:I,…; what is wrong in `error` otherwise.
std::optional<engine::SupportSelector> parseSupports(const std::string& text, std::string& error) {
  engine::SupportSelector s;
  if (text == "corner-edges" || text == "corner_edges") return s;
  const size_t colon = text.find(':');
  const std::string kind = text.substr(0, colon), list = colon == std::string::npos ? "" : text.substr(colon + 1);
  if (kind == "faces" && !list.empty()) {
    s.kind = engine::SupportSelector::Kind::faces;
    for (const auto& f : splitCommas(list)) {
      static const char* const kFaces[] = {"length-", "length+", "width-", "width+", "thickness-", "thickness+"};
      if (std::find(std::begin(kFaces), std::end(kFaces), f) == std::end(kFaces)) {
        error = "--supports faces: unknown face '" + f + "' (length-, length+, width-, width+, thickness-, thickness+)";
        return std::nullopt;
      }
      s.faces.push_back(f);
    }
    return s;
  }
  if (kind == "indices" && !list.empty()) {
    s.kind = engine::SupportSelector::Kind::indices;
    for (const auto& i : splitCommas(list)) {
      std::size_t used = 0;
      long n = -1;
      try {
        n = std::stol(i, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (i.empty() || used != i.size() || n < 0 || n > 100000000 || i.front() == '+') {
        error = "--supports indices: '" + i + "' is not a node index (an integer ≥ 0)";
        return std::nullopt;
      }
      s.indices.push_back(static_cast<int>(n));
    }
    return s;
  }
  error = "--supports must be corner-edges, faces:FACE,… or indices:I,…, got '" + text + "'";
  return std::nullopt;
}

std::string selectorText(const engine::SupportSelector& s) {
  if (s.kind == engine::SupportSelector::Kind::cornerEdges) return "corner-edges";
  std::string t = engine::toString(s.kind);
  const auto join = [&t](const auto& items) {
    t += ':';
    for (size_t i = 0; i < items.size(); ++i) {
      if (i) t += ',';
      if constexpr (std::is_same_v<std::decay_t<decltype(items[i])>, int>) t += std::to_string(items[i]);
      else t += items[i];
    }
  };
  if (s.kind == engine::SupportSelector::Kind::faces) join(s.faces);
  if (s.kind == engine::SupportSelector::Kind::indices) join(s.indices);
  return t;
}

}  // namespace

Command planCommand() {
  Command c;
  c.name = "plan";
  c.summary = "plan a case from a CT of the phantom: segment, mesh, trajectory from the thread, supports; save it";
  c.usage = "CT";
  c.options = {{"out", true, false, "the case folder to write (conventionally NAME.nscase; its name is the case's)", "CASE"},
               {"target-tets", true, false, "CGAL mesher (the default): element count to aim at, 2500 … 50000 (default 10000)", "N"},
               {"box", false, false,
                "the structured 24×6×3 box mesh of the foam's bounds (2592 elements) instead; refused for a foam "
                "that is not aligned with the image's axes"},
               {"supports", true, false,
                "the nodes held fixed: corner-edges (the default, the paper's clamping: the four edges along the "
                "foam's thickness), faces:FACE,… of the foam's oriented box (length-, length+, width-, width+, "
                "thickness-, thickness+; e.g. faces:length-,thickness-) or indices:I,… (node indices, e.g. "
                "indices:0,5,9); other selectors can be written into the case file",
                "SELECTOR"},
               {"series", true, false, "the series to read when a DICOM folder holds several", "UID"},
               {"recursive", false, false, "look for DICOM files in subfolders too"},
               {"json", false, false, "print one JSON object"}};
  c.minPositional = 1;
  c.maxPositional = 1;
  c.run = [](const ParsedArgs& args) {
    const auto out = args.value("out");
    if (!out || out->empty()) return usageError("plan", "--out CASE is required");
    io::CasePlanningOptions options;
    options.parameters.cgalMesher = !args.has("box");
    if (args.has("box") && args.has("target-tets")) return usageError("plan", "--box and --target-tets exclude each other");
    if (const auto t = args.value("target-tets")) {
      const auto n = integerIn(*t, 2500, 50000);
      if (!n) return usageError("plan", "--target-tets needs an integer 2500 … 50000, got '" + *t + "'");
      options.parameters.targetTets = *n;
    }
    if (const auto s = args.value("supports")) {
      std::string error;
      auto selector = parseSupports(*s, error);
      if (!selector) return usageError("plan", error);
      options.supports = std::move(*selector);
    }
    // The case's name: its folder's, without .nscase.
    std::filesystem::path folder = std::filesystem::path(*out).lexically_normal();
    if (folder.filename().empty()) folder = folder.parent_path();
    options.name = folder.extension() == ".nscase" ? folder.stem().string() : folder.filename().string();

    const std::string path = args.positional().front();
    io::ImportOptions importOptions;
    importOptions.seriesUid = args.value("series").value_or("");
    importOptions.recursive = args.has("recursive");
    auto volume = io::importImage(path, importOptions);
    if (!volume) return commandFailure("plan", volume.error());
    auto plan = io::planCase(*volume, options);
    if (!plan) {
      std::string message = path + ": " + plan.error();
      if (args.has("box") && plan.error().find("CGAL mesher") != std::string::npos) message += " (plan without --box, or with --target-tets N)";
      return commandFailure("plan", message);
    }
    const io::Case& planned = plan->plannedCase;
    if (auto st = io::saveCase(planned, *out); !st) return commandFailure("plan", st.error());

    std::vector<std::string> warnings = volume->metadata.warnings;
    warnings.insert(warnings.end(), plan->warnings.begin(), plan->warnings.end());
    const io::TrajectoryMetrics metrics = io::measureTrajectory(planned.trajectory.curve, planned.obstacles);
    const engine::TetMesh& mesh = *planned.mesh;
    nlohmann::json j;
    j["case"] = *out;
    j["name"] = planned.name;
    j["input"] = path;
    j["format"] = planned.image.format;
    j["mesher"] = planned.parameters.cgalMesher ? "cgal" : "box";
    if (planned.parameters.cgalMesher) {
      j["target_tets"] = planned.parameters.targetTets;
      j["cell_size_mm"] = plan->cellSizeMm;
      j["passes"] = plan->meshPasses;
    } else {
      j["box_cells"] = planned.parameters.boxCells;
    }
    j["tets"] = mesh.tetCount();
    j["nodes"] = mesh.nodeCount();
    j["markers"] = planned.markers.size();
    j["obstacles"] = planned.obstacles.size();
    j["surface_triangles"] = planned.surface ? planned.surface->triangles.size() : 0;
    j["supports"] = plan->supportNodes.size();
    j["supports_selector"] = selectorText(planned.model.supports);
    j["trajectory"] = {{"source", "thread"},
                       {"length_mm", metrics.lengthMm},
                       {"control_points", planned.trajectory.controlPoints.size()},
                       {"curve_points", planned.trajectory.curve.size()},
                       {"points_outside_mesh", planned.trajectory.pointsOutsideMesh},
                       {"max_curvature_per_mm", metrics.maxCurvature}};
    if (std::isfinite(metrics.minClearanceMm)) j["trajectory"]["min_clearance_mm"] = metrics.minClearanceMm;
    j["warnings"] = warnings;
    if (args.has("json")) {
      std::cout << jsonText(j, 2) << '\n';
    } else {
      std::cout << "Planned " << path << " into " << *out << " (case '" << planned.name << "', "
                << j["mesher"].get<std::string>() << " mesher):\n"
                << "  tetrahedra   " << mesh.tetCount() << " on " << mesh.nodeCount() << " nodes\n"
                << "  markers      " << planned.markers.size() << '\n'
                << "  obstacles    " << planned.obstacles.size() << '\n'
                << "  supports     " << plan->supportNodes.size() << " nodes (" << selectorText(planned.model.supports)
                << ")\n"
                << "  trajectory   " << metrics.lengthMm << " mm from the thread, "
                << planned.trajectory.controlPoints.size() << " control points, " << planned.trajectory.curve.size()
                << " curve points, " << planned.trajectory.pointsOutsideMesh << " outside the mesh\n";
      if (std::isfinite(metrics.minClearanceMm))
        std::cout << "  clearance    " << metrics.minClearanceMm << " mm to the nearest obstacle\n";
      for (const auto& w : warnings) std::cout << "  warning: " << w << '\n';
    }
    return kExitOk;
  };
  return c;
}

}  // namespace needlesteer::cli
