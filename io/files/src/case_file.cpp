#include "needlesteer/io/files/case_file.hpp"

#include "case_model_json.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include "needlesteer/io/meshing/tet_mesh_file.hpp"

namespace needlesteer::io {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr const char* kFormat = "needlesteer.case";
constexpr const char* kJsonName = "case.json";
constexpr const char* kLabelsName = "labels.nrrd";
constexpr const char* kSurfaceName = "surface.vtp";
constexpr const char* kMeshName = "mesh.vtu";

// A failure while reading: the message is complete (file and reason).
struct CaseError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Comparison helpers -------------------------------------------------------------------------------------

bool sameEmbedded(const engine::EmbeddedPoint& a, const engine::EmbeddedPoint& b) {
  return a.tet == b.tet && a.nodes == b.nodes && a.weights == b.weights;
}

bool sameLabels(const LabelImage& a, const LabelImage& b) {
  return a.size == b.size && a.spacing == b.spacing && a.origin == b.origin && a.direction == b.direction &&
         a.labels == b.labels;
}

bool sameSurface(const SurfaceMesh& a, const SurfaceMesh& b) { return a.points == b.points && a.triangles == b.triangles; }

bool sameMesh(const engine::TetMesh& a, const engine::TetMesh& b) {
  if (a.nodes.size() != b.nodes.size() || a.tets != b.tets || a.regions != b.regions) return false;
  for (size_t i = 0; i < a.nodes.size(); ++i)
    if (a.nodes[i].x() != b.nodes[i].x() || a.nodes[i].y() != b.nodes[i].y() || a.nodes[i].z() != b.nodes[i].z())
      return false;
  return true;
}

template <typename T>
std::string firstIndex(const std::string& name, const std::vector<T>& a, const std::vector<T>& b) {
  if (a.size() != b.size()) return name + ".size";
  for (size_t i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i])) return name + "[" + std::to_string(i) + "]";
  return {};
}

// JSON writing -------------------------------------------------------------------------------------------

json point(const PointMm& p) { return json::array({p[0], p[1], p[2]}); }

json points(const std::vector<PointMm>& ps) {
  json out = json::array();
  for (const auto& p : ps) out.push_back(point(p));
  return out;
}

template <typename A>
json numbers(const A& a) {
  json out = json::array();
  for (const auto& v : a) out.push_back(v);
  return out;
}

const char* sourceName(TrajectorySource s) {
  switch (s) {
    case TrajectorySource::Thread: return "thread";
    case TrajectorySource::Manual: return "manual";
    case TrajectorySource::None: break;
  }
  return "none";
}

// Labels as NRRD (attached header, raw uint8), readable by 3D Slicer and ITK; case.json holds the geometry.
void writeLabelsNrrd(const LabelImage& im, const fs::path& path) {
  std::ofstream out(path, std::ios::binary);
  std::ostringstream h;
  h.precision(17);
  h << "NRRD0004\n# NeedleSteer case labels: 0 air, 1 foam, 2 thread, 3 marker, 4 obstacle\n"
    << "type: uint8\ndimension: 3\nspace: left-posterior-superior\n"
    << "sizes: " << im.size[0] << " " << im.size[1] << " " << im.size[2] << "\nspace directions:";
  for (int c = 0; c < 3; ++c)
    h << " (" << im.direction[0 * 3 + c] * im.spacing[c] << "," << im.direction[1 * 3 + c] * im.spacing[c] << ","
      << im.direction[2 * 3 + c] * im.spacing[c] << ")";
  h << "\nkinds: domain domain domain\nendian: little\nencoding: raw\nspace origin: (" << im.origin[0] << ","
    << im.origin[1] << "," << im.origin[2] << ")\n\n";
  const std::string header = h.str();
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  out.write(reinterpret_cast<const char*>(im.labels.data()), static_cast<std::streamsize>(im.labels.size()));
  if (!out) throw CaseError(path.string() + ": cannot write the file");
}

