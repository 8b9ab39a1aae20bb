#include "needlesteer/io/imaging/volume.hpp"

#include <algorithm>
#include <cmath>

namespace needlesteer::io {

std::array<double, 3> Volume::indexToPhysical(const std::array<double, 3>& index) const {
  std::array<double, 3> p = origin;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) p[r] += direction[3 * r + c] * spacing[c] * index[c];
  }
  return p;
}

std::array<double, 3> Volume::physicalToIndex(const std::array<double, 3>& point) const {
  // M = D · diag(spacing); solve M · index = point − origin by the adjugate (3×3, so exact and cheap).
  double m[3][3];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m[r][c] = direction[3 * r + c] * spacing[c];
  }
  const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                     m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                     m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  const double d[3] = {point[0] - origin[0], point[1] - origin[1], point[2] - origin[2]};
  if (det == 0.0) return {0.0, 0.0, 0.0};
  const double inv[3][3] = {
      {(m[1][1] * m[2][2] - m[1][2] * m[2][1]) / det, (m[0][2] * m[2][1] - m[0][1] * m[2][2]) / det,
       (m[0][1] * m[1][2] - m[0][2] * m[1][1]) / det},
      {(m[1][2] * m[2][0] - m[1][0] * m[2][2]) / det, (m[0][0] * m[2][2] - m[0][2] * m[2][0]) / det,
       (m[0][2] * m[1][0] - m[0][0] * m[1][2]) / det},
      {(m[1][0] * m[2][1] - m[1][1] * m[2][0]) / det, (m[0][1] * m[2][0] - m[0][0] * m[2][1]) / det,
       (m[0][0] * m[1][1] - m[0][1] * m[1][0]) / det}};
  std::array<double, 3> index{};
  for (int r = 0; r < 3; ++r) index[r] = inv[r][0] * d[0] + inv[r][1] * d[1] + inv[r][2] * d[2];
  return index;
}

std::array<int, 3> Volume::nearestIndex(const std::array<double, 3>& point) const {
  const std::array<double, 3> index = physicalToIndex(point);
  return {static_cast<int>(std::lround(index[0])), static_cast<int>(std::lround(index[1])),
          static_cast<int>(std::lround(index[2]))};
}

std::pair<Voxel, Voxel> Volume::valueRange() const {
  if (voxels.empty()) return {0, 0};
  const auto [lo, hi] = std::minmax_element(voxels.begin(), voxels.end());
  return {*lo, *hi};
}

bool sameGeometry(const Volume& a, const Volume& b, double tolerance) {
  if (a.size != b.size) return false;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(a.spacing[i] - b.spacing[i]) > tolerance) return false;
    if (std::abs(a.origin[i] - b.origin[i]) > tolerance) return false;
  }
  for (int i = 0; i < 9; ++i) {
    if (std::abs(a.direction[i] - b.direction[i]) > tolerance) return false;
  }
  return true;
}

}  // namespace needlesteer::io
