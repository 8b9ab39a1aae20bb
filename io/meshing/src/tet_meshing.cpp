// CGAL Mesh_3 on a label image. Alone in this file: the Mesh_3 headers take long to compile.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Image_3.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Random.h>
#include <CGAL/exude_mesh_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/perturb_mesh_3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>

#include "needlesteer/io/meshing/meshing.hpp"

namespace needlesteer::io {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Domain = CGAL::Labeled_mesh_domain_3<K>;
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;

// The tissue labels of the image cropped to their bounding box grown by 2 voxels of air.
struct Crop {
  std::array<int, 3> offset{};
  std::array<int, 3> size{};
  std::vector<unsigned char> labels;
  std::size_t tissue = 0;
};

unsigned char tissueLabel(std::uint8_t l) {
  if (l == kLabelFoam || l == kLabelThread) return kLabelFoam;
  if (l == kLabelObstacle) return kLabelObstacle;
  return 0;
}

Crop crop(const LabelImage& im) {
  Crop c;
  std::array<int, 3> lo{im.size}, hi{-1, -1, -1};
  std::size_t v = 0;
  for (int k = 0; k < im.size[2]; ++k)
    for (int j = 0; j < im.size[1]; ++j)
      for (int i = 0; i < im.size[0]; ++i, ++v) {
        if (!tissueLabel(im.labels[v])) continue;
        ++c.tissue;
        const std::array<int, 3> p{i, j, k};
        for (int a = 0; a < 3; ++a) {
          lo[a] = std::min(lo[a], p[a]);
          hi[a] = std::max(hi[a], p[a]);
        }
      }
  if (c.tissue == 0) return c;
  for (int a = 0; a < 3; ++a) {
    c.offset[a] = lo[a] - 2;
    c.size[a] = hi[a] - lo[a] + 5;
  }
  c.labels.assign(static_cast<std::size_t>(c.size[0]) * c.size[1] * c.size[2], 0);
  for (int k = 0; k < c.size[2]; ++k)
    for (int j = 0; j < c.size[1]; ++j)
      for (int i = 0; i < c.size[0]; ++i) {
        const int si = i + c.offset[0], sj = j + c.offset[1], sk = k + c.offset[2];
        if (si < 0 || sj < 0 || sk < 0 || si >= im.size[0] || sj >= im.size[1] || sk >= im.size[2]) continue;
        const std::size_t s = static_cast<std::size_t>(si) +
                              static_cast<std::size_t>(im.size[0]) *
                                  (static_cast<std::size_t>(sj) + static_cast<std::size_t>(im.size[1]) * sk);
        const std::size_t d = static_cast<std::size_t>(i) +
                              static_cast<std::size_t>(c.size[0]) * (j + static_cast<std::size_t>(c.size[1]) * k);
        c.labels[d] = tissueLabel(im.labels[s]);
      }
  return c;
}

// A rough vertex count of a Mesh_3 mesh with this cell size, for progress only: the element count of the
// cell-size estimate below, ~5.5 tetrahedra per vertex in a Delaunay mesh.
double expectedVertices(double tissueVolume, double cellSize) {
  const double a = cellSize / 1.35 * 4.0 / std::sqrt(6.0);
  return std::max(100.0, tissueVolume / (a * a * a / (6.0 * std::sqrt(2.0))) / 5.5);
}

// What make_mesh_3 does (CGAL 5.5, make_mesh_3.h and refine_mesh_3.h: initial points of the domain,
// Mesher_3 refinement, then perturbation and exudation each limited to the refinement's time), with the
// refinement run one vertex insertion at a time (Mesher_3::one_step) so that it can report progress and
// be cancelled inside the pass: `step(vertices)` is called every few hundred insertions and returns false
// to stop. Returns false when stopped.
template <typename Step>
bool refine(C3t3& c3t3, const Domain& domain, const Criteria& criteria, Step&& step) {
  CGAL::Mesh_3::internal::init_c3t3(c3t3, domain, criteria, -1);
  c3t3.clear_cells_and_facets_from_c3t3();
  const auto t0 = std::chrono::steady_clock::now();
  CGAL::Mesh_3::Mesher_3<C3t3, Criteria, Domain> mesher(c3t3, domain, criteria);
  mesher.initialize();
  for (long n = 0; !mesher.is_algorithm_done(); ++n) {
    if (n % 256 == 0 && !step(c3t3.triangulation().number_of_vertices())) return false;
    mesher.one_step();
  }
  c3t3.clear_manifold_info();
  const double refineSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!step(c3t3.triangulation().number_of_vertices())) return false;
  namespace p = CGAL::parameters;
  CGAL::perturb_mesh_3(c3t3, domain, p::time_limit = refineSeconds);
  CGAL::exude_mesh_3(c3t3, p::time_limit = refineSeconds);
  return true;
}

