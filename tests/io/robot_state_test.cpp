// The robot link's state machine against the description (issue 7, "Robot link"):
// disconnected → connected → ready → inserting → paused → stopped / fault, buttons valid per state.
#include <gtest/gtest.h>

#include <algorithm>

#include "needlesteer/io/devices/robot_state.hpp"

namespace needlesteer::io {
namespace {

using S = RobotState;
using A = RobotAction;

// Where each action leads, written from the protocol document (docs/robot-protocol.md), independent
// of the library's tables: the two must agree.
S expectedAfter(S s, A a, bool linkAlive) {
  switch (a) {
    case A::connect: return S::connected;
    case A::disconnect: return S::disconnected;
    case A::initialize: return S::ready;
    case A::start: return S::inserting;
    case A::pause: return S::paused;
    case A::resume: return S::inserting;
    case A::stop: return S::stopped;
    case A::emergencyStop: return s == S::fault ? S::fault : S::stopped;
    case A::reset: return linkAlive ? S::connected : S::disconnected;
  }
  return s;
}

const S kAll[] = {S::disconnected, S::connected, S::ready, S::inserting, S::paused, S::stopped, S::fault};

TEST(RobotState, EveryAllowedActionLeadsAlongAnAllowedTransition) {
  for (S s : kAll) {
    for (A a : allowedActions(s)) {
      for (bool alive : {true, false}) {
        if (a == A::reset && !alive && s != S::fault) continue;
        const S to = expectedAfter(s, a, alive);
        EXPECT_TRUE(to == s || robotTransitionAllowed(s, to))
            << robotStateName(s) << " --" << robotActionName(a) << "--> " << robotStateName(to);
      }
    }
  }
}

TEST(RobotState, TheButtonsOfEachState) {
  EXPECT_EQ(allowedActions(S::disconnected), std::vector<A>{A::connect});
  // While inserting: no disconnect (stop first) and no start; stop and emergency stop always.
  EXPECT_FALSE(actionAllowed(S::inserting, A::disconnect));
  EXPECT_FALSE(actionAllowed(S::inserting, A::start));
  for (S s : {S::connected, S::ready, S::inserting, S::paused, S::stopped, S::fault}) {
    EXPECT_TRUE(actionAllowed(s, A::emergencyStop)) << robotStateName(s);
  }
  EXPECT_FALSE(actionAllowed(S::disconnected, A::emergencyStop));  // nothing to send it to
  EXPECT_TRUE(actionAllowed(S::paused, A::resume));
  EXPECT_FALSE(actionAllowed(S::ready, A::resume));
  EXPECT_TRUE(actionAllowed(S::fault, A::reset));
  EXPECT_FALSE(actionAllowed(S::fault, A::start));
}

TEST(RobotState, FaultIsReachableFromEveryConnectedStateAndLeadsOnlyToRecovery) {
  for (S s : {S::connected, S::ready, S::inserting, S::paused, S::stopped}) {
    EXPECT_TRUE(robotTransitionAllowed(s, S::fault)) << robotStateName(s);
  }
  EXPECT_FALSE(robotTransitionAllowed(S::disconnected, S::fault));
  for (S to : kAll) {
    const bool recovery = to == S::connected || to == S::disconnected;
    EXPECT_EQ(robotTransitionAllowed(S::fault, to), recovery) << robotStateName(to);
  }
  EXPECT_FALSE(robotTransitionAllowed(S::disconnected, S::inserting));
  EXPECT_FALSE(robotTransitionAllowed(S::stopped, S::inserting));  // a stop is final until initialised again
}

TEST(RobotState, NamesRoundTripAndTheWatchedStates) {
  for (S s : kAll) EXPECT_EQ(robotStateFromName(robotStateName(s)), s);
  EXPECT_FALSE(robotStateFromName("flying"));
  EXPECT_EQ(robotStateName(S::inserting), "inserting");
  std::vector<S> moving;
  std::copy_if(std::begin(kAll), std::end(kAll), std::back_inserter(moving), robotMayMove);
  EXPECT_EQ(moving, (std::vector<S>{S::ready, S::inserting, S::paused}));
}

}  // namespace
}  // namespace needlesteer::io
