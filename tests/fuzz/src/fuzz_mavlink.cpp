// libFuzzer target: MAVLink v2 parsing and the command uplink (common/mavlink, docs/gcs.md).
//
// Input: one control byte, then
//   bit 7 clear ("raw"): the bytes of a datagram / stream, as received;
//   bit 7 set ("built"): records [selector, sysid, compid, flags, n, n payload bytes]..., each
//          encoded by the real Encoder into a frame with a valid CRC (signed when flags bit 0 is
//          set), so that mutations reach the message decoding and the command rules.
//   bit 6: the uplink has a signing key (only validly signed frames pass);
//   bit 5: the uplink takes commands from system id 255 only;
//   bits 0-4: read size for the streaming parser (0: the whole input in one feed()).
// Checked: no crash, leak or undefined behaviour; every good frame has a known id and a payload
// within its length, and its raw bytes parse back alone to the same frame; the frames found do
// not depend on the read size; the uplink answers each COMMAND_LONG it refuses or accepts with
// one decision whose ack names the command, and its counters add up.
#include <cstdint>
#include <cstdlib>

#include "fuzz_check.hpp"
#include <vector>

#include "dsaa/mavlink/frame.hpp"
#include "dsaa/mavlink/messages.hpp"
#include "dsaa/mavlink/signing.hpp"
#include "dsaa/mavlink/uplink.hpp"

using namespace dsaa::mavlink;

namespace {


constexpr uint32_t kIds[] = {Heartbeat::kId, SysStatus::kId,  Attitude::kId,  GlobalPositionInt::kId, CommandLong::kId,
                             CommandAck::kId, AdsbVehicle::kId, Collision::kId, Statustext::kId};

SecretKey test_key() {
  SecretKey k{};
  for (size_t i = 0; i < k.size(); ++i) k[i] = static_cast<uint8_t>(i * 7 + 1);
  return k;
}

// Every message the codec knows, decoded from a (possibly truncated) payload.
void unpack_known(const Frame& f) {
  switch (f.msgid) {
    case Heartbeat::kId: (void)Heartbeat::unpack(f.payload); break;
    case SysStatus::kId: (void)SysStatus::unpack(f.payload); break;
    case Attitude::kId: (void)Attitude::unpack(f.payload); break;
    case GlobalPositionInt::kId: (void)GlobalPositionInt::unpack(f.payload); break;
    case CommandLong::kId: (void)CommandLong::unpack(f.payload); break;
    case CommandAck::kId: (void)CommandAck::unpack(f.payload); break;
    case AdsbVehicle::kId: (void)AdsbVehicle::unpack(f.payload); break;
    case Collision::kId: (void)Collision::unpack(f.payload); break;
    case Statustext::kId: (void)Statustext::unpack(f.payload); break;
    default: FUZZ_REQUIRE(false);
  }
}

std::vector<Bytes> parse_frames(const Bytes& in, size_t chunk) {
  std::vector<Bytes> frames;
  Parser p;
  auto take = [&](std::vector<ParseEvent> events) {
    for (const auto& ev : events) {
      if (!ev.frame) {
        FUZZ_REQUIRE(!ev.reason.empty());
        continue;
      }
      const Frame& f = *ev.frame;
      const auto info = message_info(f.msgid);
      FUZZ_REQUIRE(info.has_value());
      FUZZ_REQUIRE(!f.payload.empty() && f.payload.size() <= info->max_length);
      unpack_known(f);
      frames.push_back(f.raw);
    }
  };
  if (chunk == 0) chunk = in.size() ? in.size() : 1;
  for (size_t off = 0; off < in.size(); off += chunk) take(p.feed(in.data() + off, std::min(chunk, in.size() - off)));
  take(p.flush());
  return frames;
}

Bytes build(const uint8_t* d, size_t n) {
  Bytes out;
  SigningParams sp;
  sp.key = test_key();
  size_t i = 0;
  uint64_t ts = 1000;
  while (i + 5 <= n) {
    const uint32_t id = kIds[d[i] % (sizeof(kIds) / sizeof(kIds[0]))];
    Encoder e(d[i + 1], d[i + 2]);
    const uint8_t flags = d[i + 3];
    size_t len = d[i + 4];
    i += 5;
    len = std::min({len, n - i, static_cast<size_t>(message_info(id)->max_length)});
    Bytes payload(d + i, d + i + len);
    payload.resize(message_info(id)->max_length, 0);
    i += len;
    if (flags & 1) {
      sp.link_id = static_cast<uint8_t>(flags >> 1);
      e.enable_signing(sp);
    }
    ts += flags & 0x80 ? 0 : 1;  // sometimes a replayed timestamp
    const Bytes frame = e.encode(id, payload, ts);
    out.insert(out.end(), frame.begin(), frame.end());
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const uint8_t ctl = data[0];
  const Bytes in = (ctl & 0x80) ? build(data + 1, size - 1) : Bytes(data + 1, data + size);

  const auto whole = parse_frames(in, 0);
  if (ctl & 0x1F) FUZZ_REQUIRE(parse_frames(in, ctl & 0x1F) == whole);
  for (const auto& raw : whole) FUZZ_REQUIRE(parse_frames(raw, 0) == std::vector<Bytes>{raw});

  UplinkOptions o;
  o.allowed_address = "127.0.0.1";
  if (ctl & 0x40) o.key = test_key();
  if (ctl & 0x20) o.allowed_sysids = {255};
  Uplink up(o);
  const UplinkResult r = up.on_datagram(in, "127.0.0.1", 5000);
  size_t commands = 0;
  for (const auto& raw : whole) commands += raw.size() > 9 && raw[7] == CommandLong::kId && raw[8] == 0 && raw[9] == 0;
  FUZZ_REQUIRE(r.decisions.size() == commands);
  for (const auto& d : r.decisions) {
    FUZZ_REQUIRE(d.command.has_value() == (d.ack.result == mav_result::kAccepted));
    FUZZ_REQUIRE(d.command.has_value() == d.reason.empty());
  }
  const UplinkCounters& c = up.counters();
  FUZZ_REQUIRE(c.datagrams == 1 && c.refused_source == 0);
  FUZZ_REQUIRE(c.cmd_accepted + c.cmd_denied + c.cmd_unsupported + c.cmd_rate_limited == commands);
  FUZZ_REQUIRE(up.on_datagram(in, "10.0.0.1", 5000).decisions.empty());
  return 0;
}