std::vector<std::uint8_t> readLabelsNrrd(const fs::path& path, const std::array<int, 3>& size) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CaseError(path.string() + ": no such file (case.json names it)");
  std::string line;
  std::getline(in, line);
  if (line.rfind("NRRD", 0) != 0) throw CaseError(path.string() + ": not a NRRD file");
  std::string sizes, type, encoding;
  while (std::getline(in, line) && !line.empty()) {
    if (line.rfind("sizes:", 0) == 0) sizes = line.substr(6);
    if (line.rfind("type:", 0) == 0) type = line.substr(5);
    if (line.rfind("encoding:", 0) == 0) encoding = line.substr(9);
  }
  std::istringstream s(sizes);
  std::array<int, 3> n{-1, -1, -1};
  s >> n[0] >> n[1] >> n[2];
  if (n != size)
    throw CaseError(path.string() + ": sizes '" + sizes + "' differ from case.json's " + std::to_string(size[0]) + " " +
                    std::to_string(size[1]) + " " + std::to_string(size[2]));
  if (type.find("uint8") == std::string::npos || encoding.find("raw") == std::string::npos)
    throw CaseError(path.string() + ": must be type uint8, encoding raw (got '" + type + "', '" + encoding + "')");
  std::vector<std::uint8_t> labels(static_cast<size_t>(size[0]) * size[1] * size[2]);
  in.read(reinterpret_cast<char*>(labels.data()), static_cast<std::streamsize>(labels.size()));
  if (in.gcount() != static_cast<std::streamsize>(labels.size()))
    throw CaseError(path.string() + ": truncated: " + std::to_string(in.gcount()) + " of " +
                    std::to_string(labels.size()) + " voxels");
  return labels;
}

json caseJson(const Case& c) {
  json j;
  j["format"] = kFormat;
  j["version"] = kCaseSchemaVersion;
  j["name"] = c.name;
  const CaseImage& im = c.image;
  j["image"] = {{"path", im.path},           {"series_uid", im.seriesUid},   {"format", im.format},
                {"description", im.description}, {"size", numbers(im.size)}, {"spacing", numbers(im.spacing)},
                {"origin", numbers(im.origin)}, {"direction", numbers(im.direction)}};
  if (c.labels) {
    const LabelImage& l = *c.labels;
    j["labels"] = {{"file", kLabelsName},          {"size", numbers(l.size)},      {"spacing", numbers(l.spacing)},
                   {"origin", numbers(l.origin)}, {"direction", numbers(l.direction)}};
  } else {
    j["labels"] = nullptr;
  }
  j["thread_centerline"] = points(c.threadCenterline);
  j["markers"] = points(c.markers);
  j["obstacles"] = json::array();
  for (const auto& o : c.obstacles)
    j["obstacles"].push_back({{"centre", point(o.centre)}, {"radius", o.radius}, {"z_min", o.zMin}, {"z_max", o.zMax}});
  if (c.surface) {
    j["surface"] = {{"file", kSurfaceName}, {"points", c.surface->points.size()}, {"triangles", c.surface->triangles.size()}};
  } else {
    j["surface"] = nullptr;
  }
  if (c.mesh) {
    j["mesh"] = {{"file", kMeshName},
                 {"nodes", c.mesh->nodes.size()},
                 {"tets", c.mesh->tets.size()},
                 {"has_regions", !c.mesh->regions.empty()},
                 {"units", "m"}};
  } else {
    j["mesh"] = nullptr;
  }
  json t;
  t["source"] = sourceName(c.trajectory.source);
  t["control_points"] = points(c.trajectory.controlPoints);
  t["curve"] = points(c.trajectory.curve);
  t["embedding"] = json::array();
  for (const auto& e : c.trajectory.embedding)
    t["embedding"].push_back({{"tet", e.tet}, {"nodes", numbers(e.nodes)}, {"weights", numbers(e.weights)}});
  t["points_outside_mesh"] = c.trajectory.pointsOutsideMesh;
  j["trajectory"] = t;
  const CaseParameters& p = c.parameters;
  j["parameters"] = {{"foam_threshold_hu", p.foamThresholdHu},
                     {"bright_threshold_hu", p.brightThresholdHu},
                     {"obstacle_min_hu", p.obstacleMinHu},
                     {"mesher", p.cgalMesher ? "cgal" : "box"},
                     {"target_tets", p.targetTets},
                     {"box_cells", numbers(p.boxCells)},
                     {"curve_step_mm", p.curveStep},
                     {"tissue_E", p.tissueE},
                     {"tissue_nu", p.tissueNu},
                     {"mu_n", p.muN},
                     {"d_n", p.dN},
                     {"max_commands", p.maxCommands}};
  j["model"] = caseModelJson(c.model);
  return j;
}

