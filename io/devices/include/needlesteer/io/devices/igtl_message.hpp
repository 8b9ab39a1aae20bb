#pragma once
// OpenIGTLink messages as NeedleSteer exchanges them (docs/robot-protocol.md): the 58-byte header
// (big-endian: version u16, type char[12], device name char[20], timestamp u64, body size u64,
// CRC-64 u64), the CRC-64 of ECMA-182, and the payloads TRANSFORM, STRING, STATUS, POINT and TDATA.
// Packing and unpacking of payloads goes through Debian's OpenIGTLink 1.11 classes; the framing
// (and header version 2, which 1.11 cannot read) is ours. Lengths on the wire are millimetres, as
// Slicer and PLUS use: these plain types keep the wire's units.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "needlesteer/engine/result.hpp"

namespace needlesteer::io {

inline constexpr std::size_t kIgtlHeaderSize = 58;
inline constexpr std::size_t kIgtlTypeSize = 12;
inline constexpr std::size_t kIgtlDeviceNameSize = 20;
// Header version 2 (OpenIGTLink 3, as 3D Slicer sends): the body starts with this extended header
// (its size u16, metadata header size u16, metadata size u32, message id u32), then the content,
// then the metadata header (entry count u16; per entry key size u16, encoding u16, value size u32)
// and the metadata (keys and values).
inline constexpr std::size_t kIgtlExtendedHeaderSize = 12;

struct IgtlHeader {
  std::uint16_t version = 1;
  std::string type;        // "TRANSFORM", ...
  std::string deviceName;  // e.g. "Marker3ToTracker"
  std::uint64_t timestamp = 0;  // high 32 bits: seconds since 1970; low 32 bits: fraction of a second
  std::uint64_t bodySize = 0;
  std::uint64_t crc = 0;
};

// CRC-64 of ECMA-182 (polynomial 0x42F0E1EBA9EA3693, initial value 0, no reflection), over the body.
std::uint64_t igtlCrc64(const std::uint8_t* data, std::size_t size);
std::uint64_t igtlTimestamp(double secondsSinceEpoch);
double igtlSeconds(std::uint64_t timestamp);
// Seconds since 1970 from the system clock: what the header's timestamp holds.
double igtlNow();

// The 58 header bytes, read or written without any check (IgtlStreamParser validates).
IgtlHeader readIgtlHeader(const std::uint8_t* bytes);
void writeIgtlHeader(const IgtlHeader& header, std::uint8_t* bytes);

// A received message: its header as sent, and its content (for header version 2 the body without
// the extended header and metadata, which are kept apart).
struct IgtlMessage {
  IgtlHeader header;
  std::vector<std::uint8_t> content;
  std::uint32_t messageId = 0;  // header version 2 only
  std::vector<std::pair<std::string, std::string>> metadata;
  double receivedAt = 0;  // steady-clock seconds (igtl_channel.hpp's clock) when it was complete
};

struct IgtlTransform {
  std::string deviceName;
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();  // translation in mm
  double timestamp = 0;  // seconds since 1970
};

struct IgtlString {
  std::string deviceName;
  std::string text;
  std::uint16_t encoding = 3;  // IANA MIBenum: 3 is US-ASCII
};

// STATUS codes of the protocol (status.md): 1 OK, others an error of that kind.
enum class IgtlStatusCode : std::uint16_t {
  invalid = 0, ok = 1, unknownError = 2, panic = 3, notFound = 4, accessDenied = 5, busy = 6,
  timeOut = 7, overflow = 8, checksumError = 9, configurationError = 10, resourceError = 11,
  illegalInstruction = 12, notReady = 13, manualMode = 14, disabled = 15, notPresent = 16,
  unknownVersion = 17, hardwareFailure = 18, shutDown = 19
};

struct IgtlStatus {
  std::string deviceName;
  std::uint16_t code = 1;
  std::int64_t subcode = 0;
  std::string errorName;  // at most 20 characters
  std::string text;
  double timestamp = 0;
};

struct IgtlPoint {
  std::string name;   // at most 64 characters
  std::string group;  // at most 32
  std::array<std::uint8_t, 4> rgba{255, 255, 255, 255};
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // mm
  double radius = 0;                                   // mm
  std::string owner;  // at most 20
};

struct IgtlPoints {
  std::string deviceName;
  std::vector<IgtlPoint> points;
  double timestamp = 0;
};

struct IgtlTrackingItem {
  std::string name;  // at most 20 characters, e.g. "Marker3ToTracker"
  std::uint8_t type = 1;  // 1 tracker, 2 6D, 3 3D, 5 5D
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();  // mm
};

struct IgtlTrackingData {
  std::string deviceName;
  std::vector<IgtlTrackingItem> items;
  double timestamp = 0;
};

// Whole messages (header version 1, CRC set), ready to send. Names longer than the protocol's fields
// are an error, not cut short: a cut name would address another device.
engine::Result<std::vector<std::uint8_t>> encodeTransform(const IgtlTransform& message);
engine::Result<std::vector<std::uint8_t>> encodeString(const IgtlString& message, double timestamp = 0);
engine::Result<std::vector<std::uint8_t>> encodeStatus(const IgtlStatus& message);
engine::Result<std::vector<std::uint8_t>> encodePoints(const IgtlPoints& message);
engine::Result<std::vector<std::uint8_t>> encodeTrackingData(const IgtlTrackingData& message);

// The payload of a received message of that type; a wrong type or a content of the wrong size is an
// error naming the device, never a crash.
engine::Result<IgtlTransform> decodeTransform(const IgtlMessage& message);
engine::Result<IgtlString> decodeString(const IgtlMessage& message);
engine::Result<IgtlStatus> decodeStatus(const IgtlMessage& message);
engine::Result<IgtlPoints> decodePoints(const IgtlMessage& message);
engine::Result<IgtlTrackingData> decodeTrackingData(const IgtlMessage& message);

}  // namespace needlesteer::io
