// The synchronous closed loop: the controller's command, then the plant's step, in turn (deterministic).
#include <string>

#include "closed_loop_detail.hpp"

namespace needlesteer::engine::detail {

// Steps 1–3 of the header in turn: deterministic.
Status runSynchronous(Loop& L) {
  const Scenario& scenario = L.scenario;
  ClosedLoopReport& rep = L.rep;
  L.ctlScene->setObservations(L.observe(scenario.plant.markerLatency));
  if (Status st = L.prime(); !st) return st;
  PhaseSamples phases;
  double controllerSeconds = 0;
  Pose plantPose = L.plant->robotPose();
  ControllerStatus status = ControllerStatus::progressing;
  int plantFailuresInARow = 0;
  std::string plantFailed;
  const auto wall0 = Clock::now();
  for (int k = 0; k < scenario.maxCommands; ++k) {
    if (!L.waitWhilePaused()) break;
    auto r = timedCommand(L, k, controllerSeconds);
    if (!r) return makeError(r.error());
    status = r->status;
    // A stuck or failed controller's last command is not executed; the one that reached the target is.
    if (stopped(status)) {
      rep.message = r->message;
      break;
    }
    phases.add(r->times);
    // The plant's robot follows X, within the same velocity limit.
    // A plant step that fails is rolled back (the plant's robot stays) and retried towards the next
    // pose; many failures in a row end the run.
    const Pose tried = limitedPose(plantPose, L.ctlScene->robotPose(), L.set.maxSpeed * L.set.period, L.set.maxRotation);
    L.plant->setRobotPose(tried);
    auto ps = L.plant->step();
    if (!ps) {  // rolled back, the plant's robot pose included
      ++rep.plantFailures;
      if (++plantFailuresInARow > kMaxPlantFailures) {
        plantFailed = "plant, command " + std::to_string(k) + ": " + ps.error();
        break;
      }
      continue;
    }
    plantFailuresInARow = 0;
    ClosedLoopSample s;
    s.command = k;
    s.command6 = r->command;
    s.status = r->status;
    s.controllerForce = L.ctlScene->lambda().norm();
    s.time = (k + 1) * L.set.period;
    s.robotMove = (tried.position - plantPose.position).norm();
    s.robotRotation = plantPose.orientation.angularDistance(tried.orientation);
    s.robotPeriod = L.set.period;
    s.commandMs = r->times.total;
    plantPose = tried;
    L.ctlScene->setObservations(L.observe(scenario.plant.markerLatency));
    L.record(s, *ps);
    if (L.cancelled) break;
    if (status == ControllerStatus::reached) {
      rep.message = r->message;
      break;
    }
  }
  conclude(L, status, plantFailed, static_cast<int>(rep.samples.size()), controllerSeconds, phases, wall0);
  return {};
}

}  // namespace needlesteer::engine::detail
