#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "dsaa/radar/protocol.hpp"

using namespace dsaa::radar;

namespace {

Plot make_plot(uint32_t id) {
  Plot p;
  p.plot_id = id;
  p.sample_time_ns = 1'700'000'000'000'000'000LL + id;
  p.range_m = 1230.0 + 20.0 * id;
  p.azimuth_rad = -0.5 + 0.01 * id;
  p.elevation_rad = 0.05;
  p.range_rate_mps = -45.5;
  p.snr_db = 17.25;
  p.range_sigma_m = 7.6;
  p.azimuth_sigma_rad = 0.0297;
  p.elevation_sigma_rad = 0.0297;
  p.range_rate_sigma_mps = 1.0;
  return p;
}

PlotBatch make_batch(uint32_t scan, std::size_t n) {
  PlotBatch b;
  b.scan_id = scan;
  b.scan_start_ns = 1'700'000'000'000'000'000LL;
  b.scan_end_ns = b.scan_start_ns + 1'000'000'000LL;
  for (std::size_t i = 0; i < n; ++i) b.plots.push_back(make_plot(static_cast<uint32_t>(i + 1)));
  return b;
}

Status make_status() {
  Status s;
  s.radar_time_ns = 1'700'000'000'500'000'000LL;
  s.state = RadarState::Scanning;
  s.transmitting = true;
  s.scan_period_s = 1.0;
  s.scans_completed = 42;
  s.fault_bits = 0;
  return s;
}

void append(std::vector<uint8_t>& a, const std::vector<uint8_t>& b) { a.insert(a.end(), b.begin(), b.end()); }

struct Collected {
  std::vector<Frame> frames;
  std::vector<DecodeError> errors;
};

Collected decode_all(const std::vector<uint8_t>& bytes, std::size_t chunk = 0, bool finish = true) {
  StreamDecoder d;
  Collected c;
  const std::size_t step = chunk == 0 ? bytes.size() : chunk;
  for (std::size_t off = 0; off < bytes.size(); off += step) {
    d.feed(bytes.data() + off, std::min(step, bytes.size() - off));
    for (int guard = 0; guard < 100000; ++guard) {
      auto r = d.next();
      if (!r) break;
      if (auto* f = std::get_if<Frame>(&*r)) c.frames.push_back(*f);
      else c.errors.push_back(std::get<DecodeError>(*r));
    }
  }
  if (finish) {
    if (auto e = d.finish()) c.errors.push_back(*e);
  }
  return c;
}

void put_u32(std::vector<uint8_t>& f, std::size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) f[at + i] = static_cast<uint8_t>(v >> (8 * i));
}
// Recomputes the header CRC after a deliberate header edit, so only the edited field is wrong.
void fix_header_crc(std::vector<uint8_t>& f) { put_u32(f, 16, crc32(f.data(), 16)); }
void fix_payload_crc(std::vector<uint8_t>& f) {
  const std::size_t len = f.size() - kHeaderSize - kTrailerSize;
  put_u32(f, kHeaderSize + len, crc32(f.data() + kHeaderSize, len));
}

}  // namespace

// Published check value of CRC-32/ISO-HDLC (zlib's crc32): "123456789" -> 0xCBF43926.
TEST(RadarProtocol, Crc32CheckValue) {
  const std::string s = "123456789";
  EXPECT_EQ(crc32(reinterpret_cast<const uint8_t*>(s.data()), s.size()), 0xCBF43926u);
  EXPECT_EQ(crc32(nullptr, 0), 0u);
  // Continuation over split input equals the whole.
  const auto* p = reinterpret_cast<const uint8_t*>(s.data());
  EXPECT_EQ(crc32(p + 4, 5, crc32(p, 4)), 0xCBF43926u);
}

// Byte layout by hand (docs/radar_protocol.md): little-endian header fields.
TEST(RadarProtocol, HeaderLayout) {
  const auto f = encode(make_status(), 0x01020304u);
  ASSERT_EQ(f.size(), kHeaderSize + kStatusSize + kTrailerSize);
  EXPECT_EQ(f[0], 'D');
  EXPECT_EQ(f[1], 'S');
  EXPECT_EQ(f[2], 'R');
  EXPECT_EQ(f[3], 'P');
  EXPECT_EQ(f[4], 1);  // version
  EXPECT_EQ(f[5], 2);  // status
  EXPECT_EQ(f[6], 0);
  EXPECT_EQ(f[7], 0);
  EXPECT_EQ(f[8], 24);  // payload_length 24, little-endian
  EXPECT_EQ(f[9], 0);
  EXPECT_EQ(f[12], 0x04);  // sequence, little-endian
  EXPECT_EQ(f[15], 0x01);
  // scan_period_s = 1.0f is 0x3F800000 at payload offset 12.
  EXPECT_EQ(f[kHeaderSize + 12], 0x00);
  EXPECT_EQ(f[kHeaderSize + 15], 0x3F);
  // Plot batch size: 24 + 48 per plot.
  EXPECT_EQ(encode(make_batch(1, 3), 1).size(), kHeaderSize + 24 + 3 * 48 + kTrailerSize);
}