// JSON reading: every accessor names the file and the JSON path of what is wrong ---------------------------

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& where, const std::string& why) const {
    throw CaseError(file_ + ": " + where + ": " + why);
  }
  const json& at(const json& j, const std::string& key, const std::string& where) const {
    if (!j.is_object()) fail(where, "must be an object");
    auto it = j.find(key);
    if (it == j.end()) fail(where + "/" + key, "missing");
    return *it;
  }
  double number(const json& j, const std::string& where) const {
    if (!j.is_number()) fail(where, "must be a number, got " + std::string(j.type_name()));
    return j.get<double>();
  }
  int integer(const json& j, const std::string& where) const {
    if (!j.is_number_integer()) fail(where, "must be an integer, got " + std::string(j.type_name()));
    return j.get<int>();
  }
  std::string string(const json& j, const std::string& where) const {
    if (!j.is_string()) fail(where, "must be a string, got " + std::string(j.type_name()));
    return j.get<std::string>();
  }
  bool boolean(const json& j, const std::string& where) const {
    if (!j.is_boolean()) fail(where, "must be true or false, got " + std::string(j.type_name()));
    return j.get<bool>();
  }
  template <typename T, size_t N>
  std::array<T, N> fixed(const json& j, const std::string& where) const {
    if (!j.is_array() || j.size() != N) fail(where, "must be an array of " + std::to_string(N) + " numbers");
    std::array<T, N> out{};
    for (size_t i = 0; i < N; ++i) {
      const std::string w = where + "/" + std::to_string(i);
      if constexpr (std::is_integral_v<T>) out[i] = integer(j[i], w);
      else out[i] = number(j[i], w);
    }
    return out;
  }
  std::vector<PointMm> pointList(const json& j, const std::string& where) const {
    if (!j.is_array()) fail(where, "must be an array of [x, y, z] points");
    std::vector<PointMm> out;
    for (size_t i = 0; i < j.size(); ++i) out.push_back(fixed<double, 3>(j[i], where + "/" + std::to_string(i)));
    return out;
  }
  double num(const json& o, const std::string& key, const std::string& where) const {
    return number(at(o, key, where), where + "/" + key);
  }
  int integer(const json& o, const std::string& key, const std::string& where) const {
    return integer(at(o, key, where), where + "/" + key);
  }
  std::string str(const json& o, const std::string& key, const std::string& where) const {
    return string(at(o, key, where), where + "/" + key);
  }

 private:
  std::string file_;
};

SurfaceMesh readSurface(const fs::path& path, size_t points, size_t triangles) {
  if (!fs::is_regular_file(path)) throw CaseError(path.string() + ": no such file (case.json names it)");
  vtkNew<vtkXMLPolyDataReader> reader;
  if (!reader->CanReadFile(path.string().c_str()))
    throw CaseError(path.string() + ": not a VTK XML polydata (.vtp) file");
  reader->SetFileName(path.string().c_str());
  reader->Update();
  vtkPolyData* pd = reader->GetOutput();
  if (pd == nullptr || pd->GetPoints() == nullptr) throw CaseError(path.string() + ": VTK could not read the file");
  SurfaceMesh s;
  for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i) {
    double x[3];
    pd->GetPoint(i, x);
    s.points.push_back({x[0], x[1], x[2]});
  }
  vtkCellArray* polys = pd->GetPolys();
  vtkNew<vtkIdList> ids;
  for (polys->InitTraversal(); polys->GetNextCell(ids) != 0;) {
    if (ids->GetNumberOfIds() != 3) throw CaseError(path.string() + ": a polygon is not a triangle");
    s.triangles.push_back({static_cast<int>(ids->GetId(0)), static_cast<int>(ids->GetId(1)), static_cast<int>(ids->GetId(2))});
  }
  if (s.points.size() != points || s.triangles.size() != triangles)
    throw CaseError(path.string() + ": has " + std::to_string(s.points.size()) + " points and " +
                    std::to_string(s.triangles.size()) + " triangles, case.json says " + std::to_string(points) +
                    " and " + std::to_string(triangles));
  return s;
}

