// The demo phantom: geometry of the paper's set-up, realistic HU, partial volume, noise, determinism, and
// the same volume whether it is read back from its NRRD or from its DICOM series.
#include "needlesteer/io/imaging/phantom.hpp"

#include "temp_dir.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numeric>

#include "needlesteer/io/imaging/image_import.hpp"

namespace fs = std::filesystem;
using namespace needlesteer::io;

namespace {

using P3 = std::array<double, 3>;

using needlesteer::test::TempDir;

std::string fileBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

double dist(const P3& a, const P3& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

// Mean and standard deviation of the voxels whose centres lie in the box [lo, hi] (mm).
std::pair<double, double> stats(const Volume& v, const P3& lo, const P3& hi) {
  double sum = 0;
  double sum2 = 0;
  double n = 0;
  for (int k = 0; k < v.size[2]; ++k) {
    for (int j = 0; j < v.size[1]; ++j) {
      for (int i = 0; i < v.size[0]; ++i) {
        const P3 p = v.indexToPhysical({double(i), double(j), double(k)});
        if (p[0] < lo[0] || p[1] < lo[1] || p[2] < lo[2] || p[0] > hi[0] || p[1] > hi[1] || p[2] > hi[2])
          continue;
        const double x = v.at(i, j, k);
        sum += x;
        sum2 += x * x;
        n += 1;
      }
    }
  }
  const double mean = sum / n;
  return {mean, std::sqrt(std::max(0.0, sum2 / n - mean * mean))};
}

// The largest value among the voxels whose centres are within `radius` mm of `p`.
int maxNear(const Volume& v, const P3& p, double radius) {
  int best = -32768;
  const auto c = v.nearestIndex(p);
  const int r = static_cast<int>(std::ceil(radius / v.spacing[0])) + 1;
  for (int k = c[2] - r; k <= c[2] + r; ++k) {
    for (int j = c[1] - r; j <= c[1] + r; ++j) {
      for (int i = c[0] - r; i <= c[0] + r; ++i) {
        if (!v.contains(i, j, k) || dist(v.indexToPhysical({double(i), double(j), double(k)}), p) > radius)
          continue;
        best = std::max<int>(best, v.at(i, j, k));
      }
    }
  }
  return best;
}

const Phantom& defaultPhantom() {
  static const Phantom phantom = makePhantom();
  return phantom;
}

}  // namespace

TEST(PhantomGeometry, FollowsThePaperSetUp) {
  const Phantom& ph = defaultPhantom();
  const PhantomTruth& t = ph.truth;
  const Volume& v = ph.volume;
  // Foam 120 × 60 × 10 mm (§VI-A), 0.5 mm voxels, 5 mm of air around it.
  EXPECT_EQ(t.foamMin, (P3{0, 0, 0}));
  EXPECT_EQ(t.foamMax, (P3{120, 60, 10}));
  EXPECT_EQ(v.size, (std::array<int, 3>{260, 140, 40}));
  EXPECT_EQ(v.spacing, (P3{0.5, 0.5, 0.5}));
  EXPECT_EQ(v.origin, (P3{-4.75, -4.75, -4.75}));
  EXPECT_EQ(v.modality, "CT");
  // Thread: from the middle of the x = 0 face, 80 mm long (the insertion depth), inside the foam.
  ASSERT_GE(t.threadCenterline.size(), 2u);
  EXPECT_EQ(t.threadCenterline.front(), (P3{0, 30, 5}));
  double length = 0;
  for (std::size_t i = 1; i < t.threadCenterline.size(); ++i) {
    length += dist(t.threadCenterline[i - 1], t.threadCenterline[i]);
    EXPECT_NEAR(dist(t.threadCenterline[i - 1], t.threadCenterline[i]), 0.25, 1e-3);
  }
  EXPECT_NEAR(length, 80.0, 0.01);
  EXPECT_DOUBLE_EQ(t.threadDiameter, 0.5);
  const P3& end = t.threadCenterline.back();
  // It is the paper scenario's path y = 30 + 10 (x/80)² mm (closed form), curving off the entry's axis.
  for (const P3& p : t.threadCenterline) EXPECT_NEAR(p[1], 30.0 + 10.0 * (p[0] / 80.0) * (p[0] / 80.0), 1e-3);
  EXPECT_GT(end[1] - 30.0, 9.5);
  for (const P3& p : t.threadCenterline) {
    EXPECT_GE(p[0], 0.0);
    EXPECT_LT(p[0], 120.0 - 5);
    EXPECT_GT(p[1], 5.0);
    EXPECT_LT(p[1], 55.0);
    EXPECT_DOUBLE_EQ(p[2], 5.0);
  }
  // 25 markers of 2 mm in a 5 × 5 grid, resting on the top face (z = 10).
  ASSERT_EQ(t.markerCentres.size(), 25u);
  for (const P3& m : t.markerCentres) {
    EXPECT_DOUBLE_EQ(m[2], 10.0 + t.markerDiameter / 2);
    EXPECT_GE(m[0], 0.0);
    EXPECT_LE(m[0], 120.0);
    EXPECT_GE(m[1], 0.0);
    EXPECT_LE(m[1], 60.0);
  }
  EXPECT_NEAR(dist(t.markerCentres[0], t.markerCentres[1]), 25.0, 1e-12);
  EXPECT_NEAR(dist(t.markerCentres[0], t.markerCentres[5]), 12.0, 1e-12);
  // Obstacle: the paper scenario's cylinder of radius 3 mm at (60, 30) mm, straight ahead of the entry, so
  // that a needle that does not bend would hit it; clear of the thread.
  ASSERT_TRUE(t.obstacle.has_value());
  const PhantomObstacle& ob = *t.obstacle;
  EXPECT_EQ(ob.centre, (P3{60, 30, 5}));
  EXPECT_DOUBLE_EQ(ob.radius, 3.0);
  double clearance = 1e9;
  for (const P3& p : t.threadCenterline) {
    clearance = std::min(
        clearance, std::hypot(p[0] - ob.centre[0], p[1] - ob.centre[1]) - ob.radius - t.threadDiameter / 2);
  }
  EXPECT_GT(clearance, 1.5);
  EXPECT_GT(ob.centre[0] - ob.radius, 0.0);
  EXPECT_GT(ob.centre[1] - ob.radius, 0.0);
  EXPECT_DOUBLE_EQ(ob.height, 8.0);
}

TEST(PhantomValues, RealisticHounsfieldUnitsAndNoise) {
  const Phantom& ph = defaultPhantom();
  const Volume& v = ph.volume;
  const PhantomTruth& t = ph.truth;
  // Foam far from everything else (x 90…115, y 5…25, z 1…9) and air above the markers.
  const auto [foamMean, foamSd] = stats(v, {90, 5, 1}, {115, 25, 9});
  EXPECT_GT(foamMean, -900);
  EXPECT_LT(foamMean, -800);
  EXPECT_NEAR(foamMean, -850, 2);
  EXPECT_NEAR(foamSd, 20, 1.5);  // σ = 20 HU of noise
  // Air: −1000 with the same noise, clipped at the scanner's −1024 (which raises the mean a little).
  const auto [airMean, airSd] = stats(v, {-4.5, -4.5, 13}, {124.5, 64.5, 14.5});
  EXPECT_NEAR(airMean, -998, 2);
  EXPECT_GT(airSd, 12);
  EXPECT_LT(airSd, 20);
  EXPECT_GE(v.valueRange().first, -1024);
  EXPECT_LE(v.valueRange().second, 3071);
  // Every marker is bright at its centre.
  for (const P3& m : t.markerCentres) EXPECT_GT(maxNear(v, m, 0.5), 1500) << m[0] << ", " << m[1];
  // The thread is bright all along, even where it straddles four voxels (its axis runs along voxel faces).
  for (std::size_t i = 4; i < t.threadCenterline.size(); i += 4) {
    EXPECT_GT(maxNear(v, t.threadCenterline[i], 0.5), 2000) << "centreline point " << i;
  }
  // The obstacle is rubber (+150 HU) inside the foam.
  const PhantomObstacle& ob = *t.obstacle;
  const auto [obMean, obSd] =
      stats(v, {ob.centre[0] - 1, ob.centre[1] - 1, 2}, {ob.centre[0] + 1, ob.centre[1] + 1, 8});
  EXPECT_NEAR(obMean, 150, 10);
  (void)obSd;
}

TEST(PhantomValues, PartialVolumeAtTheEdgesOfSmallObjects) {
  PhantomOptions noiseless;
  noiseless.noiseSigma = 0;
  const Phantom ph = makePhantom(noiseless);
  const Volume& v = ph.volume;
  // Around a marker, voxels cut by its surface take values between air and marker.
  const P3 m = ph.truth.markerCentres[12];
  int intermediate = 0;
  int full = 0;
  for (int k = 0; k < v.size[2]; ++k) {
    for (int j = 0; j < v.size[1]; ++j) {
      for (int i = 0; i < v.size[0]; ++i) {
        const P3 p = v.indexToPhysical({double(i), double(j), double(k)});
        if (dist(p, m) > 1.6) continue;
        const int x = v.at(i, j, k);
        if (x > -990 && x < 1990) ++intermediate;
        if (x == 2000) ++full;
      }
    }
  }
  EXPECT_GT(intermediate, 10);
  EXPECT_GT(full, 0);
  // Noiseless foam and air are exact.
  EXPECT_EQ(v.at(200, 20, 20), -850);
  EXPECT_EQ(v.at(0, 0, 0), -1000);
  EXPECT_EQ(v.valueRange().second, 3071);  // the thread saturates the scanner's range
}

TEST(PhantomDeterminism, SameSeedSameBytesOtherSeedOtherNoise) {
  PhantomOptions o;
  o.seed = 7;
  const Phantom a = makePhantom(o);
  const Phantom b = makePhantom(o);
  EXPECT_EQ(a.volume.voxels, b.volume.voxels);
  TempDir dir("phantom_determinism");
  ASSERT_TRUE(writeVolume(a.volume, (dir / "a.nrrd").string()).ok());
  ASSERT_TRUE(writeVolume(b.volume, (dir / "b.nrrd").string()).ok());
  EXPECT_EQ(fileBytes(dir / "a.nrrd"), fileBytes(dir / "b.nrrd"));
  auto fa = writePhantom(a, (dir / "pa").string(), PhantomFormat::Dicom);
  auto fb = writePhantom(b, (dir / "pb").string(), PhantomFormat::Dicom);
  ASSERT_TRUE(fa.ok() && fb.ok());
  EXPECT_EQ(fileBytes(dir / "pa" / "dicom" / "slice_0017.dcm"),
            fileBytes(dir / "pb" / "dicom" / "slice_0017.dcm"));
  EXPECT_EQ(fileBytes(dir / "pa" / "ground_truth.json"), fileBytes(dir / "pb" / "ground_truth.json"));

  o.seed = 8;
  const Phantom c = makePhantom(o);
  ASSERT_EQ(c.volume.voxels.size(), a.volume.voxels.size());
  // Inside the foam (no clipping there): the difference of two independent N(0, σ²) noises.
  double diff = 0;
  double absDiff = 0;
  double n = 0;
  std::size_t differing = 0;
  for (int k = 12; k < 28; ++k) {
    for (int j = 12; j < 128; ++j) {
      for (int i = 12; i < 248; ++i) {
        const double d = a.volume.at(i, j, k) - c.volume.at(i, j, k);
        diff += d;
        absDiff += std::abs(d);
        differing += d != 0;
        n += 1;
      }
    }
  }
  EXPECT_GT(static_cast<double>(differing), n * 0.9);                   // other noise nearly everywhere
  EXPECT_NEAR(diff / n, 0.0, 0.2);                                      // the same structure underneath
  EXPECT_NEAR(absDiff / n, 2 * 20 / std::sqrt(std::numbers::pi), 0.5);  // E|N(0, 2σ²)| = 2σ/√π
  EXPECT_EQ(a.truth.markerCentres, c.truth.markerCentres);
}

TEST(PhantomFiles, NrrdAndDicomImportToTheSameVolume) {
  TempDir dir("phantom_files");
  const Phantom& ph = defaultPhantom();
  auto files = writePhantom(ph, dir.path().string(), PhantomFormat::Both);
  ASSERT_TRUE(files.ok()) << files.error();
  EXPECT_EQ(files->dicomFiles, 40);
  auto fromNrrd = importImageWithReport(files->nrrd);
  auto fromDicom = importImageWithReport(files->dicomFolder);
  ASSERT_TRUE(fromNrrd.ok()) << fromNrrd.error();
  ASSERT_TRUE(fromDicom.ok()) << fromDicom.error();
  const Volume& n = fromNrrd->volume;
  const Volume& d = fromDicom->volume;
  EXPECT_TRUE(sameGeometry(n, ph.volume, 1e-9));
  EXPECT_TRUE(sameGeometry(d, ph.volume, 1e-9));
  EXPECT_EQ(n.voxels, ph.volume.voxels);
  EXPECT_EQ(d.voxels, ph.volume.voxels);
  EXPECT_TRUE(fromNrrd->report.warnings.empty());
  EXPECT_TRUE(fromDicom->report.warnings.empty()) << fromDicom->report.warnings.front();
  EXPECT_TRUE(fromDicom->report.gaps.empty());
  EXPECT_EQ(d.modality, "CT");
  EXPECT_EQ(d.metadata.patientName, "NeedleSteer^Phantom");
  ASSERT_EQ(fromDicom->report.seriesFound.size(), 1u);
  EXPECT_EQ(fromDicom->report.seriesFound[0].sliceCount, 40);
  // The ground truth beside them reads back as written.
  auto truth = readPhantomTruth(files->groundTruth);
  ASSERT_TRUE(truth.ok()) << truth.error();
  EXPECT_EQ(truth->markerCentres, ph.truth.markerCentres);
  EXPECT_EQ(truth->threadCenterline, ph.truth.threadCenterline);
  EXPECT_EQ(truth->foamMax, ph.truth.foamMax);
  ASSERT_TRUE(truth->obstacle.has_value());
  EXPECT_EQ(truth->obstacle->centre, ph.truth.obstacle->centre);
  EXPECT_EQ(truth->seed, 1u);
  // Rewriting into the same folder replaces the series instead of adding to it.
  ASSERT_TRUE(writePhantom(ph, dir.path().string(), PhantomFormat::Dicom).ok());
  EXPECT_EQ(std::distance(fs::directory_iterator(files->dicomFolder), fs::directory_iterator()), 40);
}

TEST(PhantomOptions, WithoutObstacleTheFoamIsPlain) {
  PhantomOptions o;
  o.obstacle = false;
  const Phantom ph = makePhantom(o);
  EXPECT_FALSE(ph.truth.obstacle.has_value());
  const PhantomObstacle& where = *defaultPhantom().truth.obstacle;
  const auto [mean, sd] = stats(ph.volume, {where.centre[0] - 1, where.centre[1] - 1, 2},
                                {where.centre[0] + 1, where.centre[1] + 1, 8});
  EXPECT_NEAR(mean, -850, 10);
  (void)sd;
  EXPECT_NE(phantomTruthJson(ph).find("\"obstacle\": null"), std::string::npos);
}

TEST(PhantomFiles, BadGroundTruthIsAClearError) {
  TempDir dir("phantom_truth");
  std::ofstream(dir / "bad.json") << "{ not json";
  auto bad = readPhantomTruth((dir / "bad.json").string());
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("bad.json"), std::string::npos);
  auto missing = readPhantomTruth((dir / "missing.json").string());
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().find("missing.json"), std::string::npos);
}
