// The demo phantom's geometry and voxels (phantom.hpp): the foam's layout in its own frame, the pose that
// turns it into the scanner's, and the partial-volume sampling. Its options' check is phantom_check.cpp, its
// files phantom_files.cpp.
#include "needlesteer/io/imaging/phantom.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "phantom_detail.hpp"

namespace needlesteer::io {

namespace {

using namespace phantom_detail;

using P3 = std::array<double, 3>;
using M3 = std::array<double, 9>;  // row-major 3 × 3

// The paper's set-up (§VI), which the defaults of PhantomOptions are; other set-ups keep its proportions.
constexpr double kPaperThreadDepth = 80.0;   // the paper's insertion depth (§VI-A)
constexpr double kPaperThreadOffset = 10.0;  // its path y = 30 + 10 (x/80)²: the offset at x = 80
constexpr double kObstacleRadius = 3.0;      // the paper scenario's obstacle, for the paper's thread
constexpr double kObstacleAlong = 60.0;      // mm from the entry along the entry direction, idem
constexpr double kObstacleFoamCover = 1.0;   // mm of foam above and below the obstacle
constexpr double kThreadStep = 0.25;         // mm of arc length between centreline points
constexpr double kThreadDiameter = 0.5;      // mm
constexpr double kDegree = std::numbers::pi / 180.0;

// The thread: the paper scenario's desired path (engine::paperTrajectory), y = W/2 + e (x/D)² in the
// mid-plane z = H/2 for depth D and offset e, written exactly as a cubic Bézier (the degree elevation of the
// quadratic with control points (0, W/2), (D/2, W/2), (D, W/2 + e)). For the defaults that is the paper's
// y = 30 + 10 (x/80)², control points (0, 30), (80/3, 30), (160/3, 100/3), (80, 40). Tangent to x at the
// entry (the needle enters straight); x grows monotonically along it (used to find nearby segments
// quickly). So the demo case plans the insertion the paper runs.
std::array<P3, 4> threadControl(const PhantomOptions& o) {
  const double y0 = o.foamSize[1] / 2;
  const double z = o.foamSize[2] / 2;
  const double d = o.threadDepth;
  const double e = o.threadOffset;
  return {P3{0.0, y0, z}, P3{d / 3.0, y0, z}, P3{2.0 * d / 3.0, y0 + e / 3.0, z}, P3{d, y0 + e, z}};
}

P3 bezier(const std::array<P3, 4>& control, double t) {
  const double u = 1.0 - t;
  const double b[4] = {u * u * u, 3 * u * u * t, 3 * u * t * t, t * t * t};
  P3 p{0, 0, 0};
  for (int i = 0; i < 4; ++i) {
    for (int c = 0; c < 3; ++c) p[c] += b[i] * control[i][c];
  }
  return p;
}

double distance(const P3& a, const P3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

// The thread's length: its depth rounded down to whole kThreadStep, so that every point is on the curve
// (the curve from x = 0 to x = D is at least D long) and they are evenly spaced.
double threadLength(double depth) { return std::floor(depth / kThreadStep + 1e-9) * kThreadStep; }

// Points every kThreadStep mm of arc length over the first `length` mm of the curve.
std::vector<P3> threadCenterline(const std::array<P3, 4>& control, double length) {
  constexpr int kDense = 200000;
  std::vector<P3> dense(kDense + 1);
  std::vector<double> arc(kDense + 1, 0.0);
  for (int i = 0; i <= kDense; ++i) {
    dense[i] = bezier(control, static_cast<double>(i) / kDense);
    if (i > 0) arc[i] = arc[i - 1] + distance(dense[i - 1], dense[i]);
  }
  std::vector<P3> points;
  const int n = static_cast<int>(std::lround(length / kThreadStep));
  std::size_t j = 0;
  for (int k = 0; k <= n; ++k) {
    const double s = k * kThreadStep;
    while (j + 1 < arc.size() && arc[j + 1] < s) ++j;
    const double f = arc[j + 1] > arc[j] ? std::clamp((s - arc[j]) / (arc[j + 1] - arc[j]), 0.0, 1.0) : 0.0;
    P3 p;
    for (int c = 0; c < 3; ++c) p[c] = dense[j][c] + f * (dense[j + 1][c] - dense[j][c]);
    points.push_back(p);
  }
  return points;
}

M3 multiply(const M3& a, const M3& b) {
  M3 m{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < 3; ++k) m[3 * r + c] += a[3 * r + k] * b[3 * k + c];
    }
  }
  return m;
}

// R = Rz(rz) · Ry(ry) · Rx(rx), each a right-handed rotation about the scanner's axis; angles in degrees.
M3 poseRotation(const std::array<double, 3>& degrees) {
  const double cx = std::cos(degrees[0] * kDegree), sx = std::sin(degrees[0] * kDegree);
  const double cy = std::cos(degrees[1] * kDegree), sy = std::sin(degrees[1] * kDegree);
  const double cz = std::cos(degrees[2] * kDegree), sz = std::sin(degrees[2] * kDegree);
  const M3 rx{1, 0, 0, 0, cx, -sx, 0, sx, cx};
  const M3 ry{cy, 0, sy, 0, 1, 0, -sy, 0, cy};
  const M3 rz{cz, -sz, 0, sz, cz, 0, 0, 0, 1};
  return multiply(rz, multiply(ry, rx));
}

// The foam's frame in the scanner's: p = centre + R (f − centre). Pose 0 maps points unchanged, without the
// rounding of (f − c) + c, so that the paper's phantom keeps exactly its voxels and truth.
struct Pose {
  M3 r{1, 0, 0, 0, 1, 0, 0, 0, 1};
  P3 centre{0, 0, 0};
  bool identity = true;

