// needlesteer-cli mesh PATH --out DIR: segment a CT of the phantom and mesh it into the FE model; or mesh a
// label image that `segment` wrote (labels.nrrd, with geometry.json beside it) without segmenting again.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "needlesteer/io/imaging/image_import.hpp"
#include "needlesteer/io/imaging/label_image_file.hpp"
#include "needlesteer/io/meshing/meshing.hpp"
#include "needlesteer/io/meshing/tet_mesh_file.hpp"
#include "needlesteer/io/imaging/segmentation.hpp"

namespace needlesteer::cli {

namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

nlohmann::json qualityJson(const io::MeshQuality& q) {
  return {{"nodes", q.nodes},
          {"tets", q.tets},
          {"dihedral_deg", {{"min", q.minDihedralDeg}, {"max", q.maxDihedralDeg}}},
          {"dihedral_histogram_10deg", q.dihedralHistogram},
          {"radius_edge", {{"min", q.minRadiusEdge}, {"max", q.maxRadiusEdge}, {"mean", q.meanRadiusEdge}}},
          {"radius_edge_histogram", q.radiusEdgeHistogram},
          {"volume_m3", {{"min", q.minVolume}, {"max", q.maxVolume}, {"total", q.totalVolume}}}};
}

}  // namespace

Command meshCommand() {
  Command c;
  c.name = "mesh";
  c.summary = "segment a CT of the phantom (or read segment's labels.nrrd) and mesh it: tetrahedra, surface, markers, trajectory";
  c.usage = "PATH";
  c.options = {{"out", true, false, "the folder to write mesh.vtu, surface.stl/.vtp and handover.json into", "DIR"},
               {"target-tets", true, false, "element count to aim at, 2500 … 50000 (default 10000)", "N"},
               {"box", false, false, "the structured 24×6×3 box mesh of the foam's bounds (2592 elements)"},
               {"series", true, false, "the series to read when a DICOM folder holds several", "UID"},
               {"json", false, false, "print one JSON object"}};
  c.minPositional = 1;
  c.maxPositional = 1;
  c.run = [](const ParsedArgs& args) {
    const auto out = args.value("out");
    if (!out || out->empty()) return usageError("mesh", "--out DIR is required");
    io::TetMeshingOptions meshing;
    if (const auto t = args.value("target-tets")) {
      const auto n = integerIn(*t, 2500, 50000);
      if (!n) return usageError("mesh", "--target-tets needs an integer 2500 … 50000, got '" + *t + "'");
      meshing.targetTets = *n;
    }
    const bool box = args.has("box");
    if (box && args.has("target-tets")) return usageError("mesh", "--box and --target-tets exclude each other");
    const std::string path = args.positional().front();
    io::ImportOptions options;
    options.seriesUid = args.value("series").value_or("");
    auto t0 = std::chrono::steady_clock::now();
    auto volume = io::importImage(path, options);
    if (!volume) return commandFailure("mesh", volume.error());
    const double tImport = since(t0);
    t0 = std::chrono::steady_clock::now();
    // A label image is meshed as it is, with the markers and centerline of the geometry.json beside it.
    io::LabelImage labels;
    std::array<double, 3> boundsMin{}, boundsMax{};
    std::vector<std::array<double, 3>> markers, centerline;
    std::vector<std::string> warnings;
    std::string geometryPath;
    const bool fromLabels = io::isLabelVolume(*volume);
    if (fromLabels) {
      auto li = io::labelImageFromVolume(*volume);
      if (!li) return commandFailure("mesh", path + ": " + li.error());
      labels = std::move(li).value();
      const std::filesystem::path geometry = std::filesystem::path(path).parent_path() / "geometry.json";
      std::error_code gec;
      if (std::filesystem::is_regular_file(geometry, gec)) {
        geometryPath = geometry.string();
        auto g = io::readSegmentationGeometry(geometryPath);
        if (!g) return commandFailure("mesh", g.error());
        boundsMin = g->foamBoundsMin;
        boundsMax = g->foamBoundsMax;
        markers = std::move(g->markers);
        centerline = std::move(g->centerline);
      } else {
        auto b = io::tissueBounds(labels);
        if (!b) return commandFailure("mesh", path + ": " + b.error());
        boundsMin = (*b)[0];
        boundsMax = (*b)[1];
        warnings.push_back("no geometry.json beside the label image: no markers or trajectory to bind");
      }
    } else {
      auto seg = io::segment(*volume);
      if (!seg) return commandFailure("mesh", path + ": " + seg.error());
      labels = std::move(seg->labels);
      boundsMin = seg->foam.boundsMin;
      boundsMax = seg->foam.boundsMax;
      for (const auto& m : seg->markers) markers.push_back(m.centroid);
      centerline = std::move(seg->centerline);
      warnings = std::move(seg->warnings);
    }
    const double tSegment = since(t0);
    t0 = std::chrono::steady_clock::now();
    engine::TetMesh mesh;
    nlohmann::json j;
    j["input"] = fromLabels ? "labels" : "ct";
    if (fromLabels) j["geometry"] = geometryPath;
    if (box) {
      auto m = io::boxTetMesh(boundsMin, boundsMax);
      if (!m) return commandFailure("mesh", m.error());
      mesh = std::move(m).value();
      j["mesher"] = "box";
    } else {
      auto m = io::meshLabelImage(labels, meshing);
      if (!m) return commandFailure("mesh", path + ": " + m.error());
      mesh = std::move(m->mesh);
      j["mesher"] = "cgal";
      j["target_tets"] = meshing.targetTets;
      j["cell_size_mm"] = m->cellSize;
      j["passes"] = m->passes;
    }
    const double tTets = since(t0);
    t0 = std::chrono::steady_clock::now();
    io::SurfaceOptions surfaceOptions;
    surfaceOptions.targetReduction = 0.9;  // a 0.5 mm CT gives ~10⁵ triangles before decimation
    auto surface = io::extractSurface(labels, surfaceOptions);
    if (!surface) return commandFailure("mesh", path + ": " + surface.error());
    const double tSurface = since(t0);
    const io::MeshHandOver h = io::bindToMesh(mesh, markers, centerline);

    std::error_code ec;
    std::filesystem::create_directories(*out, ec);
    if (ec) return commandFailure("mesh", "cannot create '" + *out + "': " + ec.message());
    const std::filesystem::path dir(*out);
    const std::string vtu = (dir / "mesh.vtu").string(), stl = (dir / "surface.stl").string(),
                      vtp = (dir / "surface.vtp").string(), hand = (dir / "handover.json").string();
    if (auto st = io::writeVtuTetMesh(mesh, vtu); !st) return commandFailure("mesh", st.error());
    if (auto st = io::writeSurfaceStl(*surface, stl); !st) return commandFailure("mesh", st.error());
    if (auto st = io::writeSurfaceVtp(*surface, vtp); !st) return commandFailure("mesh", st.error());
    {
      nlohmann::json hj;
      hj["units"] = "m";
      hj["markers"] = nlohmann::json::array();
      for (const auto& sp : h.markers) {
        hj["markers"].push_back({{"triangle", sp.triangle},
                                 {"nodes", sp.nodes},
                                 {"weights", sp.weights},
                                 {"point", {sp.point[0], sp.point[1], sp.point[2]}},
                                 {"distance", sp.distance}});
      }
      hj["trajectory"] = nlohmann::json::array();
      for (const auto& e : h.trajectory) {
        hj["trajectory"].push_back({{"tet", e.tet}, {"nodes", e.nodes}, {"weights", e.weights}});
      }
      std::ofstream f(hand);
      f << jsonText(hj, 1) << '\n';
      if (!f) return commandFailure("mesh", "cannot write '" + hand + "'");
    }
    const io::MeshQuality q = io::meshQuality(mesh);
    std::map<std::string, int> regions;
    for (int t = 0; t < mesh.tetCount(); ++t) ++regions[std::to_string(mesh.region(t))];
    j["nodes"] = mesh.nodeCount();
    j["tets"] = mesh.tetCount();
    j["regions"] = regions;
    j["quality"] = qualityJson(q);
    j["surface"] = {{"points", surface->points.size()}, {"triangles", surface->triangles.size()}};
    j["markers_bound"] = h.markers.size();
    j["trajectory_embedded"] = h.trajectory.size();
    j["trajectory_outside"] = h.trajectoryOutside;
    j["trajectory_snapped"] = h.trajectorySnapped;
    j["files"] = {{"mesh", vtu}, {"surface_stl", stl}, {"surface_vtp", vtp}, {"handover", hand}};
    j["timings_s"] = {{"import", tImport}, {"segment", tSegment}, {"tetrahedra", tTets}, {"surface", tSurface}};
    j["warnings"] = warnings;
    if (args.has("json")) {
      std::cout << jsonText(j, 2) << '\n';
    } else {
      std::cout << "Meshed " << path << " (" << j["mesher"].get<std::string>()
                << (fromLabels ? ", from the label image" : ", segmented") << "):\n"
                << "  tetrahedra   " << mesh.tetCount() << " on " << mesh.nodeCount() << " nodes, "
                << q.totalVolume * 1e9 << " mm³\n"
                << "  dihedral     " << q.minDihedralDeg << " … " << q.maxDihedralDeg << "°\n"
                << "  radius-edge  " << q.minRadiusEdge << " … " << q.maxRadiusEdge << " (mean " << q.meanRadiusEdge
                << ")\n"
                << "  surface      " << surface->triangles.size() << " triangles\n"
                << "  markers      " << h.markers.size() << " bound to the surface\n"
                << "  trajectory   " << h.trajectory.size() << " points embedded, " << h.trajectoryOutside
                << " outside\n"
                << "  files        " << vtu << ", " << stl << ", " << vtp << ", " << hand << '\n';
      for (const auto& w : warnings) std::cout << "  warning: " << w << '\n';
    }
    return kExitOk;
  };
  return c;
}

}  // namespace needlesteer::cli
