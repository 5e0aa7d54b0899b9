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

}  // namespace

std::optional<MessageInfo> message_info(uint32_t msgid) {
  for (const auto& m : kTable) {
    if (m.id == msgid) return m;
  }
  return std::nullopt;
}

namespace {
size_t full_length(uint32_t id) { return message_info(id)->max_length; }

template <class Msg>
Bytes pack_fields(const Msg& m) {
  PackIo io;
  Msg::visit(m, io);
  return io.take();
}
template <class Msg>
Msg unpack_fields(const Bytes& payload) {
  UnpackIo io(payload, full_length(Msg::kId));
  Msg m;
  Msg::visit(m, io);
  return m;
}
}  // namespace

#define DSAA_MAVLINK_PACK(Msg)                                        \
  Bytes Msg::pack() const { return pack_fields(*this); }              \
  Msg Msg::unpack(const Bytes& p) { return unpack_fields<Msg>(p); }

DSAA_MAVLINK_PACK(Heartbeat)
DSAA_MAVLINK_PACK(SysStatus)
DSAA_MAVLINK_PACK(Attitude)
DSAA_MAVLINK_PACK(GlobalPositionInt)
DSAA_MAVLINK_PACK(CommandLong)
DSAA_MAVLINK_PACK(CommandAck)
DSAA_MAVLINK_PACK(Statustext)
DSAA_MAVLINK_PACK(Collision)
#undef DSAA_MAVLINK_PACK

// The callsign is char[9]: at most 8 characters and a terminating NUL.
Bytes AdsbVehicle::pack() const {
  AdsbVehicle m = *this;
  if (m.callsign.size() > 8) m.callsign.resize(8);
  return pack_fields(m);
}
AdsbVehicle AdsbVehicle::unpack(const Bytes& p) { return unpack_fields<AdsbVehicle>(p); }

}  // namespace dsaa::mavlink