// Read here rather than with readVtuTetMesh: that one renumbers the regions 0, 1, ..., and the case keeps
// the labels (1 foam, 4 obstacle) as the mesher wrote them.
engine::TetMesh readMesh(const fs::path& path, size_t nodes, size_t tets, bool hasRegions) {
  if (!fs::is_regular_file(path)) throw CaseError(path.string() + ": no such file (case.json names it)");
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  if (!reader->CanReadFile(path.string().c_str()))
    throw CaseError(path.string() + ": not a VTK XML unstructured grid (.vtu) file");
  reader->SetFileName(path.string().c_str());
  reader->Update();
  vtkUnstructuredGrid* grid = reader->GetOutput();
  if (grid == nullptr || grid->GetPoints() == nullptr) throw CaseError(path.string() + ": VTK could not read the file");
  engine::TetMesh m;
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i) {
    double x[3];
    grid->GetPoint(i, x);
    m.nodes.emplace_back(x[0], x[1], x[2]);
  }
  vtkDataArray* region = grid->GetCellData()->GetArray("region");
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) {
    grid->GetCellPoints(c, ids);
    if (grid->GetCellType(c) != 10 || ids->GetNumberOfIds() != 4)  // VTK_TETRA
      throw CaseError(path.string() + ": cell " + std::to_string(c) + " is not a tetrahedron");
    m.tets.push_back({static_cast<int>(ids->GetId(0)), static_cast<int>(ids->GetId(1)), static_cast<int>(ids->GetId(2)),
                      static_cast<int>(ids->GetId(3))});
    if (hasRegions) {
      if (region == nullptr) throw CaseError(path.string() + ": no cell array 'region'");
      m.regions.push_back(static_cast<int>(region->GetTuple1(c)));
    }
  }
  if (m.nodes.size() != nodes || m.tets.size() != tets)
    throw CaseError(path.string() + ": has " + std::to_string(m.nodes.size()) + " nodes and " +
                    std::to_string(m.tets.size()) + " tetrahedra, case.json says " + std::to_string(nodes) + " and " +
                    std::to_string(tets));
  return m;
}

