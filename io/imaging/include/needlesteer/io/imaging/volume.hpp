#pragma once
// Volume: a 3-D scalar image on a regular grid in physical LPS millimetres, as ITK and DICOM define it.
// CT values are Hounsfield units. Plain data: import fills it, the phantom builds it, segmentation reads it.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace needlesteer::io {

// int16 holds every HU a CT scanner writes (−1024 … 3071, extended scales up to ~30 000) at half the
// memory of float: a 512×512×600 series is 315 MB.
using Voxel = std::int16_t;
inline constexpr Voxel kAirHu = -1000;

// What the source says about the data: people see it, nothing computes with it.
struct VolumeMetadata {
  std::string patientName;
  std::string patientId;
  std::string studyUid;
  std::string studyDescription;
  std::string studyDate;
  std::string seriesUid;
  std::string seriesNumber;
  std::string seriesDescription;
  std::string manufacturer;
  std::string sourcePath;    // the file or folder it was read from
  std::string sourceFormat;  // "DICOM series", "DICOM", "NRRD", "MetaImage", "NIfTI", "synthetic"
  // Everything the import noticed that a person must see (uneven slices, rounded values...).
  std::vector<std::string> warnings;
};

struct Volume {
  std::array<int, 3> size{0, 0, 0};         // voxels along i, j, k
  std::array<double, 3> spacing{1, 1, 1};   // mm between voxel centres along i, j, k
  std::array<double, 3> origin{0, 0, 0};    // mm, LPS: the centre of voxel (0, 0, 0)
  std::array<double, 9> direction{1, 0, 0,  // row-major 3×3; column c is the LPS unit vector of
                                  0, 1, 0,  // index axis c (ITK's direction matrix)
                                  0, 0, 1};
  std::vector<Voxel> voxels;  // i fastest, then j, then k
  std::string modality;       // DICOM modality ("CT", "MR"...); empty when unknown
  VolumeMetadata metadata;

  std::size_t voxelCount() const { return voxels.size(); }
  bool empty() const { return voxels.empty(); }
  bool contains(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < size[0] && j < size[1] && k < size[2];
  }
  std::size_t linearIndex(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(size[0]) *
               (static_cast<std::size_t>(j) +
                static_cast<std::size_t>(size[1]) * static_cast<std::size_t>(k));
  }
  Voxel at(int i, int j, int k) const { return voxels[linearIndex(i, j, k)]; }
  Voxel& at(int i, int j, int k) { return voxels[linearIndex(i, j, k)]; }

  // Continuous index (voxel centres at integers) → LPS mm: origin + D · diag(spacing) · index.
  std::array<double, 3> indexToPhysical(const std::array<double, 3>& index) const;
  // LPS mm → continuous index; the exact inverse of indexToPhysical (D need not be orthogonal).
  std::array<double, 3> physicalToIndex(const std::array<double, 3>& point) const;
  // The nearest voxel's index, which may lie outside the volume (check with contains()).
  std::array<int, 3> nearestIndex(const std::array<double, 3>& point) const;
  // Smallest and largest voxel value; {0, 0} for an empty volume.
  std::pair<Voxel, Voxel> valueRange() const;
};

// Same size, and spacing, origin and direction within `tolerance` (mm, and unitless for cosines).
bool sameGeometry(const Volume& a, const Volume& b, double tolerance = 1e-6);

}  // namespace needlesteer::io
