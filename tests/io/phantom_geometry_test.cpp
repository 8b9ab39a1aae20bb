// The demo phantom on set-ups other than the paper's (issue 16): another foam size, marker grid and thread,
// the foam lying obliquely on the table, another voxel size. Every expected number is computed here from the
// documented geometry (closed forms, and the pose's rotation built with Eigen from its angles), never with
// the generator's own code.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "needlesteer/io/imaging/phantom.hpp"
#include "temp_dir.hpp"

using namespace needlesteer::io;

namespace {

using P3 = std::array<double, 3>;
using Eigen::Vector3d;
using needlesteer::test::TempDir;

Vector3d vec(const P3& a) { return {a[0], a[1], a[2]}; }

// R = Rz · Ry · Rx from degrees: right-handed rotations about the scanner's axes, first x, then y, then z.
Eigen::Matrix3d rotation(double rx, double ry, double rz) {
  const double d = std::numbers::pi / 180;
  return (Eigen::AngleAxisd(rz * d, Vector3d::UnitZ()) * Eigen::AngleAxisd(ry * d, Vector3d::UnitY()) *
          Eigen::AngleAxisd(rx * d, Vector3d::UnitX()))
      .toRotationMatrix();
}

// A foam-frame point in the scanner's frame: the foam turned by R about its centre c.
Vector3d turned(const Eigen::Matrix3d& r, const Vector3d& c, const Vector3d& f) { return c + r * (f - c); }

Vector3d voxelCentre(const Volume& v, int i, int j, int k) {
  return vec(v.indexToPhysical({double(i), double(j), double(k)}));
}

double distanceToPolyline(const Vector3d& p, const std::vector<P3>& line) {
  double best = 1e9;
  for (std::size_t i = 1; i < line.size(); ++i) {
    const Vector3d a = vec(line[i - 1]);
    const Vector3d ab = vec(line[i]) - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + t * ab - p).norm());
  }
  return best;
}

// The largest value among the voxels whose centres are within `radius` mm of `p`.
int maxNear(const Volume& v, const Vector3d& p, double radius) {
  int best = -32768;
  const auto c = v.nearestIndex({p.x(), p.y(), p.z()});
  const int r = static_cast<int>(std::ceil(radius / v.spacing[0])) + 1;
  for (int k = c[2] - r; k <= c[2] + r; ++k) {
    for (int j = c[1] - r; j <= c[1] + r; ++j) {
      for (int i = c[0] - r; i <= c[0] + r; ++i) {
        if (v.contains(i, j, k) && (voxelCentre(v, i, j, k) - p).norm() <= radius)
          best = std::max<int>(best, v.at(i, j, k));
      }
    }
  }
  return best;
}

// The value of the voxel whose centre is nearest to p.
int valueAt(const Volume& v, const Vector3d& p) {
  const auto c = v.nearestIndex({p.x(), p.y(), p.z()});
  EXPECT_TRUE(v.contains(c[0], c[1], c[2])) << p.transpose();
  return v.contains(c[0], c[1], c[2]) ? v.at(c[0], c[1], c[2]) : -32768;
}

// The foam's 8 corners in the scanner's frame for size s, pose R (about the centre s/2).
std::vector<Vector3d> turnedCorners(const Vector3d& s, const Eigen::Matrix3d& r) {
  std::vector<Vector3d> corners;
  for (int i = 0; i < 8; ++i) {
    const Vector3d f((i & 1) ? s.x() : 0.0, (i & 2) ? s.y() : 0.0, (i & 4) ? s.z() : 0.0);
    corners.push_back(turned(r, s / 2, f));
  }
  return corners;
}

// 100 × 50 × 15 mm, a 4 × 3 grid, a thread 50 mm deep bending 8 mm towards −y, noiseless, pose 0.
PhantomOptions otherSetUp() {
  PhantomOptions o;
  o.foamSize = {100, 50, 15};
  o.markerColumns = 4;
  o.markerRows = 3;
  o.threadDepth = 50;
  o.threadOffset = -8;
  o.noiseSigma = 0;
  return o;
}

const Phantom& otherPhantom() {
  static const Phantom phantom = makePhantom(otherSetUp());
  return phantom;
}

