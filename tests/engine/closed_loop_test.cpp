// The closed loop of Fig. 11 (§VI-A) and the scenario overrides. Errors are measured in the PLANT, an
// independent simulation (its own scene, mesh and state) that only receives the robot poses: the
// controller's own estimate of its error never enters these numbers.
#include "needlesteer/engine/closed_loop.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <thread>

namespace ne = needlesteer::engine;

namespace {

// The paper's mesh (2592 tetrahedra, warped solver): a run takes a few seconds. Coarser meshes
// (16 × 4 × 2, 12 × 3 × 2) do not work: the controller gets stuck at 13 mm (d_n = 7 mm is below their
// element size, the over-constrained case of §VI-A) or its first solve does not converge.
ne::Scenario coarseScenario() { return ne::paperScenario(); }

void print(const char* what, const ne::ClosedLoopReport& r) {
  std::printf("%s: %s after %d commands (%s), tip error mean %.3f mm max %.3f mm, depth %.2f mm, shaft mean %.3f "
              "max %.3f mm (%d nodes), obstacle clearance %.2f mm, %.0f commands/s\n",
              what, r.status.c_str(), r.commands, r.message.c_str(), r.meanError * 1e3, r.maxError * 1e3,
              r.finalDepth * 1e3, r.shaftMeanError * 1e3, r.shaftMaxError * 1e3, r.shaftNodes,
              r.obstacleClearance * 1e3, r.commandsPerSecond);
}

}  // namespace

TEST(Scenario, PaperScenarioIsTheCurvedPathOfSectionVIA) {
  const ne::Scenario s = ne::paperScenario();
  EXPECT_EQ(s.plant.cells, (std::array<int, 3>{24, 6, 3}));  // 2592 tetrahedra
  EXPECT_DOUBLE_EQ(s.plant.tissueE, 1300.0);
  EXPECT_DOUBLE_EQ(s.plant.tissueNu, 0.45);
  EXPECT_DOUBLE_EQ(s.plant.muN, 0.1);
  EXPECT_DOUBLE_EQ(s.plant.dN, 0.007);
  EXPECT_EQ(s.plant.solver, ne::TissueSolverMode::warped);
  EXPECT_EQ(ne::sceneDescription(s.plant).markers.size(), 25u);
  ASSERT_GE(s.trajectory.size(), 2u);
  EXPECT_NEAR(s.trajectory.back().x(), 0.080, 1e-12);
  EXPECT_NEAR(s.trajectory.back().y() - 0.030, 0.010, 1e-12);  // 10 mm off the straight line
  for (const auto& p : s.trajectory) EXPECT_NEAR(p.z(), 0.005, 1e-15);
  // The straight line y = 30 mm crosses the obstacle, the curve does not.
  EXPECT_LT(std::abs(s.obstacle.center.y() - 0.030), s.obstacle.radius);
  for (const auto& p : s.trajectory)
    EXPECT_GT(std::hypot(p.x() - s.obstacle.center.x(), p.y() - s.obstacle.center.y()), s.obstacle.radius);
}

