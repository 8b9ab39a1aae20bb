// Framing of a byte stream into OpenIGTLink messages: split delivery, bad CRC, oversized and garbage
// headers, truncation, and header version 2 (extended header + metadata) between version-1 messages.
#include <gtest/gtest.h>

#include "igtl_test_support.hpp"
#include "needlesteer/io/devices/igtl_message.hpp"
#include "needlesteer/io/devices/igtl_stream_parser.hpp"

namespace needlesteer::io {
namespace {

std::vector<std::uint8_t> transformBytes(const std::string& device, double x) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 3) = x;
  return *encodeTransform({device, m, 0});
}

std::vector<std::uint8_t> concat(std::initializer_list<std::vector<std::uint8_t>> parts) {
  std::vector<std::uint8_t> out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

double xOf(const IgtlMessage& m) { return decodeTransform(m).value().matrix(0, 3); }

TEST(IgtlStreamParser, DeliveredOneByteAtATimeGivesTheSameMessages) {
  const auto bytes = concat({transformBytes("A", 1), *encodeString({"CMD_1", "STOP", 3}), transformBytes("B", 2)});
  IgtlStreamParser parser;
  std::vector<IgtlMessage> got;
  for (std::uint8_t b : bytes) {
    parser.feed(&b, 1);
    while (auto m = parser.next()) got.push_back(*m);
  }
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].header.deviceName, "A");
  EXPECT_EQ(decodeString(got[1]).value().text, "STOP");
  EXPECT_DOUBLE_EQ(xOf(got[2]), 2.0);
  EXPECT_FALSE(parser.finish().has_value());
}

TEST(IgtlStreamParser, ABadCrcSkipsThatMessageAndKeepsTheStream) {
  auto bad = transformBytes("Bad", 5);
  bad[58 + 40] ^= 0x01;  // one bit of the body flipped
  const auto bytes = concat({transformBytes("A", 1), bad, transformBytes("B", 2)});
  IgtlStreamParser parser;
  parser.feed(bytes.data(), bytes.size());
  auto a = parser.next();
  auto b = parser.next();
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->header.deviceName, "A");
  EXPECT_EQ(b->header.deviceName, "B");
  EXPECT_FALSE(parser.next());
  EXPECT_FALSE(parser.failed());
  const auto why = parser.takeRejections();
  ASSERT_EQ(why.size(), 1u);
  EXPECT_NE(why[0].find("TRANSFORM 'Bad': CRC mismatch"), std::string::npos) << why[0];
}

TEST(IgtlStreamParser, AnOversizedBodyFailsTheStreamBeforeItIsBuffered) {
  auto huge = test::handMessage(1, "IMAGE", "Big", {});
  // Body size field (offset 42) set to 1 GiB without sending it.
  for (int i = 0; i < 8; ++i) huge[42 + i] = static_cast<std::uint8_t>(((1ULL << 30) >> (8 * (7 - i))) & 0xFF);
  IgtlStreamParser parser(IgtlParserOptions{1u << 20});
  const auto bytes = concat({transformBytes("A", 1), huge});
  parser.feed(bytes.data(), bytes.size());
  EXPECT_TRUE(parser.next());
  EXPECT_FALSE(parser.next());
  EXPECT_TRUE(parser.failed());
  EXPECT_NE(parser.failure().find("exceeds the limit of 1048576"), std::string::npos) << parser.failure();
  EXPECT_EQ(parser.buffered(), 0u);
}

// A body size near 2^64 would wrap header + body in size_t and look "complete": whatever the options
// allow, no body above 1 GiB is accepted.
TEST(IgtlStreamParser, ABodySizeThatWouldWrapIsRefusedWhateverTheOptions) {
  auto huge = test::handMessage(1, "IMAGE", "Big", {});
  const std::uint64_t size = ~0ULL - 10;  // + 58 header bytes wraps to 47
  for (int i = 0; i < 8; ++i) huge[42 + i] = static_cast<std::uint8_t>((size >> (8 * (7 - i))) & 0xFF);
  IgtlStreamParser parser(IgtlParserOptions{~0ULL});
  const auto bytes = concat({huge, transformBytes("A", 1)});
  parser.feed(bytes.data(), bytes.size());
  EXPECT_FALSE(parser.next());
  EXPECT_TRUE(parser.failed());
  EXPECT_NE(parser.failure().find("exceeds the limit of 1073741824"), std::string::npos) << parser.failure();
}