TEST(RadarProtocol, RoundTripBatchAndStatus) {
  std::vector<uint8_t> s;
  append(s, encode(make_batch(7, 5), 1));
  append(s, encode(make_status(), 2));
  append(s, encode(make_batch(8, 0), 3));
  const auto c = decode_all(s);
  ASSERT_TRUE(c.errors.empty());
  ASSERT_EQ(c.frames.size(), 3u);
  EXPECT_EQ(c.frames[0].sequence, 1u);
  const auto& b = std::get<PlotBatch>(c.frames[0].message);
  EXPECT_EQ(b.scan_id, 7u);
  EXPECT_EQ(b.scan_end_ns - b.scan_start_ns, 1'000'000'000LL);
  ASSERT_EQ(b.plots.size(), 5u);
  const Plot ref = make_plot(3);
  const Plot& p = b.plots[2];
  EXPECT_EQ(p.plot_id, 3u);
  EXPECT_EQ(p.sample_time_ns, ref.sample_time_ns);
  EXPECT_NEAR(p.range_m, ref.range_m, 1e-3);            // binary32: ~1e-4 m at 1.3 km
  EXPECT_NEAR(p.azimuth_rad, ref.azimuth_rad, 1e-7);
  EXPECT_NEAR(p.elevation_rad, ref.elevation_rad, 1e-7);
  EXPECT_NEAR(p.range_rate_mps, ref.range_rate_mps, 1e-5);
  EXPECT_NEAR(p.snr_db, ref.snr_db, 1e-5);
  EXPECT_NEAR(p.azimuth_sigma_rad, ref.azimuth_sigma_rad, 1e-8);
  const auto& st = std::get<Status>(c.frames[1].message);
  EXPECT_EQ(st.state, RadarState::Scanning);
  EXPECT_TRUE(st.transmitting);
  EXPECT_EQ(st.scans_completed, 42u);
  EXPECT_TRUE(std::get<PlotBatch>(c.frames[2].message).plots.empty());
}

TEST(RadarProtocol, ByteAtATimeEqualsWhole) {
  std::vector<uint8_t> s;
  for (uint32_t i = 1; i <= 4; ++i) append(s, encode(make_batch(i, i), i));
  const auto c = decode_all(s, 1);
  EXPECT_TRUE(c.errors.empty());
  ASSERT_EQ(c.frames.size(), 4u);
  EXPECT_EQ(std::get<PlotBatch>(c.frames[3].message).plots.size(), 4u);
}

TEST(RadarProtocol, EncoderRejectsInvalidMessages) {
  PlotBatch b = make_batch(1, 1);
  b.plots[0].range_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(encode(b, 1), std::invalid_argument);
  EXPECT_THROW(encode(make_batch(1, kMaxPlotsPerBatch + 1), 1), std::invalid_argument);
  Status s = make_status();
  s.scan_period_s = 0;
  EXPECT_THROW(encode(s, 1), std::invalid_argument);
  EXPECT_NO_THROW(encode(make_batch(1, kMaxPlotsPerBatch), 1));
}

TEST(RadarProtocol, GarbageBeforeFrameIsReportedOnceThenFrameDecodes) {
  std::vector<uint8_t> s = {0x00, 0xFF, 'D', 'S', 0x13, 'D', 0x37, 0x42};
  append(s, encode(make_status(), 9));
  const auto c = decode_all(s, 3);
  ASSERT_EQ(c.errors.size(), 1u);
  EXPECT_EQ(c.errors[0].kind, FrameError::BadMagic);
  EXPECT_EQ(c.errors[0].bytes_skipped, 8u);
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(c.frames[0].sequence, 9u);
}

// A bad frame followed by a good one (sequence 2): exactly one error of `kind`, whose reason
// contains `reason_part`, and the good frame still decodes, whole and in chunks.
static void expect_rejected_then_recovered(const std::vector<uint8_t>& bad, FrameError kind, const std::string& reason_part = "") {
  std::vector<uint8_t> s = bad;
  append(s, encode(make_batch(2, 1), 2));
  for (std::size_t chunk : {std::size_t{0}, std::size_t{5}}) {
    const auto c = decode_all(s, chunk);
    ASSERT_EQ(c.errors.size(), 1u) << to_string(kind) << " chunk " << chunk;
    EXPECT_EQ(c.errors[0].kind, kind) << c.errors[0].reason;
    EXPECT_NE(c.errors[0].reason.find(reason_part), std::string::npos) << c.errors[0].reason;
    ASSERT_EQ(c.frames.size(), 1u);
    EXPECT_EQ(c.frames[0].sequence, 2u);
  }
}

TEST(RadarProtocol, BadVersion) {
  auto bad = encode(make_status(), 1);
  bad[4] = 2;
  fix_header_crc(bad);
  expect_rejected_then_recovered(bad, FrameError::BadVersion, "version 2");
}

TEST(RadarProtocol, BadType) {
  auto bad = encode(make_status(), 1);
  bad[5] = 9;
  fix_header_crc(bad);
  expect_rejected_then_recovered(bad, FrameError::BadType, "message type 9");
}

TEST(RadarProtocol, OversizedFrameIsRejectedWithoutWaitingForItsPayload) {
  auto bad = encode(make_batch(1, 2), 1);
  put_u32(bad, 8, 0x00FFFFF0u);  // announces ~16 MB
  fix_header_crc(bad);
  expect_rejected_then_recovered(bad, FrameError::BadLength, "oversized");
}

TEST(RadarProtocol, LengthInconsistentWithType) {
  auto bad = encode(make_status(), 1);
  put_u32(bad, 8, 28);  // a status is exactly 24 bytes
  fix_header_crc(bad);
  expect_rejected_then_recovered(bad, FrameError::BadLength, "payload_length 28");
}

TEST(RadarProtocol, HeaderChecksum) {
  auto bad = encode(make_status(), 1);
  bad[13] ^= 0x01;  // sequence bit flip, header CRC not fixed
  expect_rejected_then_recovered(bad, FrameError::HeaderChecksum);
}

TEST(RadarProtocol, PayloadChecksum) {
  auto bad = encode(make_batch(1, 3), 1);
  bad[kHeaderSize + 40] ^= 0x80;
  expect_rejected_then_recovered(bad, FrameError::PayloadChecksum, "seq 1");
}

TEST(RadarProtocol, TruncatedFrameFollowedByValidFrame) {
  auto full = encode(make_batch(1, 4), 1);
  std::vector<uint8_t> s(full.begin(), full.begin() + 100);  // cut inside the payload
  append(s, encode(make_batch(2, 1), 2));
  append(s, encode(make_status(), 3));
  for (std::size_t chunk : {std::size_t{0}, std::size_t{1}, std::size_t{7}}) {
    const auto c = decode_all(s, chunk);
    ASSERT_EQ(c.errors.size(), 1u) << "chunk " << chunk;
    EXPECT_EQ(c.errors[0].kind, FrameError::Truncated);
    EXPECT_EQ(c.errors[0].bytes_skipped, 100u);
    ASSERT_EQ(c.frames.size(), 2u) << "chunk " << chunk;
    EXPECT_EQ(c.frames[0].sequence, 2u);
    EXPECT_EQ(c.frames[1].sequence, 3u);
  }
}

TEST(RadarProtocol, TruncatedHeaderFollowedByValidFrame) {
  auto full = encode(make_status(), 1);
  std::vector<uint8_t> s(full.begin(), full.begin() + 10);  // cut inside the header
  append(s, encode(make_status(), 2));
  const auto c = decode_all(s);
  // The 10 bytes plus the next frame's start fail the header CRC; the next frame is found.
  ASSERT_EQ(c.errors.size(), 1u);
  EXPECT_EQ(c.errors[0].kind, FrameError::HeaderChecksum);
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(c.frames[0].sequence, 2u);
}

TEST(RadarProtocol, StreamEndingInsideFrameIsTruncated) {
  auto full = encode(make_batch(1, 2), 1);
  std::vector<uint8_t> s(full.begin(), full.end() - 5);
  const auto c = decode_all(s);
  ASSERT_EQ(c.errors.size(), 1u);
  EXPECT_EQ(c.errors[0].kind, FrameError::Truncated);
  EXPECT_TRUE(c.frames.empty());
}

TEST(RadarProtocol, NaNAndOutOfRangeFieldsNamed) {
  struct Case {
    void (*edit)(Plot&);
    const char* field;
  };
  const Case cases[] = {
      {[](Plot& p) { p.range_m = std::nan(""); }, "range_m"},
      {[](Plot& p) { p.range_m = 25000; }, "range_m"},
      {[](Plot& p) { p.azimuth_rad = 4.0; }, "azimuth_rad"},
      {[](Plot& p) { p.elevation_rad = -1.7; }, "elevation_rad"},
      {[](Plot& p) { p.range_rate_mps = std::numeric_limits<double>::infinity(); }, "range_rate_mps"},
      {[](Plot& p) { p.snr_db = 95; }, "snr_db"},
      {[](Plot& p) { p.range_sigma_m = 0; }, "range_sigma_m"},
      {[](Plot& p) { p.azimuth_sigma_rad = 0.6; }, "azimuth_sigma_rad"},
      {[](Plot& p) { p.elevation_sigma_rad = -0.1; }, "elevation_sigma_rad"},
      {[](Plot& p) { p.range_rate_sigma_mps = std::nan(""); }, "range_rate_sigma_mps"},
      {[](Plot& p) { p.sample_time_ns = -1; }, "sample_time_ns"},
  };
  for (const Case& k : cases) {
    // Encode a valid frame, then overwrite the plot in the payload so the sender-side check
    // is bypassed, exactly as a faulty radar would.
    PlotBatch b = make_batch(1, 2);
    auto f = encode(b, 1);
    Plot bad = b.plots[1];
    k.edit(bad);
    // Build the plot bytes manually (little-endian, binary32) at plot index 1.
    std::size_t at = kHeaderSize + kPlotBatchFixedSize + kPlotSize;
    auto w32 = [&](uint32_t v) { put_u32(f, at, v); at += 4; };
    auto wf = [&](double v) { float x = static_cast<float>(v); uint32_t u; std::memcpy(&u, &x, 4); w32(u); };
    w32(bad.plot_id);
    w32(static_cast<uint32_t>(static_cast<uint64_t>(bad.sample_time_ns)));
    w32(static_cast<uint32_t>(static_cast<uint64_t>(bad.sample_time_ns) >> 32));
    for (double v : {bad.range_m, bad.azimuth_rad, bad.elevation_rad, bad.range_rate_mps, bad.snr_db,
                     bad.range_sigma_m, bad.azimuth_sigma_rad, bad.elevation_sigma_rad, bad.range_rate_sigma_mps}) {
      wf(v);
    }
    fix_payload_crc(f);
    append(f, encode(make_status(), 2));
    const auto c = decode_all(f);
    ASSERT_EQ(c.errors.size(), 1u) << k.field;
    EXPECT_EQ(c.errors[0].kind, FrameError::BadField) << k.field;
    EXPECT_NE(c.errors[0].reason.find(std::string("plot 1: ") + k.field), std::string::npos) << c.errors[0].reason;
    ASSERT_EQ(c.frames.size(), 1u) << k.field;  // the status after it still decodes
    EXPECT_EQ(c.frames[0].sequence, 2u);
  }
}

TEST(RadarProtocol, BadStatusFields) {
  auto f = encode(make_status(), 1);
  f[kHeaderSize + 8] = 7;  // state 7
  fix_payload_crc(f);
  const auto c = decode_all(f);
  ASSERT_EQ(c.errors.size(), 1u);
  EXPECT_EQ(c.errors[0].kind, FrameError::BadField);
  EXPECT_NE(c.errors[0].reason.find("state = 7"), std::string::npos);
}

TEST(RadarProtocol, PlotCountMismatchIsBadField) {
  auto f = encode(make_batch(1, 2), 1);
  f[kHeaderSize + 20] = 3;  // plot_count 3 but payload holds 2
  fix_payload_crc(f);
  const auto c = decode_all(f);
  ASSERT_EQ(c.errors.size(), 1u);
  EXPECT_EQ(c.errors[0].kind, FrameError::BadField);
}

// Random garbage, random bit flips and random cuts: never crashes, the buffer stays bounded,
// and every valid frame that was not damaged is still decoded.
TEST(RadarProtocol, FuzzNeverCrashesAndRecoversIntactFrames) {
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int round = 0; round < 200; ++round) {
    std::vector<uint8_t> s;
    int intact = 0;
    for (int k = 0; k < 12; ++k) {
      const int what = byte(rng) % 5;
      std::vector<uint8_t> f = encode(make_batch(static_cast<uint32_t>(k), static_cast<std::size_t>(byte(rng) % 6)),
                                      static_cast<uint32_t>(k));
      if (what == 0) {  // garbage run
        const int n = byte(rng) % 300;
        for (int i = 0; i < n; ++i) s.push_back(static_cast<uint8_t>(byte(rng)));
      } else if (what == 1) {  // bit flip anywhere
        f[static_cast<std::size_t>(byte(rng)) % f.size()] ^= static_cast<uint8_t>(1u << (byte(rng) % 8));
        append(s, f);
      } else if (what == 2) {  // cut
        f.resize(static_cast<std::size_t>(byte(rng)) % f.size());
        append(s, f);
      } else {
        append(s, f);
        ++intact;
      }
    }
    append(s, encode(make_status(), 999));  // a final good frame always decodes
    ++intact;
    StreamDecoder d;
    std::size_t frames = 0;
    const std::size_t chunk = 1 + static_cast<std::size_t>(byte(rng) % 64);
    for (std::size_t off = 0; off < s.size(); off += chunk) {
      d.feed(s.data() + off, std::min(chunk, s.size() - off));
      for (int guard = 0; guard < 10000; ++guard) {
        auto r = d.next();
        if (!r) break;
        if (std::holds_alternative<Frame>(*r)) ++frames;
      }
      ASSERT_LE(d.buffered(), kHeaderSize + kMaxPayloadSize + kTrailerSize + 4096 + chunk);
    }
    d.finish();
    // Intact frames can only be lost when a preceding cut frame swallowed them... which the
    // truncation check prevents; garbage can not fake a CRC-valid header in practice.
    EXPECT_GE(frames, static_cast<std::size_t>(intact)) << "round " << round;
  }
}

