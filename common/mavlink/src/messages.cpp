#include "dsaa/mavlink/messages.hpp"

#include <array>

namespace dsaa::mavlink {

namespace {
constexpr std::array<MessageInfo, 9> kTable{{
    {0, "HEARTBEAT", 50, 9, 9},
    {1, "SYS_STATUS", 124, 31, 43},
    {30, "ATTITUDE", 39, 28, 28},
    {33, "GLOBAL_POSITION_INT", 104, 28, 28},
    {76, "COMMAND_LONG", 152, 33, 33},
    {77, "COMMAND_ACK", 143, 3, 10},
    {246, "ADSB_VEHICLE", 184, 38, 38},
    {247, "COLLISION", 81, 19, 19},
    {253, "STATUSTEXT", 83, 51, 54},
}};

size_t full_length(uint32_t id) { return message_info(id)->max_length; }
}  // namespace

std::optional<MessageInfo> message_info(uint32_t msgid) {
  for (const auto& m : kTable) {
    if (m.id == msgid) return m;
  }
  return std::nullopt;
}

Bytes Heartbeat::pack() const {
  Writer w;
  w.u32(custom_mode).u8(type).u8(autopilot).u8(base_mode).u8(system_status).u8(mavlink_version);
  return w.take();
}
Heartbeat Heartbeat::unpack(const Bytes& p) {
  Reader r(p, full_length(kId));
  Heartbeat m;
  m.custom_mode = r.u32();
  m.type = r.u8();
  m.autopilot = r.u8();
  m.base_mode = r.u8();
  m.system_status = r.u8();
  m.mavlink_version = r.u8();
  return m;
}

Bytes SysStatus::pack() const {
  Writer w;
  w.u32(onboard_control_sensors_present).u32(onboard_control_sensors_enabled).u32(onboard_control_sensors_health);
  w.u16(load).u16(voltage_battery).i16(current_battery).u16(drop_rate_comm).u16(errors_comm);
  w.u16(errors_count1).u16(errors_count2).u16(errors_count3).u16(errors_count4).i8(battery_remaining);
  w.u32(onboard_control_sensors_present_extended).u32(onboard_control_sensors_enabled_extended);
  w.u32(onboard_control_sensors_health_extended);
  return w.take();
}
SysStatus SysStatus::unpack(const Bytes& p) {
  Reader r(p, full_length(kId));
  SysStatus m;
  m.onboard_control_sensors_present = r.u32();
  m.onboard_control_sensors_enabled = r.u32();
  m.onboard_control_sensors_health = r.u32();
  m.load = r.u16();
  m.voltage_battery = r.u16();
  m.current_battery = r.i16();
  m.drop_rate_comm = r.u16();
  m.errors_comm = r.u16();
  m.errors_count1 = r.u16();
  m.errors_count2 = r.u16();
  m.errors_count3 = r.u16();
  m.errors_count4 = r.u16();
  m.battery_remaining = r.i8();
  m.onboard_control_sensors_present_extended = r.u32();
  m.onboard_control_sensors_enabled_extended = r.u32();
  m.onboard_control_sensors_health_extended = r.u32();
  return m;
}

Bytes Attitude::pack() const {
  Writer w;
  w.u32(time_boot_ms).f32(roll).f32(pitch).f32(yaw).f32(rollspeed).f32(pitchspeed).f32(yawspeed);
  return w.take();
}
Attitude Attitude::unpack(const Bytes& p) {
  Reader r(p, full_length(kId));
  Attitude m;
  m.time_boot_ms = r.u32();
  m.roll = r.f32();
  m.pitch = r.f32();
  m.yaw = r.f32();
  m.rollspeed = r.f32();
  m.pitchspeed = r.f32();
  m.yawspeed = r.f32();
  return m;
}

Bytes GlobalPositionInt::pack() const {
  Writer w;
  w.u32(time_boot_ms).i32(lat).i32(lon).i32(alt).i32(relative_alt).i16(vx).i16(vy).i16(vz).u16(hdg);
  return w.take();
}
GlobalPositionInt GlobalPositionInt::unpack(const Bytes& p) {
  Reader r(p, full_length(kId));
  GlobalPositionInt m;
  m.time_boot_ms = r.u32();
  m.lat = r.i32();
  m.lon = r.i32();
  m.alt = r.i32();
  m.relative_alt = r.i32();
  m.vx = r.i16();
  m.vy = r.i16();
  m.vz = r.i16();
  m.hdg = r.u16();
  return m;
}

Bytes CommandLong::pack() const {
  Writer w;
  w.f32(param1).f32(param2).f32(param3).f32(param4).f32(param5).f32(param6).f32(param7);
  w.u16(command).u8(target_system).u8(target_component).u8(confirmation);
  return w.take();
}
CommandLong CommandLong::unpack(const Bytes& p) {
  Reader r(p, full_length(kId));
  CommandLong m;
  m.param1 = r.f32();
  m.param2 = r.f32();
  m.param3 = r.f32();
  m.param4 = r.f32();
  m.param5 = r.f32();
  m.param6 = r.f32();
  m.param7 = r.f32();
  m.command = r.u16();
  m.target_system = r.u8();
  m.target_component = r.u8();
  m.confirmation = r.u8();
  return m;
}

Bytes CommandAck::pack() const {
  Writer w;
  w.u16(command).u8(result).u8(progress).i32(result_param2).u8(target_system).u8(target_component);
  return w.take();
}
CommandAck CommandAck::unpack(const Bytes& p) {
  Reader r(p, full_length(kId));
  CommandAck m;
  m.command = r.u16();
  m.result = r.u8();
  m.progress = r.u8();
  m.result_param2 = r.i32();
  m.target_system = r.u8();
  m.target_component = r.u8();
  return m;
}

Bytes Statustext::pack() const {
  Writer w;
  w.u8(severity).chars(text, kTextLength).u16(id).u8(chunk_seq);
  return w.take();
}
Statustext Statustext::unpack(const Bytes& p) {
  Reader r(p, full_length(kId));
  Statustext m;
  m.severity = r.u8();
  m.text = r.chars(kTextLength);
  m.id = r.u16();
  m.chunk_seq = r.u8();
  return m;
}

Bytes AdsbVehicle::pack() const {
  Writer w;
  w.u32(icao_address).i32(lat).i32(lon).i32(altitude).u16(heading).u16(hor_velocity).i16(ver_velocity);
  w.u16(flags).u16(squawk).u8(altitude_type).chars(callsign.substr(0, 8), 9).u8(emitter_type).u8(tslc);
  return w.take();
}
AdsbVehicle AdsbVehicle::unpack(const Bytes& p) {
  Reader r(p, full_length(kId));
  AdsbVehicle m;
  m.icao_address = r.u32();
  m.lat = r.i32();
  m.lon = r.i32();
  m.altitude = r.i32();
  m.heading = r.u16();
  m.hor_velocity = r.u16();
  m.ver_velocity = r.i16();
  m.flags = r.u16();
  m.squawk = r.u16();
  m.altitude_type = r.u8();
  m.callsign = r.chars(9);
  m.emitter_type = r.u8();
  m.tslc = r.u8();
  return m;
}

Bytes Collision::pack() const {
  Writer w;
  w.u32(id).f32(time_to_minimum_delta).f32(altitude_minimum_delta).f32(horizontal_minimum_delta);
  w.u8(src).u8(action).u8(threat_level);
  return w.take();
}
Collision Collision::unpack(const Bytes& p) {
  Reader r(p, full_length(kId));
  Collision m;
  m.id = r.u32();
  m.time_to_minimum_delta = r.f32();
  m.altitude_minimum_delta = r.f32();
  m.horizontal_minimum_delta = r.f32();
  m.src = r.u8();
  m.action = r.u8();
  m.threat_level = r.u8();
  return m;
}

}  // namespace dsaa::mavlink
