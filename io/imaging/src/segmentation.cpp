#include "needlesteer/io/imaging/segmentation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <unordered_map>
#include <utility>

namespace needlesteer::io {

namespace {

using engine::makeError;
using P3 = std::array<double, 3>;
using Mask = std::vector<std::uint8_t>;

class Grid {
 public:
  explicit Grid(const std::array<int, 3>& size) : n_(size) {}
  std::size_t count() const {
    return static_cast<std::size_t>(n_[0]) * static_cast<std::size_t>(n_[1]) * static_cast<std::size_t>(n_[2]);
  }
  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(n_[0]) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(n_[1]) * static_cast<std::size_t>(k));
  }
  std::array<int, 3> ijk(std::size_t v) const {
    const auto nx = static_cast<std::size_t>(n_[0]);
    const auto ny = static_cast<std::size_t>(n_[1]);
    return {static_cast<int>(v % nx), static_cast<int>((v / nx) % ny), static_cast<int>(v / (nx * ny))};
  }
  bool inside(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < n_[0] && j < n_[1] && k < n_[2];
  }
  bool onBorder(const std::array<int, 3>& p) const {
    for (int c = 0; c < 3; ++c) {
      if (p[c] == 0 || p[c] == n_[c] - 1) return true;
    }
    return false;
  }
  // Calls f(neighbour) for the 6 or 26 neighbours of v inside the grid.
  template <typename F>
  void forNeighbours(std::size_t v, bool full, F&& f) const {
    const auto p = ijk(v);
    for (int dk = -1; dk <= 1; ++dk) {
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          const int manhattan = std::abs(di) + std::abs(dj) + std::abs(dk);
          if (manhattan == 0 || (!full && manhattan != 1)) continue;
          const int i = p[0] + di, j = p[1] + dj, k = p[2] + dk;
          if (inside(i, j, k)) f(index(i, j, k), di, dj, dk);
        }
      }
    }
  }
  const std::array<int, 3>& size() const { return n_; }

 private:
  std::array<int, 3> n_;
};

// Connected components of a mask: labels 1..n (0 outside the mask), voxel counts in sizes[label].
std::vector<int> components(const Grid& g, const Mask& mask, bool full, std::vector<int>& sizes) {
  std::vector<int> label(g.count(), 0);
  sizes.assign(1, 0);
  std::vector<std::size_t> stack;
  for (std::size_t s = 0; s < g.count(); ++s) {
    if (!mask[s] || label[s] != 0) continue;
    const int id = static_cast<int>(sizes.size());
    sizes.push_back(0);
    label[s] = id;
    stack.push_back(s);
    while (!stack.empty()) {
      const std::size_t v = stack.back();
      stack.pop_back();
      ++sizes[static_cast<std::size_t>(id)];
      g.forNeighbours(v, full, [&](std::size_t u, int, int, int) {
        if (mask[u] && label[u] == 0) {
          label[u] = id;
          stack.push_back(u);
        }
      });
    }
  }
  return label;
}

// Min (erode) or max (dilate) over the 3×3×3 box, separably; outside the grid counts as background.
Mask boxFilter(const Grid& g, Mask m, bool erode) {
  const auto& n = g.size();
  Mask tmp(m.size());
  for (int axis = 0; axis < 3; ++axis) {
    for (int k = 0; k < n[2]; ++k) {
      for (int j = 0; j < n[1]; ++j) {
        for (int i = 0; i < n[0]; ++i) {
          std::array<int, 3> p{i, j, k};
          const std::size_t v = g.index(i, j, k);
          std::uint8_t r = m[v];
          for (int d = -1; d <= 1; d += 2) {
            std::array<int, 3> q = p;
            q[axis] += d;
            const std::uint8_t x = g.inside(q[0], q[1], q[2]) ? m[g.index(q[0], q[1], q[2])] : 0;
            r = erode ? std::min(r, x) : std::max(r, x);
          }
          tmp[v] = r;
        }
      }
    }
    std::swap(m, tmp);
  }
  return m;
}

