// The MAVLink v2 messages of the DSAA ground link (common.xml). Fields are listed in wire
// order: base fields sorted by type size (stable), then extension fields in declaration order.
// pack() gives the full-length payload (the frame encoder truncates trailing zeros);
// unpack() accepts a truncated payload and zero-extends it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "dsaa/mavlink/bytes.hpp"

namespace dsaa::mavlink {

/// What the codec knows about a message id: the CRC_EXTRA seed and payload lengths.
struct MessageInfo {
  uint32_t id;
  const char* name;
  uint8_t crc_extra;
  uint8_t min_length;  // [bytes] base fields (a MAVLink 1 sized payload)
  uint8_t max_length;  // [bytes] base plus extension fields
};

/// The table entry for a message id, or nullopt for a message this codec does not know.
std::optional<MessageInfo> message_info(uint32_t msgid);

// --- enums used by the gateway (values from common.xml / minimal.xml) ---
namespace mav_type { constexpr uint8_t kGeneric = 0, kFixedWing = 1, kGcs = 6, kOnboardController = 18; }
namespace mav_autopilot { constexpr uint8_t kGeneric = 0, kInvalid = 8; }
namespace mav_state {
constexpr uint8_t kUninit = 0, kBoot = 1, kCalibrating = 2, kStandby = 3, kActive = 4, kCritical = 5,
                  kEmergency = 6;
}
namespace mav_mode_flag { constexpr uint8_t kCustomModeEnabled = 1, kAutoEnabled = 4, kSafetyArmed = 128; }
namespace mav_result {
constexpr uint8_t kAccepted = 0, kTemporarilyRejected = 1, kDenied = 2, kUnsupported = 3, kFailed = 4,
                  kInProgress = 5, kCancelled = 6;
}
namespace mav_severity {
constexpr uint8_t kEmergency = 0, kAlert = 1, kCritical = 2, kError = 3, kWarning = 4, kNotice = 5,
                  kInfo = 6, kDebug = 7;
}
namespace mav_collision_src { constexpr uint8_t kAdsb = 0, kMavlinkGpsGlobalInt = 1; }
namespace mav_collision_action {
constexpr uint8_t kNone = 0, kReport = 1, kAscendOrDescend = 2, kMoveHorizontally = 3,
                  kMovePerpendicular = 4, kRtl = 5, kHover = 6;
}
namespace mav_collision_threat_level { constexpr uint8_t kNone = 0, kLow = 1, kHigh = 2; }
namespace adsb_flags {
constexpr uint16_t kValidCoords = 1, kValidAltitude = 2, kValidHeading = 4, kValidVelocity = 8,
                   kValidCallsign = 16, kValidSquawk = 32, kSimulated = 64;
}
namespace adsb_altitude_type { constexpr uint8_t kPressureQnh = 0, kGeometric = 1; }
namespace mav_cmd {
// MAV_CMD_USER_1..5: reserved for user-defined commands; DSAA's meanings are in docs/gcs.md.
constexpr uint16_t kUser1 = 31010, kUser2 = 31011, kUser3 = 31012, kUser4 = 31013, kUser5 = 31014;
}

struct Heartbeat {  // HEARTBEAT (0)
  static constexpr uint32_t kId = 0;
  uint32_t custom_mode = 0;
  uint8_t type = 0;
  uint8_t autopilot = 0;
  uint8_t base_mode = 0;
  uint8_t system_status = 0;
  uint8_t mavlink_version = 3;
  /// The fields in wire order, for PackIo and UnpackIo.
  template <class M, class Io>
  static void visit(M& m, Io& io) {
    io(m.custom_mode)(m.type)(m.autopilot)(m.base_mode)(m.system_status)(m.mavlink_version);
  }
  Bytes pack() const;
  static Heartbeat unpack(const Bytes& payload);
};

struct SysStatus {  // SYS_STATUS (1)
  static constexpr uint32_t kId = 1;
  uint32_t onboard_control_sensors_present = 0;
  uint32_t onboard_control_sensors_enabled = 0;
  uint32_t onboard_control_sensors_health = 0;
  uint16_t load = 0;                  // [d%]
  uint16_t voltage_battery = 0xFFFF;  // [mV] UINT16_MAX unknown
  int16_t current_battery = -1;       // [cA] -1 unknown
  uint16_t drop_rate_comm = 0;        // [c%]
  uint16_t errors_comm = 0;
  uint16_t errors_count1 = 0, errors_count2 = 0, errors_count3 = 0, errors_count4 = 0;
  int8_t battery_remaining = -1;      // [%] -1 unknown
  // extensions
  uint32_t onboard_control_sensors_present_extended = 0;
  uint32_t onboard_control_sensors_enabled_extended = 0;
  uint32_t onboard_control_sensors_health_extended = 0;
  /// The fields in wire order, for PackIo and UnpackIo.
  template <class M, class Io>
  static void visit(M& m, Io& io) {
    io(m.onboard_control_sensors_present)(m.onboard_control_sensors_enabled)(m.onboard_control_sensors_health);
    io(m.load)(m.voltage_battery)(m.current_battery)(m.drop_rate_comm)(m.errors_comm);
    io(m.errors_count1)(m.errors_count2)(m.errors_count3)(m.errors_count4)(m.battery_remaining);
    io(m.onboard_control_sensors_present_extended)(m.onboard_control_sensors_enabled_extended);
    io(m.onboard_control_sensors_health_extended);
  }
  Bytes pack() const;
  static SysStatus unpack(const Bytes& payload);
};

struct Attitude {  // ATTITUDE (30)
  static constexpr uint32_t kId = 30;
  uint32_t time_boot_ms = 0;
  float roll = 0, pitch = 0, yaw = 0;                  // [rad] yaw -pi..pi
  float rollspeed = 0, pitchspeed = 0, yawspeed = 0;   // [rad/s]
  /// The fields in wire order, for PackIo and UnpackIo.
  template <class M, class Io>
  static void visit(M& m, Io& io) {
    io(m.time_boot_ms)(m.roll)(m.pitch)(m.yaw)(m.rollspeed)(m.pitchspeed)(m.yawspeed);
  }
  Bytes pack() const;
  static Attitude unpack(const Bytes& payload);
};

struct GlobalPositionInt {  // GLOBAL_POSITION_INT (33)
  static constexpr uint32_t kId = 33;
  uint32_t time_boot_ms = 0;
  int32_t lat = 0, lon = 0;   // [degE7]
  int32_t alt = 0;            // [mm]
  int32_t relative_alt = 0;   // [mm] above home
  int16_t vx = 0, vy = 0, vz = 0;  // [cm/s] north, east, down
  uint16_t hdg = 0xFFFF;      // [cdeg] 0..35999, UINT16_MAX unknown
  /// The fields in wire order, for PackIo and UnpackIo.
  template <class M, class Io>
  static void visit(M& m, Io& io) {
    io(m.time_boot_ms)(m.lat)(m.lon)(m.alt)(m.relative_alt)(m.vx)(m.vy)(m.vz)(m.hdg);
  }
  Bytes pack() const;
  static GlobalPositionInt unpack(const Bytes& payload);
};

struct CommandLong {  // COMMAND_LONG (76)
  static constexpr uint32_t kId = 76;
  float param1 = 0, param2 = 0, param3 = 0, param4 = 0, param5 = 0, param6 = 0, param7 = 0;
  uint16_t command = 0;
  uint8_t target_system = 0;
  uint8_t target_component = 0;
  uint8_t confirmation = 0;
  /// The fields in wire order, for PackIo and UnpackIo.
  template <class M, class Io>
  static void visit(M& m, Io& io) {
    io(m.param1)(m.param2)(m.param3)(m.param4)(m.param5)(m.param6)(m.param7);
    io(m.command)(m.target_system)(m.target_component)(m.confirmation);
  }
  Bytes pack() const;
  static CommandLong unpack(const Bytes& payload);
};

struct CommandAck {  // COMMAND_ACK (77)
  static constexpr uint32_t kId = 77;
  uint16_t command = 0;
  uint8_t result = 0;
  // extensions
  uint8_t progress = 0;
  int32_t result_param2 = 0;
  uint8_t target_system = 0;
  uint8_t target_component = 0;
  /// The fields in wire order, for PackIo and UnpackIo.
  template <class M, class Io>
  static void visit(M& m, Io& io) {
    io(m.command)(m.result)(m.progress)(m.result_param2)(m.target_system)(m.target_component);
  }
  Bytes pack() const;
  static CommandAck unpack(const Bytes& payload);
};

struct Statustext {  // STATUSTEXT (253)
  static constexpr uint32_t kId = 253;
  static constexpr size_t kTextLength = 50;
  uint8_t severity = 0;
  std::string text;  // at most 50 characters on the wire
  // extensions
  uint16_t id = 0;        // non-zero groups the chunks of a long message
  uint8_t chunk_seq = 0;
  /// The fields in wire order, for PackIo and UnpackIo.
  template <class M, class Io>
  static void visit(M& m, Io& io) {
    io(m.severity).chars(m.text, kTextLength)(m.id)(m.chunk_seq);
  }
  Bytes pack() const;
  static Statustext unpack(const Bytes& payload);
};

struct AdsbVehicle {  // ADSB_VEHICLE (246)
  static constexpr uint32_t kId = 246;
  uint32_t icao_address = 0;
  int32_t lat = 0, lon = 0;     // [degE7]
  int32_t altitude = 0;         // [mm]
  uint16_t heading = 0;         // [cdeg]
  uint16_t hor_velocity = 0;    // [cm/s]
  int16_t ver_velocity = 0;     // [cm/s] positive up
  uint16_t flags = 0;           // ADSB_FLAGS
  uint16_t squawk = 0;
  uint8_t altitude_type = 0;    // ADSB_ALTITUDE_TYPE
  std::string callsign;         // at most 8 characters + NUL (char[9])
  uint8_t emitter_type = 0;     // ADSB_EMITTER_TYPE
  uint8_t tslc = 0;             // [s] since last communication
  /// The fields in wire order, for PackIo and UnpackIo.
  template <class M, class Io>
  static void visit(M& m, Io& io) {
    io(m.icao_address)(m.lat)(m.lon)(m.altitude)(m.heading)(m.hor_velocity)(m.ver_velocity);
    io(m.flags)(m.squawk)(m.altitude_type).chars(m.callsign, 9)(m.emitter_type)(m.tslc);
  }
  Bytes pack() const;
  static AdsbVehicle unpack(const Bytes& payload);
};

struct Collision {  // COLLISION (247)
  static constexpr uint32_t kId = 247;
  uint32_t id = 0;
  float time_to_minimum_delta = 0;     // [s]
  float altitude_minimum_delta = 0;    // [m]
  float horizontal_minimum_delta = 0;  // [m]
  uint8_t src = 0;                     // MAV_COLLISION_SRC
  uint8_t action = 0;                  // MAV_COLLISION_ACTION
  uint8_t threat_level = 0;            // MAV_COLLISION_THREAT_LEVEL
  /// The fields in wire order, for PackIo and UnpackIo.
  template <class M, class Io>
  static void visit(M& m, Io& io) {
    io(m.id)(m.time_to_minimum_delta)(m.altitude_minimum_delta)(m.horizontal_minimum_delta)(m.src)(m.action)(m.threat_level);
  }
  Bytes pack() const;
  static Collision unpack(const Bytes& payload);
};

}  // namespace dsaa::mavlink
