// Each message encoded with node-mavlink's field values must give its bytes exactly, and decode
// back to the same fields.
#include "dsaa/mavlink/messages.hpp"

#include <gtest/gtest.h>

#include "dsaa/mavlink/frame.hpp"
#include "vectors.hpp"

using namespace dsaa::mavlink;
using dsaa::mavlink::test::from_hex;

namespace {
template <class Msg>
Bytes encode_as(const Msg& m, uint8_t sys, uint8_t comp, uint8_t seq) {
  Encoder e(sys, comp);
  for (int i = 0; i < seq; ++i) e.encode(m);  // advance the sequence counter
  return e.encode(m);
}
Frame parse_one(const char* hex) {
  Parser p;
  auto ev = p.feed(from_hex(hex));
  EXPECT_EQ(ev.size(), 1u);
  EXPECT_TRUE(ev.at(0).frame.has_value()) << ev.at(0).reason;
  return *ev.at(0).frame;
}
}  // namespace

TEST(MavlinkMessages, TableHasSpecValues) {
  EXPECT_EQ(message_info(0)->crc_extra, 50);
  EXPECT_EQ(message_info(1)->crc_extra, 124);
  EXPECT_EQ(message_info(30)->crc_extra, 39);
  EXPECT_EQ(message_info(33)->crc_extra, 104);
  EXPECT_EQ(message_info(76)->crc_extra, 152);
  EXPECT_EQ(message_info(77)->crc_extra, 143);
  EXPECT_EQ(message_info(246)->crc_extra, 184);
  EXPECT_EQ(message_info(247)->crc_extra, 81);
  EXPECT_EQ(message_info(253)->crc_extra, 83);
  EXPECT_FALSE(message_info(2).has_value());
  // full lengths equal pack() sizes
  EXPECT_EQ(Heartbeat{}.pack().size(), 9u);
  EXPECT_EQ(SysStatus{}.pack().size(), 43u);
  EXPECT_EQ(Attitude{}.pack().size(), 28u);
  EXPECT_EQ(GlobalPositionInt{}.pack().size(), 28u);
  EXPECT_EQ(CommandLong{}.pack().size(), 33u);
  EXPECT_EQ(CommandAck{}.pack().size(), 10u);
  EXPECT_EQ(Statustext{}.pack().size(), 54u);
  EXPECT_EQ(AdsbVehicle{}.pack().size(), 38u);
  EXPECT_EQ(Collision{}.pack().size(), 19u);
}

TEST(MavlinkMessages, Heartbeat) {
  Heartbeat m;
  m.type = 1; m.autopilot = 0; m.base_mode = 1; m.custom_mode = 0x12345678; m.system_status = 4; m.mavlink_version = 3;
  EXPECT_EQ(encode_as(m, 1, 1, 7), from_hex(test::kHeartbeat));
  const auto d = Heartbeat::unpack(parse_one(test::kHeartbeat).payload);
  EXPECT_EQ(d.custom_mode, 0x12345678u);
  EXPECT_EQ(d.system_status, 4);
  EXPECT_EQ(d.type, 1);
}

TEST(MavlinkMessages, Attitude) {
  Attitude m;
  m.time_boot_ms = 123456; m.roll = 0.1f; m.pitch = -0.05f; m.yaw = 1.5f;
  m.rollspeed = 0.01f; m.pitchspeed = -0.02f; m.yawspeed = 0.03f;
  EXPECT_EQ(encode_as(m, 1, 1, 8), from_hex(test::kAttitude));
  const auto d = Attitude::unpack(parse_one(test::kAttitude).payload);
  EXPECT_EQ(d.time_boot_ms, 123456u);
  EXPECT_FLOAT_EQ(d.pitch, -0.05f);
  EXPECT_FLOAT_EQ(d.yawspeed, 0.03f);
}

TEST(MavlinkMessages, GlobalPositionInt) {
  GlobalPositionInt m;
  m.time_boot_ms = 5000; m.lat = 414000000; m.lon = 21500000; m.alt = 1200500; m.relative_alt = 1000000;
  m.vx = 5000; m.vy = -300; m.vz = 25; m.hdg = 9000;
  EXPECT_EQ(encode_as(m, 1, 1, 9), from_hex(test::kGlobalPositionInt));
  const auto d = GlobalPositionInt::unpack(parse_one(test::kGlobalPositionInt).payload);
  EXPECT_EQ(d.lat, 414000000);
  EXPECT_EQ(d.vy, -300);
  EXPECT_EQ(d.hdg, 9000);
}