// The paper's foam lying obliquely: 15° about x, then 10° about y; noiseless.
constexpr double kRx = 15, kRy = 10, kRz = 0;

const Phantom& turnedPhantom() {
  static const Phantom phantom = [] {
    PhantomOptions o;
    o.pose = {kRx, kRy, kRz};
    o.noiseSigma = 0;
    return makePhantom(o);
  }();
  return phantom;
}

// The occupied volume (mm³) of a two-material image (air and one denser material): each voxel counts for the
// fraction of it the denser material fills, (value − air) / (dense − air).
double occupiedVolume(const Volume& v, double air, double dense) {
  double sum = 0.0;
  for (const Voxel x : v.voxels) sum += std::clamp((x - air) / (dense - air), 0.0, 1.0);
  return sum * v.spacing[0] * v.spacing[1] * v.spacing[2];
}

}  // namespace

TEST(PhantomSetUp, FoamVolumeIsItsSizeStraightAndTurned) {
  // Foam, thread and beads all of the foam's density, no obstacle, no noise: the image holds air and one
  // material, the foam box (100 × 50 × 15 mm) plus 12 beads of 2 mm diameter resting on it.
  for (const P3 pose : {P3{0, 0, 0}, P3{kRx, kRy, kRz}}) {
    PhantomOptions o = otherSetUp();
    o.obstacle = false;
    o.threadHu = o.foamHu;
    o.markerHu = o.foamHu;
    o.pose = pose;
    const Phantom ph = makePhantom(o);
    const double expected = 100.0 * 50.0 * 15.0 + 12 * 4.0 / 3.0 * std::numbers::pi * 1.0 * 1.0 * 1.0;
    // Partial volume: the supersampled fractions of the voxels the surfaces cut; their errors nearly cancel
    // (straight, the foam's faces are voxel faces and only the beads are sampled), far below 0.1 %.
    EXPECT_NEAR(occupiedVolume(ph.volume, o.airHu, o.foamHu), expected, 1e-3 * expected)
        << "pose " << pose[0] << ", " << pose[1] << ", " << pose[2];
  }
}

TEST(PhantomSetUp, MarkerGridOnTheTopFace) {
  const Phantom& ph = otherPhantom();
  const PhantomTruth& t = ph.truth;
  ASSERT_EQ(t.markerCentres.size(), 4u * 3u);
  EXPECT_EQ(t.markerColumns, 4);
  EXPECT_EQ(t.markerRows, 3);
  // The paper's insets (10 of 120 mm, 6 of 60 mm: L/12 and W/10), the rest split evenly, resting on z = 15.
  const double x0 = 100.0 / 12, dx = (100.0 - 2 * x0) / 3;  // 8.33, 27.78 mm
  const double y0 = 50.0 / 10, dy = (50.0 - 2 * y0) / 2;    // 5, 20 mm
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 4; ++i) {
      const P3& m = t.markerCentres[static_cast<std::size_t>(j * 4 + i)];
      EXPECT_NEAR(m[0], x0 + i * dx, 1e-9) << i << ", " << j;
      EXPECT_NEAR(m[1], y0 + j * dy, 1e-9) << i << ", " << j;
      EXPECT_NEAR(m[2], 15.0 + 1.0, 1e-9) << i << ", " << j;
      // The voxel nearest a bead's centre lies wholly inside the bead (0.87 mm < its 1 mm radius).
      EXPECT_EQ(valueAt(ph.volume, vec(m)), 2000) << i << ", " << j;
    }
  }
  EXPECT_EQ(t.foamMin, (P3{0, 0, 0}));
  EXPECT_EQ(t.foamMax, (P3{100, 50, 15}));
  EXPECT_EQ(ph.volume.size, (std::array<int, 3>{220, 120, 50}));  // (100, 50, 15 + 2 · 5) / 0.5
}

