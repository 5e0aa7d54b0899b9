#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dsaa/can/codec.hpp"

using namespace dsaa::can;

namespace {

// A random in-range value for every payload signal of f (NaN for some "none" signals).
Values random_values(const FrameDef& f, std::mt19937& rng) {
  Values v{};
  for (size_t i = 0; i + 2 < f.signals.size(); ++i) {
    const auto& s = f.signals[i];
    std::uniform_real_distribution<double> d(s.min, s.max);
    v[i] = s.has_none && rng() % 5 == 0 ? std::nan("") : d(rng);
    if (s.scale == 1 && s.offset == 0) v[i] = std::round(v[i]);
  }
  return v;
}

}  // namespace

TEST(CanCrc, CheckValueOfSaeJ1850) {
  const uint8_t s[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc8_j1850(s, 9), 0x4B);
}

TEST(CanBits, IntelOrderAcrossBytes) {
  std::array<uint8_t, 8> d{};
  set_bits(d, 4, 12, 0xABC);
  EXPECT_EQ(d[0], 0xC0);
  EXPECT_EQ(d[1], 0xAB);
  EXPECT_EQ(get_bits(d, 4, 12), 0xABCu);
  set_bits(d, 0, 64, 0x0123456789ABCDEFULL);
  EXPECT_EQ(d[0], 0xEF);
  EXPECT_EQ(d[7], 0x01);
}

TEST(CanCodec, EveryFrameRoundTripsBitExact) {
  std::mt19937 rng(3);
  for (const auto& f : catalogue()) {
    for (int k = 0; k < 200; ++k) {
      const Values v = random_values(f, rng);
      Frame a;
      ASSERT_EQ(encode(f, v, static_cast<uint8_t>(k), a), "") << f.name;
      EXPECT_EQ(a.id, f.id);
      EXPECT_EQ(a.dlc, 8);
      const Decoded d = decode(a);
      ASSERT_EQ(d.reject, Reject::kNone) << d.detail;
      EXPECT_EQ(d.counter, k % 16);
      for (size_t i = 0; i + 2 < f.signals.size(); ++i) {
        const auto& s = f.signals[i];
        if (std::isnan(v[i])) {
          EXPECT_TRUE(std::isnan(d.values[i])) << f.name << "." << s.name;
        } else {
          EXPECT_NEAR(d.values[i], v[i], s.scale / 2 + 1e-9 * std::abs(v[i])) << f.name << "." << s.name;
        }
      }
      // Re-encoding the decoded values gives the same bytes: the codec is bit-exact.
      Frame b;
      ASSERT_EQ(encode(f, d.values, d.counter, b), "");
      EXPECT_EQ(a.data, b.data) << f.name;
    }
  }
}

TEST(CanCodec, RangeErrorNamesTheField) {
  const FrameDef& att = *find_frame(id::kNavAtt);
  Frame out;
  EXPECT_EQ(encode(att, {1.0, 2.0, 0.0}, 0, out), "NAV_ATT.Pitch = 2 rad outside [-1.5708, 1.5708]");
  EXPECT_EQ(encode(att, {std::nan(""), 0.0, 0.0}, 0, out), "NAV_ATT.Heading is not finite (nan)");
  // A saturating signal is sent at its limit; a "none" signal carries NaN.
  const FrameDef& threat = *find_frame(id::kThreat);
  ASSERT_EQ(encode(threat, {0, 2, 1, 42, std::nan(""), 1e6}, 0, out), "");
  const Decoded d = decode(out);
  ASSERT_EQ(d.reject, Reject::kNone);
  EXPECT_TRUE(std::isnan(d.values[4]));
  EXPECT_EQ(d.values[5], 16383);
}

TEST(CanCodec, RejectsEachBadFrameWithItsReason) {
  Frame good;
  ASSERT_EQ(encode(*find_frame(id::kNavVel), {1, 2, 3}, 5, good), "");
  Frame f = good;
  f.dlc = 6;
  EXPECT_EQ(decode(f).reject, Reject::kWrongDlc);
  EXPECT_EQ(decode(f).detail, "NAV_VEL (0x103) has DLC 6, expected 8");
  f = good;
  f.data[2] ^= 0x01;
  EXPECT_EQ(decode(f).reject, Reject::kBadCrc);
  f = good;
  f.id = 0x10F;
  EXPECT_EQ(decode(f).reject, Reject::kUnknownId);
  EXPECT_EQ(decode(f).detail, "identifier 0x10F is not in the catalogue");
  f = good;
  f.extended = true;
  EXPECT_EQ(decode(f).reject, Reject::kFormat);
  // A raw value outside the range (Mode 3 of 0..2) with a valid CRC.
  f = Frame{};
  f.id = id::kManeuverCmd;
  f.dlc = 8;
  set_bits(f.data, 0, 2, 3);
  f.data[7] = frame_crc(f.id, f.data);
  const Decoded d = decode(f);
  EXPECT_EQ(d.reject, Reject::kOutOfRange);
  EXPECT_EQ(d.detail, "MNVR_CMD.Mode = 3 outside [0, 2]");
}

TEST(CanCounter, RepeatStaleLostAndResync) {
  CounterMonitor m(1000);
  uint32_t lost = 0;
  EXPECT_EQ(m.check(1, 14, 0, lost), Reject::kNone);
  EXPECT_EQ(m.check(1, 15, 10, lost), Reject::kNone);
  EXPECT_EQ(m.check(1, 15, 20, lost), Reject::kRepeatedCounter);
  EXPECT_EQ(m.check(1, 2, 30, lost), Reject::kNone);  // wraps, 15 -> 2: frames 0 and 1 lost
  EXPECT_EQ(lost, 2u);
  EXPECT_EQ(m.check(1, 14, 40, lost), Reject::kStaleCounter);
  EXPECT_EQ(m.check(2, 9, 40, lost), Reject::kNone);  // identifiers are independent
  EXPECT_EQ(m.check(1, 14, 5000, lost), Reject::kNone);  // silent longer than resync: accepted
}

