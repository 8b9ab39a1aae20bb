// The threaded closed loop (Fig. 6 of the paper): the controller on the caller's thread, the plant's
// robot on its own thread at its own rate, the two sharing commands and observations under a mutex.
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "closed_loop_detail.hpp"

namespace needlesteer::engine::detail {

namespace {

// Fig. 6: the simulation thread (the caller) and the robot thread. Everything the two share is in
// Shared, under its mutex; the plant, its noise generator and the samples belong to the robot thread
// until it is joined, the controller and its scene to the simulation thread.
struct Shared {
  std::mutex mutex;
  std::condition_variable changed;
  Pose command;            // the latest command X
  int commandIndex = -1;
  bool controllerDone = false;  // no more commands: the robot finishes its motion towards the last one
  bool abort = false;           // stop now (an error on the simulation side)
  std::vector<Vec3> observations;  // the latest markers
  int observationTick = -1;
  Pose robot;              // the plant's robot pose (its encoders)
  bool robotDone = false;
  std::string robotFailure;
};

void robotThread(Loop& L, Shared& sh) {
  const double period = L.set.period;
  const int ticks = L.scenario.robotTicks;
  const double dt = period / ticks;
  const int delay = L.scenario.plant.markerLatency * ticks;  // latency is given in commands
  const auto tick = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(dt));
  std::string failure;
  try {
    Pose pose = L.plant->robotPose();
    int failuresInARow = 0, ticksAfterDone = 0;
    const auto start = Clock::now();
    auto next = start, last = start;
    for (int t = 0;; ++t) {
      next += tick;
      if (next < Clock::now()) next = Clock::now();  // late (an overloaded machine): no burst of catch-up ticks
      std::this_thread::sleep_until(next);
      // The motion of this tick is limited by the time that has really passed since the last one
      // (at most one nominal tick): the robot never exceeds its velocity limit, whatever the scheduling.
      const auto now = Clock::now();
      const double elapsed = std::min(dt, std::chrono::duration<double>(now - last).count());
      last = now;
      const double maxMove = L.set.maxSpeed * elapsed, maxRotation = L.set.maxRotation * elapsed / period;
      Pose target;
      int index = 0;
      bool done = false;
      if (L.stopRequested()) break;
      {
        std::lock_guard<std::mutex> lock(sh.mutex);
        if (sh.abort) break;
        target = sh.command;
        index = sh.commandIndex;
        done = sh.controllerDone;
      }
      // Paused: the robot holds its pose (the next tick's motion is limited from here); a run whose
      // commands ended meanwhile ends here, the robot where it is.
      if (L.paused()) {
        if (done) break;
        continue;
      }
      const Pose tried = limitedPose(pose, target, maxMove, maxRotation);
      const double move = (tried.position - pose.position).norm();
      const double rotation = pose.orientation.angularDistance(tried.orientation);
      // At the last command (the simulation leads by a few commands at most: bounded in any case).
      if (done && ((move <= 1e-15 && rotation <= 1e-12) || ++ticksAfterDone > 100 * ticks)) break;
      L.plant->setRobotPose(tried);
      auto ps = L.plant->step();
      if (!ps) {  // rolled back, the plant's robot pose included
        ++L.rep.plantFailures;
        if (++failuresInARow > kMaxPlantFailures) {
          failure = "plant, tick " + std::to_string(t) + ": " + ps.error();
          break;
        }
        continue;
      }
      failuresInARow = 0;
      pose = tried;
      ClosedLoopSample s;
      s.command = std::max(index, 0);
      s.time = std::chrono::duration<double>(now - start).count();
      s.robotMove = move;
      s.robotRotation = rotation;
      s.robotPeriod = elapsed;
      L.record(s, *ps);
      const std::vector<Vec3>& m = L.observe(delay);
      {
        std::lock_guard<std::mutex> lock(sh.mutex);
        sh.observations = m;
        sh.observationTick = t;
        sh.robot = pose;
      }
      sh.changed.notify_all();
    }
  } catch (const std::exception& e) {
    failure = std::string("robot thread: ") + e.what();
  }
  {
    std::lock_guard<std::mutex> lock(sh.mutex);
    sh.robotDone = true;
    sh.robotFailure = failure;
  }
  sh.changed.notify_all();
}

}  // namespace