TEST(PhantomSetUp, ThreadDepthAndOffsetShapeTheCurve) {
  const PhantomTruth& t = otherPhantom().truth;
  // y = W/2 + e (x/D)² in the mid-plane, D = 50, e = −8: 50 mm long, from the middle of the x = 0 face.
  ASSERT_GE(t.threadCenterline.size(), 2u);
  EXPECT_EQ(t.threadCenterline.front(), (P3{0, 25, 7.5}));
  double length = 0;
  for (std::size_t i = 1; i < t.threadCenterline.size(); ++i) {
    length += (vec(t.threadCenterline[i]) - vec(t.threadCenterline[i - 1])).norm();
  }
  EXPECT_NEAR(length, 50.0, 0.01);
  EXPECT_DOUBLE_EQ(t.threadLength, 50.0);
  EXPECT_DOUBLE_EQ(t.threadOffset, -8.0);
  for (const P3& p : t.threadCenterline) {
    EXPECT_NEAR(p[1], 25.0 - 8.0 * (p[0] / 50.0) * (p[0] / 50.0), 1e-3);
    EXPECT_NEAR(p[2], 7.5, 1e-12);
    EXPECT_GE(p[0], 0.0);
    EXPECT_LE(p[0], 50.0);
  }
  EXPECT_LT(t.threadCenterline.back()[1], 25.0 - 7.5);  // it bends towards −y
  // The obstacle keeps the paper's proportions: 3/4 of the depth ahead, radius 0.3 |e|, 1 mm of foam above
  // and below; the thread passes beside it.
  ASSERT_TRUE(t.obstacle.has_value());
  EXPECT_NEAR(t.obstacle->centre[0], 37.5, 1e-12);
  EXPECT_NEAR(t.obstacle->centre[1], 25.0, 1e-12);
  EXPECT_NEAR(t.obstacle->centre[2], 7.5, 1e-12);
  EXPECT_NEAR(t.obstacle->radius, 2.4, 1e-12);
  EXPECT_NEAR(t.obstacle->height, 13.0, 1e-12);
  double clearance = 1e9;
  for (const P3& p : t.threadCenterline) {
    clearance = std::min(clearance, std::hypot(p[0] - 37.5, p[1] - 25.0) - 2.4 - t.threadDiameter / 2);
  }
  EXPECT_GT(clearance, 1.0);
}

TEST(PhantomPose, TruthInTheScannerFrameIsTheTurnedFoam) {
  const PhantomTruth& t = turnedPhantom().truth;
  const Eigen::Matrix3d r = rotation(kRx, kRy, kRz);
  const Vector3d c(60, 30, 5);
  EXPECT_EQ(t.poseDegrees, (P3{kRx, kRy, kRz}));
  EXPECT_EQ(t.foamSize, (P3{120, 60, 10}));
  EXPECT_EQ(t.foamCentre, (P3{60, 30, 5}));
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b)
      EXPECT_NEAR(t.foamRotation[static_cast<std::size_t>(3 * a + b)], r(a, b), 1e-12);
  }
  // The markers: the paper's grid (x = 10 + 25 i, y = 6 + 12 j, resting on z = 10), turned.
  ASSERT_EQ(t.markerCentres.size(), 25u);
  for (int j = 0; j < 5; ++j) {
    for (int i = 0; i < 5; ++i) {
      const Vector3d expected = turned(r, c, Vector3d(10.0 + 25 * i, 6.0 + 12 * j, 11.0));
      EXPECT_LT((vec(t.markerCentres[static_cast<std::size_t>(5 * j + i)]) - expected).norm(), 1e-9)
          << i << ", " << j;
    }
  }
  // The thread: back in the foam's frame, the paper's y = 30 + 10 (x/80)² in the plane z = 5.
  EXPECT_LT((vec(t.threadCenterline.front()) - turned(r, c, Vector3d(0, 30, 5))).norm(), 1e-9);
  for (const P3& p : t.threadCenterline) {
    const Vector3d f = c + r.transpose() * (vec(p) - c);
    EXPECT_NEAR(f.y(), 30.0 + 10.0 * (f.x() / 80.0) * (f.x() / 80.0), 1e-3);
    EXPECT_NEAR(f.z(), 5.0, 1e-9);
  }
  // The obstacle at (60, 30, 5), its axis the foam's z.
  ASSERT_TRUE(t.obstacle.has_value());
  EXPECT_LT((vec(t.obstacle->centre) - turned(r, c, Vector3d(60, 30, 5))).norm(), 1e-9);
  EXPECT_LT((vec(t.obstacle->axis) - r * Vector3d::UnitZ()).norm(), 1e-12);
  // foamMin/foamMax: the bounding box of the turned corners; foamCorners: the corners themselves.
  const auto corners = turnedCorners(Vector3d(120, 60, 10), r);
  Vector3d lo = corners[0], hi = corners[0];
  for (const Vector3d& q : corners) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  EXPECT_LT((vec(t.foamMin) - lo).norm(), 1e-9);
  EXPECT_LT((vec(t.foamMax) - hi).norm(), 1e-9);
  const auto truthCorners = foamCorners(t);
  for (int i = 0; i < 8; ++i)
    EXPECT_LT((vec(truthCorners[static_cast<std::size_t>(i)]) - corners[static_cast<std::size_t>(i)]).norm(),
              1e-9)
        << i;
  // The two frames through the truth's helpers, both ways.
  const P3 f{12.5, 47.0, 3.0};
  EXPECT_LT((vec(foamToScanner(t, f)) - turned(r, c, vec(f))).norm(), 1e-9);
  EXPECT_LT((vec(scannerToFoam(t, foamToScanner(t, f))) - vec(f)).norm(), 1e-9);
}