Case parseCase(const json& j, const fs::path& folder, const std::string& file) {
  const Reader r(file);
  if (!j.is_object()) r.fail("/", "must be an object");
  if (!j.contains("format") || !j["format"].is_string() || j["format"].get<std::string>() != kFormat)
    r.fail("/format", std::string("must be \"") + kFormat + "\": not a NeedleSteer case");
  const int version = r.integer(j, "version", "");
  if (version != kCaseSchemaVersion)
    r.fail("/version", "schema version " + std::to_string(version) + " is not supported (this NeedleSteer reads version " +
                           std::to_string(kCaseSchemaVersion) + ")");
  Case c;
  c.name = r.str(j, "name", "");
  {
    const json& im = r.at(j, "image", "");
    c.image.path = r.str(im, "path", "/image");
    c.image.seriesUid = r.str(im, "series_uid", "/image");
    c.image.format = r.str(im, "format", "/image");
    c.image.description = r.str(im, "description", "/image");
    c.image.size = r.fixed<int, 3>(r.at(im, "size", "/image"), "/image/size");
    c.image.spacing = r.fixed<double, 3>(r.at(im, "spacing", "/image"), "/image/spacing");
    c.image.origin = r.fixed<double, 3>(r.at(im, "origin", "/image"), "/image/origin");
    c.image.direction = r.fixed<double, 9>(r.at(im, "direction", "/image"), "/image/direction");
  }
  if (const json& l = r.at(j, "labels", ""); !l.is_null()) {
    LabelImage im;
    im.size = r.fixed<int, 3>(r.at(l, "size", "/labels"), "/labels/size");
    for (int n : im.size)
      if (n <= 0 || n > 100000) r.fail("/labels/size", "must be positive");
    im.spacing = r.fixed<double, 3>(r.at(l, "spacing", "/labels"), "/labels/spacing");
    im.origin = r.fixed<double, 3>(r.at(l, "origin", "/labels"), "/labels/origin");
    im.direction = r.fixed<double, 9>(r.at(l, "direction", "/labels"), "/labels/direction");
    im.labels = readLabelsNrrd(folder / r.str(l, "file", "/labels"), im.size);
    c.labels = std::move(im);
  }
  c.threadCenterline = r.pointList(r.at(j, "thread_centerline", ""), "/thread_centerline");
  c.markers = r.pointList(r.at(j, "markers", ""), "/markers");
  const json& obs = r.at(j, "obstacles", "");
  if (!obs.is_array()) r.fail("/obstacles", "must be an array");
  for (size_t i = 0; i < obs.size(); ++i) {
    const std::string w = "/obstacles/" + std::to_string(i);
    CaseObstacle o;
    o.centre = r.fixed<double, 3>(r.at(obs[i], "centre", w), w + "/centre");
    o.radius = r.num(obs[i], "radius", w);
    o.zMin = r.num(obs[i], "z_min", w);
    o.zMax = r.num(obs[i], "z_max", w);
    c.obstacles.push_back(o);
  }
  if (const json& s = r.at(j, "surface", ""); !s.is_null())
    c.surface = readSurface(folder / r.str(s, "file", "/surface"), static_cast<size_t>(r.integer(s, "points", "/surface")),
                            static_cast<size_t>(r.integer(s, "triangles", "/surface")));
  if (const json& m = r.at(j, "mesh", ""); !m.is_null())
    c.mesh = readMesh(folder / r.str(m, "file", "/mesh"), static_cast<size_t>(r.integer(m, "nodes", "/mesh")),
                      static_cast<size_t>(r.integer(m, "tets", "/mesh")),
                      r.boolean(r.at(m, "has_regions", "/mesh"), "/mesh/has_regions"));
  {
    const json& t = r.at(j, "trajectory", "");
    const std::string source = r.str(t, "source", "/trajectory");
    if (source == "thread") c.trajectory.source = TrajectorySource::Thread;
    else if (source == "manual") c.trajectory.source = TrajectorySource::Manual;
    else if (source == "none") c.trajectory.source = TrajectorySource::None;
    else r.fail("/trajectory/source", "must be \"thread\", \"manual\" or \"none\", got \"" + source + "\"");
    c.trajectory.controlPoints = r.pointList(r.at(t, "control_points", "/trajectory"), "/trajectory/control_points");
    c.trajectory.curve = r.pointList(r.at(t, "curve", "/trajectory"), "/trajectory/curve");
    const json& e = r.at(t, "embedding", "/trajectory");
    if (!e.is_array()) r.fail("/trajectory/embedding", "must be an array");
    const int nodeCount = c.mesh ? c.mesh->nodeCount() : 0;
    for (size_t i = 0; i < e.size(); ++i) {
      const std::string w = "/trajectory/embedding/" + std::to_string(i);
      engine::EmbeddedPoint p;
      p.tet = r.integer(e[i], "tet", w);
      p.nodes = r.fixed<int, 4>(r.at(e[i], "nodes", w), w + "/nodes");
      p.weights = r.fixed<double, 4>(r.at(e[i], "weights", w), w + "/weights");
      if (p.tet >= 0)
        for (int n : p.nodes)
          if (n < 0 || n >= nodeCount) r.fail(w + "/nodes", "node " + std::to_string(n) + " is not in the mesh");
      c.trajectory.embedding.push_back(p);
    }
    if (!c.trajectory.embedding.empty() && c.trajectory.embedding.size() != c.trajectory.curve.size())
      r.fail("/trajectory/embedding", "must have one entry per curve point");
    c.trajectory.pointsOutsideMesh = r.integer(t, "points_outside_mesh", "/trajectory");
  }
  {
    const json& p = r.at(j, "parameters", "");
    const std::string w = "/parameters";
    CaseParameters& q = c.parameters;
    q.foamThresholdHu = r.num(p, "foam_threshold_hu", w);
    q.brightThresholdHu = r.num(p, "bright_threshold_hu", w);
    q.obstacleMinHu = r.num(p, "obstacle_min_hu", w);
    const std::string mesher = r.str(p, "mesher", w);
    if (mesher != "cgal" && mesher != "box") r.fail(w + "/mesher", "must be \"box\" or \"cgal\", got \"" + mesher + "\"");
    q.cgalMesher = mesher == "cgal";
    q.targetTets = r.integer(p, "target_tets", w);
    q.boxCells = r.fixed<int, 3>(r.at(p, "box_cells", w), w + "/box_cells");
    q.curveStep = r.num(p, "curve_step_mm", w);
    if (!(q.curveStep > 0)) r.fail(w + "/curve_step_mm", "must be > 0");
    q.tissueE = r.num(p, "tissue_E", w);
    q.tissueNu = r.num(p, "tissue_nu", w);
    q.muN = r.num(p, "mu_n", w);
    q.dN = r.num(p, "d_n", w);
    q.maxCommands = r.integer(p, "max_commands", w);
  }
  if (j.contains("model")) {  // cases saved before it read as the defaults
    auto m = parseCaseModelJson(j["model"], "/model");
    if (!m) {  // "path: why"
      const std::size_t colon = m.error().find(": ");
      r.fail(m.error().substr(0, colon), colon == std::string::npos ? "invalid" : m.error().substr(colon + 2));
    }
    c.model = *m;
  }
  return c;
}

