// The controller's J must treat the markers as the plant does (controller.jacobian_markers).
// The default plant is the paper's: the foam fixed at its four corners only. There the controller's
// markers must keep their registration forces during the perturbations (forces, the default,
// closed_loop_test.cpp). With them held at the observed positions instead (held, the paper's
// footnote 1), the controller believes that raising the base bends the needle about a pinned foam.
// The real foam rises with the needle: the loop chases an error that it cannot reduce, and stops.
// A plant held at its markers (markers.hold) is the case that the held J fits, and there it reaches.
#include <gtest/gtest.h>

#include <cstdio>

#include "needlesteer/engine/closed_loop.hpp"

namespace ne = needlesteer::engine;

namespace {

void print(const char* what, const ne::ClosedLoopReport& r) {
  std::printf("%s: %s after %d commands (%s), tip error mean %.3f mm max %.3f mm, depth %.2f mm, shaft mean %.3f "
              "max %.3f mm\n",
              what, r.status.c_str(), r.commands, r.message.c_str(), r.meanError * 1e3, r.maxError * 1e3,
              r.finalDepth * 1e3, r.shaftMeanError * 1e3, r.shaftMaxError * 1e3);
}

}  // namespace

TEST(ClosedLoopMarkers, HeldMarkersJacobianStopsStuckOnTheFreeFoam) {
  ne::Scenario s = ne::paperScenario();
  ASSERT_TRUE(ne::applyOverride(s, "controller.jacobian_markers", "held").ok());
  auto r = ne::runClosedLoop(s);
  ASSERT_TRUE(r.ok()) << r.error();
  print("free foam, held markers", *r);
  // Measured: stuck at about 17 mm, when the third coupling point takes hold.
  EXPECT_TRUE(r->finite);
  EXPECT_EQ(r->status, "stuck") << r->message;
  EXPECT_LT(r->finalDepth, 0.025);
}

TEST(ClosedLoopMarkers, HeldPlantIsFollowedWithTheHeldMarkersJacobian) {
  ne::Scenario s = ne::paperScenario();
  ASSERT_TRUE(ne::applyOverride(s, "plant.markers.hold", "true").ok());
  ASSERT_TRUE(ne::applyOverride(s, "controller.jacobian_markers", "held").ok());
  auto r = ne::runClosedLoop(s);
  ASSERT_TRUE(r.ok()) << r.error();
  print("held plant, held markers", *r);
  // Measured: reached after 424 commands, mean 0.010 mm, max 0.927 mm (at the puncture), 79.0 mm.
  EXPECT_TRUE(r->finite);
  EXPECT_EQ(r->status, "reached") << r->message;
  EXPECT_GT(r->finalDepth, 0.075);
  EXPECT_LT(r->meanError, 0.5e-3);
  EXPECT_LT(r->maxError, 1.2e-3);
}
