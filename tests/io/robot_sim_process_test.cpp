// The robot link against `needlesteer-cli robot-sim` run as its own process, killed with SIGKILL
// while inserting: the operating system closes its sockets, as when a real robot controller crashes.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <regex>

#include "igtl_test_support.hpp"
#include "needlesteer/io/devices/robot_igtl_link.hpp"

extern char** environ;

namespace needlesteer::io {
namespace {

using namespace std::chrono_literals;

// A child process with its stdout on a pipe; killed and reaped when it goes out of scope.
class Child {
 public:
  explicit Child(std::vector<std::string> argv) {
    int fds[2];
    if (::pipe(fds) != 0) return;
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
    posix_spawn_file_actions_addclose(&actions, fds[0]);
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    if (posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[1]);
    out_ = fds[0];
  }
  ~Child() {
    kill();
    if (out_ >= 0) ::close(out_);
  }
  bool running() const { return pid_ > 0; }
  // The first line it prints, waiting at most the timeout.
  std::string firstLine(std::chrono::milliseconds timeout) {
    std::string line;
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      pollfd p{out_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      char c;
      if (::read(out_, &c, 1) != 1) break;
      if (c == '\n') return line;
      line += c;
    }
    return line;
  }
  void kill() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
  int out_ = -1;
};

// The fault must come from the watchdog/link detection (≤ timeout + one poll period, as measured and
// printed here: about 100.2 ms for a silent robot); the slack only absorbs the scheduling delay of a loaded
// CI machine, it is far below the 1 s within which any fault at all is awaited.
constexpr double kSchedulingSlack = 0.05;

TEST(RobotSimProcess, KillingTheRobotProcessWhileInsertingIsAFaultWithinTheWatchdogTime) {
  const std::filesystem::path cli = std::filesystem::path(NEEDLESTEER_BINARY_DIR) / "bin" / "needlesteer-cli";
  if (!std::filesystem::exists(cli)) GTEST_SKIP() << cli << " is not built";
  Child robot({cli.string(), "robot-sim", "--port", "0", "--duration", "20"});
  ASSERT_TRUE(robot.running());
  const std::string line = robot.firstLine(5000ms);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(line, m, std::regex("listening on 127\\.0\\.0\\.1:([0-9]+)"))) << line;
  RobotLinkConfig c;
  c.port = static_cast<std::uint16_t>(std::stoi(m[1]));
  auto link = std::move(IgtlRobotLink::create(c)).value();
  std::vector<RobotEvent> events;
  auto reach = [&](RobotState s) {
    return test::waitFor([&] {
      const bool there = link->state() == s;  // first: the link publishes a state with its event
      for (auto& e : link->pollEvents()) events.push_back(std::move(e));
      return there;
    }, 3000ms);
  };
  ASSERT_TRUE(link->request(RobotAction::connect));
  ASSERT_TRUE(reach(RobotState::connected));
  ASSERT_TRUE(link->request(RobotAction::initialize));
  ASSERT_TRUE(reach(RobotState::ready));
  ASSERT_TRUE(link->request(RobotAction::start));
  ASSERT_TRUE(reach(RobotState::inserting));
  engine::Pose target;
  target.position = {0.001, 0, 0};
  ASSERT_TRUE(link->sendTarget(target));
  std::this_thread::sleep_for(50ms);
  const double killedAt = steadySeconds();
  robot.kill();
  ASSERT_TRUE(reach(RobotState::fault));
  const RobotEvent* f = nullptr;
  for (const auto& e : events) {
    if (e.kind == RobotEventKind::stateChanged && e.state == RobotState::fault) f = &e;
  }
  ASSERT_NE(f, nullptr);
  EXPECT_LE(f->detectionLatency, c.watchdogTimeout + c.pollPeriod + kSchedulingSlack);
  EXPECT_LE(f->time - killedAt, c.watchdogTimeout + c.pollPeriod + kSchedulingSlack);
  std::printf("robot process killed: fault %.2f ms after the last pose, %.2f ms after the kill (%s)\n",
              f->detectionLatency * 1e3, (f->time - killedAt) * 1e3, f->text.c_str());
}

}  // namespace
}  // namespace needlesteer::io