// Background voxels not reachable from the grid's border (6-connected) become foreground.
void fillHoles(const Grid& g, Mask& m) {
  Mask outside(m.size(), 0);
  std::vector<std::size_t> stack;
  for (std::size_t v = 0; v < g.count(); ++v) {
    if (!m[v] && g.onBorder(g.ijk(v))) {
      outside[v] = 1;
      stack.push_back(v);
    }
  }
  while (!stack.empty()) {
    const std::size_t v = stack.back();
    stack.pop_back();
    g.forNeighbours(v, false, [&](std::size_t u, int, int, int) {
      if (!m[u] && !outside[u]) {
        outside[u] = 1;
        stack.push_back(u);
      }
    });
  }
  for (std::size_t v = 0; v < g.count(); ++v) {
    if (!outside[v]) m[v] = 1;
  }
}

// Median of the voxels selected by `take`, by a histogram of the int16 range.
double medianHu(const Volume& vol, const std::function<bool(std::size_t)>& take, double fallback) {
  std::vector<std::int64_t> hist(65536, 0);
  std::int64_t n = 0;
  for (std::size_t v = 0; v < vol.voxels.size(); ++v) {
    if (!take(v)) continue;
    ++hist[static_cast<std::size_t>(static_cast<int>(vol.voxels[v]) + 32768)];
    ++n;
  }
  if (n == 0) return fallback;
  std::int64_t acc = 0;
  for (std::size_t b = 0; b < hist.size(); ++b) {
    acc += hist[b];
    if (2 * acc >= n) return static_cast<double>(static_cast<int>(b) - 32768);
  }
  return fallback;
}

P3 physical(const Volume& vol, const Grid& g, std::size_t v) {
  const auto p = g.ijk(v);
  return vol.indexToPhysical({double(p[0]), double(p[1]), double(p[2])});
}

// The bounds (mm) of the faces of the voxels in the index box [lo, hi].
void faceBounds(const Volume& vol, const std::array<int, 3>& lo, const std::array<int, 3>& hi, P3& bmin, P3& bmax) {
  bmin = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
          std::numeric_limits<double>::max()};
  bmax = {-bmin[0], -bmin[1], -bmin[2]};
  for (int c = 0; c < 8; ++c) {
    const P3 idx{(c & 1) ? hi[0] + 0.5 : lo[0] - 0.5, (c & 2) ? hi[1] + 0.5 : lo[1] - 0.5,
                 (c & 4) ? hi[2] + 0.5 : lo[2] - 0.5};
    const P3 p = vol.indexToPhysical(idx);
    for (int a = 0; a < 3; ++a) {
      bmin[a] = std::min(bmin[a], p[a]);
      bmax[a] = std::max(bmax[a], p[a]);
    }
  }
}

struct BrightComponent {
  std::vector<std::size_t> voxels;
  std::array<int, 3> lo{}, hi{};
  double insideFraction = 0.0;  // of its non-bright 6-neighbours that lie in the foam
  double extentMm = 0.0;        // largest side of its bounding box
};

// Geodesic (26-neighbour, Euclidean step lengths) distances from `source` within the voxel set.
using LocalIndex = std::unordered_map<std::size_t, std::size_t>;

