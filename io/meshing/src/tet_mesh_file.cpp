#include "needlesteer/io/meshing/tet_mesh_file.hpp"

#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

#include "needlesteer/io/common/file_text.hpp"

namespace needlesteer::io {

namespace {

using detail::formatNumber;
using detail::readText;
using engine::makeError;
using engine::Result;
using engine::Status;
using engine::TetMesh;
using engine::Vec3;

// A line of a Gmsh file that cannot be read: thrown inside GmshReader, a Result at its read().
struct BadLine {
  std::string message;
};

[[noreturn]] void fail(const std::string& message) { throw BadLine{message}; }

// Element tags in increasing order become regions 0, 1, ...; a single tag means no region list.
std::vector<int> rankRegions(const std::vector<long long>& tags) {
  std::set<long long> distinct(tags.begin(), tags.end());
  if (distinct.size() <= 1) return {};
  std::map<long long, int> rank;
  for (long long t : distinct) rank.emplace(t, static_cast<int>(rank.size()));
  std::vector<int> regions;
  regions.reserve(tags.size());
  for (long long t : tags) regions.push_back(rank[t]);
  return regions;
}

Status finishMesh(TetMesh& mesh, const std::string& path, double scale) {
  if (!std::isfinite(scale) || !(scale > 0)) return makeError(path + ": scale must be > 0, got " + formatNumber(scale));
  for (Vec3& p : mesh.nodes) p *= scale;
  if (Status st = mesh.validate(); !st) return makeError(path + ": " + st.error());
  return {};
}

// Gmsh's ASCII format, read line by line (Gmsh writes one record per line).
class GmshReader {
 public:
  GmshReader(const std::string& path, const std::string& text) : path_(path) {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      lines_.push_back(line);
    }
  }

  Result<TetMesh> read() {
    try {
      parse();
    } catch (const BadLine& e) {
      return makeError(path_ + ": " + e.message);
    }
    if (!sawNodes_) return makeError(path_ + ": no $Nodes section");
    if (!sawElements_) return makeError(path_ + ": no $Elements section");
    if (mesh_.tets.empty()) return makeError(path_ + ": the file has no 4-node tetrahedron");
    mesh_.regions = rankRegions(tags_);
    return std::move(mesh_);
  }

 private:
  [[noreturn]] void bad(const std::string& why) const { fail("line " + std::to_string(line_) + ": " + why); }

  // The tokens of the next line; fails at the end of the file.
  std::vector<std::string> next(const char* expected) {
    if (line_ >= lines_.size()) fail("unexpected end of file, expected " + std::string(expected));
    std::istringstream in(lines_[line_++]);
    std::vector<std::string> tokens;
    for (std::string t; in >> t;) tokens.push_back(t);
    return tokens;
  }

  long long toInteger(const std::string& s, const char* what) const {
    try {
      size_t used = 0;
      const long long v = std::stoll(s, &used);
      if (used == s.size()) return v;
    } catch (const std::exception&) {
    }
    bad(std::string("expected ") + what + ", got '" + s + "'");
  }

  double toDouble(const std::string& s, const char* what) const {
    try {
      size_t used = 0;
      const double v = std::stod(s, &used);
      if (used == s.size() && std::isfinite(v)) return v;
    } catch (const std::exception&) {
    }
    bad(std::string("expected ") + what + ", got '" + s + "'");
  }

  void need(const std::vector<std::string>& t, size_t n, const char* what) const {
    if (t.size() < n) bad(std::string("expected ") + what);
  }

  void parse() {
    while (line_ < lines_.size()) {
      auto t = next("a section");
      if (t.empty()) continue;
      const std::string& name = t[0];
      if (name.empty() || name[0] != '$') bad("expected a section such as $Nodes, got '" + name + "'");
      if (name == "$MeshFormat") readFormat();
      else if (name == "$Entities") readEntities();
      else if (name == "$Nodes") readNodes();
      else if (name == "$Elements") readElements();
      else skipSection(name);
      if (name == "$MeshFormat" || name == "$Entities" || name == "$Nodes" || name == "$Elements") {
        auto end = next(("$End" + name.substr(1)).c_str());
        if (end.empty() || end[0] != "$End" + name.substr(1)) bad("expected $End" + name.substr(1));
      }
    }
  }

