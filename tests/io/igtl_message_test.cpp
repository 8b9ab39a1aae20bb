// OpenIGTLink messages against the protocol specification (header.md, transform.md, string.md,
// status.md, point.md, trackingdata.md) and against Debian's OpenIGTLink library as the other peer.
#include <gtest/gtest.h>

#include <cstring>
#include <Eigen/Geometry>
#include <random>

#include "igtl_library.hpp"
#include "igtl_test_support.hpp"
#include "needlesteer/io/devices/igtl_message.hpp"
#include "needlesteer/io/devices/igtl_stream_parser.hpp"

namespace needlesteer::io {
namespace {

using test::getBe;
using test::getBeFloat;

IgtlMessage parseOne(const std::vector<std::uint8_t>& bytes) {
  IgtlStreamParser parser;
  parser.feed(bytes.data(), bytes.size());
  auto m = parser.next();
  EXPECT_TRUE(m.has_value()) << parser.failure();
  return m.value_or(IgtlMessage{});
}

Eigen::Matrix4d someTransform() {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  m.topRightCorner<3, 1>() = Eigen::Vector3d(12.5, -40.25, 101.0);
  return m;
}

TEST(IgtlCrc, MatchesThePublishedCheckValueOfCrc64Ecma182) {
  // "123456789" → 0x6C40DF5F0B497347: the check value of CRC-64/ECMA-182 in the catalogue of
  // parametrised CRC algorithms (poly 0x42F0E1EBA9EA3693, init 0, no reflection, no final xor).
  const std::string s = "123456789";
  const auto* p = reinterpret_cast<const std::uint8_t*>(s.data());
  EXPECT_EQ(igtlCrc64(p, s.size()), 0x6C40DF5F0B497347ULL);
  EXPECT_EQ(test::specCrc64(p, s.size()), 0x6C40DF5F0B497347ULL);
}

TEST(IgtlCrc, EqualsTheSpecificationPolynomialOnRandomBuffers) {
  std::mt19937 rng(7);
  for (std::size_t n : {1u, 7u, 48u, 1000u}) {
    std::vector<std::uint8_t> b(n);
    for (auto& x : b) x = static_cast<std::uint8_t>(rng());
    EXPECT_EQ(igtlCrc64(b.data(), n), test::specCrc64(b.data(), n)) << n;
  }
}

TEST(IgtlTimestamp, IsSecondsAndA32BitFraction) {
  EXPECT_EQ(igtlTimestamp(1.5), (1ULL << 32) | 0x80000000ULL);
  EXPECT_NEAR(igtlSeconds(igtlTimestamp(1765600000.25)), 1765600000.25, 1e-6);
}

TEST(IgtlMessageLayout, TransformHeaderFieldsLieAtTheirSpecifiedOffsets) {
  IgtlTransform t{"TargetToRobot", someTransform(), 1765600000.5};
  const auto bytes = encodeTransform(t);
  ASSERT_TRUE(bytes) << bytes.error();
  const std::uint8_t* b = bytes->data();
  ASSERT_EQ(bytes->size(), 58u + 48u);
  EXPECT_EQ(getBe(b, 2), 1u);  // header version 1, always
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(b + 2)), "TRANSFORM");
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(b + 14)), "TargetToRobot");
  EXPECT_EQ(getBe(b + 34, 4), 1765600000u);       // seconds
  EXPECT_EQ(getBe(b + 38, 4), 0x80000000u);       // half a second
  EXPECT_EQ(getBe(b + 42, 8), 48u);               // body size
  EXPECT_EQ(getBe(b + 50, 8), test::specCrc64(b + 58, 48));
  // Body: R11 R21 R31 R12 R22 R32 R13 R23 R33 TX TY TZ, float32 big-endian.
  const Eigen::Matrix4d m = someTransform();
  for (int col = 0; col < 3; ++col)
    for (int row = 0; row < 3; ++row)
      EXPECT_FLOAT_EQ(getBeFloat(b + 58 + 4 * (3 * col + row)), static_cast<float>(m(row, col)));
  EXPECT_FLOAT_EQ(getBeFloat(b + 58 + 36), 12.5f);
  EXPECT_FLOAT_EQ(getBeFloat(b + 58 + 40), -40.25f);
  EXPECT_FLOAT_EQ(getBeFloat(b + 58 + 44), 101.0f);
}