TEST(IgtlStreamParser, GarbageWhereAHeaderBelongsFailsTheStream) {
  std::vector<std::uint8_t> garbage(80, 0xFF);
  IgtlStreamParser parser;
  parser.feed(garbage.data(), garbage.size());
  EXPECT_FALSE(parser.next());
  EXPECT_TRUE(parser.failed());
  IgtlStreamParser parser2;
  auto noType = test::handMessage(1, std::string("\x01TRANSFORM", 10), "A", std::vector<std::uint8_t>(48, 0));
  parser2.feed(noType.data(), noType.size());
  EXPECT_FALSE(parser2.next());
  EXPECT_TRUE(parser2.failed());
}

TEST(IgtlStreamParser, ATruncatedMessageAtTheEndIsReported) {
  const auto t = transformBytes("A", 1);
  IgtlStreamParser parser;
  parser.feed(t.data(), 70);
  EXPECT_FALSE(parser.next());
  const auto why = parser.finish();
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("70 bytes"), std::string::npos) << *why;
}

TEST(IgtlStreamParser, HeaderVersion2ContentAndMetadataAreReadAndTheStreamStaysInStep) {
  // A STATUS as OpenIGTLink 3 (3D Slicer) sends it on connecting: header version 2, extended header,
  // content, then metadata; between two version-1 messages.
  const auto v1Status = *encodeStatus({"Slicer", 1, 0, "", "connected", 0});
  const std::vector<std::uint8_t> content(v1Status.begin() + 58, v1Status.end());
  const auto body = test::version2Body(content, 77, {{"Units", "mm"}, {"Source", "Slicer 5"}});
  const auto v2 = test::handMessage(2, "STATUS", "Slicer", body);
  const auto bytes = concat({transformBytes("A", 1), v2, transformBytes("B", 2)});
  IgtlStreamParser parser;
  parser.feed(bytes.data(), bytes.size());
  auto a = parser.next();
  auto s = parser.next();
  auto b = parser.next();
  ASSERT_TRUE(a && s && b) << parser.failure();
  EXPECT_EQ(s->header.version, 2);
  EXPECT_EQ(s->messageId, 77u);
  const auto st = decodeStatus(*s);
  ASSERT_TRUE(st) << st.error();
  EXPECT_EQ(st->text, "connected");
  ASSERT_EQ(s->metadata.size(), 2u);
  EXPECT_EQ(s->metadata[0], (std::pair<std::string, std::string>{"Units", "mm"}));
  EXPECT_EQ(s->metadata[1], (std::pair<std::string, std::string>{"Source", "Slicer 5"}));
  EXPECT_DOUBLE_EQ(xOf(*b), 2.0);
}

TEST(IgtlStreamParser, AVersion2TransformDecodesLikeVersion1) {
  const auto v1 = transformBytes("T", 7.5);
  const std::vector<std::uint8_t> content(v1.begin() + 58, v1.end());
  const auto v2 = test::handMessage(2, "TRANSFORM", "T", test::version2Body(content, 1, {}));
  IgtlStreamParser parser;
  parser.feed(v2.data(), v2.size());
  auto m = parser.next();
  ASSERT_TRUE(m);
  EXPECT_EQ(m->content.size(), 48u);
  EXPECT_DOUBLE_EQ(xOf(*m), 7.5);
}

TEST(IgtlStreamParser, AnInconsistentExtendedHeaderSkipsOnlyThatMessage) {
  auto body = test::version2Body(std::vector<std::uint8_t>(48, 0), 1, {});
  body[4] = 0x7F;  // metadata size far beyond the body
  const auto v2 = test::handMessage(2, "TRANSFORM", "T", body);
  const auto bytes = concat({v2, transformBytes("B", 3)});
  IgtlStreamParser parser;
  parser.feed(bytes.data(), bytes.size());
  auto b = parser.next();
  ASSERT_TRUE(b);
  EXPECT_EQ(b->header.deviceName, "B");
  EXPECT_EQ(parser.rejected(), 1u);
  EXPECT_NE(parser.takeRejections().at(0).find("inconsistent version-2 extended header"), std::string::npos);
}

}  // namespace
}  // namespace needlesteer::io