bool allFinite(const Case& c) {
  auto finite = [](const std::vector<PointMm>& ps) {
    return std::all_of(ps.begin(), ps.end(), [](const PointMm& p) {
      return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
    });
  };
  return finite(c.threadCenterline) && finite(c.markers) && finite(c.trajectory.controlPoints) &&
         finite(c.trajectory.curve);
}

}  // namespace

// Comparison -------------------------------------------------------------------------------------------

bool CaseTrajectory::operator==(const CaseTrajectory& o) const {
  if (source != o.source || controlPoints != o.controlPoints || curve != o.curve ||
      pointsOutsideMesh != o.pointsOutsideMesh || embedding.size() != o.embedding.size())
    return false;
  for (size_t i = 0; i < embedding.size(); ++i)
    if (!sameEmbedded(embedding[i], o.embedding[i])) return false;
  return true;
}

std::string firstDifference(const Case& a, const Case& b) {
  if (a.name != b.name) return "name";
  if (!(a.image == b.image)) return "image";
  if (a.labels.has_value() != b.labels.has_value() || (a.labels && !sameLabels(*a.labels, *b.labels))) return "labels";
  if (auto d = firstIndex("threadCenterline", a.threadCenterline, b.threadCenterline); !d.empty()) return d;
  if (auto d = firstIndex("markers", a.markers, b.markers); !d.empty()) return d;
  if (auto d = firstIndex("obstacles", a.obstacles, b.obstacles); !d.empty()) return d;
  if (a.surface.has_value() != b.surface.has_value() || (a.surface && !sameSurface(*a.surface, *b.surface)))
    return "surface";
  if (a.mesh.has_value() != b.mesh.has_value() || (a.mesh && !sameMesh(*a.mesh, *b.mesh))) return "mesh";
  const CaseTrajectory& s = a.trajectory;
  const CaseTrajectory& t = b.trajectory;
  if (s.source != t.source) return "trajectory.source";
  if (auto d = firstIndex("trajectory.controlPoints", s.controlPoints, t.controlPoints); !d.empty()) return d;
  if (auto d = firstIndex("trajectory.curve", s.curve, t.curve); !d.empty()) return d;
  if (s.embedding.size() != t.embedding.size()) return "trajectory.embedding.size";
  for (size_t i = 0; i < s.embedding.size(); ++i)
    if (!sameEmbedded(s.embedding[i], t.embedding[i])) return "trajectory.embedding[" + std::to_string(i) + "]";
  if (s.pointsOutsideMesh != t.pointsOutsideMesh) return "trajectory.pointsOutsideMesh";
  if (!(a.parameters == b.parameters)) return "parameters";
  if (!(a.model == b.model)) return "model";
  return {};
}

bool operator==(const Case& a, const Case& b) { return firstDifference(a, b).empty(); }

// Files ----------------------------------------------------------------------------------------------------

