#include "needlesteer/io/devices/robot_state.hpp"

#include <algorithm>

namespace needlesteer::io {

namespace {

using S = RobotState;
using A = RobotAction;

constexpr std::array<std::string_view, kRobotStateCount> kStateNames{"disconnected", "connected", "ready", "inserting",
                                                                     "paused",       "stopped",   "fault"};
constexpr std::array<std::string_view, kRobotActionCount> kActionNames{
    "connect", "disconnect", "initialize", "start", "pause", "resume", "stop", "emergency_stop", "reset"};

// kTransitions[from][to]
constexpr bool T = true, F = false;
constexpr bool kTransitions[kRobotStateCount][kRobotStateCount] = {
    //            disc conn ready ins  paus stop fault
    /* disc  */ {F, T, F, F, F, F, F},
    /* conn  */ {T, F, T, F, F, T, T},
    /* ready */ {T, F, F, T, F, T, T},
    /* ins   */ {F, F, F, F, T, T, T},  // no disconnect while inserting: stop first; link loss is a fault
    /* paus  */ {F, F, F, T, F, T, T},
    /* stop  */ {T, F, T, F, F, F, T},
    /* fault */ {T, T, F, F, F, F, F},
};

const std::vector<RobotAction>& actionsOf(RobotState s) {
  static const std::array<std::vector<RobotAction>, kRobotStateCount> table{{
      /* disconnected */ {A::connect},
      /* connected    */ {A::initialize, A::disconnect, A::emergencyStop},
      /* ready        */ {A::start, A::stop, A::disconnect, A::emergencyStop},
      /* inserting    */ {A::pause, A::stop, A::emergencyStop},
      /* paused       */ {A::resume, A::stop, A::emergencyStop},
      /* stopped      */ {A::initialize, A::disconnect, A::emergencyStop},
      /* fault        */ {A::reset, A::disconnect, A::emergencyStop},
  }};
  return table[static_cast<int>(s)];
}

}  // namespace

std::string_view robotStateName(RobotState state) { return kStateNames[static_cast<int>(state)]; }
std::string_view robotActionName(RobotAction action) { return kActionNames[static_cast<int>(action)]; }

std::optional<RobotState> robotStateFromName(std::string_view name) {
  for (int i = 0; i < kRobotStateCount; ++i) {
    if (kStateNames[i] == name) return static_cast<RobotState>(i);
  }
  return std::nullopt;
}

bool robotTransitionAllowed(RobotState from, RobotState to) {
  return kTransitions[static_cast<int>(from)][static_cast<int>(to)];
}

std::vector<RobotAction> allowedActions(RobotState state) { return actionsOf(state); }

bool actionAllowed(RobotState state, RobotAction action) {
  const auto& a = actionsOf(state);
  return std::find(a.begin(), a.end(), action) != a.end();
}

bool robotMayMove(RobotState state) {
  return state == S::ready || state == S::inserting || state == S::paused;
}

}  // namespace needlesteer::io
