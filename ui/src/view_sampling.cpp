#include "needlesteer/ui/view_sampling.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace needlesteer::ui {

namespace {

// LPS mm → continuous index, precomputed once per image: index = (D · diag(spacing))⁻¹ (p − origin).
struct IndexMap {
  Eigen::Matrix3d toIndex;
  Eigen::Vector3d origin;
  std::array<int, 3> size;

  template <class Image>
  explicit IndexMap(const Image& image) : size(image.size) {
    Eigen::Matrix3d m;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) m(r, c) = image.direction[static_cast<size_t>(3 * r + c)] * image.spacing[static_cast<size_t>(c)];
    toIndex = m.inverse();
    origin = Eigen::Vector3d(image.origin[0], image.origin[1], image.origin[2]);
  }
  Eigen::Vector3d operator()(const Eigen::Vector3d& p) const { return toIndex * (p - origin); }
  // Inside the voxels' cells: −½ … size − ½ along every axis.
  bool inside(const Eigen::Vector3d& index) const {
    for (int a = 0; a < 3; ++a)
      if (!(index[a] >= -0.5 && index[a] <= size[static_cast<size_t>(a)] - 0.5)) return false;
    return true;
  }
};

double sampleAtIndex(const io::Volume& volume, const IndexMap& map, const Eigen::Vector3d& index,
                     Interpolation interpolation, double outside) {
  if (!map.inside(index)) return outside;
  if (interpolation == Interpolation::Nearest) {
    const int i = std::clamp(static_cast<int>(std::lround(index[0])), 0, volume.size[0] - 1);
    const int j = std::clamp(static_cast<int>(std::lround(index[1])), 0, volume.size[1] - 1);
    const int k = std::clamp(static_cast<int>(std::lround(index[2])), 0, volume.size[2] - 1);
    return volume.at(i, j, k);
  }
  // Trilinear between the eight surrounding voxel centres, the index clamped to the outermost centres.
  int lo[3];
  double t[3];
  for (int a = 0; a < 3; ++a) {
    const int n = volume.size[static_cast<size_t>(a)];
    const double x = std::clamp(index[a], 0.0, static_cast<double>(n - 1));
    lo[a] = std::min(static_cast<int>(std::floor(x)), std::max(n - 2, 0));
    t[a] = n > 1 ? x - lo[a] : 0.0;
  }
  const auto at = [&](int di, int dj, int dk) {
    return static_cast<double>(volume.at(std::min(lo[0] + di, volume.size[0] - 1), std::min(lo[1] + dj, volume.size[1] - 1),
                                         std::min(lo[2] + dk, volume.size[2] - 1)));
  };
  const double c00 = at(0, 0, 0) * (1 - t[0]) + at(1, 0, 0) * t[0];
  const double c10 = at(0, 1, 0) * (1 - t[0]) + at(1, 1, 0) * t[0];
  const double c01 = at(0, 0, 1) * (1 - t[0]) + at(1, 0, 1) * t[0];
  const double c11 = at(0, 1, 1) * (1 - t[0]) + at(1, 1, 1) * t[0];
  const double c0 = c00 * (1 - t[1]) + c10 * t[1];
  const double c1 = c01 * (1 - t[1]) + c11 * t[1];
  return c0 * (1 - t[2]) + c1 * t[2];
}

std::uint8_t labelAtIndex(const io::LabelImage& labels, const IndexMap& map, const Eigen::Vector3d& index) {
  if (!map.inside(index)) return io::kLabelAir;
  const int i = std::clamp(static_cast<int>(std::lround(index[0])), 0, labels.size[0] - 1);
  const int j = std::clamp(static_cast<int>(std::lround(index[1])), 0, labels.size[1] - 1);
  const int k = std::clamp(static_cast<int>(std::lround(index[2])), 0, labels.size[2] - 1);
  const size_t n = static_cast<size_t>(i) +
                   static_cast<size_t>(labels.size[0]) * (static_cast<size_t>(j) + static_cast<size_t>(labels.size[1]) * static_cast<size_t>(k));
  return n < labels.labels.size() ? labels.labels[n] : static_cast<std::uint8_t>(io::kLabelAir);
}

Eigen::Vector3d column(const io::Volume& volume, int c) {
  return Eigen::Vector3d(volume.direction[static_cast<size_t>(c)], volume.direction[static_cast<size_t>(3 + c)],
                         volume.direction[static_cast<size_t>(6 + c)]);
}

// The mm that one voxel step along the index axis most aligned with a world direction moves along it.
double alignedStep(const io::Volume& volume, const Eigen::Vector3d& direction) {
  int best = 0;
  double bestCos = -1.0;
  for (int c = 0; c < 3; ++c) {
    const double cosine = std::abs(column(volume, c).dot(direction));
    if (cosine > bestCos) bestCos = cosine, best = c;
  }
  return volume.spacing[static_cast<size_t>(best)] * std::max(bestCos, 1e-6);
}

}  // namespace

Eigen::Vector2d SlicePlane::sampleCoordinates(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d d = p - origin;
  return {d.dot(u) / spacingU, d.dot(v) / spacingV};
}

SlicePlane SliceStack::plane(int index) const {
  SlicePlane p = first;
  p.origin += std::clamp(index, 0, std::max(count - 1, 0)) * step * first.normal();
  return p;
}

