// Segmentation of the demo phantom against its ground truth (markers within 0.2 mm, centerline within 0.3 mm
// mean, the foam box's volume), and clear errors for images that are not a CT of it.
#include "needlesteer/io/imaging/segmentation.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>

#include "needlesteer/io/imaging/phantom.hpp"

using namespace needlesteer::io;

namespace {

using P3 = std::array<double, 3>;

double dist(const P3& a, const P3& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

double distanceToPolyline(const P3& p, const std::vector<P3>& line) {
  double best = std::numeric_limits<double>::max();
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const P3& a = line[i];
    const P3& b = line[i + 1];
    const P3 ab{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double len2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
    double t = len2 > 0 ? ((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1] + (p[2] - a[2]) * ab[2]) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    best = std::min(best, dist(p, {a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]}));
  }
  return best;
}

struct Fixture {
  Phantom phantom;
  Segmentation seg;
  double seconds = 0.0;
};

const Fixture& phantomSegmentation() {
  static const Fixture f = [] {
    Fixture x;
    x.phantom = makePhantom();
    const auto t0 = std::chrono::steady_clock::now();
    auto r = segment(x.phantom.volume);
    x.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error());
    if (r.ok()) x.seg = std::move(r).value();
    return x;
  }();
  return f;
}

}  // namespace

TEST(SegmentPhantom, MarkerCentroidsWithinTwoTenthsOfAMillimetre) {
  const auto& f = phantomSegmentation();
  const auto& truth = f.phantom.truth.markerCentres;
  ASSERT_EQ(f.seg.markers.size(), truth.size());
  double worst = 0.0, sum = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const double e = dist(f.seg.markers[i].centroid, truth[i]);
    worst = std::max(worst, e);
    EXPECT_LT(e, 0.2) << "marker " << i;
    sum += e;
  }
  std::cout << "[ marker centroid error: mean " << sum / double(truth.size()) << " mm, max " << worst << " mm; segmentation " << f.seconds << " s ]\n";
}

TEST(SegmentPhantom, CenterlineWithinThreeTenthsOfAMillimetreMean) {
  const auto& f = phantomSegmentation();
  const auto& truth = f.phantom.truth.threadCenterline;
  const auto& line = f.seg.centerline;
  ASSERT_GT(line.size(), 50u);
  double sum = 0.0, worst = 0.0;
  for (const P3& p : line) {
    const double e = distanceToPolyline(p, truth);
    sum += e;
    worst = std::max(worst, e);
  }
  const double mean = sum / double(line.size());
  double coverSum = 0.0, coverWorst = 0.0;
  for (const P3& p : truth) {
    const double e = distanceToPolyline(p, line);
    coverSum += e;
    coverWorst = std::max(coverWorst, e);
  }
  const double cover = coverSum / double(truth.size());
  std::cout << "[ centerline → truth: mean " << mean << " mm, max " << worst << " mm; truth → centerline: mean "
            << cover << " mm, max " << coverWorst << " mm; length " << f.seg.centerlineLength << " mm ]\n";
  EXPECT_LT(mean, 0.3);
  EXPECT_LT(cover, 0.3);
  EXPECT_LT(coverWorst, 1.0);
  // Ordered from the entry (the middle of the x = 0 face) to the end.
  EXPECT_LT(dist(line.front(), truth.front()), 0.1);  // on the foam's surface
  EXPECT_LT(dist(line.back(), truth.back()), 0.6);
  EXPECT_NEAR(f.seg.centerlineLength, f.phantom.truth.threadLength, 2.0);
}

TEST(SegmentPhantom, FoamBoxVolumeAndBounds) {
  const auto& f = phantomSegmentation();
  const double box = 120.0 * 60.0 * 10.0;
  EXPECT_NEAR(f.seg.foam.volume, box, 0.02 * box);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(f.seg.foam.boundsMin[a], f.phantom.truth.foamMin[a], 0.5);
    EXPECT_NEAR(f.seg.foam.boundsMax[a], f.phantom.truth.foamMax[a], 0.5);
  }
  EXPECT_NEAR(f.seg.foam.meanHu, -850.0, 10.0);
  EXPECT_NEAR(f.seg.foam.airHu, -1000.0, 10.0);
}

