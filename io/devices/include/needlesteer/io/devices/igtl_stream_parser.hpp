#pragma once
// Frames OpenIGTLink messages out of a byte stream (TCP delivers bytes, not messages). Bytes are fed as
// they arrive; whole messages come out. What goes wrong is told apart:
//  - a message whose framing is sound but whose body is not (bad CRC, an inconsistent version-2
//    extended header) is skipped and reported: the next message starts right after it;
//  - a header that cannot be trusted (unknown header version, a type name that is not text, a body
//    size above the limit) leaves no way to find the next message in a binary stream: the parser
//    fails for good, and the connection must be closed.
// Header version 2 (extended header + metadata, as 3D Slicer sends) is read: the content handed on is
// the part between the extended header and the metadata.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "needlesteer/io/devices/igtl_message.hpp"

namespace needlesteer::io {

// No body is ever accepted above this, whatever the options say: it keeps header + body within
// size_t on every platform and a buffer within reason.
inline constexpr std::uint64_t kIgtlMaxBodySizeCap = 1ULL << 30;  // 1 GiB

struct IgtlParserOptions {
  std::uint64_t maxBodySize = 16u << 20;  // 16 MiB: no message NeedleSteer reads comes near it
};

class IgtlStreamParser {
 public:
  explicit IgtlStreamParser(IgtlParserOptions options = {});
  void feed(const std::uint8_t* data, std::size_t size);
  // The next whole, valid message, if there is one. receivedAt is left for the caller to set.
  std::optional<IgtlMessage> next();
  // Messages skipped since the last call, one line each (which device, why).
  std::vector<std::string> takeRejections();
  bool failed() const { return failed_; }
  const std::string& failure() const { return failure_; }
  // At the end of the stream: an error when part of a message is left over (a truncated message).
  std::optional<std::string> finish() const;
  std::size_t buffered() const { return buffer_.size() - start_; }
  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t rejected() const { return rejected_; }

 private:
  void fail(std::string why);
  void reject(std::string why);
  IgtlParserOptions options_;
  std::vector<std::uint8_t> buffer_;
  std::size_t start_ = 0;
  bool failed_ = false;
  std::string failure_;
  std::vector<std::string> rejections_;
  std::uint64_t accepted_ = 0, rejected_ = 0;
};

}  // namespace needlesteer::io
