#pragma once
// The demo phantom: a deterministic synthetic CT of the paper's set-up (§VI-B) — a polyurethane foam block
// 120 × 60 × 10 mm in air, a curved metallic thread slipped inside it (the desired path), 25 spherical
// markers on its top face and, optionally, an obstacle — with partial-volume effect and CT noise, ~0.5 mm
// voxels. Written as NRRD and as a DICOM CT series with its ground truth as JSON beside it, so that import,
// segmentation and meshing can be checked against known geometry. The foam's size, the marker grid, the
// thread's depth and bend, the foam's pose on the table and the voxel size can be changed, so that the chain
// CT → segmentation → mesh can be tested on set-ups other than the paper's; the defaults are the paper's,
// and give exactly the voxels they always did.
//
// The foam's own frame (mm): the foam spans x 0…L (length; the needle enters through the x = 0 face),
// y 0…W (width), z 0…H (thickness); the "top" face is z = H. Its centre is c = (L/2, W/2, H/2).
// The scanner's frame (LPS mm) is the image's. The foam lies on the table with a pose: it (with its thread,
// markers and obstacle) is turned about its centre by R = Rz(rz) · Ry(ry) · Rx(rx) — right-handed rotations
// about the scanner's x, y and z axes, first rx, then ry, then rz — so that the point f of the foam's frame
// lies at p = c + R (f − c) in the scanner's frame, and c has the same coordinates in both. With pose 0 the
// two frames coincide and voxel faces lie on the foam's faces. The image grid stays axis-aligned in the
// scanner's frame (its direction is the identity, as a CT's usually is) and holds the turned foam plus a
// margin of air: an oblique foam's faces cut its voxels obliquely, as they would in a real scan.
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
  // The foam: length (x, the needle's direction), width (y), thickness (z), mm.
  std::array<double, 3> foamSize{120.0, 60.0, 10.0};
  // The marker beads: a grid of markerColumns (along x) × markerRows (along y) on the top face, spread as the
  // paper's are: from L/12 to L − L/12 in x and from W/10 to W − W/10 in y (10…110 and 6…54 mm for the
  // paper's foam); a single column or row lies on the face's middle line.
  int markerColumns = 5;
  int markerRows = 5;
  // The thread keeps the paper's curve, y = W/2 + offset (x/depth)² in the mid-plane z = H/2 (for the
  // defaults y = 30 + 10 (x/80)², the paper's desired path), entering at the middle of the x = 0 face.
  // threadDepth is the insertion depth: the thread's length along that curve (so it ends a little short of
  // x = depth, at x = 79.2 mm for the defaults, rounded down to its 0.25 mm point spacing); threadOffset is
  // the curve's lateral offset at x = depth, towards +y (negative: towards −y).
  double threadDepth = 80.0;   // mm
  double threadOffset = 10.0;  // mm
  // The foam's pose on the table, degrees: rx, ry, rz of R = Rz · Ry · Rx (see the top of this file).
  std::array<double, 3> pose{0.0, 0.0, 0.0};
  double voxelSize = 0.5;    // mm, isotropic
  double margin = 5.0;       // mm of air around the (turned) foam's bounding box on every side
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

// The ranges checkPhantomOptions accepts: beyond them the phantom stops being a plausible scan (a foam of
// a metre, beads that touch, a thread that leaves the foam) or the image stops fitting in memory.
inline constexpr double kPhantomMinFoamMm = 5.0;  // each of length, width, thickness
inline constexpr double kPhantomMaxFoamMm = 400.0;
// At least 3 markers in all, what a rigid registration needs; a single row or column (1 × 3) is allowed but
// puts them in a line, which leaves the rotation about that line undetermined.
inline constexpr int kPhantomMinMarkers = 3;
inline constexpr int kPhantomMaxMarkers = 100;
inline constexpr double kPhantomMinThreadDepthMm = 1.0;
// The thread ends this far from the far face and keeps this far from the side faces (or a quarter of the
// length or width of a foam too small for it).
inline constexpr double kPhantomThreadClearanceMm = 5.0;
// With the obstacle, whose radius is 0.3 × |threadOffset| (3 mm for the paper's 10 mm), the thread must bend
// at least this much to pass beside it.
inline constexpr double kPhantomMinObstacleOffsetMm = 3.0;
inline constexpr double kPhantomMaxPoseDegrees = 180.0;  // each angle in −180…180
inline constexpr double kPhantomMinVoxelMm = 0.1;
inline constexpr double kPhantomMaxVoxelMm = 2.0;
inline constexpr std::int64_t kPhantomMaxVoxels = 50'000'000;  // 100 MB of int16

// Which setting a problem is about, so that a command line can name its own option.
enum class PhantomSetting { FoamSize, Markers, Thread, Pose, VoxelSize, Margin, ImageSize };

struct PhantomOptionsProblem {
  PhantomSetting setting;
  std::string message;  // what is wrong and the accepted range, e.g. "the length must be 5 … 400 mm, got 500"
};