TEST(PhantomPose, ImageHoldsTheTurnedFoamAndSamplesItInItsFrame) {
  const Phantom& ph = turnedPhantom();
  const Volume& v = ph.volume;
  const Eigen::Matrix3d r = rotation(kRx, kRy, kRz);
  const Vector3d c(60, 30, 5);
  // Axis-aligned in the scanner's frame, every corner inside with the 5 mm margin (less up to a voxel, as the
  // margin is rounded to whole voxels).
  EXPECT_EQ(v.direction, (std::array<double, 9>{1, 0, 0, 0, 1, 0, 0, 0, 1}));
  const double h = v.spacing[0];
  for (const Vector3d& q : turnedCorners(Vector3d(120, 60, 10), r)) {
    for (int a = 0; a < 3; ++a) {
      const double lo = v.origin[a] - h / 2;
      const double hi = v.origin[a] + (v.size[a] - 0.5) * h;
      EXPECT_GE(q[a] - lo, 5.0 - h) << q.transpose();
      EXPECT_GE(hi - q[a], 5.0 - h) << q.transpose();
    }
  }
  EXPECT_EQ(phantomImageSize([] {
              PhantomOptions o;
              o.pose = {kRx, kRy, kRz};
              return o;
            }()),
            (std::array<std::int64_t, 3>{v.size[0], v.size[1], v.size[2]}));
  // Foam where the turned foam is, air where only the untilted one would be (these points are ≥ 2 mm from
  // every face and object, more than a voxel's half-diagonal, so their voxels hold one material).
  EXPECT_EQ(valueAt(v, turned(r, c, Vector3d(100, 15, 5))), -850);  // in the unturned frame: z = −5.8, air
  EXPECT_EQ(valueAt(v, turned(r, c, Vector3d(20, 45, 3))), -850);
  EXPECT_EQ(valueAt(v, turned(r, c, Vector3d(60, 30, -2))), -1000);    // below the bottom face
  EXPECT_EQ(valueAt(v, turned(r, c, Vector3d(-2, 30, 5))), -1000);     // before the entry face
  EXPECT_EQ(valueAt(v, turned(r, c, Vector3d(72.5, 12, 14))), -1000);  // above the top face, between beads
  // A bead's centre: its nearest voxel lies wholly inside it.
  EXPECT_EQ(valueAt(v, turned(r, c, Vector3d(35, 18, 11))), 2000);
}

