#include "needlesteer/io/devices/igtl_channel.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

namespace needlesteer::io {

namespace {

int millis(double seconds) {
  if (!(seconds > 0)) return 0;
  return static_cast<int>(std::min(std::ceil(seconds * 1000.0), 3.6e6));
}

void setNonBlocking(int fd) { ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL, 0) | O_NONBLOCK); }

void setNoDelay(int fd) {
  int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
}

std::string errnoText() { return std::strerror(errno); }

}  // namespace

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

IgtlChannel::IgtlChannel(int fd, IgtlParserOptions options) : fd_(fd), parser_(options) {
  setNonBlocking(fd_);
  setNoDelay(fd_);
}

IgtlChannel::~IgtlChannel() { close(); }

void IgtlChannel::close(const std::string& reason) {
  if (fd_ < 0) return;
  ::close(fd_);
  fd_ = -1;
  if (closeReason_.empty()) closeReason_ = reason;
}

engine::Result<std::unique_ptr<IgtlChannel>> IgtlChannel::connect(const std::string& host, std::uint16_t port,
                                                                  double timeoutSeconds, IgtlParserOptions options) {
  const std::string where = host + ":" + std::to_string(port);
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  if (const int rc = ::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found); rc != 0) {
    return engine::makeError("cannot resolve '" + host + "': " + ::gai_strerror(rc));
  }
  const int fd = ::socket(found->ai_family, found->ai_socktype | SOCK_CLOEXEC, found->ai_protocol);
  if (fd < 0) {
    ::freeaddrinfo(found);
    return engine::makeError("cannot open a socket: " + errnoText());
  }
  setNonBlocking(fd);
  int rc = ::connect(fd, found->ai_addr, found->ai_addrlen);
  int err = rc == 0 ? 0 : errno;  // read before freeaddrinfo, which may change errno
  ::freeaddrinfo(found);
  if (rc != 0 && err == EINPROGRESS) {
    // Wait for the handshake to the deadline; a signal (EINTR) only restarts the wait.
    const double end = steadySeconds() + timeoutSeconds;
    pollfd p{fd, POLLOUT, 0};
    for (;;) {
      const double left = end - steadySeconds();
      rc = left > 0 ? ::poll(&p, 1, millis(left)) : 0;
      if (rc >= 0 || errno != EINTR) break;
    }
    if (rc == 0) {
      ::close(fd);
      return engine::makeError("cannot connect to " + where + ": no answer within " +
                               std::to_string(millis(timeoutSeconds)) + " ms");
    }
    if (rc < 0) {
      err = errno;
    } else {
      err = 0;
      socklen_t len = sizeof err;
      if (::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len) != 0) err = errno;
    }
    rc = err == 0 ? 0 : -1;
  }
  if (rc != 0) {
    const std::string why = std::strerror(err);
    ::close(fd);
    return engine::makeError("cannot connect to " + where + ": " + why);
  }
  return std::make_unique<IgtlChannel>(fd, options);
}

engine::Status IgtlChannel::send(const std::vector<std::uint8_t>& bytes, double timeoutSeconds) {
  if (fd_ < 0) return engine::makeError("not connected (" + closeReason_ + ")");
  const double end = steadySeconds() + timeoutSeconds;
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
      const double left = end - steadySeconds();
      pollfd p{fd_, POLLOUT, 0};
      if (left <= 0 || ::poll(&p, 1, millis(left)) <= 0) {
        close("sending timed out: the peer does not read");
        return engine::makeError(closeReason_);
      }
      continue;
    }
    close("sending failed: " + errnoText());
    return engine::makeError(closeReason_);
  }
  return {};
}

std::vector<IgtlMessage> IgtlChannel::receive(double timeoutSeconds) {
  std::vector<IgtlMessage> out;
  if (fd_ < 0) return out;
  pollfd p{fd_, POLLIN, 0};
  // ppoll: a sub-millisecond wait, so that a watchdog deadline is met to the microsecond.
  const double wait = std::max(0.0, timeoutSeconds);
  timespec ts{static_cast<time_t>(wait), static_cast<long>((wait - std::floor(wait)) * 1e9)};
  const int rc = ::ppoll(&p, 1, &ts, nullptr);
  if (rc > 0) {
    std::uint8_t buf[65536];
    // At most 1 MiB per call: a flooding peer must not keep the caller (and its watchdog) from
    // handling what already arrived.
    for (int chunk = 0; chunk < 16; ++chunk) {
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n > 0) {
        parser_.feed(buf, static_cast<std::size_t>(n));
        if (static_cast<std::size_t>(n) < sizeof buf) break;
        continue;
      }
      if (n == 0) {
        const auto leftover = parser_.finish();
        close(leftover ? "the peer closed the connection; " + *leftover : "the peer closed the connection");
      } else if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
        close("receiving failed: " + errnoText());
      }
      break;
    }
  }
  const double now = steadySeconds();
  while (auto m = parser_.next()) {
    m->receivedAt = now;
    out.push_back(std::move(*m));
  }
  if (parser_.failed()) close("unreadable stream: " + parser_.failure());
  return out;
}

engine::Result<std::unique_ptr<IgtlListener>> IgtlListener::listen(std::uint16_t port, bool loopbackOnly) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return engine::makeError("cannot open a socket: " + errnoText());
  int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(loopbackOnly ? INADDR_LOOPBACK : INADDR_ANY);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(fd, 4) != 0) {
    const std::string why = errnoText();
    ::close(fd);
    return engine::makeError("cannot listen on port " + std::to_string(port) + ": " + why);
  }
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  setNonBlocking(fd);
  return std::unique_ptr<IgtlListener>(new IgtlListener(fd, ntohs(a.sin_port)));
}

IgtlListener::~IgtlListener() {
  if (fd_ >= 0) ::close(fd_);
}

std::unique_ptr<IgtlChannel> IgtlListener::accept(double timeoutSeconds, IgtlParserOptions options) {
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, millis(timeoutSeconds)) <= 0) return nullptr;
  const int fd = ::accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC);
  if (fd < 0) return nullptr;
  return std::make_unique<IgtlChannel>(fd, options);
}

}  // namespace needlesteer::io