TEST(CanChecker, RefusesOwnFramesAndCounts) {
  FrameChecker fcc(Node::kFcc);
  Frame nav, cmd;
  ASSERT_EQ(encode(*find_frame(id::kNavVel), {0, 0, 0}, 0, nav), "");
  ASSERT_EQ(encode(*find_frame(id::kDaaStatus), {1, 0, 0, 0, 0, 1}, 0, cmd), "");
  uint32_t lost;
  EXPECT_EQ(fcc.check(nav, 0, lost).reject, Reject::kWrongSender);
  EXPECT_EQ(fcc.check(cmd, 0, lost).reject, Reject::kNone);
  EXPECT_EQ(fcc.check(cmd, 1, lost).reject, Reject::kRepeatedCounter);
  EXPECT_EQ(fcc.accepted(), 1u);
  EXPECT_EQ(fcc.rejected(Reject::kWrongSender), 1u);
  EXPECT_EQ(fcc.rejected_total(), 2u);
}

TEST(CanNav, NineFramesAssembleOneSolution) {
  NavData n;
  n.sample_time_us = 1766000000123456;
  n.valid = true;
  n.lat_rad = 0.7834;
  n.lon_rad = -0.0213;
  n.alt_m = 1523.4;
  n.declination_rad = 0.05;
  n.vel_ned_mps = {55.1, -3.2, 1.1};
  n.heading_rad = 6.1;
  n.pitch_rad = 0.05;
  n.roll_rad = -0.3;
  n.rates_radps = {0.01, -0.02, 0.3};
  n.accel_mps2 = {0.1, 0.2, -9.81};
  n.att_sigma_rad = {0.0035, 0.0017, 0.0017};
  n.pos_sigma_m = {1.5, 1.5, 3.0};
  n.vel_sigma_mps = {0.05, 0.05, 0.1};
  NavFrames frames;
  ASSERT_EQ(encode_nav(n, 9, frames), "");
  NavAssembler a;
  std::optional<NavData> got;
  // Any order: the last of the nine completes the solution.
  for (size_t i = kNavFrames; i-- > 0;) {
    EXPECT_FALSE(got);
    got = a.add(decode(frames[i]));
  }
  ASSERT_TRUE(got);
  EXPECT_EQ(got->sample_time_us, n.sample_time_us);
  EXPECT_TRUE(got->valid);
  EXPECT_NEAR(got->lat_rad, n.lat_rad, 1e-9);
  EXPECT_NEAR(got->lon_rad, n.lon_rad, 1e-9);
  EXPECT_NEAR(got->alt_m, n.alt_m, 0.05);
  EXPECT_NEAR(got->heading_rad, n.heading_rad, 5e-5);
  EXPECT_NEAR(got->accel_mps2[2], -9.81, 0.005);
  EXPECT_NEAR(got->vel_sigma_mps[2], 0.1, 0.025);
  // A solution interrupted by the next counter is dropped and counted.
  ASSERT_EQ(encode_nav(n, 10, frames), "");
  EXPECT_FALSE(a.add(decode(frames[0])));
  ASSERT_EQ(encode_nav(n, 11, frames), "");
  EXPECT_FALSE(a.add(decode(frames[1])));
  EXPECT_EQ(a.incomplete(), 1u);
}

TEST(CanTyped, OutboundMessagesRoundTrip) {
  ManeuverData m{2, true, 3, 61.5, 0.12, 4.5, 77, std::nan("")};
  std::array<Frame, 2> f2;
  ASSERT_EQ(encode_maneuver(m, 3, f2), "");
  const auto m2 = decode_maneuver(decode(f2[0]), decode(f2[1]));
  EXPECT_EQ(m2.mode, 2u);
  EXPECT_TRUE(m2.active);
  EXPECT_EQ(m2.track_id, 77u);
  EXPECT_NEAR(m2.flight_path_rad, 0.12, 5e-5);
  EXPECT_TRUE(std::isnan(m2.predicted_miss_m));

  ThreatData t{1, 2, true, 1234, 12.3, 150, 900, -45.5, 20.1};
  ASSERT_EQ(encode_threat(t, 0, 0, f2), "");
  const auto t2 = decode_threat(decode(f2[0]), decode(f2[1]));
  EXPECT_EQ(t2.track_id, 1234u);
  EXPECT_NEAR(t2.time_to_violation_s, 12.3, 0.05);
  EXPECT_NEAR(t2.vsep_m, -45.5, 0.25);

  TrackData k{5, 1, 3, 99, 4321.5, 12, -0.7, 0.05, -150.3};
  ASSERT_EQ(encode_track(k, 0, 0, f2), "");
  const auto k2 = decode_track(decode(f2[0]), decode(f2[1]));
  EXPECT_EQ(k2.slot, 5u);
  EXPECT_EQ(k2.sensors, 3u);
  EXPECT_NEAR(k2.range_m, 4321.5, 0.25);
  EXPECT_NEAR(k2.range_rate_mps, -150.3, 0.05);

  StatusData s{3, 1, 2, 1, false, true};
  Frame f;
  ASSERT_EQ(encode_status(s, 0, f), "");
  const auto s2 = decode_status(decode(f));
  EXPECT_EQ(s2.track_count, 3u);
  EXPECT_TRUE(s2.nav_ok);
}
