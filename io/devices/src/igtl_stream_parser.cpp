#include "needlesteer/io/devices/igtl_stream_parser.hpp"

#include <algorithm>
#include <utility>

namespace needlesteer::io {

namespace {

std::uint64_t be(const std::uint8_t* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return v;
}

// A type name is printable ASCII, left-aligned, padded with NULs: anything else means the bytes
// read as a header are not one.
bool plausibleType(const std::uint8_t* p) {
  if (p[0] < 0x21 || p[0] > 0x7E) return false;
  bool padding = false;
  for (std::size_t i = 0; i < kIgtlTypeSize; ++i) {
    if (p[i] == 0) {
      padding = true;
    } else if (padding || p[i] < 0x20 || p[i] > 0x7E) {
      return false;
    }
  }
  return true;
}

}  // namespace

IgtlStreamParser::IgtlStreamParser(IgtlParserOptions options) : options_(options) {}

void IgtlStreamParser::feed(const std::uint8_t* data, std::size_t size) {
  if (failed_ || size == 0) return;
  if (start_ > 0 && start_ >= buffer_.size() / 2) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
    start_ = 0;
  }
  buffer_.insert(buffer_.end(), data, data + size);
}

void IgtlStreamParser::fail(std::string why) {
  failed_ = true;
  failure_ = std::move(why);
  buffer_.clear();
  start_ = 0;
}

void IgtlStreamParser::reject(std::string why) {
  ++rejected_;
  if (rejections_.size() < 100) rejections_.push_back(std::move(why));
}

std::vector<std::string> IgtlStreamParser::takeRejections() { return std::exchange(rejections_, {}); }

std::optional<std::string> IgtlStreamParser::finish() const {
  if (failed_) return failure_;
  if (buffered() > 0) {
    return "the stream ended inside a message (" + std::to_string(buffered()) + " bytes of it received)";
  }
  return std::nullopt;
}

std::optional<IgtlMessage> IgtlStreamParser::next() {
  while (!failed_ && buffered() >= kIgtlHeaderSize) {
    const std::uint8_t* p = buffer_.data() + start_;
    const IgtlHeader h = readIgtlHeader(p);
    if (h.version < 1 || h.version > 3) {
      fail("header version " + std::to_string(h.version) + " is not 1 or 2: the stream is out of step");
      break;
    }
    if (!plausibleType(p + 2)) {
      fail("the bytes where a message type belongs are not a type name: the stream is out of step");
      break;
    }
    const std::uint64_t limit = std::min(options_.maxBodySize, kIgtlMaxBodySizeCap);
    if (h.bodySize > limit) {
      fail(h.type + " '" + h.deviceName + "': body of " + std::to_string(h.bodySize) + " bytes exceeds the limit of " +
           std::to_string(limit));
      break;
    }
    const std::size_t total = kIgtlHeaderSize + static_cast<std::size_t>(h.bodySize);
    if (buffered() < total) break;
    const std::uint8_t* body = p + kIgtlHeaderSize;
    const std::size_t bodySize = static_cast<std::size_t>(h.bodySize);
    start_ += total;
    const std::string who = h.type + " '" + h.deviceName + "'";
    if (igtlCrc64(body, bodySize) != h.crc) {
      reject(who + ": CRC mismatch, message skipped");
      continue;
    }
    IgtlMessage m;
    m.header = h;
    if (h.version == 1) {
      m.content.assign(body, body + bodySize);
    } else {
      if (bodySize < kIgtlExtendedHeaderSize) {
        reject(who + ": header version 2 without room for its extended header, message skipped");
        continue;
      }
      const std::size_t extSize = be(body, 2);
      const std::size_t metaHeaderSize = be(body + 2, 2);
      const std::size_t metaSize = be(body + 4, 4);
      m.messageId = static_cast<std::uint32_t>(be(body + 8, 4));
      if (extSize < kIgtlExtendedHeaderSize || extSize + metaHeaderSize + metaSize > bodySize) {
        reject(who + ": inconsistent version-2 extended header (sizes " + std::to_string(extSize) + ", " +
               std::to_string(metaHeaderSize) + ", " + std::to_string(metaSize) + " in a body of " +
               std::to_string(bodySize) + "), message skipped");
        continue;
      }
      const std::size_t contentEnd = bodySize - metaHeaderSize - metaSize;
      m.content.assign(body + extSize, body + contentEnd);
      // Metadata: read when well formed; a malformed one costs the metadata, not the content.
      const std::uint8_t* mh = body + contentEnd;
      if (metaHeaderSize >= 2) {
        const std::size_t count = be(mh, 2);
        if (2 + 8 * count == metaHeaderSize) {
          const std::uint8_t* mv = mh + metaHeaderSize;
          std::size_t used = 0;
          for (std::size_t i = 0; i < count; ++i) {
            const std::size_t keySize = be(mh + 2 + 8 * i, 2);
            const std::size_t valueSize = be(mh + 2 + 8 * i + 4, 4);
            if (used + keySize + valueSize > metaSize) break;
            m.metadata.emplace_back(std::string(reinterpret_cast<const char*>(mv + used), keySize),
                                    std::string(reinterpret_cast<const char*>(mv + used + keySize), valueSize));
            used += keySize + valueSize;
          }
        }
      }
    }
    ++accepted_;
    return m;
  }
  return std::nullopt;
}

}  // namespace needlesteer::io
