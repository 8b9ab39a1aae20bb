// The helpers of both loop modes: the robot's velocity limit, the timed controller command and the
// run's outcome in the report.
#include "closed_loop_detail.hpp"

namespace needlesteer::engine::detail {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The pose `to`, limited to one command's motion from `from` (the robot's velocity limit).
Pose limitedPose(const Pose& from, const Pose& to, double maxMove, double maxRotation) {
  if (!to.position.allFinite() || !to.orientation.coeffs().allFinite()) return from;  // hold on NaN/inf
  Pose p = to;
  const Vec3 d = to.position - from.position;
  if (d.norm() > maxMove) p.position = from.position + d * (maxMove / d.norm());
  const double angle = from.orientation.angularDistance(to.orientation);
  if (angle > maxRotation) p.orientation = from.orientation.slerp(maxRotation / angle, to.orientation);
  return p;
}

// The controller's next command (Algorithm 1), its wall clock added to `controllerSeconds`.
Result<CommandReport> timedCommand(Loop& L, int k, double& controllerSeconds) {
  const auto t0 = Clock::now();
  auto r = L.ctl->command();
  controllerSeconds += std::chrono::duration<double>(Clock::now() - t0).count();
  if (!r) return makeError("controller, command " + std::to_string(k) + ": " + r.error());
  if (L.hooks.command) L.hooks.command(k, *r, L.ctlScene->robotPose());
  return r;
}

// The run's outcome, the same for both loop modes: the controller's last status, unless the plant (or
// the robot thread) failed or the observer cancelled.
void conclude(Loop& L, ControllerStatus status, const std::string& failure, int commands, double controllerSeconds,
              const PhaseSamples& phases, Clock::time_point wall0) {
  ClosedLoopReport& rep = L.rep;
  rep.wallSeconds = std::chrono::duration<double>(Clock::now() - wall0).count();
  rep.commands = commands;
  rep.status = failure.empty() ? toString(status) : "plant_failed";
  if (!failure.empty()) rep.message = failure;
  if (status == ControllerStatus::progressing && rep.message.empty()) rep.message = "max_commands reached";
  if (L.cancelled) {
    rep.status = "cancelled";
    rep.message = "cancelled by the caller";
  }
  rep.commandsPerSecond = controllerSeconds > 0 ? commands / controllerSeconds : 0.0;
  phases.write(rep);
}

}  // namespace needlesteer::engine::detail