TEST(MavlinkMessages, CommandLongTruncatesTrailingZero) {
  CommandLong m;
  m.target_system = 1; m.target_component = 1; m.command = 31012; m.param1 = 2;
  const Bytes b = encode_as(m, 255, 190, 3);
  EXPECT_EQ(b, from_hex(test::kCommandLong));
  EXPECT_EQ(b[1], 32);  // 33-byte payload, confirmation = 0 dropped
  const auto d = CommandLong::unpack(parse_one(test::kCommandLong).payload);
  EXPECT_EQ(d.command, 31012);
  EXPECT_FLOAT_EQ(d.param1, 2.0f);
  EXPECT_EQ(d.confirmation, 0);
}

TEST(MavlinkMessages, CommandAckWithExtensions) {
  CommandAck m;
  m.command = 31012; m.result = mav_result::kAccepted; m.target_system = 255; m.target_component = 190;
  EXPECT_EQ(encode_as(m, 1, 1, 10), from_hex(test::kCommandAck));
  const auto d = CommandAck::unpack(parse_one(test::kCommandAck).payload);
  EXPECT_EQ(d.target_system, 255);
  EXPECT_EQ(d.target_component, 190);
}

TEST(MavlinkMessages, Statustext) {
  Statustext m;
  m.severity = mav_severity::kWarning; m.text = "radar: DEGRADED";
  EXPECT_EQ(encode_as(m, 1, 1, 11), from_hex(test::kStatustext));
  const auto d = Statustext::unpack(parse_one(test::kStatustext).payload);
  EXPECT_EQ(d.text, "radar: DEGRADED");
  EXPECT_EQ(d.severity, 4);
}

TEST(MavlinkMessages, AdsbVehicle) {
  AdsbVehicle m;
  m.icao_address = 42; m.lat = 414100000; m.lon = 21600000; m.altitude_type = 1; m.altitude = 1300000;
  m.heading = 27000; m.hor_velocity = 6000; m.ver_velocity = -150; m.callsign = "DSAA42"; m.tslc = 1;
  m.flags = 1 | 2 | 4 | 8 | 16;
  EXPECT_EQ(encode_as(m, 1, 1, 12), from_hex(test::kAdsbVehicle));
  const auto d = AdsbVehicle::unpack(parse_one(test::kAdsbVehicle).payload);
  EXPECT_EQ(d.callsign, "DSAA42");
  EXPECT_EQ(d.ver_velocity, -150);
  EXPECT_EQ(d.tslc, 1);
  AdsbVehicle long_name;
  long_name.callsign = "TOOLONGCALL";  // char[9]: 8 characters and the NUL
  EXPECT_EQ(AdsbVehicle::unpack(long_name.pack()).callsign, "TOOLONGC");
}

TEST(MavlinkMessages, Collision) {
  Collision m;
  m.id = 42; m.action = 2; m.threat_level = 2; m.time_to_minimum_delta = 25.5f;
  m.altitude_minimum_delta = -30; m.horizontal_minimum_delta = 150;
  EXPECT_EQ(encode_as(m, 1, 1, 13), from_hex(test::kCollision));
  const auto d = Collision::unpack(parse_one(test::kCollision).payload);
  EXPECT_FLOAT_EQ(d.horizontal_minimum_delta, 150.0f);
  EXPECT_EQ(d.threat_level, 2);
}

TEST(MavlinkMessages, SysStatusExtensionsTruncated) {
  SysStatus m;
  m.onboard_control_sensors_present = 0x04200020; m.onboard_control_sensors_enabled = 0x04200020;
  m.onboard_control_sensors_health = 0x00200020; m.load = 250; m.drop_rate_comm = 12; m.errors_comm = 3;
  const Bytes b = encode_as(m, 1, 1, 14);
  EXPECT_EQ(b, from_hex(test::kSysStatus));
  EXPECT_EQ(b[1], 31);  // zero extensions dropped
  const auto d = SysStatus::unpack(parse_one(test::kSysStatus).payload);
  EXPECT_EQ(d.onboard_control_sensors_health, 0x00200020u);
  EXPECT_EQ(d.current_battery, -1);
  EXPECT_EQ(d.battery_remaining, -1);
  EXPECT_EQ(d.onboard_control_sensors_present_extended, 0u);
}
