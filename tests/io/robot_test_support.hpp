#pragma once
// Drives a robot link through its states for tests (events drained, bounded waits).
#include <chrono>

#include "igtl_test_support.hpp"
#include "needlesteer/io/devices/robot_link.hpp"

namespace needlesteer::test {

// Waits until the link is in `state` (reading the state before draining: the link publishes a state
// together with its event).
inline bool reachState(io::RobotLink& link, io::RobotState state,
                       std::chrono::milliseconds timeout = std::chrono::milliseconds(3000)) {
  return waitFor([&] {
    const bool there = link.state() == state;
    (void)link.pollEvents();
    return there;
  }, timeout);
}

// connect → initialize → start: true once the link is inserting.
inline bool bringToInserting(io::RobotLink& link) {
  using io::RobotAction;
  using io::RobotState;
  return link.request(RobotAction::connect) && reachState(link, RobotState::connected) &&
         link.request(RobotAction::initialize) && reachState(link, RobotState::ready) &&
         link.request(RobotAction::start) && reachState(link, RobotState::inserting);
}

}  // namespace needlesteer::test
