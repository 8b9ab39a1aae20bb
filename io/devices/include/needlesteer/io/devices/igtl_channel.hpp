#pragma once
// TCP for OpenIGTLink: a connection (POSIX socket, every wait bounded by a timeout, no SIGPIPE) with
// an IgtlStreamParser on its receiving side, and a listener for the servers NeedleSteer runs (the
// simulated robot). Used from one thread at a time: the worker thread of the link that owns it.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "needlesteer/engine/result.hpp"
#include "needlesteer/io/devices/igtl_message.hpp"
#include "needlesteer/io/devices/igtl_stream_parser.hpp"

namespace needlesteer::io {

// Seconds of a monotonic clock: the time base of receipt times, watchdogs and staleness.
double steadySeconds();

class IgtlChannel {
 public:
  explicit IgtlChannel(int fd, IgtlParserOptions options = {});
  ~IgtlChannel();
  IgtlChannel(const IgtlChannel&) = delete;
  IgtlChannel& operator=(const IgtlChannel&) = delete;

  static engine::Result<std::unique_ptr<IgtlChannel>> connect(const std::string& host, std::uint16_t port,
                                                              double timeoutSeconds, IgtlParserOptions options = {});

  bool isOpen() const { return fd_ >= 0; }
  // Sends a whole message or fails (and closes) after the timeout. A caller that also runs a watchdog
  // passes a timeout well under it (the robot link: half its watchdog timeout).
  engine::Status send(const std::vector<std::uint8_t>& bytes, double timeoutSeconds = 0.5);
  // Waits up to the timeout for bytes, then returns the whole messages received (receivedAt set).
  // When the peer closed, the stream went out of step or a message was too big, the channel is
  // closed and closeReason() says why.
  std::vector<IgtlMessage> receive(double timeoutSeconds);
  std::vector<std::string> takeRejections() { return parser_.takeRejections(); }
  // Every message rejected so far (takeRejections keeps at most 100 reasons between two calls).
  std::uint64_t rejectedCount() const { return parser_.rejected(); }
  const std::string& closeReason() const { return closeReason_; }
  void close(const std::string& reason = "closed here");

 private:
  int fd_;
  IgtlStreamParser parser_;
  std::string closeReason_;
};

class IgtlListener {
 public:
  // Listens on 127.0.0.1 (or every interface) at the port; port 0 takes a free one (see port()).
  static engine::Result<std::unique_ptr<IgtlListener>> listen(std::uint16_t port, bool loopbackOnly = true);
  ~IgtlListener();
  IgtlListener(const IgtlListener&) = delete;
  IgtlListener& operator=(const IgtlListener&) = delete;
  std::uint16_t port() const { return port_; }
  // A client that connected within the timeout, or none.
  std::unique_ptr<IgtlChannel> accept(double timeoutSeconds, IgtlParserOptions options = {});

 private:
  IgtlListener(int fd, std::uint16_t port) : fd_(fd), port_(port) {}
  int fd_;
  std::uint16_t port_;
};

}  // namespace needlesteer::io