  void skipSection(const std::string& name) {
    const std::string end = "$End" + name.substr(1);
    while (true) {
      auto t = next(end.c_str());
      if (!t.empty() && t[0] == end) return;
    }
  }

  void readFormat() {
    auto t = next("the format version");
    need(t, 3, "'version file-type data-size'");
    if (t[1] != "0") bad("binary .msh files are not supported; save the mesh as ASCII");
    if (t[0] == "2.2" || t[0] == "2.1" || t[0] == "2") version_ = 2;
    else if (t[0] == "4.1") version_ = 4;
    else bad("unsupported .msh version " + t[0] + " (supported: 2.2 and 4.1, ASCII)");
  }

  void requireFormat() const {
    if (version_ == 0) bad("section before $MeshFormat");
  }

  void readEntities() {
    requireFormat();
    auto t = next("the entity counts");
    need(t, 4, "'numPoints numCurves numSurfaces numVolumes'");
    long long counts[4];
    for (int d = 0; d < 4; ++d) counts[d] = toInteger(t[static_cast<size_t>(d)], "an entity count");
    for (int d = 0; d < 4; ++d) {
      for (long long i = 0; i < counts[d]; ++i) {
        auto e = next("an entity");
        if (d < 3) continue;
        // volumeTag minX minY minZ maxX maxY maxZ numPhysicalTags physicalTag ...
        need(e, 8, "a volume entity");
        const long long tag = toInteger(e[0], "a volume tag");
        const long long physicalCount = toInteger(e[7], "a physical tag count");
        if (physicalCount > 0) {
          need(e, 9, "a physical tag");
          volumePhysical_[tag] = toInteger(e[8], "a physical tag");
        }
      }
    }
  }

  void addNode(long long tag, const std::vector<std::string>& xyz, size_t first) {
    if (!nodeIndex_.emplace(tag, mesh_.nodeCount()).second) bad("node tag " + std::to_string(tag) + " is repeated");
    mesh_.nodes.emplace_back(toDouble(xyz[first], "a coordinate"), toDouble(xyz[first + 1], "a coordinate"),
                             toDouble(xyz[first + 2], "a coordinate"));
  }

  void readNodes() {
    requireFormat();
    sawNodes_ = true;
    if (version_ == 2) {
      auto t = next("the node count");
      need(t, 1, "the node count");
      const long long n = toInteger(t[0], "the node count");
      for (long long i = 0; i < n; ++i) {
        auto v = next("a node");
        need(v, 4, "'tag x y z'");
        addNode(toInteger(v[0], "a node tag"), v, 1);
      }
      return;
    }
    auto t = next("the node block header");
    need(t, 4, "'numEntityBlocks numNodes minNodeTag maxNodeTag'");
    const long long blocks = toInteger(t[0], "a block count");
    for (long long b = 0; b < blocks; ++b) {
      auto h = next("a node block");
      need(h, 4, "'entityDim entityTag parametric numNodesInBlock'");
      const long long dim = toInteger(h[0], "an entity dimension");
      const bool parametric = toInteger(h[2], "the parametric flag") != 0;
      const long long n = toInteger(h[3], "a node count");
      std::vector<long long> tags;
      for (long long i = 0; i < n; ++i) {
        auto v = next("a node tag");
        need(v, 1, "a node tag");
        tags.push_back(toInteger(v[0], "a node tag"));
      }
      for (long long i = 0; i < n; ++i) {
        auto v = next("node coordinates");
        need(v, static_cast<size_t>(3 + (parametric ? dim : 0)), "'x y z' (and parametric coordinates)");
        addNode(tags[static_cast<size_t>(i)], v, 0);
      }
    }
  }

  static const char* volumeTypeName(long long type) {
    switch (type) {
      case 5: return "8-node hexahedron";
      case 6: return "6-node prism";
      case 7: return "5-node pyramid";
      case 11: return "10-node tetrahedron";
      case 12: return "27-node hexahedron";
      case 13: return "18-node prism";
      case 14: return "14-node pyramid";
      case 17: return "20-node hexahedron";
      case 18: return "15-node prism";
      case 19: return "13-node pyramid";
      case 29: return "20-node tetrahedron";
      case 30: return "35-node tetrahedron";
      case 31: return "56-node tetrahedron";
      default: return nullptr;
    }
  }

