#pragma once
// Segmentation of a CT of the paper's set-up (§VI-B): the foam block, the metallic thread slipped inside it
// (the desired path), the markers on its surface and the obstacles the plan must avoid.
//
// Foam: threshold between air and foam, a 3×3×3 opening (cuts the markers and noise off; a box is
// unchanged by it), largest 6-connected component, hole filling. Thread: the longest bright component inside
// the foam, ordered by its geodesic (Dijkstra, 26-neighbour) distance from the end that touches the air,
// averaged in slabs along that distance with background-subtracted HU weights, then smoothed. Markers:
// compact bright blobs on the foam's surface, intensity-weighted sub-voxel centroids. Obstacles: regions
// of intermediate density (between foam and bright) inside the foam, away from bright structures.
#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "needlesteer/engine/result.hpp"
#include "needlesteer/io/imaging/image_import.hpp"
#include "needlesteer/io/imaging/volume.hpp"

namespace needlesteer::io {

enum Label : std::uint8_t { kLabelAir = 0, kLabelFoam = 1, kLabelThread = 2, kLabelMarker = 3, kLabelObstacle = 4 };

// A label image on the geometry of the volume it came from.
struct LabelImage {
  std::array<int, 3> size{0, 0, 0};
  std::array<double, 3> spacing{1, 1, 1};
  std::array<double, 3> origin{0, 0, 0};
  std::array<double, 9> direction{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::vector<std::uint8_t> labels;  // i fastest, as Volume::voxels

  std::size_t count(std::uint8_t label) const;
  double voxelVolume() const { return spacing[0] * spacing[1] * spacing[2]; }  // mm³
};

// The label image as an int16 Volume (same geometry), e.g. to write it with writeVolume.
Volume labelsAsVolume(const LabelImage& labels);

struct SegmentationOptions {
  double foamThresholdHu = -925.0;    // air/foam boundary (air −1000, soft foams −950…−800)
  double brightThresholdHu = 500.0;   // thread and markers are above it
  double obstacleMinHu = -400.0;      // obstacles lie between this and brightThresholdHu
  double minObstacleVolume = 5.0;     // mm³: smaller intermediate-density regions are ignored
  double minThreadLength = 10.0;      // mm: the thread is the longest bright structure at least this long
  double maxMarkerDiameter = 6.0;     // mm: bright blobs larger than this are not markers
  double centerlineStep = 0.5;        // mm of geodesic distance per slab
  int smoothingHalfWidth = 2;         // slabs on each side in the moving average of the centerline
  ProgressCallback progress;
  const std::atomic<bool>* cancel = nullptr;
};

struct MarkerBlob {
  std::array<double, 3> centroid{};  // mm, LPS, HU-weighted with background subtraction
  int voxels = 0;                    // voxels above the bright threshold
  double volume = 0.0;               // mm³ of those voxels
};

struct ObstacleRegion {
  std::array<double, 3> centroid{};  // mm, LPS
  std::array<double, 3> boundsMin{};
  std::array<double, 3> boundsMax{};
  int voxels = 0;
  double volume = 0.0;  // mm³
};

struct FoamStats {
  int voxels = 0;  // the foam with everything inside it (thread, obstacles)
  double volume = 0.0;  // mm³
  std::array<double, 3> boundsMin{};  // mm, LPS, of the voxels' faces
  std::array<double, 3> boundsMax{};
  double meanHu = 0.0;  // background estimates used for the weighting
  double airHu = 0.0;
};

struct Segmentation {
  LabelImage labels;
  FoamStats foam;
  // From the entry point on the foam surface to the end, one point per slab, mm, LPS.
  std::vector<std::array<double, 3>> centerline;
  double centerlineLength = 0.0;  // mm, along the polyline
  std::vector<MarkerBlob> markers;  // sorted by y, then x (rows of the marker grid)
  std::vector<ObstacleRegion> obstacles;
  std::vector<std::string> warnings;
};

// An error (saying why) when the volume is empty, not in HU, holds no foam surrounded by air, or when
// cancelled. A missing thread or missing markers are warnings, not errors.
engine::Result<Segmentation> segment(const Volume& volume, const SegmentationOptions& options = {});

}  // namespace needlesteer::io
