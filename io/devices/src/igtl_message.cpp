#include "needlesteer/io/devices/igtl_message.hpp"

#include <igtlMessageHeader.h>
#include <igtlPointMessage.h>
#include <igtlStatusMessage.h>
#include <igtlStringMessage.h>
#include <igtlTrackingDataMessage.h>
#include <igtlTransformMessage.h>
#include <igtl_util.h>

#include <chrono>
#include <cmath>
#include <cstring>

namespace needlesteer::io {

namespace {

constexpr std::size_t kTransformSize = 48;
constexpr std::size_t kStatusFixedSize = 30;  // code u16, subcode i64, error name char[20]
constexpr std::size_t kPointElementSize = 136;
constexpr std::size_t kTrackingElementSize = 70;

std::uint64_t readBe(const std::uint8_t* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return v;
}

void writeBe(std::uint64_t v, std::uint8_t* p, int bytes) {
  for (int i = bytes - 1; i >= 0; --i) {
    p[i] = static_cast<std::uint8_t>(v & 0xFF);
    v >>= 8;
  }
}

// A fixed-size text field: up to its first NUL, or all of it.
std::string fixedText(const std::uint8_t* p, std::size_t size) {
  std::size_t n = 0;
  while (n < size && p[n] != 0) ++n;
  return std::string(reinterpret_cast<const char*>(p), n);
}

std::vector<std::uint8_t> packed(igtl::MessageBase* m) {
  m->Pack();
  const auto* p = static_cast<const std::uint8_t*>(m->GetPackPointer());
  return std::vector<std::uint8_t>(p, p + m->GetPackSize());
}

void stamp(igtl::MessageBase* m, double seconds) {
  const std::uint64_t ts = igtlTimestamp(seconds);
  m->SetTimeStamp(static_cast<unsigned>(ts >> 32), static_cast<unsigned>(ts & 0xFFFFFFFFu));
}

engine::Status checkName(const std::string& what, const std::string& name, std::size_t limit) {
  if (name.size() > limit) {
    return engine::makeError(what + " '" + name + "' is longer than the protocol's " + std::to_string(limit) +
                             " characters");
  }
  return {};
}

// The library unpacks a body only behind a version-1 header of the body's own size: give it one
// (and its CRC, which the library then checks: a second, independent check of our framing).
template <typename M>
engine::Status unpackWithLibrary(const IgtlMessage& message, M* m, const std::vector<std::uint8_t>& body) {
  IgtlHeader h = message.header;
  h.version = 1;
  h.bodySize = body.size();
  h.crc = igtlCrc64(body.data(), body.size());
  igtl::MessageHeader::Pointer header = igtl::MessageHeader::New();
  header->InitPack();
  writeIgtlHeader(h, static_cast<std::uint8_t*>(header->GetPackPointer()));
  header->Unpack();
  m->SetMessageHeader(header);
  m->AllocatePack();
  if (!body.empty()) std::memcpy(m->GetPackBodyPointer(), body.data(), body.size());
  if ((m->Unpack(1) & igtl::MessageBase::UNPACK_BODY) == 0) {
    return engine::makeError(message.header.type + " '" + message.header.deviceName +
                             "': OpenIGTLink could not unpack its body");
  }
  return {};
}

engine::Status expectType(const IgtlMessage& message, const char* type) {
  if (message.header.type != type) {
    return engine::makeError("message '" + message.header.deviceName + "' is a " + message.header.type +
                             ", not a " + type);
  }
  return {};
}

engine::Error sizeError(const IgtlMessage& message, const std::string& expected) {
  return engine::makeError(message.header.type + " '" + message.header.deviceName + "': content of " +
                           std::to_string(message.content.size()) + " bytes, expected " + expected);
}

Eigen::Matrix4d fromIgtl(igtl::Matrix4x4& m) {
  Eigen::Matrix4d out;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) out(i, j) = m[i][j];
  return out;
}

void toIgtl(const Eigen::Matrix4d& in, igtl::Matrix4x4& m) {
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) m[i][j] = static_cast<float>(in(i, j));
}

bool finite(const Eigen::Matrix4d& m) { return m.allFinite(); }

}  // namespace

