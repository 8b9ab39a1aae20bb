// ThreadRole on Linux: prctl names the thread, setpriority on its thread id sets its own nice value.
#include "needlesteer/engine/thread_role.hpp"

#include <cerrno>
#include <cstring>
#include <string>

#if defined(__linux__)
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace needlesteer::engine {

#if defined(__linux__)
namespace {
id_t threadId() { return static_cast<id_t>(::syscall(SYS_gettid)); }
}  // namespace

bool setThreadRole(ThreadRole role, const char* name) {
  bool ok = true;
  if (name && *name) {
    char shortName[16] = {};
    std::strncpy(shortName, name, sizeof shortName - 1);
    ok = ::prctl(PR_SET_NAME, shortName, 0, 0, 0) == 0;
  }
  if (role == ThreadRole::background) {
    // Only ever lowered: an unprivileged thread cannot raise itself back, so never below its current.
    const int target = kBackgroundNice;
    if (threadNice() < target) ok = ::setpriority(PRIO_PROCESS, threadId(), target) == 0 && ok;
  }
  return ok;
}

int threadNice() {
  errno = 0;
  const int n = ::getpriority(PRIO_PROCESS, threadId());
  return errno == 0 ? n : 0;
}
std::string lockProcessMemory() {
  static const std::string result = [] {
    if (::mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT) == 0) return std::string();
    const int e = errno;
    return std::string("the process's memory is not locked (mlockall: ") + std::strerror(e) +
           "): under memory pressure its pages may be paged out and the pose path stall; raise RLIMIT_MEMLOCK";
  }();
  return result;
}
#else
std::string lockProcessMemory() { return "the process's memory is not locked: not supported on this system"; }
bool setThreadRole(ThreadRole, const char*) { return false; }
int threadNice() { return 0; }
#endif

}  // namespace needlesteer::engine
