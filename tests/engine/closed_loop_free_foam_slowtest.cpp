// The paper's plant as §VI-A describes it: the foam fixed at its four corners only, not held at its
// markers (markers.hold false), simulated with the exact tissue solver. The controller's markers are
// registered to the plant's as always; what changes is how they behave while J is taken.
//  - held (the paper's footnote 1): the markers stay where they were observed, so the controller
//    believes that pushing the base sideways or up bends the needle about a pinned foam. The real,
//    free foam moves with the needle instead; the loop chases an error it cannot reduce and stops.
//  - forces: the registration forces stay and the foam moves as its corners let it (the plant's own
//    boundary conditions): the loop follows the curve to the end.
// The bounds are the paper's figures (mean 0.75 mm, max 1.2 mm) and the aim (mean 0.5 mm).
#include <gtest/gtest.h>

#include <cstdio>

#include "needlesteer/engine/closed_loop.hpp"

namespace ne = needlesteer::engine;

namespace {

ne::Scenario freeFoamScenario(const char* markers) {
  ne::Scenario s = ne::paperScenario();
  EXPECT_TRUE(ne::applyOverride(s, "plant.markers.hold", "false").ok());
  EXPECT_TRUE(ne::applyOverride(s, "plant.solver.tissue", "exact").ok());
  EXPECT_TRUE(ne::applyOverride(s, "controller.jacobian_markers", markers).ok());
  return s;
}

void print(const char* what, const ne::ClosedLoopReport& r) {
  std::printf("%s: %s after %d commands (%s), tip error mean %.3f mm max %.3f mm, depth %.2f mm, shaft mean %.3f "
              "max %.3f mm\n",
              what, r.status.c_str(), r.commands, r.message.c_str(), r.meanError * 1e3, r.maxError * 1e3,
              r.finalDepth * 1e3, r.shaftMeanError * 1e3, r.shaftMaxError * 1e3);
}

}  // namespace

TEST(ClosedLoopFreeFoam, MarkerForcesJacobianFollowsTheCurveToTheEnd) {
  auto r = ne::runClosedLoop(freeFoamScenario("forces"));
  ASSERT_TRUE(r.ok()) << r.error();
  print("free foam, marker forces", *r);
  // Measured: reached after 730 commands, mean 0.122 mm, max 0.927 mm (at the puncture), 79.1 mm
  // deep, shaft mean 0.112 mm, max 0.210 mm.
  EXPECT_TRUE(r->finite);
  EXPECT_EQ(r->status, "reached") << r->message;
  EXPECT_GT(r->finalDepth, 0.075);
  EXPECT_LT(r->meanError, 0.5e-3);
  EXPECT_LT(r->maxError, 1.2e-3);
  EXPECT_LT(r->shaftMaxError, 1.2e-3);
  EXPECT_GT(r->samples.back().plantTip.y() - 0.030, 0.008);  // the curve, not the straight line
  EXPECT_GT(r->obstacleClearance, 0.0);
}

TEST(ClosedLoopFreeFoam, HeldMarkersJacobianStopsStuckWithoutDiverging) {
  auto r = ne::runClosedLoop(freeFoamScenario("held"));
  ASSERT_TRUE(r.ok()) << r.error();
  print("free foam, held markers", *r);
  // Measured: stuck at 16.9 mm after the third coupling point (17 mm) takes hold.
  EXPECT_TRUE(r->finite);
  EXPECT_EQ(r->status, "stuck") << r->message;
  EXPECT_LT(r->finalDepth, 0.025);
}