TEST(Scenario, DottedKeyOverrides) {
  ne::Scenario s = ne::paperScenario();
  ASSERT_TRUE(ne::applyOverride(s, "controller.tissue.E", "1040").ok());
  EXPECT_DOUBLE_EQ(s.controller.tissueE, 1040.0);
  EXPECT_DOUBLE_EQ(s.plant.tissueE, 1300.0);
  ASSERT_TRUE(ne::applyOverride(s, "plant.markers.noise", "1e-4").ok());
  EXPECT_DOUBLE_EQ(s.plant.markerNoise, 1e-4);
  ASSERT_TRUE(ne::applyOverride(s, "mu_n", "0.3").ok());
  EXPECT_DOUBLE_EQ(s.plant.muN, 0.3);
  EXPECT_DOUBLE_EQ(s.controller.muN, 0.3);
  ASSERT_TRUE(ne::applyOverride(s.plant, "d_n", "0.01").ok());
  ASSERT_TRUE(ne::applyOverride(s.plant, "needle.E", "1.5e11").ok());
  ASSERT_TRUE(ne::applyOverride(s.plant, "tissue.nu", "0.4").ok());
  ASSERT_TRUE(ne::applyOverride(s.plant, "solver.tissue", "exact").ok());
  EXPECT_DOUBLE_EQ(s.plant.dN, 0.01);
  EXPECT_DOUBLE_EQ(s.plant.needleE, 1.5e11);
  EXPECT_DOUBLE_EQ(s.plant.tissueNu, 0.4);
  EXPECT_EQ(s.plant.solver, ne::TissueSolverMode::exact);
  EXPECT_EQ(s.plant.needleTangent, ne::BeamTangent::material);
  ASSERT_TRUE(ne::applyOverride(s, "solver.needle_tangent", "full").ok());
  EXPECT_EQ(s.plant.needleTangent, ne::BeamTangent::full);
  EXPECT_EQ(ne::sceneDescription(s.controller).needleTangent, ne::BeamTangent::full);
  ASSERT_TRUE(ne::applyOverride(s, "solver.tissue_tangent", "full").ok());
  EXPECT_EQ(ne::sceneDescription(s.plant).tissueTangent, ne::TissueTangent::full);
  ASSERT_TRUE(ne::applyOverride(s, "trajectory.points", "0.001,0.03,0.005;0.05,0.032,0.005").ok());
  EXPECT_EQ(s.trajectory.size(), 2u);
  EXPECT_DOUBLE_EQ(s.trajectory[1].y(), 0.032);

  needlesteer::engine::Status bad = ne::applyOverride(s, "tissue.Young", "1000");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("tissue.Young"), std::string::npos) << bad.error();
  bad = ne::applyOverride(s, "plant.mu_n", "2");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("mu_n"), std::string::npos) << bad.error();
  bad = ne::applyOverride(s, "solver.needle_tangent", "geometric");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("material or full"), std::string::npos) << bad.error();
  bad = ne::applyOverride(s, "tissue.E", "soft");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("tissue.E"), std::string::npos) << bad.error();
}

// Equal parameters (the paper's first experiment): the plant's tip, driven only by the controller's
// poses, follows the curved path 10 mm off the straight line, i.e. the foam had to be deformed and the
// needle steered around the obstacle. The plant's foam is fixed at its corners only (the paper's).
TEST(ClosedLoop, EqualParametersFollowTheCurvedTrajectoryInThePlant) {
  auto r = ne::runClosedLoop(coarseScenario());
  ASSERT_TRUE(r.ok()) << r.error();
  print("equal parameters", *r);
  EXPECT_TRUE(r->finite);
  // Measured (free foam, step length 0.7, J with the markers' forces): `reached` after 913 commands,
  // mean 0.079 mm, max 0.93 mm (at puncture), 79.5 mm deep, shaft mean 0.053 mm, max 0.12 mm.
  EXPECT_NE(r->status, "plant_failed") << r->message;
  EXPECT_EQ(r->status, "reached") << r->message;
  // The command that reached the target was executed by the plant too: it is the last sample.
  ASSERT_FALSE(r->samples.empty());
  EXPECT_EQ(r->samples.back().status, ne::ControllerStatus::reached);
  EXPECT_GT(r->finalDepth, 0.075);
  EXPECT_LT(r->meanError, 0.2e-3);
  EXPECT_LT(r->maxError, 1.2e-3);
  EXPECT_LT(r->shaftMaxError, 1.5e-3);
  // The tip ended about 10 mm off the straight line: the curve was followed, not the straight line.
  EXPECT_GT(r->samples.back().plantTip.y() - 0.030, 0.008);
  EXPECT_GT(r->shaftNodes, 5);
  EXPECT_GT(r->obstacleClearance, 0.0);
  EXPECT_GT(r->commandsPerSecond, 0.0);
}

// The controller's foam 20 % softer than the plant's: the registration on the plant's markers keeps
// the tip on the path, with a looser bound (the paper: 0.75 to 1.1 mm mean).
TEST(ClosedLoop, ControllerStiffnessOffByTwentyPercentStillFollows) {
  ne::Scenario s = coarseScenario();
  ASSERT_TRUE(ne::applyOverride(s, "controller.tissue.E", "1040").ok());
  auto r = ne::runClosedLoop(s);
  ASSERT_TRUE(r.ok()) << r.error();
  print("controller E -20%", *r);
  EXPECT_TRUE(r->finite);
  // Measured: `reached`, mean 0.38 mm, max 1.05 mm, 78.0 mm deep (the paper: 0.75 to 1.1 mm mean).
  EXPECT_NE(r->status, "plant_failed") << r->message;
  EXPECT_GT(r->finalDepth, 0.072);
  EXPECT_LT(r->meanError, 1.1e-3);
  EXPECT_LT(r->maxError, 2.0e-3);
}

