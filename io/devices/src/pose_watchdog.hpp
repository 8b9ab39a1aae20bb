#pragma once
// The robot link's watchdog (IgtlRobotLink::checkTimers): while the robot may move, no pose for
// `timeout` is a fault. What it adds to a plain timeout: a stall of this workstation is not taken for a
// silent robot. The link's worker checks at least every poll period; a gap of more than the poll period
// plus kStallThreshold between two checks means the machine did not run it (measured on a loaded
// 2-core VM: CPU-bound threads kept a CPU ~100 ms while the woken link worker waited, perf sched). After
// such a stall the robot has kResumeGrace to be heard: a robot that streamed meanwhile is (its poses
// wait in the socket, or its sender stalled with the worker); a silent one faults kResumeGrace late at
// most, once per stall, and the fault says the workstation stalled.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

namespace needlesteer::io {

class PoseWatchdog {
 public:
  static constexpr double kStallThreshold = 0.020;  // s
  static constexpr double kResumeGrace = 0.020;     // s

  PoseWatchdog(double timeout, double pollPeriod) : timeout_(timeout), pollPeriod_(pollPeriod) {}

  // One check at steady time `now`, the last pose `age` s old. Returns the fault's text, or nothing.
  std::optional<std::string> check(double now, double age, bool robotMayMove) {
    if (lastCheck_ > 0 && now - lastCheck_ > pollPeriod_ + kStallThreshold) {
      resumedAt_ = now;
      stalledFor_ = now - lastCheck_;
    }
    lastCheck_ = now;
    if (!robotMayMove || age <= timeout_ || now - resumedAt_ < kResumeGrace) return std::nullopt;
    std::string why = "watchdog: no robot pose for " + std::to_string(std::lround(age * 1e3)) + " ms";
    if (resumedAt_ > now - age)  // the stall was within the silence
      why += " (this workstation itself stalled " + std::to_string(std::lround(stalledFor_ * 1e3)) + " ms)";
    return why;
  }

  // How long the worker may wait on its socket before the next check: until the deadline (or the end of
  // a grace), at most the poll period.
  double wait(double now, double age) const {
    double left = timeout_ - age + 1e-4;
    if (now - resumedAt_ < kResumeGrace) left = std::max(left, resumedAt_ + kResumeGrace - now);
    return left < 0 ? 0.0 : (left > pollPeriod_ ? pollPeriod_ : left);
  }

 private:
  double timeout_, pollPeriod_;
  double lastCheck_ = 0;
  double resumedAt_ = -1e300;
  double stalledFor_ = 0;
};

}  // namespace needlesteer::io
