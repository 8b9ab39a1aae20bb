#pragma once
// Shared by the OpenIGTLink tests: the CRC-64 written from the protocol's specification (ECMA-182,
// bit by bit, independent of the library's table), hand-built messages, and bounded waits.
#include <chrono>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <thread>
#include <vector>

namespace needlesteer::test {

inline std::uint64_t specCrc64(const std::uint8_t* data, std::size_t size) {
  constexpr std::uint64_t kPoly = 0x42F0E1EBA9EA3693ULL;
  std::uint64_t crc = 0;
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= static_cast<std::uint64_t>(data[i]) << 56;
    for (int b = 0; b < 8; ++b) crc = (crc & (1ULL << 63)) ? (crc << 1) ^ kPoly : (crc << 1);
  }
  return crc;
}

inline void putBe(std::vector<std::uint8_t>& out, std::uint64_t v, int bytes) {
  for (int i = bytes - 1; i >= 0; --i) out.push_back(static_cast<std::uint8_t>((v >> (8 * i)) & 0xFF));
}

inline std::uint64_t getBe(const std::uint8_t* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return v;
}

inline float getBeFloat(const std::uint8_t* p) {
  const auto bits = static_cast<std::uint32_t>(getBe(p, 4));
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

// A whole message laid out by hand as the specification says (header.md), with a correct CRC.
inline std::vector<std::uint8_t> handMessage(std::uint16_t version, const std::string& type, const std::string& device,
                                             const std::vector<std::uint8_t>& body, std::uint64_t timestamp = 0) {
  std::vector<std::uint8_t> out;
  putBe(out, version, 2);
  for (std::size_t i = 0; i < 12; ++i) out.push_back(i < type.size() ? static_cast<std::uint8_t>(type[i]) : 0);
  for (std::size_t i = 0; i < 20; ++i) out.push_back(i < device.size() ? static_cast<std::uint8_t>(device[i]) : 0);
  putBe(out, timestamp, 8);
  putBe(out, body.size(), 8);
  putBe(out, specCrc64(body.data(), body.size()), 8);
  out.insert(out.end(), body.begin(), body.end());
  return out;
}

// The body of a header-version-2 message (OpenIGTLink 3): extended header, content, metadata header,
// metadata, with the given message id and key/value pairs.
inline std::vector<std::uint8_t> version2Body(const std::vector<std::uint8_t>& content, std::uint32_t messageId,
                                              const std::vector<std::pair<std::string, std::string>>& metadata) {
  std::vector<std::uint8_t> metaHeader, meta;
  putBe(metaHeader, metadata.size(), 2);
  for (const auto& [k, v] : metadata) {
    putBe(metaHeader, k.size(), 2);
    putBe(metaHeader, 3, 2);  // US-ASCII
    putBe(metaHeader, v.size(), 4);
    meta.insert(meta.end(), k.begin(), k.end());
    meta.insert(meta.end(), v.begin(), v.end());
  }
  std::vector<std::uint8_t> body;
  putBe(body, 12, 2);
  putBe(body, metaHeader.size(), 2);
  putBe(body, meta.size(), 4);
  putBe(body, messageId, 4);
  body.insert(body.end(), content.begin(), content.end());
  body.insert(body.end(), metaHeader.begin(), metaHeader.end());
  body.insert(body.end(), meta.begin(), meta.end());
  return body;
}

// Polls `done` until it holds or `timeout` passes; returns whether it held.
inline bool waitFor(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return done();
}

}  // namespace needlesteer::test