TEST(IgtlMessageLayout, OurTransformIsReadByTheLibraryWithItsOwnCrcCheck) {
  const auto bytes = encodeTransform({"TargetToRobot", someTransform(), 0});
  ASSERT_TRUE(bytes);
  igtl::MessageHeader::Pointer h = igtl::MessageHeader::New();
  h->InitPack();
  std::memcpy(h->GetPackPointer(), bytes->data(), 58);
  h->Unpack();
  EXPECT_STREQ(h->GetDeviceType(), "TRANSFORM");
  igtl::TransformMessage::Pointer t = igtl::TransformMessage::New();
  t->SetMessageHeader(h);
  t->AllocatePack();
  std::memcpy(t->GetPackBodyPointer(), bytes->data() + 58, 48);
  ASSERT_TRUE(t->Unpack(1) & igtl::MessageBase::UNPACK_BODY);
  igtl::Matrix4x4 m;
  t->GetMatrix(m);
  EXPECT_FLOAT_EQ(m[1][3], -40.25f);
  EXPECT_FLOAT_EQ(m[0][1], static_cast<float>(someTransform()(0, 1)));
}

TEST(IgtlMessageLayout, StringStatusPointAndTdataBodies) {
  {  // STRING: encoding u16, length u16, bytes
    const auto s = encodeString({"CMD_17", "START_UP", 3});
    ASSERT_TRUE(s);
    const std::uint8_t* b = s->data() + 58;
    EXPECT_EQ(getBe(s->data() + 42, 8), 4u + 8u);
    EXPECT_EQ(getBe(b, 2), 3u);
    EXPECT_EQ(getBe(b + 2, 2), 8u);
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(b + 4), 8), "START_UP");
  }
  {  // STATUS: code u16, subcode i64, error name char[20], NUL-terminated message
    const auto s = encodeStatus({"RobotStatus", 13, -5, "NOT_READY", "homing", 0});
    ASSERT_TRUE(s);
    const std::uint8_t* b = s->data() + 58;
    EXPECT_EQ(getBe(s->data() + 42, 8), 30u + 7u);
    EXPECT_EQ(getBe(b, 2), 13u);
    EXPECT_EQ(static_cast<std::int64_t>(getBe(b + 2, 8)), -5);
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(b + 10)), "NOT_READY");
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(b + 30)), "homing");
  }
  {  // POINT: 136 bytes per point
    IgtlPoints pts;
    pts.deviceName = "HolderMarkers";
    pts.points.push_back({"M1", "Holder", {1, 2, 3, 4}, {10.5, -2, 3.25}, 1.5, "Robot"});
    pts.points.push_back({"M2", "Holder", {5, 6, 7, 8}, {0, 0, 1}, 2, ""});
    const auto s = encodePoints(pts);
    ASSERT_TRUE(s);
    const std::uint8_t* b = s->data() + 58;
    EXPECT_EQ(getBe(s->data() + 42, 8), 2u * 136u);
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(b)), "M1");
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(b + 64)), "Holder");
    EXPECT_EQ(b[96], 1);
    EXPECT_EQ(b[99], 4);
    EXPECT_FLOAT_EQ(getBeFloat(b + 100), 10.5f);
    EXPECT_FLOAT_EQ(getBeFloat(b + 108), 3.25f);
    EXPECT_FLOAT_EQ(getBeFloat(b + 112), 1.5f);  // the DIAMETER field carries the library's radius
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(b + 116)), "Robot");
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(b + 136)), "M2");
  }
  {  // TDATA: 70 bytes per item: name char[20], type u8, reserved u8, 12 floats
    IgtlTrackingData td;
    td.deviceName = "Tracker";
    td.items.push_back({"Marker3ToTracker", 2, someTransform()});
    const auto s = encodeTrackingData(td);
    ASSERT_TRUE(s);
    const std::uint8_t* b = s->data() + 58;
    EXPECT_EQ(getBe(s->data() + 42, 8), 70u);
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(b)), "Marker3ToTracker");
    EXPECT_EQ(b[20], 2);
    EXPECT_FLOAT_EQ(getBeFloat(b + 22 + 36), 12.5f);
  }
}

