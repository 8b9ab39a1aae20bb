#pragma once
// What a thread of NeedleSteer does, told to the OS (and to top, perf and gdb, which show its name).
// The threads on the robot's pose path (the robot link's worker, the tracker receiver, the simulated
// robot's server) and the simulations that must keep the command period (the guidance session's
// controller and plant, the simulated robot's plant) keep the default priority; work that may lag (the
// recording writer: its queue absorbs it) runs at nice +10, which needs no privilege. Linux gives each
// thread its own nice value, and a thread inherits its creator's.
//
// Measured with perf sched beside two CPU burners and four guidance tests (docs/robot-protocol.md,
// "Under load"). The compute threads were also tried at nice +10: a controller then gets about a tenth
// of a CPU against two burners, and a real-foam session's robot missed its 1 s follow timeout.
// SCHED_FIFO for the io threads was tried too and left out: the guidance tests failed as often under
// load, and one session did not end within 30 s.
#include <string>

namespace needlesteer::engine {

enum class ThreadRole {
  io,          // on the pose or command path: default priority
  compute,     // a simulation paced in real time: default priority
  background,  // may lag behind (a writer with a queue): nice +10 (kBackgroundNice)
};

inline constexpr int kBackgroundNice = 10;

// Names the calling thread (the first 15 characters; "ns-" by convention) and sets its priority for
// the role. Returns false when the OS refused either (the thread runs on, unchanged); never throws.
bool setThreadRole(ThreadRole role, const char* name);

// The calling thread's nice value (tests, diagnostics).
int threadNice();

// Keeps the process's pages in memory from now on (mlockall with MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT:
// each page is locked when first touched, nothing is pre-faulted). This machine's kernel pages out
// cold pages by itself (DAMON "pageout" on physical addresses): beside two CPU burners a guidance
// session's thread slept 2692 ms until kdamond woke it, and the robot link's worker, waiting on that
// thread, with it, far past the 100 ms watchdog. Done once per process; later calls return the first
// result. Empty on success, otherwise why not (for an unprivileged user RLIMIT_MEMLOCK is usually too
// small: LimitMEMLOCK=infinity in a systemd unit, or `ulimit -l unlimited`).
std::string lockProcessMemory();

}  // namespace needlesteer::engine
