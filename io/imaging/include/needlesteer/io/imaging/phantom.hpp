#pragma once
// The demo phantom: a deterministic synthetic CT of the paper's set-up (§VI-B) — a polyurethane foam block
// 120 × 60 × 10 mm in air, a curved metallic thread slipped inside it (the desired path), 25 spherical
// markers on its top face and, optionally, an obstacle — with partial-volume effect and CT noise, ~0.5 mm
// voxels. Written as NRRD and as a DICOM CT series with its ground truth as JSON beside it, so that import,
// segmentation and meshing can be checked against known geometry.
//
// Frame (LPS mm): the foam spans x 0…120 (length; the needle enters through the x = 0 face), y 0…60
// (width), z 0…10 (thickness); the "top" face is z = 10. Voxel faces lie on the foam's faces.
//
// Densities (HU), chosen to be realistic: air −1000; polyurethane foam of ~0.15 g/cm³ ≈ −850 (soft foams
// span about −950…−800); steel attenuates ~16× water, ≈ +15000, so even the 0.5 mm thread's partial-volume
// voxels are bright and its core saturates; the markers are small ceramic/aluminium beads, +2000; the
// obstacle is a silicone-rubber plug, +150. Noise: Gaussian, σ = 20 HU, a typical value for a 0.5 mm
// reconstruction. Values are then clipped to a scanner's 12-bit range, −1024…3071, as CT images are.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "needlesteer/engine/result.hpp"
#include "needlesteer/io/imaging/volume.hpp"

namespace needlesteer::io {

struct PhantomOptions {
  std::uint64_t seed = 1;  // noise; the same seed gives the same voxels (and the same NRRD bytes)
  bool obstacle = true;
  double voxelSize = 0.5;    // mm, isotropic
  double margin = 5.0;       // mm of air around the foam on every side
  int supersampling = 4;     // samples per voxel and axis for the partial-volume effect (4 → 64)
  double noiseSigma = 20.0;  // HU; 0 for a noiseless phantom
  double airHu = -1000.0;
  double foamHu = -850.0;
  double threadHu = 15000.0;
  double markerHu = 2000.0;
  double obstacleHu = 150.0;
  double minHu = -1024.0;  // the scanner's range: every voxel is clipped to it
  double maxHu = 3071.0;
};

// A cylinder across the foam's thickness (axis along z), placed where the straight line from the
// thread's entry to its end passes, so that a straight insertion would hit it and the thread avoids it.
struct PhantomObstacle {
  std::array<double, 3> centre{};  // mm, the middle of the axis
  std::array<double, 3> axis{0, 0, 1};
  double radius = 0.0;  // mm
  double height = 0.0;  // mm
  double hu = 0.0;
};

struct PhantomTruth {
  std::array<double, 3> foamMin{};  // mm, LPS
  std::array<double, 3> foamMax{};
  // The thread's centreline from its entry point (the middle of the x = 0 face) to its end, one point every
  // 0.25 mm of arc length: a cubic Bézier in the foam's mid-plane z = 5 mm, 80 mm long.
  std::vector<std::array<double, 3>> threadCenterline;
  double threadDiameter = 0.5;                       // mm
  double threadLength = 80.0;                        // mm
  std::vector<std::array<double, 3>> markerCentres;  // 25, a 5 × 5 grid resting on the top face
  double markerDiameter = 2.0;                       // mm
  std::optional<PhantomObstacle> obstacle;
  double airHu = 0.0;
  double foamHu = 0.0;
  double threadHu = 0.0;
  double markerHu = 0.0;
  double noiseSigma = 0.0;
  double minHu = 0.0;
  double maxHu = 0.0;
  std::uint64_t seed = 0;
};

struct Phantom {
  Volume volume;  // 260 × 140 × 40 voxels with the defaults
  PhantomTruth truth;
};

Phantom makePhantom(const PhantomOptions& options = {});

enum class PhantomFormat { Nrrd, Dicom, Both };

struct PhantomFiles {
  std::string nrrd;         // <dir>/phantom.nrrd (empty when not written)
  std::string dicomFolder;  // <dir>/dicom (slice_0000.dcm ...), empty when not written
  std::string groundTruth;  // <dir>/ground_truth.json
  int dicomFiles = 0;
};

// Writes the phantom into `dir` (created if needed) and its ground truth as ground_truth.json.
engine::Result<PhantomFiles> writePhantom(const Phantom& phantom, const std::string& dir,
                                          PhantomFormat format);

// The ground truth as JSON text (what ground_truth.json holds), and back.
std::string phantomTruthJson(const Phantom& phantom);
engine::Result<PhantomTruth> readPhantomTruth(const std::string& path);

}  // namespace needlesteer::io
