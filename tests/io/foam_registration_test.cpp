// The foam registered to the tracker (io/foam_registration.hpp): the paper's 25 markers at rest, seen
// by a tracker through a known rigid transform with 0.1 mm of noise, give that transform back; a marker
// moved by 5 mm is refused by name. The transform and the marker layout come from outside the code
// under test (the test's own numbers and the paper's §V grid).
#include <gtest/gtest.h>

#include <random>

#include "needlesteer/engine/paper_setup.hpp"
#include "needlesteer/io/guidance/foam_registration.hpp"

namespace needlesteer::io {
namespace {

using engine::Vec3;

// The paper's grid (Fig. 7): 5 × 5 markers on the top face z = 10 mm of the 120 × 60 mm foam, at the
// centres of the cells, row by row from (12, 6, 10) mm.
std::vector<Vec3> paperGrid() {
  std::vector<Vec3> m;
  for (int row = 0; row < 5; ++row)
    for (int col = 0; col < 5; ++col) m.push_back({0.012 + 0.024 * col, 0.006 + 0.012 * row, 0.010});
  return m;
}

Eigen::Isometry3d trackerFromModel() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(2.1, Vec3(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  t.translation() = Vec3(0.412, -0.275, 1.130);  // a tracker a metre away
  return t;
}

TEST(FoamRegistration, TheModelsMarkersAtRestAreThePapersGrid) {
  const auto rest = restMarkers(engine::paperScenario().controller);
  const auto grid = paperGrid();
  ASSERT_EQ(rest.size(), grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) EXPECT_LT((rest[i] - grid[i]).norm(), 1e-12) << i;
}

TEST(FoamRegistration, ANoisyTrackerGivesTheTransformBack) {
  const auto model = paperGrid();
  const Eigen::Isometry3d truth = trackerFromModel();
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.1e-3);  // 0.1 mm per coordinate, an optical tracker's
  std::vector<Vec3> tracker;
  for (const Vec3& p : model) tracker.push_back(truth * p + Vec3(noise(rng), noise(rng), noise(rng)));
  auto r = registerFoam(tracker, model);
  ASSERT_TRUE(r) << r.error();
  const Eigen::Isometry3d err = r->modelFromTracker * truth;  // identity when exact
  EXPECT_LT(Eigen::AngleAxisd(err.linear()).angle(), 2e-3);    // rad, for 0.1 mm over a 120 mm layout
  EXPECT_LT(err.translation().norm(), 0.1e-3);
  EXPECT_GT(r->rms, 0.05e-3);  // the noise shows: √3 × 0.1 mm less the fit's share
  EXPECT_LT(r->rms, 0.25e-3);
  ASSERT_EQ(r->residuals.size(), model.size());
}

TEST(FoamRegistration, AMarkerMovedBy5mmIsRefusedByName) {
  const auto model = paperGrid();
  std::vector<Vec3> tracker;
  for (const Vec3& p : model) tracker.push_back(trackerFromModel() * p);
  tracker[7] += trackerFromModel().linear() * Vec3(0, 0, 0.005);  // M7 lifted off the foam
  auto r = registerFoam(tracker, model);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("marker M7 is"), std::string::npos) << r.error();
  EXPECT_NE(r.error().find("limit 2.0 mm"), std::string::npos) << r.error();
  // With a looser limit the same fit is accepted, M7 the worst.
  auto loose = registerFoam(tracker, model, 10e-3);
  ASSERT_TRUE(loose) << loose.error();
  EXPECT_EQ(loose->worst, 7);
}

TEST(FoamRegistration, TooFewOrCollinearMarkersAreErrors) {
  const std::vector<Vec3> two{{0, 0, 0}, {0.01, 0, 0}};
  auto few = registerFoam(two, two);
  ASSERT_FALSE(few);
  EXPECT_EQ(few.error().rfind("foam registration: needs at least 3 markers", 0), 0u) << few.error();
  const std::vector<Vec3> line{{0, 0, 0}, {0.01, 0, 0}, {0.02, 0, 0}, {0.03, 0, 0}};
  EXPECT_FALSE(registerFoam(line, line));
}

}  // namespace
}  // namespace needlesteer::io
