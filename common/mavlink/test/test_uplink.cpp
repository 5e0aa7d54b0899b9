#include "dsaa/mavlink/uplink.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "vectors.hpp"

using namespace dsaa::mavlink;
using dsaa::mavlink::test::from_hex;

namespace {
constexpr const char* kGcs = "127.0.0.1";
UplinkOptions opts() {
  UplinkOptions o;
  o.sysid = 1;
  o.compid = 1;
  o.allowed_address = kGcs;
  return o;
}
CommandLong cmd(uint16_t id, float p1 = 0) {
  CommandLong c;
  c.command = id;
  c.param1 = p1;
  c.target_system = 1;
  c.target_component = 1;
  return c;
}
}  // namespace

TEST(MavlinkUplink, AcceptsNodeMavlinkSetAvoidMode) {
  Uplink u(opts());
  const auto r = u.on_datagram(from_hex(test::kCommandLong), kGcs, 0);
  ASSERT_EQ(r.decisions.size(), 1u);
  const auto& d = r.decisions[0];
  EXPECT_EQ(d.ack.result, mav_result::kAccepted);
  ASSERT_TRUE(d.command);
  EXPECT_EQ(d.command->action, GcsAction::kSetAvoidMode);
  EXPECT_EQ(d.command->int_param, 2);
  EXPECT_EQ(d.ack.target_system, 255);
  EXPECT_EQ(d.ack.target_component, 190);
  EXPECT_EQ(u.counters().cmd_accepted, 1u);
  EXPECT_TRUE(r.refusals.empty());
}

TEST(MavlinkUplink, RefusesOtherAddressWithoutAnswer) {
  Uplink u(opts());
  const auto r = u.on_datagram(from_hex(test::kCommandLong), "127.0.0.2", 0);
  EXPECT_TRUE(r.decisions.empty());
  ASSERT_EQ(r.refusals.size(), 1u);
  EXPECT_NE(r.refusals[0].find("127.0.0.2"), std::string::npos);
  EXPECT_EQ(u.counters().refused_source, 1u);
  EXPECT_EQ(u.counters().cmd_accepted, 0u);
}

TEST(MavlinkUplink, CommandChecks) {
  Uplink u(opts());
  EXPECT_EQ(u.decide(cmd(mav_cmd::kUser1), 255, 190).command->action, GcsAction::kStartTest);
  EXPECT_EQ(u.decide(cmd(mav_cmd::kUser2), 255, 190).command->action, GcsAction::kTerminateTest);
  EXPECT_EQ(u.decide(cmd(mav_cmd::kUser4), 255, 190).command->action, GcsAction::kPauseTest);
  auto unsup = u.decide(cmd(400), 255, 190);  // MAV_CMD_COMPONENT_ARM_DISARM: not ours
  EXPECT_EQ(unsup.ack.result, mav_result::kUnsupported);
  EXPECT_FALSE(unsup.command);
  EXPECT_NE(unsup.reason.find("not supported"), std::string::npos);
  for (float bad : {3.0f, -1.0f, 1.5f, std::nanf("")}) {
    auto d = u.decide(cmd(mav_cmd::kUser3, bad), 255, 190);
    EXPECT_EQ(d.ack.result, mav_result::kDenied) << bad;
    EXPECT_NE(d.reason.find("param1"), std::string::npos) << d.reason;
  }
  CommandLong other = cmd(mav_cmd::kUser1);
  other.target_system = 9;
  auto d = u.decide(other, 255, 190);
  EXPECT_EQ(d.ack.result, mav_result::kDenied);
  EXPECT_NE(d.reason.find("target_system 9"), std::string::npos);
  CommandLong broadcast = cmd(mav_cmd::kUser1);
  broadcast.target_system = 0;
  broadcast.target_component = 0;
  EXPECT_EQ(u.decide(broadcast, 255, 190).ack.result, mav_result::kAccepted);
}

TEST(MavlinkUplink, GarbageAndCorruptCountedNotAnswered) {
  Uplink u(opts());
  Bytes bad = from_hex(test::kCommandLong);
  bad[20] ^= 0x10;
  const auto r = u.on_datagram(bad, kGcs, 0);
  EXPECT_TRUE(r.decisions.empty());
  EXPECT_GE(u.counters().parse_errors, 1u);
  EXPECT_EQ(u.parse_errors_by_kind().at("bad_checksum"), 1u);
  const uint64_t garbage_before = u.parse_errors_by_kind().count("garbage") ? u.parse_errors_by_kind().at("garbage") : 0;
  u.on_datagram(Bytes{1, 2, 3}, kGcs, 0);
  EXPECT_EQ(u.parse_errors_by_kind().at("garbage"), garbage_before + 1);
  u.on_datagram(from_hex(test::kHeartbeat), kGcs, 0);
  EXPECT_EQ(u.counters().gcs_heartbeats, 1u);
}

