// engine/thread_role.hpp: what the kernel reports for a thread after setThreadRole (its name in
// /proc, its nice value) and for the process after lockProcessMemory (VmLck in /proc/self/status).
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "needlesteer/engine/thread_role.hpp"

namespace needlesteer::engine {
namespace {

std::string threadComm() {
  std::ifstream f("/proc/thread-self/comm");
  std::string s;
  std::getline(f, s);
  return s;
}

long lockedKb() {
  std::ifstream f("/proc/self/status");
  for (std::string line; std::getline(f, line);)
    if (line.rfind("VmLck:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

TEST(ThreadRole, ABackgroundThreadIsNamedAndRunsAtNiceTenAndAnIoThreadKeepsItsPriority) {
  std::string backgroundName, ioName;
  int backgroundNice = -100, ioNice = -100, before = threadNice();
  bool okBackground = false, okIo = false;
  std::thread([&] {
    okBackground = setThreadRole(ThreadRole::background, "ns-test-writer-long-name");
    backgroundName = threadComm();
    backgroundNice = threadNice();
  }).join();
  std::thread([&] {
    okIo = setThreadRole(ThreadRole::io, "ns-test-io");
    ioName = threadComm();
    ioNice = threadNice();
  }).join();
  EXPECT_TRUE(okBackground);
  EXPECT_TRUE(okIo);
  EXPECT_EQ(backgroundName, "ns-test-writer-");  // the kernel keeps 15 characters
  EXPECT_EQ(backgroundNice, 10);
  EXPECT_EQ(ioName, "ns-test-io");
  EXPECT_EQ(ioNice, before);
  EXPECT_EQ(threadNice(), before);  // the caller's own priority is untouched
}

TEST(ThreadRole, LockedMemoryIsWhatTheKernelReports) {
  const std::string why = lockProcessMemory();
  EXPECT_EQ(lockProcessMemory(), why);  // once per process
  std::vector<char> touched(8u << 20, 1);  // 8 MiB touched after the call
  const long kb = lockedKb();
  if (why.empty()) {
    EXPECT_GE(kb, 8 * 1024) << "mlockall succeeded, yet the kernel reports " << kb << " kB locked";
  } else {
    EXPECT_NE(why.find("mlockall"), std::string::npos) << why;
    EXPECT_LT(kb, 8 * 1024);
  }
  EXPECT_EQ(touched[touched.size() - 1], 1);
}

}  // namespace
}  // namespace needlesteer::engine
