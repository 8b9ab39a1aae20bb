// CGAL meshing reports its progress from inside the refinement pass and stops there when asked: the
// callback is called many times with non-decreasing fractions in [0, 1] ending at 1, and returning false
// (or setting the cancel flag) during the refinement ends meshLabelImage with "meshing cancelled" at once,
// with no further report.
#include <gtest/gtest.h>

#include <atomic>
#include <vector>

#include "needlesteer/io/meshing/meshing.hpp"

using namespace needlesteer;
using namespace needlesteer::io;

namespace {

// 50 × 30 × 20 voxels of 1 mm holding a 40 × 20 × 10 mm box of foam.
LabelImage foamBox() {
  LabelImage im;
  im.size = {50, 30, 20};
  im.labels.assign(50 * 30 * 20, kLabelAir);
  for (int k = 5; k < 15; ++k)
    for (int j = 5; j < 25; ++j)
      for (int i = 5; i < 45; ++i) im.labels[static_cast<std::size_t>(i + 50 * (j + 30 * k))] = kLabelFoam;
  return im;
}

}  // namespace

TEST(MeshCgalProgress, ReportedInsideTheRefinement) {
  TetMeshingOptions o;
  o.targetTets = 8000;
  std::vector<double> fractions;
  o.progress = [&](double f) {
    fractions.push_back(f);
    return true;
  };
  auto r = meshLabelImage(foamBox(), o);
  ASSERT_TRUE(r.ok()) << r.error();
  // One report per 256 insertions: a mesh of this size has ~1500 vertices.
  ASSERT_GT(fractions.size(), 5u);
  EXPECT_DOUBLE_EQ(fractions.front(), 0.0);
  EXPECT_DOUBLE_EQ(fractions.back(), 1.0);
  int insidePass = 0;
  for (std::size_t i = 0; i < fractions.size(); ++i) {
    EXPECT_GE(fractions[i], 0.0);
    EXPECT_LE(fractions[i], 1.0);
    if (i) {
      EXPECT_GE(fractions[i], fractions[i - 1]);
    }
    if (fractions[i] > 0.0 && fractions[i] < 0.45) ++insidePass;  // strictly within the first pass
  }
  EXPECT_GT(insidePass, 2);
  std::cout << "[ " << fractions.size() << " progress reports, " << r->mesh.tetCount() << " tets, " << r->passes
            << " passes ]\n";
}

TEST(MeshCgalProgress, CancelFromTheCallbackStopsTheRefinement) {
  TetMeshingOptions o;
  o.targetTets = 8000;
  int calls = 0;
  // The first report opens the pass; the second comes after 256 vertex insertions, inside the refinement.
  o.progress = [&](double) { return ++calls < 2; };
  auto r = meshLabelImage(foamBox(), o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error(), "meshing cancelled");
  EXPECT_EQ(calls, 2);  // nothing reported after the cancel: meshing stopped there

  // At the very first report.
  calls = 0;
  o.progress = [&](double) {
    ++calls;
    return false;
  };
  r = meshLabelImage(foamBox(), o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error(), "meshing cancelled");
  EXPECT_EQ(calls, 1);
}

TEST(MeshCgalProgress, CancelFlagStopsTheRefinement) {
  TetMeshingOptions o;
  o.targetTets = 8000;
  std::atomic<bool> cancel{false};
  o.cancel = &cancel;
  int calls = 0;
  o.progress = [&](double f) {
    ++calls;
    if (f > 0.0) cancel = true;  // from the first report with vertices inserted
    return true;
  };
  auto r = meshLabelImage(foamBox(), o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error(), "meshing cancelled");
  EXPECT_GE(calls, 2);
  const int atCancel = calls;
  EXPECT_LE(atCancel, 3);
}