// Pure random bytes: no frames, no crash, errors reported.
TEST(RadarProtocol, PureGarbage) {
  std::mt19937 rng(7);
  std::vector<uint8_t> s(100000);
  for (auto& b : s) b = static_cast<uint8_t>(rng());
  const auto c = decode_all(s, 1000);
  EXPECT_TRUE(c.frames.empty());
  EXPECT_FALSE(c.errors.empty());
  for (const auto& e : c.errors) EXPECT_NE(e.kind, FrameError::BadField);
}

TEST(RadarProtocol, ErrorNames) {
  EXPECT_STREQ(to_string(FrameError::BadMagic), "bad_magic");
  EXPECT_STREQ(to_string(FrameError::PayloadChecksum), "payload_checksum");
  EXPECT_STREQ(to_string(FrameError::Truncated), "truncated");
}

// Found by fuzz_radar (tests/fuzz, docs/fuzzing.md): a complete, CRC-valid status frame whose
// last 12 bytes start a CRC-valid header (of a bad version). Read in one piece the header was
// seen inside the frame and the frame called truncated; read 13 bytes at a time the frame was
// complete before the header could be checked, and was decoded. Only a header lying wholly
// inside the frame now counts, so the result no longer depends on the read size.
TEST(RadarProtocol, FuzzFoundResultDoesNotDependOnReadSize) {
  const std::vector<uint8_t> s = {
      0x44, 0x53, 0x52, 0x50, 0x01, 0x02, 0x00, 0x00, 0x18, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x77, 0xff, 0xd4,
      0x92, 0x5b, 0x07, 0x00, 0x00, 0x00, 0x00, 0x02, 0x01, 0x00, 0x00, 0x00, 0x00, 0x80, 0x07, 0x00, 0x00, 0x44, 0x53,
      0x52, 0x50, 0x5a, 0xf8, 0xff, 0xff, 0x68, 0x1e, 0xac, 0xaa, 0xff, 0x00, 0x00, 0x00, 0xf7, 0xa4, 0x18, 0xb5};
  for (std::size_t chunk : {std::size_t{0}, std::size_t{1}, std::size_t{13}, std::size_t{47}}) {
    const auto c = decode_all(s, chunk);
    ASSERT_EQ(c.frames.size(), 1u) << "chunk " << chunk;
    EXPECT_EQ(c.frames[0].sequence, 1u);
    ASSERT_EQ(c.errors.size(), 1u) << "chunk " << chunk;  // the 8 bytes after the frame
    EXPECT_EQ(c.errors[0].kind, FrameError::BadMagic);
  }
}