Status runThreaded(Loop& L) {
  const Scenario& scenario = L.scenario;
  ClosedLoopReport& rep = L.rep;
  Shared sh;
  sh.command = L.ctlScene->robotPose();
  sh.robot = L.plant->robotPose();
  sh.observations = L.observe(scenario.plant.markerLatency * scenario.robotTicks);
  L.ctlScene->setObservations(sh.observations);
  if (Status st = L.prime(); !st) return st;
  const double period = L.set.period;
  // The simulation may lead the robot by scenario.maxLead commands' motion at most, the command about
  // to be computed included: before it, the robot must be within maxLead − 1 commands of the last one
  // (a micrometre and a microradian of slack, for a robot that has just arrived).
  const int waitLead = scenario.maxLead - 1;
  const double maxLead = waitLead * L.set.maxSpeed * period + 1e-6, maxLeadRotation = waitLead * L.set.maxRotation + 1e-6;
  PhaseSamples phases;
  double controllerSeconds = 0;
  ControllerStatus status = ControllerStatus::progressing;
  std::string failure;
  int commands = 0;
  const auto wall0 = Clock::now();
  std::thread robot(robotThread, std::ref(L), std::ref(sh));
  // Joins the robot thread on every way out of this function; without a normal finish, it stops at once.
  struct Joiner {
    std::thread& thread;
    Shared& shared;
    // No more commands: the robot finishes its motion towards the last one (finished) or stops at once.
    void join(bool finished) {
      {
        std::lock_guard<std::mutex> lock(shared.mutex);
        shared.controllerDone = true;
        if (!finished) shared.abort = true;
      }
      shared.changed.notify_all();
      if (thread.joinable()) thread.join();
    }
    ~Joiner() { join(false); }
  } joiner{robot, sh};
  const auto periodTicks = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period));
  auto next = Clock::now();
  int seenTick = -1;
  for (int k = 0; k < scenario.maxCommands && !L.stopRequested(); ++k) {
    if (L.paused()) {
      if (!L.waitWhilePaused()) break;
      next = Clock::now();
    }
    std::this_thread::sleep_until(next);
    next += periodTicks;
    {
      std::unique_lock<std::mutex> lock(sh.mutex);
      const Pose mine = L.ctlScene->robotPose();
      // Wait while the robot lags more than maxLead behind (bounded: a robot thread that has stopped
      // ends the wait).
      sh.changed.wait(lock, [&] {
        return sh.robotDone || ((sh.robot.position - mine.position).norm() <= maxLead &&
                                sh.robot.orientation.angularDistance(mine.orientation) <= maxLeadRotation);
      });
      if (sh.robotDone) {
        failure = sh.robotFailure.empty() ? "the robot thread stopped" : sh.robotFailure;
        break;
      }
      if (sh.observationTick != seenTick) {
        seenTick = sh.observationTick;
        L.ctlScene->setObservations(sh.observations);
      }
    }
    auto r = timedCommand(L, k, controllerSeconds);
    if (!r) return makeError(r.error());
    status = r->status;
    if (stopped(status)) {  // as in the synchronous loop: not executed
      rep.message = r->message;
      break;
    }
    phases.add(r->times);
    ++commands;
    {
      std::lock_guard<std::mutex> lock(sh.mutex);
      sh.command = L.ctlScene->robotPose();
      sh.commandIndex = k;
    }
    if (status == ControllerStatus::reached) {  // the robot thread still moves to it, then stops
      rep.message = r->message;
      break;
    }
  }
  joiner.join(true);
  if (failure.empty() && !sh.robotFailure.empty()) failure = sh.robotFailure;
  conclude(L, status, failure, commands, controllerSeconds, phases, wall0);
  return {};
}

}  // namespace needlesteer::engine::detail
