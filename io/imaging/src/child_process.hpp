#pragma once
// Running a parser that may abort on malformed input (GDCM, built by Debian with assertions on) in a forked
// child process: an abort or a crash ends the child, and the parent reports it as an error.
// The child sends length-prefixed fields over a pipe; both ends are this same program, so fields are in
// native byte order.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace needlesteer::io::detail {

// The child's end: buffered; flush() after each record so the parent sees progress.
class ChildChannel {
 public:
  explicit ChildChannel(int fd) : fd_(fd) {}
  void u32(std::uint32_t v) { raw(&v, sizeof v); }
  void i64(std::int64_t v) { raw(&v, sizeof v); }
  void f64(double v) { raw(&v, sizeof v); }
  void str(const std::string& s);
  void bytes(const void* data, std::size_t n) { raw(data, n); }
  void flush();

 private:
  void raw(const void* data, std::size_t n);
  int fd_;
  std::vector<char> buffer_;
};

// The parent's end. Every read returns false once the child has ended (or died) before sending it all.
class ParentChannel {
 public:
  explicit ParentChannel(int fd) : fd_(fd) {}
  // Asked about every 100 ms while waiting for the child: false gives up (the read returns false), so a
  // cancellation is honoured even while the child is busy with one large file.
  void setStillWanted(std::function<bool()> stillWanted) { stillWanted_ = std::move(stillWanted); }
  bool gaveUp() const { return gaveUp_; }
  bool u32(std::uint32_t& v) { return raw(&v, sizeof v); }
  bool i64(std::int64_t& v) { return raw(&v, sizeof v); }
  bool f64(double& v) { return raw(&v, sizeof v); }
  bool str(std::string& s);
  bool bytes(void* data, std::size_t n) { return raw(data, n); }

 private:
  bool raw(void* data, std::size_t n);
  bool fill();
  int fd_;
  std::function<bool()> stillWanted_;
  bool gaveUp_ = false;
  std::vector<char> buffer_ = std::vector<char>(1 << 16);
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
};

struct ChildExit {
  bool started = false;  // false: fork or pipe failed (see `error`)
  bool exitedNormally = false;
  int exitCode = 0;  // when it exited normally
  int signal = 0;    // the signal that ended it otherwise (SIGABRT: a failed assertion)
  bool stoppedByParent = false;
  std::string diagnostics;  // the end of what it wrote on stderr (an assertion message...)
  std::string error;
};

// Runs `child` in a forked process and `parent` here on what it sends. `parent` returns false to stop the
// child early (it is killed). The child never returns into the caller's code: it ends with _exit.
ChildExit runInChildProcess(const std::function<void(ChildChannel&)>& child,
                            const std::function<bool(ParentChannel&)>& parent);

// "aborted (SIGABRT): <diagnostics>" or "exited with status 3": for error messages.
std::string describeChildFailure(const ChildExit& exit);

}  // namespace needlesteer::io::detail