std::vector<double> dijkstra(const Grid& g, const Volume& vol, const LocalIndex& local,
                             const std::vector<std::size_t>& voxels, const std::vector<std::size_t>& sources) {
  std::vector<double> d(voxels.size(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  for (std::size_t s : sources) {
    d[s] = 0.0;
    q.push({0.0, s});
  }
  while (!q.empty()) {
    const auto [dv, a] = q.top();
    q.pop();
    if (dv > d[a]) continue;
    g.forNeighbours(voxels[a], true, [&](std::size_t u, int di, int dj, int dk) {
      const auto it = local.find(u);
      if (it == local.end()) return;
      const std::size_t bb = it->second;
      const double step = std::sqrt(di * di * vol.spacing[0] * vol.spacing[0] + dj * dj * vol.spacing[1] * vol.spacing[1] +
                                    dk * dk * vol.spacing[2] * vol.spacing[2]);
      if (dv + step < d[bb]) {
        d[bb] = dv + step;
        q.push({d[bb], bb});
      }
    });
  }
  return d;
}

std::size_t farthest(const std::vector<double>& d) {
  std::size_t best = 0;
  for (std::size_t a = 0; a < d.size(); ++a) {
    if (std::isfinite(d[a]) && d[a] > d[best]) best = a;
  }
  return best;
}

}  // namespace

std::size_t LabelImage::count(std::uint8_t label) const {
  return static_cast<std::size_t>(std::count(labels.begin(), labels.end(), label));
}

Volume labelsAsVolume(const LabelImage& labels) {
  Volume v;
  v.size = labels.size;
  v.spacing = labels.spacing;
  v.origin = labels.origin;
  v.direction = labels.direction;
  v.voxels.assign(labels.labels.begin(), labels.labels.end());
  v.metadata.sourceFormat = "labels";
  return v;
}

// Everything after the foam's first mask, on the crop around the foam (markers included).
engine::Status segmentRegion(const Volume& vol, Mask foam, const SegmentationOptions& o,
                             const std::function<bool(double)>& stop, Segmentation& seg) {
  const auto cancelled = [] { return makeError("segmentation cancelled"); };
  const Grid g(vol.size);
  const std::size_t n = g.count();
  Mask bright(n);
  for (std::size_t v = 0; v < n; ++v) bright[v] = vol.voxels[v] > o.brightThresholdHu ? 1 : 0;

  // Bright components: the thread lies inside the foam, the markers outside it.
  std::vector<int> brightSizes;
  const std::vector<int> bcc = components(g, bright, true, brightSizes);
  std::vector<BrightComponent> comps(brightSizes.size());
  for (std::size_t v = 0; v < n; ++v) {
    if (bcc[v] == 0) continue;
    auto& c = comps[static_cast<std::size_t>(bcc[v])];
    const auto p = g.ijk(v);
    if (c.voxels.empty()) {
      c.lo = p;
      c.hi = p;
    }
    for (int a = 0; a < 3; ++a) {
      c.lo[a] = std::min(c.lo[a], p[a]);
      c.hi[a] = std::max(c.hi[a], p[a]);
    }
    c.voxels.push_back(v);
  }
  for (std::size_t id = 1; id < comps.size(); ++id) {
    auto& c = comps[id];
    std::size_t in = 0, all = 0;
    for (std::size_t v : c.voxels) {
      g.forNeighbours(v, false, [&](std::size_t u, int, int, int) {
        if (bright[u]) return;
        ++all;
        in += foam[u];
      });
    }
    c.insideFraction = all ? double(in) / double(all) : 0.0;
    for (int a = 0; a < 3; ++a) c.extentMm = std::max(c.extentMm, (c.hi[a] - c.lo[a] + 1) * vol.spacing[a]);
  }
  for (std::size_t id = 1; id < comps.size(); ++id) {
    if (comps[id].insideFraction > 0.5) {
      for (std::size_t v : comps[id].voxels) foam[v] = 1;
    }
  }
  fillHoles(g, foam);
  std::array<int, 3> flo{vol.size}, fhi{-1, -1, -1};
  std::size_t foamCount = 0;
  for (std::size_t v = 0; v < n; ++v) {
    if (!foam[v]) continue;
    const auto p = g.ijk(v);
    if (g.onBorder(p)) {
      return makeError("cannot segment: the foam touches the image's border (no air around it): is this a CT "
                       "of the phantom in Hounsfield units?");
    }
    ++foamCount;
    for (int a = 0; a < 3; ++a) {
      flo[a] = std::min(flo[a], p[a]);
      fhi[a] = std::max(fhi[a], p[a]);
    }
  }
  seg.foam.voxels = static_cast<int>(foamCount);
  seg.foam.volume = double(foamCount) * vol.spacing[0] * vol.spacing[1] * vol.spacing[2];
  faceBounds(vol, flo, fhi, seg.foam.boundsMin, seg.foam.boundsMax);
  const double foamHu = medianHu(vol, [&](std::size_t v) { return foam[v] && !bright[v]; }, -850.0);
  const double airHu =
      medianHu(vol, [&](std::size_t v) { return !foam[v] && vol.voxels[v] <= o.foamThresholdHu; }, -1000.0);
  seg.foam.meanHu = foamHu;
  seg.foam.airHu = airHu;
  double obstacleHu = foamHu;
  auto background = [&](std::size_t v) {
    return seg.labels.labels[v] == kLabelObstacle ? obstacleHu : foam[v] ? foamHu : airHu;
  };
  if (stop(0.5)) return cancelled();

  seg.labels.size = vol.size;
  seg.labels.spacing = vol.spacing;
  seg.labels.origin = vol.origin;
  seg.labels.direction = vol.direction;
  seg.labels.labels.assign(n, kLabelAir);
  auto& L = seg.labels.labels;
  for (std::size_t v = 0; v < n; ++v) L[v] = foam[v] ? kLabelFoam : kLabelAir;

  // Obstacles: intermediate density inside the foam, more than 2 voxels from anything bright.
  {
    Mask nearBright = boxFilter(g, boxFilter(g, bright, false), false);
    Mask ob(n);
    for (std::size_t v = 0; v < n; ++v) {
      ob[v] = (foam[v] && !nearBright[v] && vol.voxels[v] > o.obstacleMinHu && vol.voxels[v] <= o.brightThresholdHu)
                  ? 1
                  : 0;
    }
    std::vector<int> obSizes;
    const std::vector<int> occ = components(g, ob, false, obSizes);
    std::vector<ObstacleRegion> regions(obSizes.size());
    std::vector<std::array<int, 3>> rlo(obSizes.size(), vol.size), rhi(obSizes.size(), {-1, -1, -1});
    for (std::size_t v = 0; v < n; ++v) {
      if (occ[v] == 0) continue;
      const auto id = static_cast<std::size_t>(occ[v]);
      const P3 p = physical(vol, g, v);
      for (int a = 0; a < 3; ++a) regions[id].centroid[a] += p[a];
      ++regions[id].voxels;
      const auto q = g.ijk(v);
      for (int a = 0; a < 3; ++a) {
        rlo[id][a] = std::min(rlo[id][a], q[a]);
        rhi[id][a] = std::max(rhi[id][a], q[a]);
      }
    }
    const double vv = vol.spacing[0] * vol.spacing[1] * vol.spacing[2];
    std::vector<std::uint8_t> keep(obSizes.size(), 0);
    for (std::size_t id = 1; id < regions.size(); ++id) {
      auto& r = regions[id];
      r.volume = r.voxels * vv;
      if (r.volume < o.minObstacleVolume) continue;
      keep[id] = 1;
      for (double& c : r.centroid) c /= r.voxels;
      faceBounds(vol, rlo[id], rhi[id], r.boundsMin, r.boundsMax);
      seg.obstacles.push_back(r);
    }
    for (std::size_t v = 0; v < n; ++v) {
      if (occ[v] && keep[static_cast<std::size_t>(occ[v])]) L[v] = kLabelObstacle;
    }
    // An obstacle's own density is the background of a marker's weighting where the two are close.
    obstacleHu = medianHu(vol, [&](std::size_t v) { return L[v] == kLabelObstacle; }, foamHu);
  }
  if (stop(0.6)) return cancelled();

  // The thread: the bright component inside the foam with the longest geodesic extent.
  std::size_t threadId = 0;
  std::vector<double> threadDist;
  double threadSpan = 0.0;
  for (std::size_t id = 1; id < comps.size(); ++id) {
    const auto& c = comps[id];
    if (c.insideFraction <= 0.5 || c.extentMm < o.minThreadLength) continue;
    LocalIndex local;
    for (std::size_t a = 0; a < c.voxels.size(); ++a) local.emplace(c.voxels[a], a);
    const std::size_t endA = farthest(dijkstra(g, vol, local, c.voxels, {0}));
    const std::vector<double> dA = dijkstra(g, vol, local, c.voxels, {endA});
    const std::size_t endB = farthest(dA);
    if (dA[endB] <= threadSpan) continue;
    // The entry is the end with more air (outside the foam) around it.
    auto airAround = [&](std::size_t a) {
      const auto p = g.ijk(c.voxels[a]);
      int count = 0;
      for (int dk = -2; dk <= 2; ++dk)
        for (int dj = -2; dj <= 2; ++dj)
          for (int di = -2; di <= 2; ++di) {
            if (g.inside(p[0] + di, p[1] + dj, p[2] + dk) && !foam[g.index(p[0] + di, p[1] + dj, p[2] + dk)]) ++count;
          }
      return count;
    };
    threadId = id;
    threadSpan = dA[endB];
    const std::size_t entry = airAround(endB) > airAround(endA) ? endB : endA;
    // Distances from the whole cut face at the entry (the thread's voxels that touch the air there), so
    // that the slabs lie across the thread from the first one on.
    const std::vector<double> dEntry = entry == endA ? dA : dijkstra(g, vol, local, c.voxels, {entry});
    std::vector<std::size_t> face;
    for (std::size_t a = 0; a < c.voxels.size(); ++a) {
      if (dEntry[a] > 4.0 * o.centerlineStep) continue;
      bool air = false;
      g.forNeighbours(c.voxels[a], false, [&](std::size_t u, int, int, int) { air = air || !foam[u]; });
      if (air) face.push_back(a);
    }
    if (face.empty()) face.push_back(entry);
    threadDist = dijkstra(g, vol, local, c.voxels, face);
  }
  if (stop(0.75)) return cancelled();
  if (threadId == 0) {
    seg.warnings.push_back("no thread found: no bright structure inside the foam is " +
                           std::to_string(o.minThreadLength) + " mm long");
  } else {
    const auto& c = comps[threadId];
    for (std::size_t v : c.voxels) L[v] = kLabelThread;
    // Slabs of geodesic distance; the voxels within 2 of the thread take their nearest thread voxel's.
    std::unordered_map<std::size_t, double> d;
    std::vector<std::size_t> frontier;
    for (std::size_t a = 0; a < c.voxels.size(); ++a) {
      d[c.voxels[a]] = threadDist[a];
      frontier.push_back(c.voxels[a]);
    }
    std::vector<std::size_t> region = frontier;
    for (int ring = 0; ring < 2; ++ring) {
      std::vector<std::size_t> next;
      for (std::size_t v : frontier) {
        g.forNeighbours(v, true, [&](std::size_t u, int, int, int) {
          if (bright[u] || d.count(u)) return;
          d[u] = d.at(v);
          next.push_back(u);
        });
      }
      region.insert(region.end(), next.begin(), next.end());
      frontier = std::move(next);
    }
    const auto bins = static_cast<std::size_t>(threadSpan / o.centerlineStep) + 1;
    std::vector<P3> sum(bins, P3{0, 0, 0});
    std::vector<double> weight(bins, 0.0);
    for (std::size_t v : region) {
      const auto b = std::min(bins - 1, static_cast<std::size_t>(d.at(v) / o.centerlineStep));
      const double w = vol.voxels[v] - background(v);
      const P3 p = physical(vol, g, v);
      for (int a = 0; a < 3; ++a) sum[b][a] += w * p[a];
      weight[b] += w;
    }
    std::vector<P3> raw;
    for (std::size_t b = 0; b < bins; ++b) {
      if (weight[b] > 0.0) raw.push_back({sum[b][0] / weight[b], sum[b][1] / weight[b], sum[b][2] / weight[b]});
    }
    const int m = static_cast<int>(raw.size());
    for (int i = 0; i < m; ++i) {
      const int h = std::min({o.smoothingHalfWidth, i, m - 1 - i});
      P3 p{0, 0, 0};
      for (int t = i - h; t <= i + h; ++t) {
        for (int a = 0; a < 3; ++a) p[a] += raw[static_cast<std::size_t>(t)][a];
      }
      for (double& x : p) x /= (2 * h + 1);
      seg.centerline.push_back(p);
    }
    // The entry point on the foam's surface: the centerline's first tangent followed out of the foam.
    if (seg.centerline.size() > 4) {
      const P3 a = seg.centerline.front();
      const P3& b = seg.centerline[4];
      P3 t{a[0] - b[0], a[1] - b[1], a[2] - b[2]};
      const double len = std::hypot(t[0], t[1], t[2]);
      const double step = 0.02 * std::min({vol.spacing[0], vol.spacing[1], vol.spacing[2]});
      for (double s = step; len > 0 && s < 2.0 * o.centerlineStep; s += step) {
        const P3 p{a[0] + t[0] / len * s, a[1] + t[1] / len * s, a[2] + t[2] / len * s};
        const auto q = vol.nearestIndex(p);
        if (!vol.contains(q[0], q[1], q[2]) || !foam[g.index(q[0], q[1], q[2])]) {
          const double back = s - step;  // the last sample inside: the point stays in the foam
          seg.centerline.insert(seg.centerline.begin(),
                                P3{a[0] + t[0] / len * back, a[1] + t[1] / len * back, a[2] + t[2] / len * back});
          break;
        }
      }
    }
    for (std::size_t i = 1; i < seg.centerline.size(); ++i) {
      const P3& a = seg.centerline[i - 1];
      const P3& b = seg.centerline[i];
      seg.centerlineLength += std::hypot(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
    }
  }
  if (stop(0.85)) return cancelled();

  // Markers: compact bright blobs outside the foam, near its surface; HU-weighted centroids over the blob's
  // bounding box grown by 2 voxels, each voxel's weight its HU minus the background (foam or air) it lies in.
  const auto nearFoam = boxFilter(g, boxFilter(g, foam, false), false);
  for (std::size_t id = 1; id < comps.size(); ++id) {
    const auto& c = comps[id];
    if (id == threadId || c.insideFraction > 0.5) continue;
    if (c.extentMm > o.maxMarkerDiameter) {
      seg.warnings.push_back("a bright structure of " + std::to_string(c.extentMm) +
                             " mm outside the foam is too large for a marker");
      continue;
    }
    bool touches = false;
    for (std::size_t v : c.voxels) touches = touches || nearFoam[v];
    if (!touches) {
      seg.warnings.push_back("a bright blob away from the foam's surface is ignored");
      continue;
    }
    auto touchesBlob = [&](int i, int j, int k) {
      for (int dk = -1; dk <= 1; ++dk)
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            if (g.inside(i + di, j + dj, k + dk) &&
                static_cast<std::size_t>(bcc[g.index(i + di, j + dj, k + dk)]) == id) {
              return true;
            }
          }
      return false;
    };
    MarkerBlob mk;
    P3 s{0, 0, 0};
    double w = 0.0;
    for (int k = c.lo[2] - 2; k <= c.hi[2] + 2; ++k)
      for (int j = c.lo[1] - 2; j <= c.hi[1] + 2; ++j)
        for (int i = c.lo[0] - 2; i <= c.hi[0] + 2; ++i) {
          if (!g.inside(i, j, k)) continue;
          const std::size_t v = g.index(i, j, k);
          if (bcc[v] != 0 && static_cast<std::size_t>(bcc[v]) != id) continue;
          // Inside the foam only what touches the blob: deeper voxels hold no bead, only foam or obstacle rims.
          if (foam[v] && !touchesBlob(i, j, k)) continue;
          const double x = vol.voxels[v] - background(v);
          const P3 p = vol.indexToPhysical({double(i), double(j), double(k)});
          for (int a = 0; a < 3; ++a) s[a] += x * p[a];
          w += x;
        }
    if (w <= 0.0) continue;
    mk.centroid = {s[0] / w, s[1] / w, s[2] / w};
    mk.voxels = static_cast<int>(c.voxels.size());
    mk.volume = mk.voxels * vol.spacing[0] * vol.spacing[1] * vol.spacing[2];
    for (std::size_t v : c.voxels) L[v] = kLabelMarker;
    seg.markers.push_back(mk);
  }
  const double row = o.maxMarkerDiameter;
  std::sort(seg.markers.begin(), seg.markers.end(), [row](const MarkerBlob& a, const MarkerBlob& b) {
    const long ra = std::lround(a.centroid[1] / row), rb = std::lround(b.centroid[1] / row);
    return ra != rb ? ra < rb : a.centroid[0] < b.centroid[0];
  });
  if (seg.markers.empty()) seg.warnings.push_back("no marker found on the foam's surface");
  if (stop(1.0)) return cancelled();
  return {};
}

engine::Result<Segmentation> segment(const Volume& vol, const SegmentationOptions& o) {
  if (vol.empty() || vol.size[0] < 3 || vol.size[1] < 3 || vol.size[2] < 3) {
    return makeError("cannot segment: the volume is empty or thinner than 3 voxels along an axis");
  }
  if (vol.voxels.size() != static_cast<std::size_t>(vol.size[0]) * static_cast<std::size_t>(vol.size[1]) *
                               static_cast<std::size_t>(vol.size[2])) {
    return makeError("cannot segment: the voxel count does not match the volume's size");
  }
  const std::function<bool(double)> stop = [&](double fraction) {
    if (o.cancel && o.cancel->load()) return true;
    return o.progress && !o.progress(fraction);
  };
  const auto cancelled = [] { return makeError("segmentation cancelled"); };
  const Grid g(vol.size);
  const std::size_t n = g.count();
  Segmentation seg;
  if (!vol.modality.empty() && vol.modality != "CT") {
    seg.warnings.push_back("the image's modality is " + vol.modality + ", not CT: thresholds assume HU");
  }
  const auto [lo, hi] = vol.valueRange();
  std::size_t airCount = 0;
  for (Voxel x : vol.voxels) airCount += x <= o.foamThresholdHu ? 1 : 0;
  if (airCount == 0) {
    return makeError("cannot segment: no voxel is air (≤ " + std::to_string(int(o.foamThresholdHu)) +
                     " HU; values span " + std::to_string(lo) + " … " + std::to_string(hi) +
                     "): is this a CT in Hounsfield units?");
  }
  if (stop(0.05)) return cancelled();

  // Foam: (air, bright) threshold, opened by a 3×3×3 box (markers' rims and noise go), largest component.
  Mask bright(n), mask(n);
  for (std::size_t v = 0; v < n; ++v) {
    bright[v] = vol.voxels[v] > o.brightThresholdHu ? 1 : 0;
    mask[v] = (vol.voxels[v] > o.foamThresholdHu && !bright[v]) ? 1 : 0;
  }
  mask = boxFilter(g, boxFilter(g, std::move(mask), true), false);
  if (stop(0.2)) return cancelled();
  std::vector<int> sizes;
  std::vector<int> cc = components(g, mask, false, sizes);
  if (sizes.size() <= 1) {
    return makeError("cannot segment: no foam (a region between " + std::to_string(int(o.foamThresholdHu)) +
                     " and " + std::to_string(int(o.brightThresholdHu)) + " HU) in the image");
  }
  const auto largest = static_cast<int>(std::max_element(sizes.begin() + 1, sizes.end()) - sizes.begin());
  Mask foam(n);
  for (std::size_t v = 0; v < n; ++v) foam[v] = cc[v] == largest ? 1 : 0;
  if (stop(0.35)) return cancelled();
  // The rest runs on the foam's bounding box grown by a marker's size and a few voxels.
  std::array<int, 3> clo{vol.size}, chi{-1, -1, -1};
  for (std::size_t v = 0; v < n; ++v) {
    if (!foam[v]) continue;
    const auto p = g.ijk(v);
    for (int a = 0; a < 3; ++a) {
      clo[a] = std::min(clo[a], p[a]);
      chi[a] = std::max(chi[a], p[a]);
    }
  }
  Volume sub;
  sub.spacing = vol.spacing;
  sub.direction = vol.direction;
  sub.modality = vol.modality;
  for (int a = 0; a < 3; ++a) {
    if (clo[a] == 0 || chi[a] == vol.size[a] - 1) {
      return makeError("cannot segment: the foam touches the image's border (no air around it): is this a CT "
                       "of the phantom in Hounsfield units?");
    }
    const int margin = static_cast<int>(std::ceil(o.maxMarkerDiameter / vol.spacing[a])) + 3;
    clo[a] = std::max(0, clo[a] - margin);
    chi[a] = std::min(vol.size[a] - 1, chi[a] + margin);
    sub.size[a] = chi[a] - clo[a] + 1;
  }
  sub.origin = vol.indexToPhysical({double(clo[0]), double(clo[1]), double(clo[2])});
  const Grid sg(sub.size);
  sub.voxels.resize(sg.count());
  Mask subFoam(sg.count());
  for (int k = 0; k < sub.size[2]; ++k)
    for (int j = 0; j < sub.size[1]; ++j)
      for (int i = 0; i < sub.size[0]; ++i) {
        const std::size_t from = g.index(i + clo[0], j + clo[1], k + clo[2]);
        sub.voxels[sg.index(i, j, k)] = vol.voxels[from];
        subFoam[sg.index(i, j, k)] = foam[from];
      }
  Mask().swap(foam);
  if (auto st = segmentRegion(sub, std::move(subFoam), o, stop, seg); !st) return makeError(st.error());
  // The labels back on the whole image's grid.
  LabelImage full;
  full.size = vol.size;
  full.spacing = vol.spacing;
  full.origin = vol.origin;
  full.direction = vol.direction;
  full.labels.assign(n, kLabelAir);
  for (int k = 0; k < sub.size[2]; ++k)
    for (int j = 0; j < sub.size[1]; ++j)
      for (int i = 0; i < sub.size[0]; ++i) {
        full.labels[g.index(i + clo[0], j + clo[1], k + clo[2])] = seg.labels.labels[sg.index(i, j, k)];
      }
  seg.labels = std::move(full);
  return seg;
}


}  // namespace needlesteer::io
