#include "dsaa/mavlink/telemetry.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "dsaa/core/units.hpp"

using namespace dsaa::mavlink;
using dsaa::core::deg_to_rad;

namespace {
OwnShip own_at_45n_10e() {
  OwnShip o;
  o.lat_rad = deg_to_rad(45.0);
  o.lon_rad = deg_to_rad(10.0);
  o.alt_m = 1000.0;
  o.vel_ned_mps[0] = 50.0;
  o.vel_ned_mps[1] = -3.0;
  o.vel_ned_mps[2] = 0.25;
  o.heading_rad = deg_to_rad(270.0);
  o.pitch_rad = 0.05;
  o.roll_rad = -0.1;
  o.body_rates_radps[2] = 0.02;
  return o;
}
}  // namespace

TEST(MavlinkTelemetry, AttitudeWrapsYaw) {
  const auto a = make_attitude(own_at_45n_10e(), 777);
  EXPECT_EQ(a.time_boot_ms, 777u);
  EXPECT_NEAR(a.yaw, -dsaa::core::kPi / 2, 1e-6);
  EXPECT_FLOAT_EQ(a.roll, -0.1f);
  EXPECT_FLOAT_EQ(a.yawspeed, 0.02f);
}

TEST(MavlinkTelemetry, GlobalPositionIntUnits) {
  const auto g = make_global_position_int(own_at_45n_10e(), 1, 900.0);
  EXPECT_EQ(g.lat, 450000000);
  EXPECT_EQ(g.lon, 100000000);
  EXPECT_EQ(g.alt, 1000000);
  EXPECT_EQ(g.relative_alt, 100000);
  EXPECT_EQ(g.vx, 5000);
  EXPECT_EQ(g.vy, -300);
  EXPECT_EQ(g.vz, 25);
  EXPECT_EQ(g.hdg, 27000);
  OwnShip bad = own_at_45n_10e();
  bad.heading_rad = std::nan("");
  EXPECT_EQ(make_global_position_int(bad, 1, 0).hdg, 0xFFFF);  // unknown
}

TEST(MavlinkTelemetry, AdsbVehiclePlacesTrackOnWgs84) {
  // 1000 m north of 45 N at h = 1000 m: dlat = 1000 / (M + h), meridian radius
  // M(45 deg) = 6367381.8 m -> 89969.1 degE7; the tangent plane rises 1000^2 / (2 R) = 0.078 m.
  TrackReport t;
  t.track_id = 42;
  t.pos_ned_m[0] = 1000.0;
  t.vel_ned_mps[1] = -60.0;  // flying west
  t.vel_ned_mps[2] = 1.5;    // descending
  t.age_s = 0.4;
  const auto a = make_adsb_vehicle(own_at_45n_10e(), t);
  EXPECT_NEAR(a.lat, 450089969, 2);
  EXPECT_NEAR(a.lon, 100000000, 1);
  EXPECT_NEAR(a.altitude, 1000078, 2);
  EXPECT_EQ(a.heading, 27000);
  EXPECT_EQ(a.hor_velocity, 6000);
  EXPECT_EQ(a.ver_velocity, -150);
  EXPECT_EQ(a.icao_address, 42u);
  EXPECT_EQ(a.callsign, "DSAA42");
  EXPECT_EQ(a.altitude_type, adsb_altitude_type::kGeometric);
  EXPECT_TRUE(a.flags & adsb_flags::kValidHeading);
  // 1000 m east: dlon = 1000 / ((N + h) cos lat), N(45 deg) = 6388838.3 m -> 126808.3 degE7.
  TrackReport e;
  e.pos_ned_m[1] = 1000.0;
  EXPECT_NEAR(make_adsb_vehicle(own_at_45n_10e(), e).lon, 100126808, 2);
  EXPECT_FALSE(make_adsb_vehicle(own_at_45n_10e(), e).flags & adsb_flags::kValidHeading);  // at rest
}

TEST(MavlinkTelemetry, CollisionLevelsAndActions) {
  ThreatReport t;
  t.track_id = 7; t.tcpa_s = 25.5; t.dcpa_m = 150; t.vcpa_m = -30;
  t.alert_level = 0;
  EXPECT_EQ(make_collision(t).threat_level, mav_collision_threat_level::kNone);
  EXPECT_EQ(make_collision(t).action, mav_collision_action::kNone);
  t.alert_level = 1;
  EXPECT_EQ(make_collision(t).threat_level, mav_collision_threat_level::kLow);
  EXPECT_EQ(make_collision(t).action, mav_collision_action::kReport);
  t.alert_level = 3;
  t.maneuver_active = true;
  t.demanded_flight_path_rad = deg_to_rad(5.0);
  auto c = make_collision(t);
  EXPECT_EQ(c.threat_level, mav_collision_threat_level::kHigh);
  EXPECT_EQ(c.action, mav_collision_action::kAscendOrDescend);
  EXPECT_FLOAT_EQ(c.time_to_minimum_delta, 25.5f);
  EXPECT_FLOAT_EQ(c.altitude_minimum_delta, -30.0f);
  EXPECT_EQ(c.id, 7u);
  t.demanded_flight_path_rad = 0.0;
  EXPECT_EQ(make_collision(t).action, mav_collision_action::kMoveHorizontally);
  t.tcpa_s = std::nan("");
  EXPECT_FLOAT_EQ(make_collision(t).time_to_minimum_delta, 0.0f);
}

TEST(MavlinkTelemetry, SysStatusBits) {
  EXPECT_EQ(sys_status_sensor_bit("AHRS"), 0x200000u);
  EXPECT_EQ(sys_status_sensor_bit("PROXIMITY"), 0x4000000u);
  EXPECT_EQ(sys_status_sensor_bit("NOPE"), 0u);
  ServiceStatus nav{0x200000 | 0x20, true, true, true, 12.0};
  ServiceStatus radar{0x4000000, true, true, false, 55.0};   // degraded
  ServiceStatus fusion{0x4000000, true, true, true, 5.0};
  ServiceStatus eo{0x80, false, false, false, 0.0};           // never heard from
  const auto s = make_sys_status({nav, radar, fusion, eo}, LinkStats{97, 3});
  EXPECT_EQ(s.onboard_control_sensors_present, 0x4200020u);
  EXPECT_EQ(s.onboard_control_sensors_enabled, 0x4200020u);
  EXPECT_EQ(s.onboard_control_sensors_health, 0x200020u);  // PROXIMITY unhealthy: radar degraded
  EXPECT_EQ(s.load, 550);
  EXPECT_EQ(s.drop_rate_comm, 300);  // 3 of 100 = 3.00 %
  EXPECT_EQ(s.errors_comm, 3);
  EXPECT_EQ(s.voltage_battery, 0xFFFF);
}

TEST(MavlinkTelemetry, StatustextChunks) {
  EXPECT_EQ(make_statustext(6, "short", 9).size(), 1u);
  EXPECT_EQ(make_statustext(6, "short", 9)[0].id, 0);
  const std::string long_text(120, 'x');
  const auto c = make_statustext(4, long_text, 9);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].text.size(), 50u);
  EXPECT_EQ(c[2].text.size(), 20u);
  EXPECT_EQ(c[2].chunk_seq, 2);
  EXPECT_EQ(c[1].id, 9);
}