// μ_n = 1 in both: the shaft sticks to the foam, the controller ends stuck (the paper's μ_n > 0.6) and
// nothing diverges.
TEST(ClosedLoop, StickyNeedleEndsStuckWithoutNaN) {
  ne::Scenario s = coarseScenario();
  ASSERT_TRUE(ne::applyOverride(s, "mu_n", "1").ok());
  auto r = ne::runClosedLoop(s);
  ASSERT_TRUE(r.ok()) << r.error();
  print("mu_n = 1", *r);
  EXPECT_EQ(r->status, "stuck");
  EXPECT_FALSE(r->message.empty());
  EXPECT_TRUE(r->finite);
  EXPECT_LT(r->finalDepth, 0.040);
}

// Fig. 6: the simulation thread produces commands while the robot thread interpolates the plant's
// robot towards the latest one. The paper's published figures for this loop: mean ≤ 0.75 mm,
// max ≤ 1.2 mm; the robot never exceeds the 25 mm/s of the scenario, measured on the wall clock.
// On the paper's plant (its foam free but for the corners). The simulation never leads the robot by
// more than loop.max_lead (1) commands: at each command, the robot's last pose (from the plant hook,
// on the robot thread) is within one command's motion of the new command. With a lead of up to three
// commands (before loop.max_lead) the registration lagged the foam that the needle drags, and 2 of 28
// runs here ended stuck.
TEST(ClosedLoop, ThreadedLoopFollowsWithinThePapersFiguresAndTheVelocityLimit) {
  ne::Scenario s = coarseScenario();
  ASSERT_TRUE(ne::applyOverride(s, "loop.mode", "threaded").ok());
  ASSERT_EQ(s.maxLead, 1);
  std::mutex m;
  ne::Pose robot = ne::sceneDescription(s.plant).needleBase;  // until the robot thread's first tick
  double lead = 0, leadRotation = 0;
  int commands = 0;
  ne::ClosedLoopHooks hooks;
  hooks.plant = [&](const ne::ClosedLoopSample&, const ne::Scene& plant, const ne::Trajectory&) {
    std::lock_guard<std::mutex> lock(m);
    robot = plant.robotPose();
  };
  hooks.command = [&](int, const ne::CommandReport&, const ne::Pose& commanded) {
    std::lock_guard<std::mutex> lock(m);
    lead = std::max(lead, (commanded.position - robot.position).norm());
    leadRotation = std::max(leadRotation, commanded.orientation.angularDistance(robot.orientation));
    ++commands;
  };
  auto r = ne::runClosedLoop(s, ne::JacobianSpace::constraint, hooks);
  ASSERT_TRUE(r.ok()) << r.error();
  print("threaded", *r);
  const ne::InverseControllerSettings set;
  std::printf("largest lead of a command over the robot: %.4f mm, %.2e rad (one command: %.4f mm)\n", lead * 1e3,
              leadRotation, s.maxSpeed * set.period * 1e3);
  EXPECT_GT(commands, 100);
  EXPECT_LE(lead, s.maxSpeed * set.period + 1.01e-6);
  EXPECT_LE(leadRotation, set.maxRotation + 1.01e-6);
  EXPECT_EQ(r->loop, ne::LoopMode::threaded);
  EXPECT_TRUE(r->finite);
  EXPECT_EQ(r->status, "reached") << r->message;
  EXPECT_GT(r->finalDepth, 0.075);
  EXPECT_LE(r->meanError, 0.75e-3);
  EXPECT_LE(r->maxError, 1.2e-3);
  // The robot ticked more often than commands came (it interpolates), each tick within the limit.
  EXPECT_GT(static_cast<int>(r->samples.size()), r->commands);
  double travelled = 0;
  for (const auto& x : r->samples) {
    ASSERT_GT(x.robotPeriod, 0.0);
    EXPECT_LE(x.robotMove, s.maxSpeed * x.robotPeriod * (1 + 1e-12) + 1e-15) << "at t = " << x.time << " s";
    travelled += x.robotMove;
  }
  EXPECT_LE(r->maxRobotSpeed, s.maxSpeed * (1 + 1e-12));
  EXPECT_GT(travelled, 0.075);  // the robot really carried the needle in
}