TEST(SegmentPhantom, ObstacleRegionAndLabels) {
  const auto& f = phantomSegmentation();
  ASSERT_TRUE(f.phantom.truth.obstacle.has_value());
  ASSERT_EQ(f.seg.obstacles.size(), 1u);
  const auto& ob = *f.phantom.truth.obstacle;
  const auto& r = f.seg.obstacles.front();
  EXPECT_LT(dist(r.centroid, ob.centre), 0.3);
  const double v = M_PI * ob.radius * ob.radius * ob.height;
  EXPECT_NEAR(r.volume, v, 0.1 * v);
  const auto& L = f.seg.labels;
  EXPECT_EQ(L.size, f.phantom.volume.size);
  EXPECT_EQ(L.labels.size(), f.phantom.volume.voxels.size());
  EXPECT_GT(L.count(kLabelThread), 0u);
  EXPECT_EQ(L.count(kLabelObstacle), static_cast<std::size_t>(r.voxels));
  EXPECT_NEAR(double(L.count(kLabelMarker)) * L.voxelVolume(), 25 * 4.0 / 3.0 * M_PI, 25.0);
  const Volume lv = labelsAsVolume(L);
  EXPECT_TRUE(sameGeometry(lv, f.phantom.volume));
  EXPECT_TRUE(f.seg.warnings.empty());
}

TEST(SegmentRejects, ImagesThatAreNotACtOfThePhantom) {
  Volume zeros;
  zeros.size = {20, 20, 20};
  zeros.voxels.assign(8000, 0);
  auto r = segment(zeros);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("Hounsfield"), std::string::npos) << r.error();
  Volume empty;
  r = segment(empty);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("empty"), std::string::npos) << r.error();
  Volume air = zeros;
  air.voxels.assign(8000, kAirHu);
  r = segment(air);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("no foam"), std::string::npos) << r.error();
  // Foam filling the whole field of view: no air around it.
  Volume full = zeros;
  full.voxels.assign(8000, -850);
  full.voxels[0] = kAirHu;
  r = segment(full);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("border"), std::string::npos) << r.error();
}

TEST(SegmentProgress, ReportsAndCancels) {
  PhantomOptions po;
  po.voxelSize = 1.0;
  po.supersampling = 1;
  const Phantom ph = makePhantom(po);
  SegmentationOptions o;
  std::vector<double> seen;
  o.progress = [&](double x) {
    seen.push_back(x);
    return true;
  };
  auto r = segment(ph.volume, o);
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_FALSE(seen.empty());
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
  o.progress = [](double x) { return x < 0.3; };
  r = segment(ph.volume, o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("cancelled"), std::string::npos);
  std::atomic<bool> cancel{true};
  o.progress = nullptr;
  o.cancel = &cancel;
  EXPECT_FALSE(segment(ph.volume, o).ok());
}

TEST(SegmentPhantom, FinerVoxelsKeepTheAccuracy) {
  PhantomOptions po;
  po.voxelSize = 0.25;
  po.supersampling = 2;
  const Phantom ph = makePhantom(po);
  auto r = segment(ph.volume);
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_EQ(r->markers.size(), 25u);
  double worst = 0.0;
  for (std::size_t i = 0; i < 25; ++i) worst = std::max(worst, dist(r->markers[i].centroid, ph.truth.markerCentres[i]));
  double sum = 0.0;
  for (const P3& p : r->centerline) sum += distanceToPolyline(p, ph.truth.threadCenterline);
  const double mean = sum / double(r->centerline.size());
  std::cout << "[ 0.25 mm voxels (" << ph.volume.voxelCount() << "): markers max " << worst << " mm, centerline mean "
            << mean << " mm ]\n";
  EXPECT_LT(worst, 0.2);
  EXPECT_LT(mean, 0.3);
  EXPECT_NEAR(r->foam.volume, 72000.0, 0.02 * 72000.0);
}
