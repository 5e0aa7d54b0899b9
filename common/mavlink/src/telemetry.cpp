#include "dsaa/mavlink/telemetry.hpp"

#include <algorithm>
#include <cmath>

#include "dsaa/core/frames.hpp"
#include "dsaa/core/units.hpp"

namespace dsaa::mavlink {

namespace {
template <class T>
T clamp_round(double v) {
  const double lo = static_cast<double>(std::numeric_limits<T>::min());
  const double hi = static_cast<double>(std::numeric_limits<T>::max());
  if (!std::isfinite(v)) return 0;
  return static_cast<T>(std::llround(std::clamp(v, lo, hi)));
}
int32_t deg_e7(double rad) { return clamp_round<int32_t>(core::rad_to_deg(rad) * 1e7); }
uint16_t cdeg_0_360(double rad) {
  if (!std::isfinite(rad)) return 0xFFFF;
  uint16_t c = static_cast<uint16_t>(std::llround(core::rad_to_deg(core::wrap_two_pi(rad)) * 100.0));
  return c >= 36000 ? 0 : c;
}
}  // namespace

Attitude make_attitude(const OwnShip& own, uint32_t time_boot_ms) {
  Attitude a;
  a.time_boot_ms = time_boot_ms;
  a.roll = static_cast<float>(own.roll_rad);
  a.pitch = static_cast<float>(own.pitch_rad);
  a.yaw = static_cast<float>(core::wrap_pi(own.heading_rad));
  a.rollspeed = static_cast<float>(own.body_rates_radps[0]);
  a.pitchspeed = static_cast<float>(own.body_rates_radps[1]);
  a.yawspeed = static_cast<float>(own.body_rates_radps[2]);
  return a;
}

GlobalPositionInt make_global_position_int(const OwnShip& own, uint32_t time_boot_ms, double home_alt_m) {
  GlobalPositionInt g;
  g.time_boot_ms = time_boot_ms;
  g.lat = deg_e7(own.lat_rad);
  g.lon = deg_e7(own.lon_rad);
  g.alt = clamp_round<int32_t>(own.alt_m * 1000.0);
  g.relative_alt = clamp_round<int32_t>((own.alt_m - home_alt_m) * 1000.0);
  g.vx = clamp_round<int16_t>(own.vel_ned_mps[0] * 100.0);
  g.vy = clamp_round<int16_t>(own.vel_ned_mps[1] * 100.0);
  g.vz = clamp_round<int16_t>(own.vel_ned_mps[2] * 100.0);
  g.hdg = cdeg_0_360(own.heading_rad);
  return g;
}

AdsbVehicle make_adsb_vehicle(const OwnShip& own, const TrackReport& t) {
  const core::LocalNed ned(core::Geodetic{own.lat_rad, own.lon_rad, own.alt_m});
  const core::Geodetic g = ned.to_geodetic(core::Vec3(t.pos_ned_m[0], t.pos_ned_m[1], t.pos_ned_m[2]));
  AdsbVehicle a;
  a.icao_address = t.track_id & 0xFFFFFFu;
  a.lat = deg_e7(g.lat_rad);
  a.lon = deg_e7(g.lon_rad);
  a.altitude = clamp_round<int32_t>(g.alt_m * 1000.0);
  const double vn = t.vel_ned_mps[0], ve = t.vel_ned_mps[1], vd = t.vel_ned_mps[2];
  const double ground_speed = std::hypot(vn, ve);
  a.heading = ground_speed > 0.1 ? cdeg_0_360(std::atan2(ve, vn)) : 0;
  a.hor_velocity = clamp_round<uint16_t>(ground_speed * 100.0);
  a.ver_velocity = clamp_round<int16_t>(-vd * 100.0);
  a.flags = adsb_flags::kValidCoords | adsb_flags::kValidAltitude | adsb_flags::kValidVelocity |
            adsb_flags::kValidCallsign | (ground_speed > 0.1 ? adsb_flags::kValidHeading : 0);
  a.altitude_type = adsb_altitude_type::kGeometric;
  a.callsign = "DSAA" + std::to_string(t.track_id % 10000);
  a.emitter_type = 0;  // ADSB_EMITTER_TYPE_NO_INFO: radar cannot classify
  a.tslc = clamp_round<uint8_t>(std::max(0.0, t.age_s));
  return a;
}

Collision make_collision(const ThreatReport& t) {
  Collision c;
  c.id = t.track_id & 0xFFFFFFu;
  c.src = mav_collision_src::kAdsb;  // the intruder is announced as ADSB_VEHICLE with this id
  c.time_to_minimum_delta = static_cast<float>(std::isfinite(t.tcpa_s) ? t.tcpa_s : 0.0);
  c.altitude_minimum_delta = static_cast<float>(std::isfinite(t.vcpa_m) ? t.vcpa_m : 0.0);
  c.horizontal_minimum_delta = static_cast<float>(std::isfinite(t.dcpa_m) ? t.dcpa_m : 0.0);
  c.threat_level = t.alert_level == 0 ? mav_collision_threat_level::kNone
                   : t.alert_level == 1 ? mav_collision_threat_level::kLow
                                        : mav_collision_threat_level::kHigh;
  if (t.maneuver_active) {
    c.action = std::abs(t.demanded_flight_path_rad) > core::deg_to_rad(1.0) ? mav_collision_action::kAscendOrDescend
                                                                          : mav_collision_action::kMoveHorizontally;
  } else {
    c.action = t.alert_level > 0 ? mav_collision_action::kReport : mav_collision_action::kNone;
  }
  return c;
}

uint32_t sys_status_sensor_bit(const std::string& name) {
  static const std::pair<const char*, uint32_t> kBits[] = {
      {"3D_GYRO", 0x1},           {"3D_ACCEL", 0x2},
      {"3D_MAG", 0x4},            {"ABSOLUTE_PRESSURE", 0x8},
      {"DIFFERENTIAL_PRESSURE", 0x10}, {"GPS", 0x20},
      {"OPTICAL_FLOW", 0x40},     {"VISION_POSITION", 0x80},
      {"LASER_POSITION", 0x100},  {"EXTERNAL_GROUND_TRUTH", 0x200},
      {"ANGULAR_RATE_CONTROL", 0x400}, {"ATTITUDE_STABILIZATION", 0x800},
      {"YAW_POSITION", 0x1000},   {"Z_ALTITUDE_CONTROL", 0x2000},
      {"XY_POSITION_CONTROL", 0x4000}, {"MOTOR_OUTPUTS", 0x8000},
      {"RC_RECEIVER", 0x10000},   {"AHRS", 0x200000},
      {"TERRAIN", 0x400000},      {"LOGGING", 0x1000000},
      {"BATTERY", 0x2000000},     {"PROXIMITY", 0x4000000},
      {"SATCOM", 0x8000000},      {"PREARM_CHECK", 0x10000000},
      {"OBSTACLE_AVOIDANCE", 0x20000000}, {"PROPULSION", 0x40000000},
  };
  for (const auto& [n, b] : kBits) {
    if (name == n) return b;
  }
  return 0;
}

SysStatus make_sys_status(const std::vector<ServiceStatus>& services, const LinkStats& link) {
  SysStatus s;
  uint32_t present = 0, not_enabled = 0, not_healthy = 0;
  double load = 0;
  for (const auto& sv : services) {
    if (sv.present) present |= sv.sensor_bits;
    if (!sv.present || !sv.enabled) not_enabled |= sv.sensor_bits;
    if (!sv.present || !sv.healthy) not_healthy |= sv.sensor_bits;
    if (sv.present && std::isfinite(sv.cpu_percent)) load = std::max(load, sv.cpu_percent);
  }
  s.onboard_control_sensors_present = present;
  s.onboard_control_sensors_enabled = present & ~not_enabled;
  s.onboard_control_sensors_health = present & ~not_healthy;
  s.load = clamp_round<uint16_t>(std::min(load, 100.0) * 10.0);
  const uint64_t total = link.received + link.errors;
  s.drop_rate_comm = total == 0 ? 0 : clamp_round<uint16_t>(10000.0 * static_cast<double>(link.errors) / total);
  s.errors_comm = static_cast<uint16_t>(std::min<uint64_t>(link.errors, 0xFFFF));
  return s;
}

std::vector<Statustext> make_statustext(uint8_t severity, const std::string& text, uint16_t id) {
  std::vector<Statustext> out;
  const size_t n = Statustext::kTextLength;
  if (text.size() <= n) {
    Statustext s;
    s.severity = severity;
    s.text = text;
    out.push_back(s);
    return out;
  }
  for (size_t off = 0, seq = 0; off < text.size() && seq < 256; off += n, ++seq) {
    Statustext s;
    s.severity = severity;
    s.text = text.substr(off, n);
    s.id = id == 0 ? 1 : id;
    s.chunk_seq = static_cast<uint8_t>(seq);
    out.push_back(s);
  }
  return out;
}

}  // namespace dsaa::mavlink
