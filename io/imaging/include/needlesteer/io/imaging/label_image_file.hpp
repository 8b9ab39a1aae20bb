#pragma once
// Reading back what `needlesteer-cli segment` writes: the label image (labels.nrrd, an int16 volume whose
// voxels are the Label values 0 … 4) and the geometry beside it (geometry.json: foam bounds, thread
// centerline, marker centroids, mm, LPS), so that `mesh` can mesh a segmentation without segmenting again.
#include <array>
#include <string>
#include <vector>

#include "needlesteer/engine/result.hpp"
#include "needlesteer/io/imaging/segmentation.hpp"
#include "needlesteer/io/imaging/volume.hpp"

namespace needlesteer::io {

// Every voxel holds one of the labels (air, foam, thread, marker, obstacle) and some voxel is tissue.
// A CT never passes: its air is about −1000 HU.
bool isLabelVolume(const Volume& volume);

// The volume as a label image (same geometry); an error naming the first voxel that is not a label.
engine::Result<LabelImage> labelImageFromVolume(const Volume& volume);

struct SegmentationGeometry {
  std::array<double, 3> foamBoundsMin{}, foamBoundsMax{};  // mm, LPS
  std::vector<std::array<double, 3>> centerline;            // mm, LPS, from the entry
  std::vector<std::array<double, 3>> markers;               // centroids, mm, LPS
};

// geometry.json as `segment` writes it; an error naming the file and the entry that is missing or wrong.
engine::Result<SegmentationGeometry> readSegmentationGeometry(const std::string& path);

// The foam's bounds (mm, LPS, of the voxels' faces) from the labels: foam, thread and obstacles.
engine::Result<std::array<std::array<double, 3>, 2>> tissueBounds(const LabelImage& labels);

}  // namespace needlesteer::io