std::uint64_t igtlCrc64(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  return crc64(const_cast<unsigned char*>(data), static_cast<igtl_uint64>(size), 0ULL);
}

std::uint64_t igtlTimestamp(double seconds) {
  if (!std::isfinite(seconds) || seconds <= 0) return 0;
  const double whole = std::floor(seconds);
  const double frac = std::min((seconds - whole) * 4294967296.0, 4294967295.0);
  return (static_cast<std::uint64_t>(whole) << 32) | static_cast<std::uint64_t>(frac);
}

double igtlSeconds(std::uint64_t timestamp) {
  return static_cast<double>(timestamp >> 32) + static_cast<double>(timestamp & 0xFFFFFFFFu) / 4294967296.0;
}

double igtlNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

IgtlHeader readIgtlHeader(const std::uint8_t* b) {
  IgtlHeader h;
  h.version = static_cast<std::uint16_t>(readBe(b, 2));
  h.type = fixedText(b + 2, kIgtlTypeSize);
  h.deviceName = fixedText(b + 14, kIgtlDeviceNameSize);
  h.timestamp = readBe(b + 34, 8);
  h.bodySize = readBe(b + 42, 8);
  h.crc = readBe(b + 50, 8);
  return h;
}

void writeIgtlHeader(const IgtlHeader& h, std::uint8_t* b) {
  std::memset(b, 0, kIgtlHeaderSize);
  writeBe(h.version, b, 2);
  std::memcpy(b + 2, h.type.data(), std::min(h.type.size(), kIgtlTypeSize));
  std::memcpy(b + 14, h.deviceName.data(), std::min(h.deviceName.size(), kIgtlDeviceNameSize));
  writeBe(h.timestamp, b + 34, 8);
  writeBe(h.bodySize, b + 42, 8);
  writeBe(h.crc, b + 50, 8);
}

engine::Result<std::vector<std::uint8_t>> encodeTransform(const IgtlTransform& message) {
  if (auto s = checkName("device name", message.deviceName, kIgtlDeviceNameSize); !s) return engine::Error{s.error()};
  if (!finite(message.matrix)) return engine::makeError("TRANSFORM '" + message.deviceName + "': not finite");
  igtl::TransformMessage::Pointer m = igtl::TransformMessage::New();
  m->SetDeviceName(message.deviceName.c_str());
  igtl::Matrix4x4 mat;
  toIgtl(message.matrix, mat);
  m->SetMatrix(mat);
  stamp(m, message.timestamp);
  return packed(m);
}

engine::Result<std::vector<std::uint8_t>> encodeString(const IgtlString& message, double timestamp) {
  if (auto s = checkName("device name", message.deviceName, kIgtlDeviceNameSize); !s) return engine::Error{s.error()};
  if (message.text.size() > 0xFFFF) return engine::makeError("STRING '" + message.deviceName + "': longer than 65535 bytes");
  igtl::StringMessage::Pointer m = igtl::StringMessage::New();
  m->SetDeviceName(message.deviceName.c_str());
  m->SetString(message.text.c_str());
  m->SetEncoding(message.encoding);
  stamp(m, timestamp);
  return packed(m);
}

engine::Result<std::vector<std::uint8_t>> encodeStatus(const IgtlStatus& message) {
  if (auto s = checkName("device name", message.deviceName, kIgtlDeviceNameSize); !s) return engine::Error{s.error()};
  if (auto s = checkName("STATUS error name", message.errorName, 20); !s) return engine::Error{s.error()};
  igtl::StatusMessage::Pointer m = igtl::StatusMessage::New();
  m->SetDeviceName(message.deviceName.c_str());
  m->SetCode(message.code);
  m->SetSubCode(message.subcode);
  m->SetErrorName(message.errorName.c_str());
  m->SetStatusString(message.text.c_str());
  stamp(m, message.timestamp);
  return packed(m);
}

