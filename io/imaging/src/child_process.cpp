#include "child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>

namespace needlesteer::io::detail {

namespace {

constexpr std::size_t kChildBuffer = 1 << 20;
constexpr std::size_t kLargeRead = 1 << 15;  // read straight into the destination above this size

bool writeAll(int fd, const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

std::string tailOf(FILE* file, long maxBytes) {
  if (!file) return {};
  std::fflush(file);
  if (std::fseek(file, 0, SEEK_END) != 0) return {};
  const long size = std::ftell(file);
  if (size <= 0) return {};
  const long from = size > maxBytes ? size - maxBytes : 0;
  std::fseek(file, from, SEEK_SET);
  std::string text(static_cast<std::size_t>(size - from), '\0');
  text.resize(std::fread(text.data(), 1, text.size(), file));
  // Keep the last non-empty line: an assertion prints "prog: file:line: function: Assertion `...' failed."
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) text.pop_back();
  const std::size_t nl = text.find_last_of('\n');
  if (nl != std::string::npos) text = text.substr(nl + 1);
  return text;
}

}  // namespace

void ChildChannel::str(const std::string& s) {
  u32(static_cast<std::uint32_t>(s.size()));
  raw(s.data(), s.size());
}

void ChildChannel::raw(const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  if (buffer_.size() + n > kChildBuffer) {
    flush();
    if (n > kChildBuffer) {
      if (!writeAll(fd_, p, n)) ::_exit(3);  // the parent went away: nothing left to do
      return;
    }
  }
  buffer_.insert(buffer_.end(), p, p + n);
}

void ChildChannel::flush() {
  if (buffer_.empty()) return;
  if (!writeAll(fd_, buffer_.data(), buffer_.size())) ::_exit(3);
  buffer_.clear();
}

bool ParentChannel::fill() {
  if (gaveUp_) return false;
  for (;;) {
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, 100);
    if (ready < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (ready == 0) {
      if (stillWanted_ && !stillWanted_()) {
        gaveUp_ = true;
        return false;
      }
      continue;
    }
    const ssize_t r = ::read(fd_, buffer_.data(), buffer_.size());
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    begin_ = 0;
    end_ = static_cast<std::size_t>(r);
    return true;
  }
}

bool ParentChannel::raw(void* data, std::size_t n) {
  char* out = static_cast<char*>(data);
  while (n > 0) {
    if (begin_ == end_) {
      if (n >= kLargeRead && !gaveUp_) {
        // Large payloads (pixel data) go straight into the destination.
        pollfd p{fd_, POLLIN, 0};
        const int ready = ::poll(&p, 1, 100);
        if (ready < 0 && errno != EINTR) return false;
        if (ready <= 0) {
          if (ready == 0 && stillWanted_ && !stillWanted_()) {
            gaveUp_ = true;
            return false;
          }
          continue;
        }
        const ssize_t r = ::read(fd_, out, n);
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) return false;
        out += r;
        n -= static_cast<std::size_t>(r);
        continue;
      }
      if (!fill()) return false;
    }
    const std::size_t take = std::min(n, end_ - begin_);
    std::memcpy(out, buffer_.data() + begin_, take);
    begin_ += take;
    out += take;
    n -= take;
  }
  return true;
}

bool ParentChannel::str(std::string& s) {
  std::uint32_t n = 0;
  if (!u32(n)) return false;
  if (n > (64u << 20)) return false;  // no header string is this long: a corrupt stream
  s.assign(n, '\0');
  return raw(s.data(), n);
}

ChildExit runInChildProcess(const std::function<void(ChildChannel&)>& child,
                            const std::function<bool(ParentChannel&)>& parent) {
  ChildExit result;
  int fds[2];
  if (::pipe(fds) != 0) {
    result.error = std::string("cannot create a pipe: ") + std::strerror(errno);
    return result;
  }
  FILE* errFile = std::tmpfile();  // the child's stderr, read back for assertion messages
  std::fflush(nullptr);            // nothing buffered may be written twice
  const pid_t pid = ::fork();
  if (pid < 0) {
    result.error = std::string("cannot start a process: ") + std::strerror(errno);
    ::close(fds[0]);
    ::close(fds[1]);
    if (errFile) std::fclose(errFile);
    return result;
  }
  if (pid == 0) {
    ::close(fds[0]);
    ::signal(SIGPIPE, SIG_IGN);
    if (errFile) ::dup2(::fileno(errFile), STDERR_FILENO);
    // Keep only stdin/out/err and our pipe: an inherited write end of another import's pipe would delay
    // that import's end-of-data until this child exits.
    const unsigned keep = static_cast<unsigned>(fds[1]);
    if (keep > 3) ::close_range(3, keep - 1, 0);
    ::close_range(keep + 1, ~0U, 0);
    int code = 0;
    try {
      ChildChannel channel(fds[1]);
      child(channel);
      channel.flush();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      code = 2;
    } catch (...) {
      code = 2;
    }
    ::_exit(code);  // no atexit handlers, no static destructors, no flushing of the parent's buffers
  }
  ::close(fds[1]);
#ifdef F_SETPIPE_SZ
  ::fcntl(fds[0], F_SETPIPE_SZ, 1 << 20);  // fewer wake-ups for pixel data; a hint, failure is harmless
#endif
  result.started = true;
  bool keepGoing = true;
  {
    ParentChannel channel(fds[0]);
    try {
      keepGoing = parent(channel);
    } catch (...) {
      keepGoing = false;
    }
  }
  if (!keepGoing) {
    ::kill(pid, SIGKILL);
    result.stoppedByParent = true;
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) {
    result.exitedNormally = true;
    result.exitCode = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    result.signal = WTERMSIG(status);
  }
  result.diagnostics = tailOf(errFile, 4096);
  if (errFile) std::fclose(errFile);
  return result;
}

std::string describeChildFailure(const ChildExit& exit) {
  if (!exit.started) return exit.error;
  std::string text;
  if (exit.exitedNormally) {
    text = "the reader exited with status " + std::to_string(exit.exitCode);
  } else if (exit.signal == SIGABRT) {
    text = "GDCM aborted";
  } else {
    const char* name = ::strsignal(exit.signal);
    const std::string signalName = name ? std::string(name) : "signal " + std::to_string(exit.signal);
    text = "GDCM crashed (" + signalName + ")";
  }
  const std::string& d = exit.diagnostics;
  // glibc: "prog: src/file.cxx:591: signature: Assertion `expr' failed." → "assertion `expr' failed
  // (file.cxx:591)"
  const std::size_t a = d.find("Assertion `");
  if (a != std::string::npos) {
    std::string where;
    const std::size_t colon = d.find(": ");
    if (colon != std::string::npos && colon < a) {
      const std::size_t end = d.find(": ", colon + 2);
      if (end != std::string::npos && end < a) {
        where = d.substr(colon + 2, end - colon - 2);
        const std::size_t slash = where.find_last_of('/');
        if (slash != std::string::npos) where = where.substr(slash + 1);
      }
    }
    std::string assertion = d.substr(a);
    assertion[0] = 'a';
    if (!assertion.empty() && assertion.back() == '.') assertion.pop_back();
    text += ": " + assertion + (where.empty() ? "" : " (" + where + ")");
  } else if (!d.empty()) {
    text += ": " + d;
  }
  return text;
}

}  // namespace needlesteer::io::detail
