// DSAA state -> MAVLink telemetry messages. Plain input types (no DDS): the gcs_gateway
// service fills them from its topics. SI units and radians in, MAVLink's units out.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dsaa/mavlink/messages.hpp"

namespace dsaa::mavlink {

struct OwnShip {
  double lat_rad = 0, lon_rad = 0, alt_m = 0;  // [rad] [m] WGS84 (ellipsoid height)
  double vel_ned_mps[3] = {0, 0, 0};           // [m/s] NED
  double heading_rad = 0, pitch_rad = 0, roll_rad = 0;
  double body_rates_radps[3] = {0, 0, 0};      // [rad/s] BRF p, q, r
};

/// ATTITUDE from own-ship; yaw wrapped to [-pi, pi) as MAVLink requires.
Attitude make_attitude(const OwnShip& own, uint32_t time_boot_ms);

/// GLOBAL_POSITION_INT; `home_alt_m` is the altitude relative_alt refers to.
GlobalPositionInt make_global_position_int(const OwnShip& own, uint32_t time_boot_ms, double home_alt_m);

struct TrackReport {
  uint32_t track_id = 0;
  double pos_ned_m[3] = {0, 0, 0};    // [m] relative to own-ship, NED
  double vel_ned_mps[3] = {0, 0, 0};  // [m/s] absolute, NED
  double age_s = 0;                   // [s] since the last sensor update
};

/// ADSB_VEHICLE for a firm track, placed at own-ship position + relative NED position on WGS84.
/// ICAO address = track id (24 bits) so COLLISION.id can name it; callsign "DSAA<id>".
AdsbVehicle make_adsb_vehicle(const OwnShip& own, const TrackReport& track);

struct ThreatReport {
  uint32_t track_id = 0;
  uint8_t alert_level = 0;   // 0 none, 1 preventive, 2 corrective, 3 warning
  double tcpa_s = 0, dcpa_m = 0, vcpa_m = 0;
  bool maneuver_active = false;          // an escape is commanded against this track
  double demanded_flight_path_rad = 0;    // of that escape
};

/// COLLISION: threat level NONE/LOW/HIGH from the alert level (0 / 1 / 2-3); action
/// ASCEND_OR_DESCEND when the escape has a flight-path demand above 1 degree, MOVE_HORIZONTALLY
/// for a level escape, REPORT for an alert without an escape, NONE otherwise.
Collision make_collision(const ThreatReport& threat);

/// MAV_SYS_STATUS_SENSOR bit of a name such as "AHRS", "GPS", "PROXIMITY",
/// "VISION_POSITION", "OBSTACLE_AVOIDANCE", "LOGGING"; 0 for an unknown name.
uint32_t sys_status_sensor_bit(const std::string& name);

struct ServiceStatus {
  uint32_t sensor_bits = 0;  // MAV_SYS_STATUS_SENSOR bits this service stands for
  bool present = false;      // a health sample was seen
  bool enabled = false;      // running (possibly degraded)
  bool healthy = false;      // running, fresh, not degraded
  double cpu_percent = 0;
};

struct LinkStats {
  uint64_t received = 0;   // good frames
  uint64_t errors = 0;     // bad frames / garbage events
};

/// SYS_STATUS: a bit is present/enabled/healthy when every service mapped to it is (present
/// when any is). load = busiest service's CPU in d%, comm figures from the uplink.
SysStatus make_sys_status(const std::vector<ServiceStatus>& services, const LinkStats& link);

/// STATUSTEXT chunks of a message: one for <= 50 characters, else chunks sharing `id` (non-zero)
/// with chunk_seq 0.. ; the last chunk is zero-terminated when shorter than 50.
std::vector<Statustext> make_statustext(uint8_t severity, const std::string& text, uint16_t id);

}  // namespace dsaa::mavlink