int SliceStack::nearestIndex(const Eigen::Vector3d& p) const {
  if (count <= 0) return 0;
  const double d = first.distance(p) / step;
  return std::clamp(static_cast<int>(std::lround(d)), 0, count - 1);
}

SliceStack makeSliceStack(const io::Volume& volume, const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                          const Eigen::Vector3d& w) {
  SliceStack stack;
  if (volume.empty()) return stack;
  const Eigen::Vector3d n = w.normalized();
  // World extent of the voxel centres along u, v and n (the eight corners of the index box).
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (int corner = 0; corner < 8; ++corner) {
    const std::array<double, 3> index{(corner & 1) ? volume.size[0] - 1.0 : 0.0, (corner & 2) ? volume.size[1] - 1.0 : 0.0,
                                      (corner & 4) ? volume.size[2] - 1.0 : 0.0};
    const auto p = volume.indexToPhysical(index);
    const Eigen::Vector3d q(p[0], p[1], p[2]);
    const Eigen::Vector3d c(q.dot(u), q.dot(v), q.dot(n));
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  const double stepU = alignedStep(volume, u);
  const double stepV = alignedStep(volume, v);
  const double stepN = alignedStep(volume, n);
  SlicePlane& p = stack.first;
  p.u = u;
  p.v = v;
  p.w = n;
  p.spacingU = stepU;
  p.spacingV = stepV;
  p.width = static_cast<int>(std::lround((hi[0] - lo[0]) / stepU)) + 1;
  p.height = static_cast<int>(std::lround((hi[1] - lo[1]) / stepV)) + 1;
  p.origin = lo[0] * u + lo[1] * v + lo[2] * n;
  stack.step = stepN;
  stack.count = static_cast<int>(std::lround((hi[2] - lo[2]) / stepN)) + 1;
  return stack;
}

double sampleVolume(const io::Volume& volume, const Eigen::Vector3d& lpsMm, Interpolation interpolation,
                    double outside) {
  if (volume.empty()) return outside;
  const IndexMap map(volume);
  return sampleAtIndex(volume, map, map(lpsMm), interpolation, outside);
}

std::uint8_t sampleLabel(const io::LabelImage& labels, const Eigen::Vector3d& lpsMm) {
  if (labels.labels.empty()) return io::kLabelAir;
  const IndexMap map(labels);
  return labelAtIndex(labels, map, map(lpsMm));
}

int windowLevelGrey(double value, double window, double level) {
  const double w = std::max(window, 1e-6);
  const double t = std::clamp((value - (level - w / 2)) / w, 0.0, 1.0);
  return static_cast<int>(std::lround(255.0 * t));
}

QColor labelColour(std::uint8_t label) {
  switch (label) {
    case io::kLabelFoam: return QColor(242, 201, 76);
    case io::kLabelThread: return QColor(235, 40, 40);
    case io::kLabelMarker: return QColor(40, 220, 80);
    case io::kLabelObstacle: return QColor(60, 110, 255);
    default: return QColor(0, 0, 0, 0);
  }
}

QImage reslice(const io::Volume& volume, const io::LabelImage* labels, const SlicePlane& plane,
               const ResliceOptions& options) {
  QImage image(std::max(plane.width, 1), std::max(plane.height, 1), QImage::Format_RGB32);
  image.fill(Qt::black);
  if (volume.empty() || plane.width <= 0 || plane.height <= 0) return image;
  const IndexMap volumeMap(volume);
  const bool overlay = labels && !labels->labels.empty() && options.labelOpacity > 0;
  std::optional<IndexMap> labelMap;
  if (overlay) labelMap.emplace(*labels);
  const double alpha = std::clamp(options.labelOpacity, 0.0, 1.0);
  // The index moves linearly with the sample: step it instead of mapping every sample.
  const Eigen::Vector3d indexOrigin = volumeMap(plane.origin);
  const Eigen::Vector3d indexDu = volumeMap.toIndex * (plane.spacingU * plane.u);
  const Eigen::Vector3d indexDv = volumeMap.toIndex * (plane.spacingV * plane.v);
  for (int r = 0; r < plane.height; ++r) {
    auto* line = reinterpret_cast<QRgb*>(image.scanLine(r));
    for (int c = 0; c < plane.width; ++c) {
      const Eigen::Vector3d index = indexOrigin + c * indexDu + r * indexDv;
      const double value = sampleAtIndex(volume, volumeMap, index, options.interpolation, io::kAirHu);
      const int grey = volumeMap.inside(index) ? windowLevelGrey(value, options.window, options.level) : 0;
      int red = grey, green = grey, blue = grey;
      if (overlay) {
        const std::uint8_t label = labelAtIndex(*labels, *labelMap, (*labelMap)(plane.samplePoint(c, r)));
        if (label != io::kLabelAir) {
          const QColor colour = labelColour(label);
          if (colour.alpha() > 0) {
            red = static_cast<int>(std::lround((1 - alpha) * grey + alpha * colour.red()));
            green = static_cast<int>(std::lround((1 - alpha) * grey + alpha * colour.green()));
            blue = static_cast<int>(std::lround((1 - alpha) * grey + alpha * colour.blue()));
          }
        }
      }
      line[c] = qRgb(red, green, blue);
    }
  }
  return image;
}

}  // namespace needlesteer::ui