  P3 toScanner(const P3& f) const { return identity ? f : turn(f, false); }
  P3 toFoam(const P3& p) const { return identity ? p : turn(p, true); }
  P3 direction(const P3& d) const {  // a direction of the foam's frame in the scanner's
    if (identity) return d;
    P3 out{0, 0, 0};
    for (int a = 0; a < 3; ++a) {
      for (int k = 0; k < 3; ++k) out[a] += r[3 * a + k] * d[k];
    }
    return out;
  }

 private:
  P3 turn(const P3& p, bool inverse) const {  // centre + R (p − centre), or with Rᵀ
    const P3 d{p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]};
    P3 out = centre;
    for (int a = 0; a < 3; ++a) {
      for (int k = 0; k < 3; ++k) out[a] += (inverse ? r[3 * k + a] : r[3 * a + k]) * d[k];
    }
    return out;
  }
};

constexpr M3 kIdentity{1, 0, 0, 0, 1, 0, 0, 0, 1};

Pose poseOf(const std::array<double, 3>& foamSize, const std::array<double, 3>& degrees) {
  Pose pose;
  pose.centre = {foamSize[0] / 2, foamSize[1] / 2, foamSize[2] / 2};
  pose.identity = degrees[0] == 0.0 && degrees[1] == 0.0 && degrees[2] == 0.0;
  if (!pose.identity) pose.r = poseRotation(degrees);
  return pose;
}

Pose poseOf(const PhantomTruth& t) {
  Pose pose;
  pose.centre = t.foamCentre;
  pose.r = t.foamRotation;
  pose.identity = t.foamRotation == kIdentity;
  return pose;
}

// The foam-frame corner i: x = L when i & 1, y = W when i & 2, z = H when i & 4.
P3 boxCorner(const std::array<double, 3>& size, int i) {
  return {(i & 1) ? size[0] : 0.0, (i & 2) ? size[1] : 0.0, (i & 4) ? size[2] : 0.0};
}

double segmentDistance(const P3& p, const P3& a, const P3& b) {
  P3 ab{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  P3 ap{p[0] - a[0], p[1] - a[1], p[2] - a[2]};
  const double len2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
  double t = len2 > 0 ? (ap[0] * ab[0] + ap[1] * ab[1] + ap[2] * ab[2]) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const P3 q{a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]};
  return distance(p, q);
}

struct Box {
  P3 lo{0, 0, 0};
  P3 hi{0, 0, 0};
};

constexpr double kEps = 1e-9;

bool overlaps(const Box& a, const Box& b) {
  for (int c = 0; c < 3; ++c) {
    if (a.lo[c] >= b.hi[c] - kEps || a.hi[c] <= b.lo[c] + kEps) return false;
  }
  return true;
}