// The first problem with `options`, or none. makePhantom does not check: options from a user go through
// this first (it allocates nothing, so it also refuses an image too large before it is made).
std::optional<PhantomOptionsProblem> checkPhantomOptions(const PhantomOptions& options);

// The image's size in voxels for `options`, without making it (what makePhantom's volume.size will be).
std::array<std::int64_t, 3> phantomImageSize(const PhantomOptions& options);

// A cylinder across the foam's thickness (axis along the foam's z), placed where the straight line from the
// thread's entry to its end passes, so that a straight insertion would hit it and the thread avoids it.
// For another thread it keeps the paper's proportions: at 3/4 of the depth (60 of 80 mm), radius
// 0.3 × |offset| (3 of 10 mm), 1 mm of foam above and below it. In the truth, centre and axis are in the
// scanner's frame (the axis is the foam's z axis).
struct PhantomObstacle {
  std::array<double, 3> centre{};  // mm, the middle of the axis
  std::array<double, 3> axis{0, 0, 1};
  double radius = 0.0;  // mm
  double height = 0.0;  // mm
  double hu = 0.0;
};

// What the phantom is made of. Every point is in the scanner's frame (LPS mm): where a segmentation of the
// CT must find it. The foam's pose gives the foam's own frame, to compare there too.
struct PhantomTruth {
  // The axis-aligned bounding box of the foam in the scanner's frame (what a segmentation's foam bounds
  // find); for pose 0 the foam itself, 0…L × 0…W × 0…H.
  std::array<double, 3> foamMin{};  // mm, LPS
  std::array<double, 3> foamMax{};
  // The foam's pose: p = foamCentre + foamRotation · (f − foamCentre) takes a point f of the foam's own
  // frame (the box 0…foamSize) to the scanner's (see the top of this file, and foamToScanner below).
  std::array<double, 3> foamSize{};                               // mm: length, width, thickness
  std::array<double, 3> foamCentre{};                             // mm, the same in both frames
  std::array<double, 9> foamRotation{1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major R; column c: the foam's axis c
  std::array<double, 3> poseDegrees{};                            // rx, ry, rz of R = Rz · Ry · Rx
  // The thread's centreline from its entry point (the middle of the foam's x = 0 face) to its end, one point
  // every 0.25 mm of arc length: in the foam's frame a cubic Bézier in its mid-plane, y = W/2 + offset
  // (x/depth)² (for the defaults y = 30 + 10 (x/80)², 80 mm long).
  std::vector<std::array<double, 3>> threadCenterline;
  double threadDiameter = 0.5;  // mm
  double threadLength = 80.0;   // mm: the depth, rounded down to the 0.25 mm point spacing
  double threadOffset = 10.0;   // mm: the curve's lateral offset at x = depth, in the foam's frame
  // Resting on the top face, row by row: index j · markerColumns + i for column i (along x), row j (along y).
  std::vector<std::array<double, 3>> markerCentres;  // 25, a 5 × 5 grid, for the defaults
  int markerColumns = 5;
  int markerRows = 5;
  double markerDiameter = 2.0;  // mm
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

// The foam's frame and the scanner's, through the truth's pose; exact (no rounding) for pose 0.
std::array<double, 3> foamToScanner(const PhantomTruth& truth, const std::array<double, 3>& foamPoint);
std::array<double, 3> scannerToFoam(const PhantomTruth& truth, const std::array<double, 3>& scannerPoint);
// The foam's 8 corners in the scanner's frame: corner i is the foam-frame corner with x = L when i & 1,
// y = W when i & 2, z = H when i & 4 (and 0 otherwise).
std::array<std::array<double, 3>, 8> foamCorners(const PhantomTruth& truth);

struct Phantom {
  Volume volume;  // 260 × 140 × 40 voxels with the defaults; axis-aligned in the scanner's frame
  PhantomTruth truth;
};

// Options outside checkPhantomOptions' ranges give a phantom without meaning (or an image too large).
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

// The ground truth as JSON text (what ground_truth.json holds), and back. Version 2, mm, every point in the
// scanner's frame (LPS) unless said: "foam" {min, max (the scanner-frame bounding box), size, centre,
// corners (8, ordered as foamCorners), hu}, "pose" {angles_deg [rx, ry, rz], rotation (3 rows of R),
// convention}, "thread" {diameter, length, offset (foam frame), hu, entry, end, centerline}, "markers"
// {diameter, hu, grid [columns, rows], centres}, "obstacle" (null, or {shape, centre, axis, radius, height,
// hu}), "air_hu", "noise_sigma_hu", "scanner_range_hu", "seed", "volume" {size, spacing, origin, direction}.
// A version-1 file (no pose, size, grid or offset) reads as the paper's foam at pose 0.
std::string phantomTruthJson(const Phantom& phantom);
engine::Result<PhantomTruth> readPhantomTruth(const std::string& path);

}  // namespace needlesteer::io