  // Points, lines, triangles and quadrangles of any order (the boundary Gmsh saves with the volume).
  static bool lowerDimensional(long long type) {
    static const std::set<long long> types{1, 2, 3, 8, 9, 10, 15, 16, 20, 21, 22, 23, 24, 25, 26, 27, 28, 36, 37};
    return types.count(type) > 0;
  }

  [[noreturn]] void unsupported(long long tag, long long type) const {
    const char* name = volumeTypeName(type);
    bad("element " + std::to_string(tag) + " has type " + std::to_string(type) +
        (name ? std::string(" (") + name + ")" : std::string(" (unknown)")) +
        "; only 4-node tetrahedra (type 4) are supported");
  }

  void addTet(long long tag, const std::vector<std::string>& t, size_t first, long long regionTag) {
    need(t, first + 4, "4 node tags");
    std::array<int, 4> tet{};
    for (size_t a = 0; a < 4; ++a) {
      const long long nodeTag = toInteger(t[first + a], "a node tag");
      auto it = nodeIndex_.find(nodeTag);
      if (it == nodeIndex_.end())
        bad("element " + std::to_string(tag) + " uses node tag " + std::to_string(nodeTag) + ", which $Nodes does not define");
      tet[a] = it->second;
    }
    mesh_.tets.push_back(tet);
    tags_.push_back(regionTag);
  }

  void readElements() {
    requireFormat();
    if (!sawNodes_) bad("$Elements before $Nodes");
    sawElements_ = true;
    if (version_ == 2) {
      auto t = next("the element count");
      need(t, 1, "the element count");
      const long long n = toInteger(t[0], "the element count");
      for (long long i = 0; i < n; ++i) {
        auto e = next("an element");
        // tag type numTags tag... node...
        need(e, 3, "'tag type numTags ...'");
        const long long tag = toInteger(e[0], "an element tag");
        const long long type = toInteger(e[1], "an element type");
        const long long ntags = toInteger(e[2], "a tag count");
        if (ntags < 0) bad("negative tag count");
        if (type == 4) {
          need(e, static_cast<size_t>(3 + ntags), "the element's tags");
          const long long physical = ntags > 0 ? toInteger(e[3], "a physical tag") : 0;
          addTet(tag, e, static_cast<size_t>(3 + ntags), physical);
        } else if (!lowerDimensional(type)) {
          unsupported(tag, type);
        }
      }
      return;
    }
    auto t = next("the element block header");
    need(t, 4, "'numEntityBlocks numElements minElementTag maxElementTag'");
    const long long blocks = toInteger(t[0], "a block count");
    for (long long b = 0; b < blocks; ++b) {
      auto h = next("an element block");
      need(h, 4, "'entityDim entityTag elementType numElementsInBlock'");
      const long long dim = toInteger(h[0], "an entity dimension");
      const long long entity = toInteger(h[1], "an entity tag");
      const long long type = toInteger(h[2], "an element type");
      const long long n = toInteger(h[3], "an element count");
      auto physical = volumePhysical_.find(entity);
      const long long regionTag = physical == volumePhysical_.end() ? 0 : physical->second;
      for (long long i = 0; i < n; ++i) {
        auto e = next("an element");
        need(e, 1, "an element tag");
        const long long tag = toInteger(e[0], "an element tag");
        if (dim < 3) continue;
        if (type != 4) unsupported(tag, type);
        addTet(tag, e, 1, regionTag);
      }
    }
  }

  std::string path_;
  std::vector<std::string> lines_;
  size_t line_ = 0;  // lines read so far: the 1-based number of the last one
  int version_ = 0;
  bool sawNodes_ = false, sawElements_ = false;
  TetMesh mesh_;
  std::unordered_map<long long, int> nodeIndex_;
  std::vector<long long> tags_;
  std::map<long long, long long> volumePhysical_;
};

// Collects the messages VTK would otherwise print on the terminal.
class VtkErrorCollector : public vtkCommand {
 public:
  static VtkErrorCollector* New() { return new VtkErrorCollector; }
  void Execute(vtkObject*, unsigned long, void* data) override {
    if (data) messages += std::string(messages.empty() ? "" : "; ") + static_cast<const char*>(data);
  }
  std::string messages;
};

std::string trimmed(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  return s;
}

}  // namespace