engine::Status saveCase(const Case& c, const std::string& folderName) {
  const fs::path folder = fs::absolute(fs::path(folderName)).lexically_normal();
  std::error_code ec;
  if (folder.filename().empty()) return engine::makeError("'" + folderName + "': not a folder name for a case");
  if (fs::exists(folder, ec)) {
    // Never replace a folder that is not a case (or empty): the user may have picked the wrong one.
    if (!fs::is_directory(folder, ec)) return engine::makeError(folder.string() + ": exists and is not a folder");
    if (!fs::is_empty(folder, ec) && !fs::exists(folder / kJsonName, ec))
      return engine::makeError(folder.string() + ": exists and is not a NeedleSteer case (no case.json); not replaced");
  }
  if (!allFinite(c)) return engine::makeError(folder.string() + ": the case holds a point that is not finite; not saved");
  const std::string tag = std::to_string(::getpid());
  const fs::path tmp = folder.parent_path() / (folder.filename().string() + ".saving-" + tag);
  const fs::path old = folder.parent_path() / (folder.filename().string() + ".old-" + tag);
  fs::remove_all(tmp, ec);
  if (!fs::create_directories(tmp, ec) || ec)
    return engine::makeError(tmp.string() + ": cannot create the folder: " + ec.message());
  try {
    if (c.labels) {
      if (c.labels->labels.size() != static_cast<size_t>(c.labels->size[0]) * c.labels->size[1] * c.labels->size[2])
        throw CaseError(folder.string() + ": the label image's voxel count does not match its size");
      writeLabelsNrrd(*c.labels, tmp / kLabelsName);
    }
    if (c.surface)
      if (auto st = writeSurfaceVtp(*c.surface, (tmp / kSurfaceName).string()); !st) throw CaseError(st.error());
    if (c.mesh)
      if (auto st = writeVtuTetMesh(*c.mesh, (tmp / kMeshName).string()); !st) throw CaseError(st.error());
    const std::string text = caseJson(c).dump(1, '\t') + "\n";
    std::ofstream out(tmp / kJsonName, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw CaseError((tmp / kJsonName).string() + ": cannot write the file");
  } catch (const std::exception& e) {
    fs::remove_all(tmp, ec);
    return engine::makeError(e.what());
  }
  const bool replacing = fs::exists(folder, ec);
  if (replacing) {
    fs::remove_all(old, ec);
    fs::rename(folder, old, ec);
    if (ec) {
      fs::remove_all(tmp, ec);
      return engine::makeError(folder.string() + ": cannot replace the previous case: " + ec.message());
    }
  }
  fs::rename(tmp, folder, ec);
  if (ec) {
    const std::string why = ec.message();
    if (replacing) fs::rename(old, folder, ec);
    fs::remove_all(tmp, ec);
    return engine::makeError(folder.string() + ": cannot move the saved case into place: " + why);
  }
  if (replacing) fs::remove_all(old, ec);
  return {};
}

engine::Result<Case> openCase(const std::string& folderOrJson) {
  std::error_code ec;
  fs::path folder = folderOrJson;
  if (fs::is_regular_file(folder, ec) && folder.filename() == kJsonName) folder = folder.parent_path();
  if (!fs::exists(folder, ec)) return engine::makeError(folderOrJson + ": no such case folder");
  if (!fs::is_directory(folder, ec))
    return engine::makeError(folderOrJson + ": not a case folder (a case is a folder holding case.json)");
  const fs::path file = folder / kJsonName;
  std::ifstream in(file, std::ios::binary);
  if (!in) return engine::makeError(file.string() + ": no such file: the folder is not a NeedleSteer case");
  std::stringstream buffer;
  buffer << in.rdbuf();
  json j;
  try {
    j = json::parse(buffer.str());
  } catch (const json::parse_error& e) {
    // nlohmann's message gives the byte; say the line as well.
    const std::string text = buffer.str();
    const size_t byte = std::min(e.byte, text.size());
    const long line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(byte > 0 ? byte - 1 : 0), '\n');
    return engine::makeError(file.string() + ":" + std::to_string(line) + ": malformed JSON: " + e.what());
  }
  try {
    return parseCase(j, folder, file.string());
  } catch (const CaseError& e) {
    return engine::makeError(e.what());
  } catch (const std::exception& e) {
    return engine::makeError(file.string() + ": " + e.what());
  }
}

// Trajectory geometry -------------------------------------------------------------------------------------

namespace {

using engine::Vec3;
Vec3 v(const PointMm& p) { return {p[0], p[1], p[2]}; }
PointMm p3(const Vec3& x) { return {x.x(), x.y(), x.z()}; }

// Barry–Goldman evaluation of the centripetal Catmull–Rom segment p1→p2 at t in [t1, t2].
Vec3 catmullRom(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3, double t0, double t1, double t2,
                double t3, double t) {
  const Vec3 a1 = (t1 - t) / (t1 - t0) * p0 + (t - t0) / (t1 - t0) * p1;
  const Vec3 a2 = (t2 - t) / (t2 - t1) * p1 + (t - t1) / (t2 - t1) * p2;
  const Vec3 a3 = (t3 - t) / (t3 - t2) * p2 + (t - t2) / (t3 - t2) * p3;
  const Vec3 b1 = (t2 - t) / (t2 - t0) * a1 + (t - t0) / (t2 - t0) * a2;
  const Vec3 b2 = (t3 - t) / (t3 - t1) * a2 + (t - t1) / (t3 - t1) * a3;
  return (t2 - t) / (t2 - t1) * b1 + (t - t1) / (t2 - t1) * b2;
}

}  // namespace