engine::Result<std::vector<std::uint8_t>> encodePoints(const IgtlPoints& message) {
  if (auto s = checkName("device name", message.deviceName, kIgtlDeviceNameSize); !s) return engine::Error{s.error()};
  igtl::PointMessage::Pointer m = igtl::PointMessage::New();
  m->SetDeviceName(message.deviceName.c_str());
  for (const IgtlPoint& p : message.points) {
    if (auto s = checkName("point name", p.name, 64); !s) return engine::Error{s.error()};
    if (auto s = checkName("point group", p.group, 32); !s) return engine::Error{s.error()};
    if (auto s = checkName("point owner", p.owner, 20); !s) return engine::Error{s.error()};
    if (!p.position.allFinite() || !std::isfinite(p.radius)) {
      return engine::makeError("POINT '" + message.deviceName + "': point '" + p.name + "' is not finite");
    }
    igtl::PointElement::Pointer e = igtl::PointElement::New();
    e->SetName(p.name.c_str());
    e->SetGroupName(p.group.c_str());
    e->SetRGBA(p.rgba[0], p.rgba[1], p.rgba[2], p.rgba[3]);
    e->SetPosition(static_cast<float>(p.position.x()), static_cast<float>(p.position.y()),
                   static_cast<float>(p.position.z()));
    e->SetRadius(static_cast<float>(p.radius));
    e->SetOwner(p.owner.c_str());
    m->AddPointElement(e);
  }
  stamp(m, message.timestamp);
  return packed(m);
}

engine::Result<std::vector<std::uint8_t>> encodeTrackingData(const IgtlTrackingData& message) {
  if (auto s = checkName("device name", message.deviceName, kIgtlDeviceNameSize); !s) return engine::Error{s.error()};
  igtl::TrackingDataMessage::Pointer m = igtl::TrackingDataMessage::New();
  m->SetDeviceName(message.deviceName.c_str());
  for (const IgtlTrackingItem& item : message.items) {
    if (auto s = checkName("tracking item name", item.name, 20); !s) return engine::Error{s.error()};
    if (!finite(item.matrix)) return engine::makeError("TDATA '" + message.deviceName + "': '" + item.name + "' is not finite");
    igtl::TrackingDataElement::Pointer e = igtl::TrackingDataElement::New();
    e->SetName(item.name.c_str());
    e->SetType(item.type);
    igtl::Matrix4x4 mat;
    toIgtl(item.matrix, mat);
    e->SetMatrix(mat);
    m->AddTrackingDataElement(e);
  }
  stamp(m, message.timestamp);
  return packed(m);
}

engine::Result<IgtlTransform> decodeTransform(const IgtlMessage& message) {
  if (auto s = expectType(message, "TRANSFORM"); !s) return engine::Error{s.error()};
  if (message.content.size() != kTransformSize) return sizeError(message, "48");
  igtl::TransformMessage::Pointer m = igtl::TransformMessage::New();
  if (auto s = unpackWithLibrary(message, m.GetPointer(), message.content); !s) return engine::Error{s.error()};
  igtl::Matrix4x4 mat;
  m->GetMatrix(mat);
  IgtlTransform out;
  out.deviceName = message.header.deviceName;
  out.matrix = fromIgtl(mat);
  out.timestamp = igtlSeconds(message.header.timestamp);
  if (!finite(out.matrix)) return engine::makeError("TRANSFORM '" + out.deviceName + "': not finite");
  return out;
}

engine::Result<IgtlString> decodeString(const IgtlMessage& message) {
  if (auto s = expectType(message, "STRING"); !s) return engine::Error{s.error()};
  const auto& c = message.content;
  if (c.size() < 4) return sizeError(message, "at least 4");
  const std::size_t length = readBe(c.data() + 2, 2);
  if (4 + length > c.size()) return sizeError(message, std::to_string(4 + length) + " (its length field)");
  igtl::StringMessage::Pointer m = igtl::StringMessage::New();
  if (auto s = unpackWithLibrary(message, m.GetPointer(), c); !s) return engine::Error{s.error()};
  IgtlString out;
  out.deviceName = message.header.deviceName;
  out.encoding = m->GetEncoding();
  // The bytes its length field declares, a NUL among them included: the library's C string stops at the
  // first NUL, and "START_UP\0EMERGENCY" read as START_UP.
  out.text.assign(reinterpret_cast<const char*>(c.data() + 4), length);
  return out;
}