// The synchronous mode is deterministic: two runs give bit-identical samples.
TEST(ClosedLoop, SynchronousLoopIsDeterministic) {
  ne::Scenario s = coarseScenario();
  s.maxCommands = 150;
  ASSERT_TRUE(ne::applyOverride(s, "markers.noise", "5e-5").ok());  // the seeded noise too
  auto a = ne::runClosedLoop(s);
  auto b = ne::runClosedLoop(s);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->loop, ne::LoopMode::synchronous);
  ASSERT_EQ(a->samples.size(), b->samples.size());
  ASSERT_GT(a->samples.size(), 100u);
  for (size_t i = 0; i < a->samples.size(); ++i) {
    ASSERT_EQ(a->samples[i].plantTip, b->samples[i].plantTip) << "sample " << i;
    ASSERT_EQ(a->samples[i].tipError, b->samples[i].tipError) << "sample " << i;
    ASSERT_EQ(a->samples[i].command6, b->samples[i].command6) << "sample " << i;
  }
  EXPECT_EQ(a->meanError, b->meanError);
  EXPECT_EQ(a->shaftMaxError, b->shaftMaxError);
}

TEST(Scenario, LoopModeKeys) {
  ne::Scenario s = ne::paperScenario();
  EXPECT_EQ(s.loop, ne::LoopMode::synchronous);
  ASSERT_TRUE(ne::applyOverride(s, "loop.mode", "threaded").ok());
  EXPECT_EQ(s.loop, ne::LoopMode::threaded);
  ASSERT_TRUE(ne::applyOverride(s, "loop.robot_ticks", "4").ok());
  EXPECT_EQ(s.robotTicks, 4);
  auto bad = ne::applyOverride(s, "loop.mode", "async");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("'loop.mode'"), std::string::npos) << bad.error();
  EXPECT_FALSE(ne::applyOverride(s, "loop.robot_ticks", "0").ok());
  EXPECT_EQ(s.maxLead, 1);
  ASSERT_TRUE(ne::applyOverride(s, "loop.max_lead", "3").ok());
  EXPECT_EQ(s.maxLead, 3);
  EXPECT_FALSE(ne::applyOverride(s, "loop.max_lead", "0").ok());
  EXPECT_FALSE(ne::applyOverride(s, "loop.max_lead", "11").ok());
}

// d_n = 20 mm (the paper's sweep, 5 to 40 mm: average error 0.79 to 3.4 mm). Regression: a coupling
// point created at the tip 0.8 mm before the end of the path tied the tip laterally to the foam that
// carries the target; the controller dragged the foam sideways chasing it (plant shaft error 14 mm,
// the deformed path stretched to 92.8 mm). Fixed by InsertionParameters::activationLength.
TEST(ClosedLoop, SlidingPointsEveryTwentyMillimetresReachTheEnd) {
  ne::Scenario s = coarseScenario();
  ASSERT_TRUE(ne::applyOverride(s, "d_n", "0.02").ok());
  auto r = ne::runClosedLoop(s);
  ASSERT_TRUE(r.ok()) << r.error();
  print("d_n = 20 mm", *r);
  EXPECT_TRUE(r->finite);
  EXPECT_EQ(r->status, "reached") << r->message;
  EXPECT_GT(r->finalDepth, 0.075);
  EXPECT_LT(r->finalDepth, 0.088);  // the 80 mm path stretched by 10 % at most, not a foam dragged with the tip
  EXPECT_LE(r->meanError, 1.1e-3);
  EXPECT_LE(r->shaftMeanError, 3.4e-3);  // the paper's worst average, at d_n = 40 mm
  EXPECT_LT(r->shaftMaxError, 7e-3);
}

// Marker noise σ = 0.05 mm on each coordinate (fixed seed): the registration on noisy markers keeps
// the tip on the path within the paper's figures. Regression: this run ended `stuck` at 13.5 mm while
// each new coupling point tied the tip to the foam (InsertionParameters::activationLength); the
// noise made the then uncontrollable lateral error jump from one command to the next.
TEST(ClosedLoop, NoisyMarkersStillFollowWithinThePapersFigures) {
  ne::Scenario s = coarseScenario();
  ASSERT_TRUE(ne::applyOverride(s, "plant.markers.noise", "5e-5").ok());
  ASSERT_TRUE(ne::applyOverride(s, "plant.markers.seed", "1").ok());
  auto r = ne::runClosedLoop(s);
  ASSERT_TRUE(r.ok()) << r.error();
  print("markers.noise = 0.05 mm", *r);
  EXPECT_TRUE(r->finite);
  EXPECT_EQ(r->status, "reached") << r->message;
  EXPECT_GT(r->finalDepth, 0.075);
  EXPECT_LE(r->meanError, 0.75e-3);
  EXPECT_LE(r->maxError, 1.2e-3);
}