engine::TetMesh extract(const C3t3& c3t3, const LabelImage& im, const Crop& c) {
  engine::TetMesh mesh;
  std::map<Tr::Vertex_handle, int> index;
  const Tr& tr = c3t3.triangulation();
  for (auto cell = c3t3.cells_in_complex_begin(); cell != c3t3.cells_in_complex_end(); ++cell) {
    std::array<int, 4> t{};
    for (int i = 0; i < 4; ++i) {
      const Tr::Vertex_handle vh = cell->vertex(i);
      auto it = index.find(vh);
      if (it == index.end()) {
        const auto p = tr.point(cell, i).point();
        // Mesh coordinates are mm along the index axes from the crop's first voxel centre.
        std::array<double, 3> idx{p.x() / im.spacing[0] + c.offset[0], p.y() / im.spacing[1] + c.offset[1],
                                  p.z() / im.spacing[2] + c.offset[2]};
        engine::Vec3 x = engine::Vec3::Zero();
        for (int r = 0; r < 3; ++r) {
          x[r] = im.origin[static_cast<std::size_t>(r)];
          for (int a = 0; a < 3; ++a) {
            x[r] += im.direction[static_cast<std::size_t>(3 * r + a)] * im.spacing[static_cast<std::size_t>(a)] *
                    idx[static_cast<std::size_t>(a)];
          }
        }
        it = index.emplace(vh, mesh.nodeCount()).first;
        mesh.nodes.push_back(x * kMmToM);
      }
      t[static_cast<std::size_t>(i)] = it->second;
    }
    mesh.tets.push_back(t);
    mesh.regions.push_back(static_cast<int>(c3t3.subdomain_index(cell)));
    if (mesh.signedVolume(mesh.tetCount() - 1) < 0.0) std::swap(mesh.tets.back()[2], mesh.tets.back()[3]);
  }
  return mesh;
}

}  // namespace

engine::Result<TetMeshingResult> meshLabelImage(const LabelImage& im, const TetMeshingOptions& o) {
  if (im.labels.empty() || im.labels.size() != static_cast<std::size_t>(im.size[0]) * im.size[1] * im.size[2]) {
    return engine::makeError("cannot mesh: the label image is empty or its size does not match its voxels");
  }
  if (o.cellSize <= 0.0 && (o.targetTets < 100 || o.targetTets > 1000000)) {
    return engine::makeError("cannot mesh: the target element count must be 100 … 1000000, got " +
                             std::to_string(o.targetTets));
  }
  if (o.radiusEdgeRatio < 2.0) {
    return engine::makeError("cannot mesh: the radius-edge bound must be ≥ 2 (Mesh_3 may not terminate below)");
  }
  const Crop c = crop(im);
  if (c.tissue == 0) return engine::makeError("cannot mesh: the label image holds no foam");
  const double tissueVolume = double(c.tissue) * im.voxelVolume();
  _image* raw = _createImage(static_cast<std::size_t>(c.size[0]), static_cast<std::size_t>(c.size[1]),
                             static_cast<std::size_t>(c.size[2]), 1, im.spacing[0], im.spacing[1], im.spacing[2], 1,
                             WK_FIXED, SGN_UNSIGNED);
  if (!raw) return engine::makeError("cannot mesh: out of memory for the label image");
  std::memcpy(raw->data, c.labels.data(), c.labels.size());
  const CGAL::Image_3 image(raw);
  CGAL::Random rng(0);  // the same image gives the same mesh
  const Domain domain = Domain::create_labeled_image_mesh_domain(image, CGAL::parameters::p_rng = &rng);

  TetMeshingResult result;
  // A regular tetrahedron of edge a has volume a³/(6√2) and circumradius a√6/4; Mesh_3's elements are on
  // average smaller than the bound, hence the factor found on the phantom.
  double cellSize = o.cellSize;
  if (cellSize <= 0.0) {
    const double a = std::cbrt(tissueVolume / o.targetTets * 6.0 * std::sqrt(2.0));
    cellSize = 1.35 * a * std::sqrt(6.0) / 4.0;
  }
  const double minSpacing = std::min({im.spacing[0], im.spacing[1], im.spacing[2]});
  const int maxPasses = o.cellSize > 0.0 || !o.retryTowardsTarget ? 1 : 2;
  double reported = 0.0;
  const auto cancelled = [&](double fraction) {
    if (o.cancel && o.cancel->load()) return true;
    reported = std::max(reported, std::min(1.0, fraction));  // non-decreasing, as ProgressCallback promises
    return o.progress && !o.progress(reported);
  };
  for (int pass = 0; pass < maxPasses; ++pass) {
    if (cancelled(double(pass) / maxPasses)) return engine::makeError("meshing cancelled");
    namespace p = CGAL::parameters;
    const double facetDistance = o.facetDistance > 0 ? o.facetDistance : std::max(0.5 * minSpacing, cellSize / 5);
    const Criteria criteria(p::facet_angle = o.facetAngle, p::facet_size = o.facetSize > 0 ? o.facetSize : cellSize,
                            p::facet_distance = facetDistance,
                            p::cell_radius_edge_ratio = o.radiusEdgeRatio, p::cell_size = cellSize);
    const double expected = expectedVertices(tissueVolume, cellSize);
    C3t3 c3t3;
    // The refinement takes ~90 % of a pass; the optimisation after it is bounded by the refinement's time.
    const bool done = refine(c3t3, domain, criteria, [&](std::size_t vertices) {
      const double within = 0.9 * std::min(1.0, double(vertices) / expected);
      return !cancelled((pass + within) / maxPasses);
    });
    if (!done) return engine::makeError("meshing cancelled");
    result.mesh = extract(c3t3, im, c);
    result.cellSize = cellSize;
    result.passes = pass + 1;
    const double ratio = double(result.mesh.tetCount()) / o.targetTets;
    if (o.cellSize > 0.0 || !o.retryTowardsTarget || (ratio > 0.7 && ratio < 1.4) || result.mesh.tetCount() == 0) {
      break;
    }
    cellSize *= std::cbrt(ratio);
  }
  if (auto st = result.mesh.validate(); !st) return engine::makeError("the tetrahedral mesh is invalid: " + st.error());
  result.quality = meshQuality(result.mesh);
  if (o.progress) o.progress(1.0);  // done: the answer no longer matters
  return result;
}

}  // namespace needlesteer::io
