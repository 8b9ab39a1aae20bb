// The ranges of the demo phantom's options (phantom.hpp, checkPhantomOptions): each problem names the setting
// at fault and what it accepts, before anything is allocated.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

#include "needlesteer/io/imaging/phantom.hpp"
#include "phantom_detail.hpp"

namespace needlesteer::io {

namespace {

using namespace phantom_detail;

// A number as people write it: 120, 0.5, 79.1667.
std::string num(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

bool inRange(double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; }

PhantomOptionsProblem problem(PhantomSetting setting, std::string message) {
  return {setting, std::move(message)};
}

// How far the thread keeps from the foam's faces along an extent: 5 mm, or a quarter of a small foam's.
double threadClearance(double extent) { return std::min(kPhantomThreadClearanceMm, extent / 4); }

std::optional<PhantomOptionsProblem> checkFoamSize(const PhantomOptions& o) {
  static const char* const kNames[3] = {"length", "width", "thickness"};
  for (int c = 0; c < 3; ++c) {
    if (!inRange(o.foamSize[c], kPhantomMinFoamMm, kPhantomMaxFoamMm)) {
      return problem(PhantomSetting::FoamSize, std::string("the foam's ") + kNames[c] + " must be " +
                                                   num(kPhantomMinFoamMm) + " … " + num(kPhantomMaxFoamMm) +
                                                   " mm, got " + num(o.foamSize[c]));
    }
  }
  return std::nullopt;
}

std::optional<PhantomOptionsProblem> checkVoxels(const PhantomOptions& o) {
  if (!inRange(o.voxelSize, kPhantomMinVoxelMm, kPhantomMaxVoxelMm)) {
    return problem(PhantomSetting::VoxelSize, "the voxel size must be " + num(kPhantomMinVoxelMm) + " … " +
                                                  num(kPhantomMaxVoxelMm) + " mm, got " + num(o.voxelSize));
  }
  // The beads stand a diameter above the top face, and the margin is rounded to whole voxels.
  const double least = kMarkerDiameter + o.voxelSize;
  if (!std::isfinite(o.margin) || o.margin < least) {
    return problem(PhantomSetting::Margin, "the margin of air must be at least " + num(least) +
                                               " mm (the markers' diameter and a voxel), got " +
                                               num(o.margin));
  }
  return std::nullopt;
}

// Beads closer than two diameters would touch or merge in the image (and the bead lookup assumes they do
// not).
std::optional<PhantomOptionsProblem> checkMarkerPitch(double extent, double inset, int n, const char* axis,
                                                      const char* what) {
  if (n < 2) return std::nullopt;
  const double pitch = gridPitch(extent, inset, n);
  const double least = 2 * kMarkerDiameter;
  if (pitch >= least) return std::nullopt;
  return problem(PhantomSetting::Markers,
                 std::to_string(n) + " " + what + " on a foam " + num(extent) + " mm " + axis +
                     " put the beads " + num(pitch) + " mm apart; they need at least " + num(least) +
                     " mm (twice their diameter): fewer " + what + " or a larger foam");
}

std::optional<PhantomOptionsProblem> checkMarkers(const PhantomOptions& o) {
  const long long count = static_cast<long long>(o.markerColumns) * o.markerRows;
  if (o.markerColumns < 1 || o.markerRows < 1 || count < kPhantomMinMarkers || count > kPhantomMaxMarkers) {
    return problem(PhantomSetting::Markers, "the marker grid needs at least 1 column and 1 row and " +
                                                std::to_string(kPhantomMinMarkers) + " … " +
                                                std::to_string(kPhantomMaxMarkers) + " markers in all, got " +
                                                std::to_string(o.markerColumns) + " × " +
                                                std::to_string(o.markerRows));
  }
  if (auto p =
          checkMarkerPitch(o.foamSize[0], markerInsetX(o.foamSize[0]), o.markerColumns, "long", "columns")) {
    return p;
  }
  return checkMarkerPitch(o.foamSize[1], markerInsetY(o.foamSize[1]), o.markerRows, "wide", "rows");
}

std::optional<PhantomOptionsProblem> checkThread(const PhantomOptions& o) {
  const double length = o.foamSize[0], width = o.foamSize[1];
  const double deepest = length - threadClearance(length);
  if (!inRange(o.threadDepth, kPhantomMinThreadDepthMm, deepest)) {
    return problem(PhantomSetting::Thread, "the thread's depth must be " + num(kPhantomMinThreadDepthMm) +
                                               " … " + num(deepest) + " mm for a foam " + num(length) +
                                               " mm long (it ends at least " + num(threadClearance(length)) +
                                               " mm before the far face), got " + num(o.threadDepth));
  }
  const double widest = width / 2 - threadClearance(width);
  if (!inRange(std::abs(o.threadOffset), 0.0, widest)) {
    return problem(PhantomSetting::Thread, "the thread's offset must be within ±" + num(widest) +
                                               " mm for a foam " + num(width) + " mm wide (it keeps " +
                                               num(threadClearance(width)) +
                                               " mm from the side faces), got " + num(o.threadOffset));
  }
  // y' = 2 e / D at the end: beyond D/2 the thread would turn more than 45° from the entry direction (and
  // could cut the obstacle, which is placed for a gentle bend).
  if (std::abs(o.threadOffset) > o.threadDepth / 2) {
    return problem(PhantomSetting::Thread,
                   "the thread's offset must be within ±" + num(o.threadDepth / 2) +
                       " mm, half its depth (its end turns at most 45° from the entry "
                       "direction), got " +
                       num(o.threadOffset));
  }
  if (o.obstacle && std::abs(o.threadOffset) < kPhantomMinObstacleOffsetMm) {
    return problem(
        PhantomSetting::Thread,
        "with the obstacle the thread's offset must be at least " + num(kPhantomMinObstacleOffsetMm) +
            " mm either way (the obstacle's radius is 0.3 × the offset, and the thread must pass it), "
            "got " +
            num(o.threadOffset) + ": bend the thread more or leave the obstacle out");
  }
  return std::nullopt;
}

std::optional<PhantomOptionsProblem> checkPose(const PhantomOptions& o) {
  static const char* const kNames[3] = {"rx", "ry", "rz"};
  for (int c = 0; c < 3; ++c) {
    if (!inRange(o.pose[c], -kPhantomMaxPoseDegrees, kPhantomMaxPoseDegrees)) {
      return problem(PhantomSetting::Pose,
                     std::string("the pose's ") + kNames[c] + " must be " + num(-kPhantomMaxPoseDegrees) +
                         " … " + num(kPhantomMaxPoseDegrees) + " degrees, got " + num(o.pose[c]));
    }
  }
  return std::nullopt;
}

std::optional<PhantomOptionsProblem> checkImageSize(const PhantomOptions& o) {
  const auto size = phantomImageSize(o);
  const double voxels =
      static_cast<double>(size[0]) * static_cast<double>(size[1]) * static_cast<double>(size[2]);
  if (voxels <= static_cast<double>(kPhantomMaxVoxels)) return std::nullopt;
  std::ostringstream text;
  text << std::fixed << std::setprecision(1) << "the image would be " << size[0] << " × " << size[1] << " × "
       << size[2] << " = " << voxels / 1e6 << " million voxels, more than the "
       << kPhantomMaxVoxels / 1'000'000 << " million allowed: a coarser voxel size or a smaller foam";
  return problem(PhantomSetting::ImageSize, text.str());
}

}  // namespace

std::optional<PhantomOptionsProblem> checkPhantomOptions(const PhantomOptions& options) {
  // In this order: the later checks use what the earlier ones accepted (the size, then the voxel size).
  for (const auto& check :
       {checkFoamSize, checkVoxels, checkMarkers, checkThread, checkPose, checkImageSize}) {
    if (auto p = check(options)) return p;
  }
  return std::nullopt;
}

}  // namespace needlesteer::io
