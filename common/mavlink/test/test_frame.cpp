// Streaming parser: chunking, resynchronisation after garbage and corruption, reasons.
#include "dsaa/mavlink/frame.hpp"
#include "dsaa/mavlink/crc.hpp"
#include "dsaa/mavlink/messages.hpp"

#include <gtest/gtest.h>

#include "vectors.hpp"

using namespace dsaa::mavlink;
using dsaa::mavlink::test::from_hex;

namespace {
struct Tally {
  std::vector<Frame> frames;
  std::vector<ParseEvent> errors;
  void add(std::vector<ParseEvent> evs) {
    for (auto& e : evs) {
      if (e.frame) frames.push_back(*e.frame);
      else errors.push_back(e);
    }
  }
};
Bytes cat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}
}  // namespace

TEST(MavlinkFrame, TruncatedLengthKeepsOneByte) {
  EXPECT_EQ(truncated_length(Bytes{0, 0, 0}), 1u);
  EXPECT_EQ(truncated_length(Bytes{1, 0, 2, 0, 0}), 3u);
  EXPECT_EQ(truncated_length(Bytes{1, 2}), 2u);
}

TEST(MavlinkFrame, HeaderFieldsAndSequence) {
  Encoder e(7, 42);
  Heartbeat hb;
  const Bytes a = e.encode(hb), b = e.encode(hb);
  EXPECT_EQ(a[0], 0xFD);
  EXPECT_EQ(a[4], 0);
  EXPECT_EQ(b[4], 1);
  EXPECT_EQ(a[5], 7);
  EXPECT_EQ(a[6], 42);
  Encoder wrap(1, 1);
  for (int i = 0; i < 256; ++i) wrap.encode(hb);
  EXPECT_EQ(wrap.next_seq(), 0);  // 8-bit sequence wraps
}

TEST(MavlinkFrame, EncoderRejectsUnknownIdAndOversize) {
  Encoder e(1, 1);
  EXPECT_THROW(e.encode(2, Bytes(5, 1)), std::invalid_argument);
  EXPECT_THROW(e.encode(0, Bytes(10, 1)), std::invalid_argument);
}

TEST(MavlinkFrame, ByteAtATimeWithGarbage) {
  const Bytes stream = cat({Bytes{0x00, 0x55, 0xFE}, from_hex(test::kHeartbeat), Bytes{0x11, 0x22},
                            from_hex(test::kCommandLong), from_hex(test::kCollision)});
  Parser p;
  Tally t;
  for (uint8_t b : stream) t.add(p.feed(&b, 1));
  t.add(p.flush());
  ASSERT_EQ(t.frames.size(), 3u);
  EXPECT_EQ(t.frames[0].msgid, 0u);
  EXPECT_EQ(t.frames[1].msgid, 76u);
  EXPECT_EQ(t.frames[1].sysid, 255);
  EXPECT_EQ(t.frames[1].seq, 3);
  EXPECT_EQ(t.frames[2].msgid, 247u);
  EXPECT_EQ(t.frames[2].raw, from_hex(test::kCollision));
  ASSERT_EQ(t.errors.size(), 2u);
  EXPECT_EQ(t.errors[0].error, ParseError::kGarbage);
  EXPECT_EQ(t.errors[0].dropped_bytes, 3u);
  EXPECT_EQ(t.errors[1].dropped_bytes, 2u);
}

TEST(MavlinkFrame, CorruptFrameIsReportedAndNextFrameFound) {
  Bytes bad = from_hex(test::kAttitude);
  bad[15] ^= 0x01;  // flip a payload bit
  Parser p;
  Tally t;
  t.add(p.feed(cat({bad, from_hex(test::kHeartbeat)})));
  t.add(p.flush());
  ASSERT_EQ(t.frames.size(), 1u);
  EXPECT_EQ(t.frames[0].msgid, 0u);
  ASSERT_GE(t.errors.size(), 1u);
  EXPECT_EQ(t.errors[0].error, ParseError::kBadChecksum);
  EXPECT_NE(t.errors[0].reason.find("ATTITUDE"), std::string::npos) << t.errors[0].reason;
}

TEST(MavlinkFrame, WrongCrcExtraIsBadChecksum) {
  // A HEARTBEAT header with its CRC computed without CRC_EXTRA must fail.
  Bytes f = from_hex(test::kHeartbeat);
  f[f.size() - 2] ^= 0xFF;
  Parser p;
  auto ev = p.feed(f);
  auto tail = p.flush();
  ASSERT_FALSE(ev.empty());
  EXPECT_EQ(ev[0].error, ParseError::kBadChecksum);
}

TEST(MavlinkFrame, UnknownIdUnsupportedFlagsAndLength) {
  Bytes unknown = from_hex(test::kHeartbeat);
  unknown[7] = 2;  // SYSTEM_TIME: not in the table
  Bytes flags = from_hex(test::kHeartbeat);
  flags[2] = 0x02;
  Bytes longer = from_hex(test::kHeartbeat);
  longer[1] = 20;  // HEARTBEAT is at most 9 bytes
  // A HEARTBEAT with payload length 0 and a correct CRC (fuzz finding, tests/fuzz/mavlink).
  Bytes empty = {0xfd, 0x00, 0x00, 0x00, 0x2e, 0x40, 0xfd, 0x00, 0x00, 0x00};
  uint16_t crc = crc_calculate(empty.data() + 1, empty.size() - 1);
  crc = crc_accumulate(message_info(0)->crc_extra, crc);
  empty.push_back(static_cast<uint8_t>(crc));
  empty.push_back(static_cast<uint8_t>(crc >> 8));
  for (const auto& [frame, kind] : {std::pair{unknown, ParseError::kUnknownMessage},
                                    std::pair{flags, ParseError::kUnsupportedFlags},
                                    std::pair{longer, ParseError::kLengthTooLong},
                                    std::pair{empty, ParseError::kEmptyPayload}}) {
    Parser p;
    auto ev = p.feed(frame);
    ASSERT_FALSE(ev.empty());
    EXPECT_EQ(ev[0].error, kind) << ev[0].reason;
    EXPECT_FALSE(ev[0].reason.empty());
  }
}

TEST(MavlinkFrame, FlushReportsPartialFrame) {
  Bytes f = from_hex(test::kAttitude);
  f.resize(20);
  Parser p;
  EXPECT_TRUE(p.feed(f).empty());
  auto ev = p.flush();
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].error, ParseError::kTruncated);
  EXPECT_EQ(ev[0].dropped_bytes, 20u);
  EXPECT_TRUE(p.flush().empty());
}

TEST(MavlinkFrame, SignedFrameParsed) {
  Parser p;
  auto ev = p.feed(from_hex(test::kCommandLongSigned));
  ASSERT_EQ(ev.size(), 1u);
  ASSERT_TRUE(ev[0].frame);
  ASSERT_TRUE(ev[0].frame->signature);
  EXPECT_EQ(ev[0].frame->signature->link_id, 5);
  EXPECT_EQ(ev[0].frame->signature->timestamp, 123456789000ULL);
}