Result<TetMesh> readGmshTetMesh(const std::string& path, double scale) {
  auto text = readText(path);
  if (!text) return makeError(text.error());
  auto mesh = GmshReader(path, *text).read();
  if (!mesh) return mesh;
  if (Status st = finishMesh(*mesh, path, scale); !st) return makeError(st.error());
  return mesh;
}

Result<TetMesh> readVtuTetMesh(const std::string& path, double scale, const std::string& regionArray) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return makeError(path + ": no such file");
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  vtkNew<VtkErrorCollector> errors;
  reader->AddObserver(vtkCommand::ErrorEvent, errors);
  reader->AddObserver(vtkCommand::WarningEvent, errors);
  if (!reader->CanReadFile(path.c_str())) return makeError(path + ": not a VTK XML unstructured grid (.vtu) file");
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkUnstructuredGrid* grid = reader->GetOutput();
  if (!errors->messages.empty() || grid == nullptr)
    return makeError(path + ": VTK could not read the file: " + trimmed(errors->messages));
  TetMesh mesh;
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i) {
    double x[3];
    grid->GetPoint(i, x);
    mesh.nodes.emplace_back(x[0], x[1], x[2]);
  }
  vtkDataArray* tags = nullptr;
  if (!regionArray.empty() || grid->GetCellData()->HasArray("region")) {
    const std::string name = regionArray.empty() ? "region" : regionArray;
    tags = grid->GetCellData()->GetArray(name.c_str());
    if (tags == nullptr) return makeError(path + ": no cell data array named '" + name + "'");
    if (tags->GetNumberOfComponents() != 1) return makeError(path + ": cell array '" + name + "' must have one component");
  }
  std::vector<long long> regionTags;
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) {
    const int type = grid->GetCellType(c);
    if (type != VTK_TETRA)
      return makeError(path + ": cell " + std::to_string(c) + " has VTK cell type " + std::to_string(type) +
                       "; only VTK_TETRA (10) cells are supported");
    grid->GetCellPoints(c, ids);
    std::array<int, 4> t{};
    for (int a = 0; a < 4; ++a) t[static_cast<size_t>(a)] = static_cast<int>(ids->GetId(a));
    mesh.tets.push_back(t);
    if (tags) {
      const double v = tags->GetTuple1(c);
      if (!std::isfinite(v) || v != std::floor(v))
        return makeError(path + ": cell " + std::to_string(c) + " has a non-integer region " + formatNumber(v));
      regionTags.push_back(static_cast<long long>(v));
    }
  }
  if (mesh.tets.empty()) return makeError(path + ": the file has no cell");
  mesh.regions = rankRegions(regionTags);
  if (Status st = finishMesh(mesh, path, scale); !st) return makeError(st.error());
  return mesh;
}

Status writeVtuTetMesh(const TetMesh& mesh, const std::string& path) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (const Vec3& p : mesh.nodes) points->InsertNextPoint(p.x(), p.y(), p.z());
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  grid->Allocate(mesh.tetCount());
  vtkNew<vtkIntArray> region;
  region->SetName("region");
  for (int e = 0; e < mesh.tetCount(); ++e) {
    const auto& t = mesh.tets[static_cast<size_t>(e)];
    const vtkIdType ids[4] = {t[0], t[1], t[2], t[3]};
    grid->InsertNextCell(VTK_TETRA, 4, ids);
    region->InsertNextValue(mesh.region(e));
  }
  grid->GetCellData()->AddArray(region);
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  vtkNew<VtkErrorCollector> errors;
  writer->AddObserver(vtkCommand::ErrorEvent, errors);
  writer->SetFileName(path.c_str());
  writer->SetInputData(grid);
  if (writer->Write() != 1 || !errors->messages.empty())
    return makeError(path + ": VTK could not write the file: " + trimmed(errors->messages));
  return {};
}

}  // namespace needlesteer::io