bool within(const Box& a, const Box& b) {
  for (int c = 0; c < 3; ++c) {
    if (a.lo[c] < b.lo[c] - kEps || a.hi[c] > b.hi[c] + kEps) return false;
  }
  return true;
}

bool inside(const P3& p, const Box& b) {
  for (int c = 0; c < 3; ++c) {
    if (p[c] < b.lo[c] || p[c] > b.hi[c]) return false;
  }
  return true;
}

// The distance from p to the box (0 inside), and the signed one (negative inside: minus the distance to
// the nearest face). Both change by at most |Δp| when p moves by Δp, which the turned voxels' test uses.
double boxDistance(const P3& p, const Box& b) {
  double sum = 0.0;
  for (int c = 0; c < 3; ++c) {
    const double d = std::max({b.lo[c] - p[c], 0.0, p[c] - b.hi[c]});
    sum += d * d;
  }
  return std::sqrt(sum);
}

double signedBoxDistance(const P3& p, const Box& b) {
  if (!inside(p, b)) return boxDistance(p, b);
  double depth = std::numeric_limits<double>::infinity();
  for (int c = 0; c < 3; ++c) depth = std::min({depth, p[c] - b.lo[c], b.hi[c] - p[c]});
  return -depth;
}

// The smallest box holding the points, grown by `pad` on every side.
Box boundsOf(const std::vector<P3>& points, double pad) {
  Box b{{1e9, 1e9, 1e9}, {-1e9, -1e9, -1e9}};
  for (const P3& p : points) {
    for (int c = 0; c < 3; ++c) {
      b.lo[c] = std::min(b.lo[c], p[c] - pad);
      b.hi[c] = std::max(b.hi[c], p[c] + pad);
    }
  }
  return b;
}

// The scanner-frame bounding box of the turned foam.
Box turnedFoamBounds(const std::array<double, 3>& size, const Pose& pose) {
  std::vector<P3> corners;
  for (int i = 0; i < 8; ++i) corners.push_back(pose.toScanner(boxCorner(size, i)));
  return boundsOf(corners, 0.0);
}

// The image grid: axis-aligned, voxel faces on the bounding box's low faces (so on the foam's faces for
// pose 0), `margin` (rounded to whole voxels) of air beyond the box on every side.
struct Grid {
  std::array<std::int64_t, 3> size{0, 0, 0};
  P3 origin{0, 0, 0};
};

Grid gridFor(const PhantomOptions& o, const Box& foamBounds) {
  const double h = o.voxelSize;
  const double m = std::round(o.margin / h) * h;
  Grid g;
  for (int c = 0; c < 3; ++c) {
    g.size[c] = std::llround((foamBounds.hi[c] - foamBounds.lo[c] + 2 * m) / h);
    g.origin[c] = foamBounds.lo[c] - m + h / 2;
  }
  return g;
}

// What the phantom holds, in the foam's own frame (the truth turns it into the scanner's).
struct FoamLayout {
  std::vector<P3> thread;
  double threadLength = 0.0;
  std::vector<P3> markers;  // row by row
  std::array<double, 2> markerPitch{1, 1};
  std::optional<PhantomObstacle> obstacle;
};

FoamLayout foamLayout(const PhantomOptions& o) {
  const double length = o.foamSize[0], width = o.foamSize[1], thickness = o.foamSize[2];
  FoamLayout layout;
  layout.threadLength = threadLength(o.threadDepth);
  layout.thread = threadCenterline(threadControl(o), layout.threadLength);
  const double mr = kMarkerDiameter / 2;
  for (int j = 0; j < o.markerRows; ++j) {
    for (int i = 0; i < o.markerColumns; ++i) {
      // Evenly over the top face, in from its edges as the paper's; each bead rests on the face.
      layout.markers.push_back({gridPosition(length, markerInsetX(length), i, o.markerColumns),
                                gridPosition(width, markerInsetY(width), j, o.markerRows), thickness + mr});
    }
  }
  layout.markerPitch = {gridPitch(length, markerInsetX(length), o.markerColumns),
                        gridPitch(width, markerInsetY(width), o.markerRows)};
  if (o.obstacle) {
    // Straight ahead of the entry, where a needle that does not bend would hit it; the paper's thread
    // passes it with about 2.5 mm between its axis and the obstacle's surface (the paper scenario's obstacle
    // at (60, 30) mm). Other threads keep the proportions: the ratios are exactly 1 for the paper's, which
    // keeps its numbers.
    const P3& a = layout.thread.front();
    PhantomObstacle ob;
    ob.centre = {a[0] + kObstacleAlong * (o.threadDepth / kPaperThreadDepth), a[1], thickness / 2};
    ob.radius = kObstacleRadius * (std::abs(o.threadOffset) / kPaperThreadOffset);
    // Foam above and below it, so that the surface marker over it rests on foam, not on rubber.
    ob.height = thickness - 2 * kObstacleFoamCover;
    ob.hu = o.obstacleHu;
    layout.obstacle = ob;
  }
  return layout;
}