engine::Result<IgtlStatus> decodeStatus(const IgtlMessage& message) {
  if (auto s = expectType(message, "STATUS"); !s) return engine::Error{s.error()};
  if (message.content.size() < kStatusFixedSize) return sizeError(message, "at least 30");
  // The message text is NUL-terminated by the protocol; a peer that leaves the NUL out must not
  // make the library read past the body, so the library gets a terminated copy.
  std::vector<std::uint8_t> body = message.content;
  if (body.size() == kStatusFixedSize || body.back() != 0) body.push_back(0);
  igtl::StatusMessage::Pointer m = igtl::StatusMessage::New();
  if (auto s = unpackWithLibrary(message, m.GetPointer(), body); !s) return engine::Error{s.error()};
  IgtlStatus out;
  out.deviceName = message.header.deviceName;
  out.code = static_cast<std::uint16_t>(m->GetCode());
  out.subcode = m->GetSubCode();
  out.errorName = fixedText(message.content.data() + 10, 20);
  out.text = m->GetStatusString();
  out.timestamp = igtlSeconds(message.header.timestamp);
  return out;
}

engine::Result<IgtlPoints> decodePoints(const IgtlMessage& message) {
  if (auto s = expectType(message, "POINT"); !s) return engine::Error{s.error()};
  if (message.content.size() % kPointElementSize != 0) return sizeError(message, "a multiple of 136");
  igtl::PointMessage::Pointer m = igtl::PointMessage::New();
  if (auto s = unpackWithLibrary(message, m.GetPointer(), message.content); !s) return engine::Error{s.error()};
  IgtlPoints out;
  out.deviceName = message.header.deviceName;
  out.timestamp = igtlSeconds(message.header.timestamp);
  for (int i = 0; i < m->GetNumberOfPointElement(); ++i) {
    igtl::PointElement::Pointer e;
    m->GetPointElement(i, e);
    IgtlPoint p;
    // Names are read from the content itself: a 64-character name has no NUL on the wire.
    const std::uint8_t* raw = message.content.data() + static_cast<std::size_t>(i) * kPointElementSize;
    p.name = fixedText(raw, 64);
    p.group = fixedText(raw + 64, 32);
    p.owner = fixedText(raw + 116, 20);
    e->GetRGBA(p.rgba.data());
    float xyz[3];
    e->GetPosition(xyz);
    p.position = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
    p.radius = e->GetRadius();
    if (!p.position.allFinite() || !std::isfinite(p.radius)) {
      return engine::makeError("POINT '" + out.deviceName + "': point '" + p.name + "' is not finite");
    }
    out.points.push_back(std::move(p));
  }
  return out;
}

engine::Result<IgtlTrackingData> decodeTrackingData(const IgtlMessage& message) {
  if (auto s = expectType(message, "TDATA"); !s) return engine::Error{s.error()};
  if (message.content.size() % kTrackingElementSize != 0) return sizeError(message, "a multiple of 70");
  igtl::TrackingDataMessage::Pointer m = igtl::TrackingDataMessage::New();
  if (auto s = unpackWithLibrary(message, m.GetPointer(), message.content); !s) return engine::Error{s.error()};
  IgtlTrackingData out;
  out.deviceName = message.header.deviceName;
  out.timestamp = igtlSeconds(message.header.timestamp);
  for (int i = 0; i < m->GetNumberOfTrackingDataElements(); ++i) {
    igtl::TrackingDataElement::Pointer e;
    m->GetTrackingDataElement(i, e);
    IgtlTrackingItem item;
    item.name = fixedText(message.content.data() + static_cast<std::size_t>(i) * kTrackingElementSize, 20);
    item.type = e->GetType();
    igtl::Matrix4x4 mat;
    e->GetMatrix(mat);
    item.matrix = fromIgtl(mat);
    if (!finite(item.matrix)) return engine::makeError("TDATA '" + out.deviceName + "': '" + item.name + "' is not finite");
    out.items.push_back(std::move(item));
  }
  return out;
}

}  // namespace needlesteer::io