// The observer sees every sample the report keeps, in order, and stops the run when it returns false
// (the GUI's progress bar and Cancel); the report then has the plant's final trajectory and shaft.
TEST(ClosedLoop, ObserverSeesEverySampleAndCancels) {
  std::vector<ne::ClosedLoopSample> seen;
  auto r = ne::runClosedLoop(coarseScenario(), ne::JacobianSpace::constraint, [&](const ne::ClosedLoopSample& s) {
    seen.push_back(s);
    return seen.size() < 12;
  });
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r->status, "cancelled");
  EXPECT_EQ(r->message, "cancelled by the caller");
  ASSERT_EQ(seen.size(), 12u);
  ASSERT_EQ(r->samples.size(), seen.size());
  for (std::size_t i = 0; i < seen.size(); ++i) {
    EXPECT_EQ(seen[i].command, r->samples[i].command);
    EXPECT_EQ(seen[i].plantTip, r->samples[i].plantTip);
  }
  EXPECT_EQ(static_cast<int>(r->plantTrajectory.size()), static_cast<int>(coarseScenario().trajectory.size()));
  ASSERT_FALSE(r->plantShaft.empty());
  // The needle's last node is the tip the last sample measured.
  EXPECT_EQ(r->plantShaft.back(), r->samples.back().plantTip);
}

// The hooks of a live session: the command hook sees each command's E, J and dX (the dX the plant's
// sample reports), the plant hook sees the plant itself, a pause holds everything (no command, no plant
// step) and changes nothing in the outcome of the deterministic loop, and the cancel flag stops it.
TEST(ClosedLoop, HooksPauseChangesNothingAndCancelStops) {
  ne::Scenario scenario = coarseScenario();
  scenario.maxCommands = 30;
  auto plain = ne::runClosedLoop(scenario);
  ASSERT_TRUE(plain.ok()) << plain.error();
  ASSERT_EQ(plain->samples.size(), 30u);

  std::atomic<bool> pause{false}, cancel{false};
  std::atomic<int> commands{0};
  std::vector<ne::Vec6> dX;
  std::vector<double> errorNorms;
  int plantCalls = 0;
  bool tipsAgree = true;
  ne::ClosedLoopHooks hooks;
  hooks.pause = &pause;
  hooks.cancel = &cancel;
  hooks.command = [&](int k, const ne::CommandReport& r, const ne::Pose&) {
    EXPECT_EQ(k, commands.load());
    dX.push_back(r.command);
    errorNorms.push_back(r.error.norm());
    if (++commands == 20) cancel = true;  // the operator's stop, seen at the next plant step
  };
  hooks.plant = [&](const ne::ClosedLoopSample& s, const ne::Scene& plant, const ne::Trajectory&) {
    ++plantCalls;
    tipsAgree = tipsAgree && plant.needle().tipPosition() == s.plantTip;
  };
  hooks.sample = [&](const ne::ClosedLoopSample& s) {
    if (s.command == 9) pause = true;
    return true;
  };
  int commandsWhilePaused = -1;
  std::thread operatorThread([&] {
    while (!pause) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const int before = commands;
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    commandsWhilePaused = commands - before;
    pause = false;
  });
  auto r = ne::runClosedLoop(scenario, ne::JacobianSpace::constraint, hooks);
  operatorThread.join();
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(commandsWhilePaused, 0);
  EXPECT_EQ(r->status, "cancelled");
  ASSERT_EQ(r->samples.size(), 20u);
  EXPECT_EQ(plantCalls, 20);
  EXPECT_TRUE(tipsAgree);
  ASSERT_EQ(dX.size(), 20u);
  for (std::size_t i = 0; i < 20; ++i) {
    EXPECT_EQ(dX[i], r->samples[i].command6);
    EXPECT_EQ(r->samples[i].plantTip, plain->samples[i].plantTip) << "command " << i;
    EXPECT_TRUE(std::isfinite(errorNorms[i]));
  }
}