// Standard normal deviates from mt19937_64 (whose output the C++ standard fixes) by Box–Muller, so the
// noise does not depend on the standard library's distribution implementation.
class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed) : engine_(seed) {}
  double next() {
    if (haveSpare_) {
      haveSpare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - static_cast<double>(engine_() >> 11) * 0x1.0p-53;  // (0, 1]
    const double u2 = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * std::numbers::pi * u2;
    spare_ = r * std::sin(a);
    haveSpare_ = true;
    return r * std::cos(a);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool haveSpare_ = false;
};

// The geometry the voxels sample, in the foam's frame, with the boxes that bound each object there.
struct Scene {
  Box foam;
  std::vector<P3> thread;
  double threadRadius = 0.0;
  Box threadBox;
  std::vector<P3> markers;
  double markerRadius = 0.0;
  int markerColumns = 1;
  int markerRows = 1;
  std::array<double, 2> markerPitch{1, 1};
  Box markerBox;
  std::optional<PhantomObstacle> obstacle;
  Box obstacleBox;
  Pose pose;
  const PhantomOptions* o = nullptr;

  bool inThread(const P3& p) const {
    if (p[0] < 0.0 || !inside(p, threadBox)) return false;  // the thread starts at the entry face
    // x grows along the centreline: only the segments near p's x can be within reach.
    const double reach = threadRadius + kThreadStep;
    auto it = std::lower_bound(thread.begin(), thread.end(), p[0] - reach,
                               [](const P3& q, double x) { return q[0] < x; });
    std::size_t i = it == thread.begin() ? 0 : static_cast<std::size_t>(it - thread.begin()) - 1;
    for (; i + 1 < thread.size() && thread[i][0] <= p[0] + reach; ++i) {
      if (segmentDistance(p, thread[i], thread[i + 1]) <= threadRadius) return true;
    }
    return false;
  }
  bool inMarker(const P3& p) const {
    if (!inside(p, markerBox)) return false;
    // A regular grid: only the nearest bead can contain p (checkPhantomOptions keeps beads two diameters
    // apart).
    const double fx = (p[0] - markers.front()[0]) / markerPitch[0];
    const double fy = (p[1] - markers.front()[1]) / markerPitch[1];
    const int i = std::clamp(static_cast<int>(std::lround(fx)), 0, markerColumns - 1);
    const int j = std::clamp(static_cast<int>(std::lround(fy)), 0, markerRows - 1);
    return distance(p, markers[static_cast<std::size_t>(j * markerColumns + i)]) <= markerRadius;
  }
  bool inObstacle(const P3& p) const {
    if (!obstacle || !inside(p, obstacleBox)) return false;
    const double dx = p[0] - obstacle->centre[0];
    const double dy = p[1] - obstacle->centre[1];
    return dx * dx + dy * dy <= obstacle->radius * obstacle->radius;
  }
  double huAt(const P3& p) const {  // p in the foam's frame
    if (inThread(p)) return o->threadHu;
    if (inMarker(p)) return o->markerHu;
    if (inside(p, foam)) return inObstacle(p) ? o->obstacleHu : o->foamHu;
    return o->airHu;
  }
  // A sample point of the image, in the scanner's frame, classified where the geometry is: in the foam's.
  double huAtScanner(const P3& p) const { return huAt(pose.toFoam(p)); }
};

Scene sceneFor(const FoamLayout& layout, const PhantomOptions& o) {
  Scene scene;
  scene.o = &o;
  scene.pose = poseOf(o.foamSize, o.pose);
  scene.foam = {{0.0, 0.0, 0.0}, o.foamSize};
  scene.thread = layout.thread;
  scene.threadRadius = kThreadDiameter / 2;
  scene.threadBox = boundsOf(scene.thread, scene.threadRadius);
  scene.markers = layout.markers;
  scene.markerRadius = kMarkerDiameter / 2;
  scene.markerColumns = o.markerColumns;
  scene.markerRows = o.markerRows;
  scene.markerPitch = layout.markerPitch;
  scene.markerBox = boundsOf(scene.markers, scene.markerRadius);
  scene.obstacle = layout.obstacle;
  if (layout.obstacle) {
    const auto& ob = *layout.obstacle;
    scene.obstacleBox = {{ob.centre[0] - ob.radius, ob.centre[1] - ob.radius, ob.centre[2] - ob.height / 2},
                         {ob.centre[0] + ob.radius, ob.centre[1] + ob.radius, ob.centre[2] + ob.height / 2}};
  }
  return scene;
}

// A voxel that holds one material only takes its value without supersampling; one that may hold more
// (mixed) is supersampled, which is always right, only slower.
struct VoxelClass {
  bool mixed = true;
  double hu = 0.0;  // when not mixed
};

// Pose 0: the voxel is a box of the foam's frame, tested exactly against the objects' boxes (the tests the
// paper's phantom was always made with, so its voxels stay the same).
VoxelClass classifyAligned(const Scene& s, const P3& c, double h) {
  const Box cell{{c[0] - h / 2, c[1] - h / 2, c[2] - h / 2}, {c[0] + h / 2, c[1] + h / 2, c[2] + h / 2}};
  const bool mixed = overlaps(cell, s.threadBox) || overlaps(cell, s.markerBox) ||
                     (s.obstacle && overlaps(cell, s.obstacleBox)) ||
                     (overlaps(cell, s.foam) && !within(cell, s.foam));
  return {mixed, within(cell, s.foam) ? s.o->foamHu : s.o->airHu};
}

// Turned foam: the voxel is an oblique box of the foam's frame; its bounding sphere (centre mapped into the
// foam's frame, radius half its diagonal) is tested instead — conservative, as a voxel whose sphere stays
// clear of every object's box and of the foam's faces holds one material.
VoxelClass classifyTurned(const Scene& s, const P3& c, double h) {
  const P3 q = s.pose.toFoam(c);
  const double r = h * std::sqrt(3.0) / 2 + kEps;
  if (boxDistance(q, s.threadBox) <= r || boxDistance(q, s.markerBox) <= r ||
      (s.obstacle && boxDistance(q, s.obstacleBox) <= r)) {
    return {};
  }
  const double d = signedBoxDistance(q, s.foam);
  if (std::abs(d) <= r) return {};
  return {false, d < 0 ? s.o->foamHu : s.o->airHu};
}

// The voxels: the partial volume of each, noise, the scanner's range.
void fillVoxels(Volume& v, const Scene& scene, const PhantomOptions& options) {
  const double h = options.voxelSize;
  const int ss = std::max(1, options.supersampling);
  std::vector<double> offsets(ss);
  for (int s = 0; s < ss; ++s) offsets[s] = ((s + 0.5) / ss - 0.5) * h;
  GaussianNoise noise(options.seed);
  const double lo = std::max(options.minHu, -32768.0);
  const double hi = std::min(options.maxHu, 32767.0);
  std::size_t index = 0;
  for (int k = 0; k < v.size[2]; ++k) {
    for (int j = 0; j < v.size[1]; ++j) {
      for (int i = 0; i < v.size[0]; ++i, ++index) {
        const P3 c{v.origin[0] + i * h, v.origin[1] + j * h, v.origin[2] + k * h};
        const VoxelClass cls =
            scene.pose.identity ? classifyAligned(scene, c, h) : classifyTurned(scene, c, h);
        double hu = cls.hu;
        if (cls.mixed) {
          // Partial volume: the mean over ss³ sample points in the voxel.
          double sum = 0.0;
          for (double dz : offsets) {
            for (double dy : offsets) {
              for (double dx : offsets) sum += scene.huAtScanner({c[0] + dx, c[1] + dy, c[2] + dz});
            }
          }
          hu = sum / (ss * ss * ss);
        }
        if (options.noiseSigma > 0) hu += options.noiseSigma * noise.next();
        v.voxels[index] = static_cast<Voxel>(std::clamp(std::nearbyint(hu), lo, std::max(lo, hi)));
      }
    }
  }
}

// The truth: the layout turned into the scanner's frame, with the pose that turned it.
PhantomTruth truthFor(const FoamLayout& layout, const PhantomOptions& o) {
  const Pose pose = poseOf(o.foamSize, o.pose);
  PhantomTruth truth;
  const Box bounds = turnedFoamBounds(o.foamSize, pose);
  truth.foamMin = bounds.lo;
  truth.foamMax = bounds.hi;
  truth.foamSize = o.foamSize;
  truth.foamCentre = pose.centre;
  truth.foamRotation = pose.r;
  truth.poseDegrees = o.pose;
  for (const P3& p : layout.thread) truth.threadCenterline.push_back(pose.toScanner(p));
  truth.threadDiameter = kThreadDiameter;
  truth.threadLength = layout.threadLength;
  truth.threadOffset = o.threadOffset;
  for (const P3& p : layout.markers) truth.markerCentres.push_back(pose.toScanner(p));
  truth.markerColumns = o.markerColumns;
  truth.markerRows = o.markerRows;
  truth.markerDiameter = kMarkerDiameter;
  if (layout.obstacle) {
    PhantomObstacle ob = *layout.obstacle;
    ob.centre = pose.toScanner(ob.centre);
    ob.axis = pose.direction(ob.axis);
    truth.obstacle = ob;
  }
  truth.airHu = o.airHu;
  truth.foamHu = o.foamHu;
  truth.threadHu = o.threadHu;
  truth.markerHu = o.markerHu;
  truth.noiseSigma = o.noiseSigma;
  truth.minHu = o.minHu;
  truth.maxHu = o.maxHu;
  truth.seed = o.seed;
  return truth;
}

}  // namespace