TEST(MavlinkUplink, SigningRequiredWhenKeyConfigured) {
  UplinkOptions o = opts();
  o.key = key_from_passphrase("dsaa-test");
  Uplink u(o);
  const uint64_t now = 123456789000ULL + 50;
  auto unsigned_r = u.on_datagram(from_hex(test::kCommandLong), kGcs, now);
  ASSERT_EQ(unsigned_r.decisions.size(), 1u);
  EXPECT_EQ(unsigned_r.decisions[0].ack.result, mav_result::kDenied);
  EXPECT_FALSE(unsigned_r.decisions[0].command);
  EXPECT_EQ(u.counters().refused_unsigned, 1u);

  auto good = u.on_datagram(from_hex(test::kCommandLongSigned), kGcs, now);
  ASSERT_EQ(good.decisions.size(), 1u);
  EXPECT_EQ(good.decisions[0].ack.result, mav_result::kAccepted);

  auto replay = u.on_datagram(from_hex(test::kCommandLongSigned), kGcs, now);
  ASSERT_EQ(replay.decisions.size(), 1u);
  EXPECT_EQ(replay.decisions[0].ack.result, mav_result::kDenied);
  EXPECT_NE(replay.decisions[0].reason.find("replay"), std::string::npos);
  EXPECT_EQ(u.counters().refused_signature, 1u);
  EXPECT_EQ(u.counters().cmd_accepted, 1u);
}

TEST(MavlinkUplink, CommandsAreRateLimitedAndTheExcessCounted) {
  // 5 per second, 5 at once: 12 valid commands at the same instant -> 5 accepted, 7
  // TEMPORARILY_REJECTED (each answered, each counted); 1 s later 5 more pass; 0 = no limit.
  UplinkOptions o = opts();
  o.max_commands_per_s = 5;
  o.command_burst = 5;
  Uplink u(o);
  const auto frame = from_hex(test::kCommandLong);
  int accepted = 0, limited = 0;
  for (int i = 0; i < 12; ++i) {
    const auto r = u.on_datagram(frame, kGcs, 1000);
    ASSERT_EQ(r.decisions.size(), 1u);
    if (r.decisions[0].ack.result == mav_result::kAccepted) {
      ++accepted;
      EXPECT_TRUE(r.decisions[0].command);
    } else {
      ++limited;
      EXPECT_EQ(r.decisions[0].ack.result, mav_result::kTemporarilyRejected);
      EXPECT_FALSE(r.decisions[0].command);
      ASSERT_EQ(r.refusals.size(), 1u);
      EXPECT_NE(r.refusals[0].find("rate limit"), std::string::npos);
    }
  }
  EXPECT_EQ(accepted, 5);
  EXPECT_EQ(limited, 7);
  EXPECT_EQ(u.counters().cmd_rate_limited, 7u);
  EXPECT_EQ(u.counters().cmd_accepted, 5u);
  int later = 0;
  for (int i = 0; i < 8; ++i) later += u.on_datagram(frame, kGcs, 1000 + 100000).decisions[0].ack.result == mav_result::kAccepted;
  EXPECT_EQ(later, 5);  // signing clock +1 s (10 us units): the bucket is full again, not more
  // A clock step back refills nothing.
  EXPECT_EQ(u.on_datagram(frame, kGcs, 10).decisions[0].ack.result, mav_result::kTemporarilyRejected);
  UplinkOptions free = opts();
  free.max_commands_per_s = 0;
  Uplink unlimited(free);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(unlimited.on_datagram(frame, kGcs, 1000).decisions[0].ack.result, mav_result::kAccepted);
  UplinkOptions bad = opts();
  bad.command_burst = 0;
  EXPECT_THROW(Uplink{bad}, std::invalid_argument);
}

TEST(MavlinkUplink, CommandsOnlyFromTheAllowedSystemIds) {
  // node-mavlink's COMMAND_LONG comes from system 255 (QGroundControl's default id).
  UplinkOptions o = opts();
  o.allowed_sysids = {200};
  Uplink u(o);
  const auto r = u.on_datagram(from_hex(test::kCommandLong), kGcs, 0);
  ASSERT_EQ(r.decisions.size(), 1u);
  EXPECT_EQ(r.decisions[0].ack.result, mav_result::kDenied);
  EXPECT_FALSE(r.decisions[0].command);
  ASSERT_EQ(r.refusals.size(), 1u);
  EXPECT_NE(r.refusals[0].find("system 255"), std::string::npos);
  EXPECT_EQ(u.counters().refused_sysid, 1u);
  o.allowed_sysids = {200, 255};
  Uplink ok(o);
  EXPECT_EQ(ok.on_datagram(from_hex(test::kCommandLong), kGcs, 0).decisions[0].ack.result, mav_result::kAccepted);
}