TEST(IgtlMessageRoundTrip, EveryTypeComesBackAsSent) {
  const auto t = decodeTransform(parseOne(*encodeTransform({"EndEffectorToRobot", someTransform(), 1765600000.25})));
  ASSERT_TRUE(t) << t.error();
  EXPECT_EQ(t->deviceName, "EndEffectorToRobot");
  EXPECT_LT((t->matrix - someTransform()).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_NEAR(t->timestamp, 1765600000.25, 1e-6);

  const auto s = decodeString(parseOne(*encodeString({"ACK_3", "PAUSE", 3})));
  ASSERT_TRUE(s) << s.error();
  EXPECT_EQ(s->deviceName, "ACK_3");
  EXPECT_EQ(s->text, "PAUSE");

  const auto st = decodeStatus(parseOne(*encodeStatus({"RobotStatus", 1, 42, "INSERTING", "moving", 0})));
  ASSERT_TRUE(st) << st.error();
  EXPECT_EQ(st->code, 1);
  EXPECT_EQ(st->subcode, 42);
  EXPECT_EQ(st->errorName, "INSERTING");
  EXPECT_EQ(st->text, "moving");

  IgtlPoints pts;
  pts.deviceName = "HolderMarkers";
  pts.points.push_back({std::string(64, 'n'), "G", {9, 8, 7, 6}, {1.25, 2.5, -3.75}, 0.5, "O"});
  const auto p = decodePoints(parseOne(*encodePoints(pts)));
  ASSERT_TRUE(p) << p.error();
  ASSERT_EQ(p->points.size(), 1u);
  EXPECT_EQ(p->points[0].name, std::string(64, 'n'));  // a full-length name has no NUL on the wire
  EXPECT_EQ(p->points[0].position, Eigen::Vector3d(1.25, 2.5, -3.75));
  EXPECT_EQ(p->points[0].rgba[2], 7);

  IgtlTrackingData td;
  td.deviceName = "Tracker";
  td.items.push_back({"Marker1ToTracker", 2, someTransform()});
  td.items.push_back({"Marker2ToTracker", 3, Eigen::Matrix4d::Identity()});
  const auto d = decodeTrackingData(parseOne(*encodeTrackingData(td)));
  ASSERT_TRUE(d) << d.error();
  ASSERT_EQ(d->items.size(), 2u);
  EXPECT_EQ(d->items[1].name, "Marker2ToTracker");
  EXPECT_LT((d->items[0].matrix - someTransform()).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(IgtlMessageRoundTrip, AStatusPackedByTheLibraryIsReadByUs) {
  igtl::StatusMessage::Pointer m = igtl::StatusMessage::New();
  m->SetDeviceName("Slicer");
  m->SetCode(igtl::StatusMessage::STATUS_NOT_READY);
  m->SetSubCode(7);
  m->SetErrorName("WAIT");
  m->SetStatusString("starting");
  m->Pack();
  const auto* p = static_cast<const std::uint8_t*>(m->GetPackPointer());
  const auto st = decodeStatus(parseOne({p, p + m->GetPackSize()}));
  ASSERT_TRUE(st) << st.error();
  EXPECT_EQ(st->code, static_cast<int>(IgtlStatusCode::notReady));
  EXPECT_EQ(st->errorName, "WAIT");
  EXPECT_EQ(st->text, "starting");
}

TEST(IgtlMessageErrors, WrongSizesAndTypesAreErrorsNotCrashes) {
  IgtlMessage m;
  m.header.type = "TRANSFORM";
  m.header.deviceName = "X";
  m.content.assign(40, 0);
  auto t = decodeTransform(m);
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().find("40 bytes, expected 48"), std::string::npos) << t.error();
  m.header.type = "STRING";
  m.content = {0, 3, 0, 200, 'a', 'b'};  // says 200 bytes, holds 2
  EXPECT_FALSE(decodeString(m));
  m.header.type = "POINT";
  m.content.assign(100, 0);
  EXPECT_FALSE(decodePoints(m));
  m.header.type = "STATUS";
  m.content.assign(30, 'x');  // no message text, no NUL at all
  const auto st = decodeStatus(m);
  ASSERT_TRUE(st) << st.error();
  EXPECT_EQ(st->text, "");
  EXPECT_FALSE(decodeTransform(m));  // a STATUS is not a TRANSFORM
  EXPECT_FALSE(encodeTransform({std::string(21, 'd'), Eigen::Matrix4d::Identity(), 0}));
  Eigen::Matrix4d bad = Eigen::Matrix4d::Identity();
  bad(0, 3) = std::nan("");
  EXPECT_FALSE(encodeTransform({"T", bad, 0}));
}

}  // namespace
}  // namespace needlesteer::io