TEST(PhantomPose, BrightVoxelsLieOnTheThreadAndTheThreadIsBrightAllAlong) {
  const Phantom& ph = turnedPhantom();
  const Volume& v = ph.volume;
  const PhantomTruth& t = ph.truth;
  const double h = v.spacing[0];
  // Above 2500 HU only the thread (the beads are 2000): such a voxel holds thread, so its centre is within
  // the thread's radius plus half a voxel diagonal of the centreline.
  const double reach = t.threadDiameter / 2 + h * std::sqrt(3.0) / 2 + 1e-9;
  int bright = 0;
  for (int k = 0; k < v.size[2]; ++k) {
    for (int j = 0; j < v.size[1]; ++j) {
      for (int i = 0; i < v.size[0]; ++i) {
        if (v.at(i, j, k) < 2500) continue;
        ++bright;
        const Vector3d p = voxelCentre(v, i, j, k);
        EXPECT_LE(distanceToPolyline(p, t.threadCenterline), reach) << p.transpose();
      }
    }
  }
  // Not all along: where the axis runs along a voxel edge, each voxel there holds under 21 % of thread.
  EXPECT_GT(bright, static_cast<int>(t.threadLength / (4 * h)));
  // Along it, a voxel within one voxel of every millimetre of the centreline is bright: even where the axis
  // runs along a voxel edge, each of the four voxels there holds a quarter of its cross-section, a fraction
  // (π 0.25² / 4) / 0.5² = 0.196 (3 of its 4 × 4 samples across, 0.19), so ≈ 2100 HU; 1500 leaves room for
  // the sampling of an oblique axis. The first and last millimetre are left out: the thread's ends fill
  // their voxels only partly.
  for (std::size_t i = 4; i + 4 < t.threadCenterline.size(); i += 4) {
    EXPECT_GT(maxNear(v, vec(t.threadCenterline[i]), h), 1500) << "centreline point " << i;
  }
}

TEST(PhantomOptionsCheck, RangesNameTheSettingAtFault) {
  EXPECT_FALSE(checkPhantomOptions({}).has_value());
  EXPECT_FALSE(checkPhantomOptions(otherSetUp()).has_value());
  EXPECT_EQ(phantomImageSize({}), (std::array<std::int64_t, 3>{260, 140, 40}));
  const auto settingOf = [](auto change) {
    PhantomOptions o;
    change(o);
    const auto p = checkPhantomOptions(o);
    return p ? p->setting : static_cast<PhantomSetting>(-1);
  };
  EXPECT_EQ(settingOf([](PhantomOptions& o) { o.foamSize[2] = 4.9; }), PhantomSetting::FoamSize);
  EXPECT_EQ(settingOf([](PhantomOptions& o) { o.foamSize[0] = 401; }), PhantomSetting::FoamSize);
  EXPECT_EQ(settingOf([](PhantomOptions& o) { o.foamSize[1] = std::nan(""); }), PhantomSetting::FoamSize);
  EXPECT_EQ(settingOf([](PhantomOptions& o) { o.markerColumns = 1, o.markerRows = 2; }),
            PhantomSetting::Markers);
  EXPECT_EQ(settingOf([](PhantomOptions& o) { o.markerColumns = 11, o.markerRows = 10; }),
            PhantomSetting::Markers);
  // 100 mm over 25 columns: 4.17 mm apart, enough; over 26, 4 mm; 27: 3.85 mm, too close.
  EXPECT_EQ(settingOf([](PhantomOptions& o) { o.markerColumns = 25, o.markerRows = 1; }),
            static_cast<PhantomSetting>(-1));
  EXPECT_EQ(settingOf([](PhantomOptions& o) { o.markerColumns = 27, o.markerRows = 1; }),
            PhantomSetting::Markers);
  EXPECT_EQ(settingOf([](PhantomOptions& o) { o.threadDepth = 115.5; }), PhantomSetting::Thread);
  EXPECT_EQ(settingOf([](PhantomOptions& o) { o.threadDepth = 115; }), static_cast<PhantomSetting>(-1));
  EXPECT_EQ(settingOf([](PhantomOptions& o) { o.threadOffset = -25.5; }), PhantomSetting::Thread);
  EXPECT_EQ(settingOf([](PhantomOptions& o) { o.threadDepth = 10, o.threadOffset = 6; }),
            PhantomSetting::Thread);
  EXPECT_EQ(settingOf([](PhantomOptions& o) { o.threadOffset = 2; }), PhantomSetting::Thread);
  EXPECT_EQ(settingOf([](PhantomOptions& o) { o.threadOffset = 2, o.obstacle = false; }),
            static_cast<PhantomSetting>(-1));
  EXPECT_EQ(settingOf([](PhantomOptions& o) { o.pose[1] = 180.5; }), PhantomSetting::Pose);
  EXPECT_EQ(settingOf([](PhantomOptions& o) { o.voxelSize = 0.09; }), PhantomSetting::VoxelSize);
  EXPECT_EQ(settingOf([](PhantomOptions& o) { o.voxelSize = 2.5; }), PhantomSetting::VoxelSize);
  EXPECT_EQ(settingOf([](PhantomOptions& o) { o.margin = 2; }), PhantomSetting::Margin);
  // 400 mm cubed at 0.5 mm: (400 + 10) / 0.5 = 820 voxels a side, 551 million.
  const auto huge = [](PhantomOptions& o) { o.foamSize = {400, 400, 400}; };
  EXPECT_EQ(settingOf(huge), PhantomSetting::ImageSize);
  PhantomOptions o;
  huge(o);
  EXPECT_EQ(phantomImageSize(o), (std::array<std::int64_t, 3>{820, 820, 820}));
  const auto p = checkPhantomOptions(o);
  ASSERT_TRUE(p.has_value());
  EXPECT_NE(p->message.find("820 × 820 × 820 = 551.4 million voxels"), std::string::npos) << p->message;
}

