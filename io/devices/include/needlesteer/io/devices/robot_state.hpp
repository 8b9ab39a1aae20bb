#pragma once
// The robot link's state machine (issue 7, docs/robot-protocol.md):
//   disconnected → connected → ready → inserting ⇄ paused → stopped, and fault from any connected state.
// One table says which transitions exist, another which user actions each state allows: the robot
// panel enables its buttons from allowedActions(), the link refuses everything else.
#include <array>
#include <optional>
#include <string_view>
#include <vector>

namespace needlesteer::io {

enum class RobotState { disconnected, connected, ready, inserting, paused, stopped, fault };
inline constexpr int kRobotStateCount = 7;

enum class RobotAction {
  connect,        // disconnected → connected (when the TCP connection opens)
  disconnect,     // connected, ready, stopped, fault → disconnected
  initialize,     // connected, stopped → ready (CMD START_UP acknowledged)
  start,          // ready → inserting (CMD START_INSERTION acknowledged); targets are sent only here
  pause,          // inserting → paused at once (CMD PAUSE)
  resume,         // paused → inserting (CMD RESUME acknowledged)
  stop,           // ready, inserting, paused → stopped at once (CMD STOP)
  emergencyStop,  // every connected state → stopped at once (CMD EMERGENCY); from fault it stays fault
  reset,          // fault → connected (link alive) or disconnected (link lost)
};
inline constexpr int kRobotActionCount = 9;

std::string_view robotStateName(RobotState state);
std::string_view robotActionName(RobotAction action);
std::optional<RobotState> robotStateFromName(std::string_view name);

// Whether the machine may go from one state to the other (a state to itself is not a transition).
bool robotTransitionAllowed(RobotState from, RobotState to);
// The user actions valid in a state.
std::vector<RobotAction> allowedActions(RobotState state);
bool actionAllowed(RobotState state, RobotAction action);
// Whether the robot may be moving (the watchdog watches these states).
bool robotMayMove(RobotState state);

}  // namespace needlesteer::io
