// Reading back segment's output: a label image round trip through labelsAsVolume, CT values rejected with the
// voxel named, the tissue's bounds by hand (voxel faces, spacing, origin, a flipped axis), and geometry.json
// errors naming the file and the entry.
#include "needlesteer/io/imaging/label_image_file.hpp"

#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <fstream>

using namespace needlesteer;
using namespace needlesteer::io;

namespace {

// 10 × 8 × 6 voxels of 0.5 × 1 × 2 mm, origin (1, 2, 3) mm; foam in i 2…6, j 1…5, k 1…3, a thread voxel and
// a marker voxel above it.
LabelImage sample() {
  LabelImage im;
  im.size = {10, 8, 6};
  im.spacing = {0.5, 1.0, 2.0};
  im.origin = {1.0, 2.0, 3.0};
  im.labels.assign(10 * 8 * 6, kLabelAir);
  const auto at = [&](int i, int j, int k) -> std::uint8_t& { return im.labels[static_cast<std::size_t>(i + 10 * (j + 8 * k))]; };
  for (int k = 1; k <= 3; ++k)
    for (int j = 1; j <= 5; ++j)
      for (int i = 2; i <= 6; ++i) at(i, j, k) = kLabelFoam;
  at(4, 3, 2) = kLabelThread;
  at(4, 3, 4) = kLabelMarker;  // markers are not tissue: not in the bounds
  return im;
}

}  // namespace

TEST(LabelImageFile, RoundTripAndCtRejected) {
  const LabelImage im = sample();
  const Volume v = labelsAsVolume(im);
  EXPECT_TRUE(isLabelVolume(v));
  auto back = labelImageFromVolume(v);
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back->labels, im.labels);
  EXPECT_EQ(back->size, im.size);
  EXPECT_EQ(back->spacing, im.spacing);
  EXPECT_EQ(back->origin, im.origin);

  Volume ct = v;
  ct.voxels[3 + 10 * (2 + 8 * 1)] = -1000;  // air in HU at voxel (3, 2, 1)
  EXPECT_FALSE(isLabelVolume(ct));
  auto r = labelImageFromVolume(ct);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("(3, 2, 1) holds -1000"), std::string::npos) << r.error();
  Volume air = v;
  std::fill(air.voxels.begin(), air.voxels.end(), Voxel{0});
  EXPECT_FALSE(isLabelVolume(air));  // labels, but no tissue
  EXPECT_FALSE(isLabelVolume(Volume{}));
}

TEST(LabelImageFile, TissueBoundsByHand) {
  LabelImage im = sample();
  auto b = tissueBounds(im);
  ASSERT_TRUE(b.ok());
  // x: voxels 2…6 → faces 1.5 … 6.5 × 0.5 mm + 1; y: 0.5 … 5.5 × 1 + 2; z: 0.5 … 3.5 × 2 + 3.
  EXPECT_DOUBLE_EQ((*b)[0][0], 1.75);
  EXPECT_DOUBLE_EQ((*b)[1][0], 4.25);
  EXPECT_DOUBLE_EQ((*b)[0][1], 2.5);
  EXPECT_DOUBLE_EQ((*b)[1][1], 7.5);
  EXPECT_DOUBLE_EQ((*b)[0][2], 4.0);
  EXPECT_DOUBLE_EQ((*b)[1][2], 10.0);
  // The i axis pointing to −x: x = 1 − 0.5 i, so the faces 1.5 … 6.5 give −2.25 … 0.25.
  im.direction = {-1, 0, 0, 0, 1, 0, 0, 0, 1};
  b = tissueBounds(im);
  ASSERT_TRUE(b.ok());
  EXPECT_DOUBLE_EQ((*b)[0][0], -2.25);
  EXPECT_DOUBLE_EQ((*b)[1][0], 0.25);
  std::fill(im.labels.begin(), im.labels.end(), kLabelAir);
  EXPECT_FALSE(tissueBounds(im).ok());
}

TEST(LabelImageFile, GeometryJsonAndItsErrors) {
  test::TempDir dir("label_geometry");
  const auto write = [&](const std::string& name, const std::string& text) {
    const std::string p = (dir / name).string();
    std::ofstream(p) << text;
    return p;
  };
  const std::string good = write("good.json", R"({"units": "mm", "frame": "LPS",
    "foam": {"bounds_min": [0, 0, 0], "bounds_max": [120, 60, 10]},
    "centerline": [[0, 30, 5], [40, 32.5, 5]], "markers": [{"centroid": [10, 5, 10.5], "voxels": 30}]})");
  auto g = readSegmentationGeometry(good);
  ASSERT_TRUE(g.ok()) << g.error();
  EXPECT_EQ(g->foamBoundsMax, (std::array<double, 3>{120, 60, 10}));
  ASSERT_EQ(g->centerline.size(), 2u);
  EXPECT_DOUBLE_EQ(g->centerline[1][1], 32.5);
  ASSERT_EQ(g->markers.size(), 1u);
  EXPECT_DOUBLE_EQ(g->markers[0][2], 10.5);

  const auto expectError = [&](const std::string& name, const std::string& text, const std::string& part) {
    const std::string p = write(name, text);
    auto r = readSegmentationGeometry(p);
    ASSERT_FALSE(r.ok()) << name;
    EXPECT_NE(r.error().find(p), std::string::npos) << r.error();
    EXPECT_NE(r.error().find(part), std::string::npos) << r.error();
  };
  expectError("units.json", R"({"units": "m", "frame": "LPS"})", "\"units\": \"mm\"");
  expectError("nofoam.json", R"({"units": "mm", "frame": "LPS"})", "foam");
  expectError("badmin.json", R"({"units": "mm", "frame": "LPS", "foam": {"bounds_min": [0, 0], "bounds_max": [1, 1, 1]}})",
              "foam.bounds_min");
  expectError("badline.json", R"({"units": "mm", "frame": "LPS", "foam": {"bounds_min": [0, 0, 0], "bounds_max": [1, 1, 1]},
    "centerline": [[0, 0, 0], [1, "a", 0]]})", "centerline[1]");
  expectError("badmarker.json", R"({"units": "mm", "frame": "LPS", "foam": {"bounds_min": [0, 0, 0], "bounds_max": [1, 1, 1]},
    "markers": [{"voxels": 3}]})", "markers[0].centroid");
  expectError("truncated.json", R"({"units": "mm", )", "malformed JSON");
  auto missing = readSegmentationGeometry((dir / "none.json").string());
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().find("none.json"), std::string::npos);
}