std::vector<PointMm> sampleTrajectory(const std::vector<PointMm>& cps, double stepMm) {
  // Drop repeated points: a zero-length segment has no direction.
  std::vector<Vec3> p;
  for (const auto& c : cps)
    if (p.empty() || (v(c) - p.back()).norm() > 1e-9) p.push_back(v(c));
  if (p.size() < 2) return {};
  if (!(stepMm > 0)) stepMm = 1.0;
  const size_t n = p.size();
  std::vector<PointMm> out{p3(p[0])};
  for (size_t i = 0; i + 1 < n; ++i) {
    const Vec3& a = p[i];
    const Vec3& b = p[i + 1];
    // End segments: a phantom point extrapolated quadratically from the three end points, so that the
    // curve keeps bending as it did (a mirrored neighbour would straighten the end and kink the next point).
    const Vec3 before = i > 0 ? p[i - 1] : n > 2 ? Vec3(3 * a - 3 * b + p[2]) : Vec3(2 * a - b);
    const Vec3 after = i + 2 < n ? p[i + 2] : n > 2 ? Vec3(3 * b - 3 * a + p[n - 3]) : Vec3(2 * b - a);
    const double t0 = 0;
    const double t1 = t0 + std::sqrt((a - before).norm());
    const double t2 = t1 + std::sqrt((b - a).norm());
    const double t3 = t2 + std::sqrt((after - b).norm());
    const int samples = std::max(1, static_cast<int>(std::ceil((b - a).norm() / stepMm)));
    for (int s = 1; s < samples; ++s)
      out.push_back(p3(catmullRom(before, a, b, after, t0, t1, t2, t3, t1 + (t2 - t1) * s / samples)));
    out.push_back(p3(b));  // exactly the control point
  }
  return out;
}

double obstacleClearance(const PointMm& p, const CaseObstacle& o) {
  const double radial = std::hypot(p[0] - o.centre[0], p[1] - o.centre[1]) - o.radius;
  const double axial = std::max(o.zMin - p[2], p[2] - o.zMax);  // > 0 above or below the cylinder
  if (radial <= 0 && axial <= 0) return std::max(radial, axial);
  return std::hypot(std::max(radial, 0.0), std::max(axial, 0.0));
}

TrajectoryMetrics measureTrajectory(const std::vector<PointMm>& curve, const std::vector<CaseObstacle>& obstacles) {
  TrajectoryMetrics m;
  m.minClearanceMm = std::numeric_limits<double>::infinity();
  double arc = 0.0;
  for (size_t i = 0; i < curve.size(); ++i) {
    if (i > 0) arc += (v(curve[i]) - v(curve[i - 1])).norm();
    if (i > 0 && i + 1 < curve.size()) {
      // The circle through three points: κ = 4·area / (|ab| |bc| |ca|).
      const Vec3 ab = v(curve[i]) - v(curve[i - 1]);
      const Vec3 ac = v(curve[i + 1]) - v(curve[i - 1]);
      const Vec3 bc = v(curve[i + 1]) - v(curve[i]);
      const double denominator = ab.norm() * bc.norm() * ac.norm();
      if (denominator > 0) m.maxCurvature = std::max(m.maxCurvature, 2.0 * ab.cross(ac).norm() / denominator);
    }
    for (size_t k = 0; k < obstacles.size(); ++k) {
      const double d = obstacleClearance(curve[i], obstacles[k]);
      if (d < m.minClearanceMm) {
        m.minClearanceMm = d;
        m.closestObstacle = static_cast<int>(k);
        m.clearanceAtMm = arc;
      }
    }
  }
  m.lengthMm = arc;
  return m;
}

CaseObstacle obstacleCylinder(const ObstacleRegion& r) {
  CaseObstacle o;
  o.centre = r.centroid;
  o.zMin = r.boundsMin[2];
  o.zMax = r.boundsMax[2];
  const double h = o.zMax - o.zMin;
  o.radius = h > 0 ? std::sqrt(r.volume / (M_PI * h)) : 0.0;
  return o;
}

void embedTrajectory(Case& c) {
  c.trajectory.embedding.clear();
  c.trajectory.pointsOutsideMesh = 0;
  if (!c.mesh || c.mesh->nodes.empty()) return;
  Eigen::Matrix3Xd x(3, c.mesh->nodeCount());
  for (int i = 0; i < c.mesh->nodeCount(); ++i) x.col(i) = c.mesh->nodes[static_cast<size_t>(i)];
  for (const auto& p : c.trajectory.curve) {
    const auto e = engine::locatePoint(c.mesh->tets, x, Vec3(p[0], p[1], p[2]) * kMmToM, 1e-9);
    if (e) {
      c.trajectory.embedding.push_back(*e);
    } else {
      c.trajectory.embedding.push_back(engine::EmbeddedPoint{});  // tet −1: outside
      ++c.trajectory.pointsOutsideMesh;
    }
  }
}

}  // namespace needlesteer::io