TEST(PhantomFiles, TurnedTruthReadsBackAndAVersion1FileIsThePapers) {
  TempDir dir("phantom_geometry_truth");
  PhantomOptions o = otherSetUp();
  o.pose = {-20, 5, 30};
  o.voxelSize = 1.0;
  o.supersampling = 1;
  const Phantom ph = makePhantom(o);
  const std::string json = phantomTruthJson(ph);
  std::ofstream(dir / "turned.json") << json;
  auto back = readPhantomTruth((dir / "turned.json").string());
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back->foamRotation, ph.truth.foamRotation);
  EXPECT_EQ(back->poseDegrees, (P3{-20, 5, 30}));
  EXPECT_EQ(back->foamSize, (P3{100, 50, 15}));
  EXPECT_EQ(back->foamCentre, (P3{50, 25, 7.5}));
  EXPECT_EQ(back->foamMin, ph.truth.foamMin);
  EXPECT_EQ(back->markerColumns, 4);
  EXPECT_EQ(back->markerRows, 3);
  EXPECT_DOUBLE_EQ(back->threadOffset, -8.0);
  EXPECT_EQ(back->markerCentres, ph.truth.markerCentres);
  EXPECT_EQ(back->threadCenterline, ph.truth.threadCenterline);
  // The file's corners are the turned foam's, for readers without these helpers.
  const auto j = nlohmann::json::parse(json);
  const auto corners = turnedCorners(Vector3d(100, 50, 15), rotation(-20, 5, 30));
  ASSERT_EQ(j.at("foam").at("corners").size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    const auto& q = j["foam"]["corners"][i];
    EXPECT_LT((Vector3d(q[0].get<double>(), q[1].get<double>(), q[2].get<double>()) - corners[i]).norm(),
              1e-9)
        << i;
  }
  // A version-1 file (before the pose and the grid) was always the paper's foam at pose 0.
  auto old = nlohmann::json::parse(phantomTruthJson(makePhantom([] {
    PhantomOptions paper;
    paper.voxelSize = 2.0;
    paper.supersampling = 1;
    return paper;
  }())));
  old["version"] = 1;
  old.erase("pose");
  old["foam"].erase("size");
  old["foam"].erase("centre");
  old["foam"].erase("corners");
  old["markers"].erase("grid");
  old["thread"].erase("offset");
  std::ofstream(dir / "v1.json") << old.dump(2);
  auto v1 = readPhantomTruth((dir / "v1.json").string());
  ASSERT_TRUE(v1.ok()) << v1.error();
  EXPECT_EQ(v1->foamSize, (P3{120, 60, 10}));
  EXPECT_EQ(v1->foamCentre, (P3{60, 30, 5}));
  EXPECT_EQ(v1->foamRotation, (std::array<double, 9>{1, 0, 0, 0, 1, 0, 0, 0, 1}));
  EXPECT_EQ(v1->poseDegrees, (P3{0, 0, 0}));
  EXPECT_EQ(v1->markerColumns, 5);
  EXPECT_EQ(v1->markerRows, 5);
  EXPECT_DOUBLE_EQ(v1->threadOffset, 10.0);
}