Phantom makePhantom(const PhantomOptions& options) {
  const FoamLayout layout = foamLayout(options);
  Phantom phantom;
  phantom.truth = truthFor(layout, options);
  const PhantomTruth& truth = phantom.truth;

  Volume& v = phantom.volume;
  const double h = options.voxelSize;
  const Grid grid = gridFor(options, {truth.foamMin, truth.foamMax});
  v.size = {static_cast<int>(grid.size[0]), static_cast<int>(grid.size[1]), static_cast<int>(grid.size[2])};
  v.spacing = {h, h, h};
  v.origin = grid.origin;
  v.direction = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  v.modality = "CT";
  v.metadata.patientName = "NeedleSteer^Phantom";
  v.metadata.patientId = "NS-PHANTOM-" + std::to_string(options.seed);
  v.metadata.studyDescription = "NeedleSteer demo phantom";
  v.metadata.seriesDescription =
      "Synthetic CT: foam, thread, markers (seed " + std::to_string(options.seed) + ")";
  v.metadata.manufacturer = "NeedleSteer";
  v.metadata.sourceFormat = "synthetic";
  v.voxels.assign(static_cast<std::size_t>(v.size[0]) * v.size[1] * v.size[2], 0);
  fillVoxels(v, sceneFor(layout, options), options);
  return phantom;
}

std::array<std::int64_t, 3> phantomImageSize(const PhantomOptions& options) {
  return gridFor(options, turnedFoamBounds(options.foamSize, poseOf(options.foamSize, options.pose))).size;
}

std::array<double, 3> foamToScanner(const PhantomTruth& truth, const std::array<double, 3>& foamPoint) {
  return poseOf(truth).toScanner(foamPoint);
}

std::array<double, 3> scannerToFoam(const PhantomTruth& truth, const std::array<double, 3>& scannerPoint) {
  return poseOf(truth).toFoam(scannerPoint);
}

std::array<std::array<double, 3>, 8> foamCorners(const PhantomTruth& truth) {
  const Pose pose = poseOf(truth);
  std::array<P3, 8> corners;
  for (int i = 0; i < 8; ++i)
    corners[static_cast<std::size_t>(i)] = pose.toScanner(boxCorner(truth.foamSize, i));
  return corners;
}

}  // namespace needlesteer::io
