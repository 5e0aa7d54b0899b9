// The CAN message catalogue between the RTT box and the flight control computer (FCC): every
// frame's identifier, period, sender and signals. This table is the one definition; the DBC
// file deploy/can/dsaa.dbc is written from it (dsaa-can-dbc) and test_can_dbc checks that the
// committed file and this table agree on every signal. docs/can.md explains each message.
//
// Classic CAN 2.0A (11-bit identifiers, DLC 8). Byte order Intel (little-endian, DBC "@1"),
// bit numbering as in DBC: bit k is bit (k % 8) of byte (k / 8). Every frame carries
//   Counter  bits 52..55  rolling 0..15, +1 per frame sent on that identifier
//   CRC      bits 56..63  CRC-8 SAE J1850 over the identifier (2 bytes, little-endian) and bytes 0..6
// so the payload signals live in bits 0..51.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace dsaa::can {

constexpr unsigned kCounterStart = 52;
constexpr unsigned kCounterLength = 4;
constexpr unsigned kCrcStart = 56;
constexpr unsigned kCrcLength = 8;
constexpr unsigned kPayloadBits = 52;
constexpr uint8_t kDlc = 8;

enum class Node { kFcc, kRtt };
const char* to_string(Node n);

struct Signal {
  const char* name;
  unsigned start;       // [bit] DBC start bit (Intel order)
  unsigned length;      // [bit]
  bool is_signed;       // two's complement
  double scale;         // physical = raw * scale + offset
  double offset;
  double min, max;      // physical range accepted on both sides (values outside: an error)
  const char* unit;
  bool has_none;        // raw all-ones means "no value" (NaN physical); the range excludes it
  bool clamp;           // values beyond the range are sent as the range limit ("at least")
  const char* comment;
};

struct FrameDef {
  const char* name;
  uint32_t id;          // 11-bit identifier
  unsigned period_ms;   // cycle time
  Node sender;
  std::vector<Signal> signals;  // payload signals, then Counter and CRC
  const char* comment;
};

/// Every frame of the catalogue, in identifier order.
const std::vector<FrameDef>& catalogue();
/// The definition of `id`, or nullptr for an identifier the catalogue does not have.
const FrameDef* find_frame(uint32_t id);
/// Index of signal `name` in `f.signals`; throws std::out_of_range when absent.
size_t signal_index(const FrameDef& f, const std::string& name);

/// Identifiers (the enumeration is what the codec and the bridge use).
namespace id {
constexpr uint32_t kManeuverCmd = 0x080;
constexpr uint32_t kManeuverInfo = 0x081;
constexpr uint32_t kDaaStatus = 0x090;
constexpr uint32_t kNavTime = 0x100;
constexpr uint32_t kNavLat = 0x101;
constexpr uint32_t kNavLon = 0x102;
constexpr uint32_t kNavVel = 0x103;
constexpr uint32_t kNavAtt = 0x104;
constexpr uint32_t kNavRates = 0x105;
constexpr uint32_t kNavAccel = 0x106;
constexpr uint32_t kNavAttSigma = 0x107;
constexpr uint32_t kNavSigma = 0x108;
constexpr uint32_t kThreat = 0x200;
constexpr uint32_t kThreatGeom = 0x201;
constexpr uint32_t kTrack = 0x280;
constexpr uint32_t kTrackAngles = 0x281;
}  // namespace id

/// The nine NAV frames that together carry one navigation solution (same Counter value).
constexpr uint32_t kNavIds[] = {id::kNavTime,  id::kNavLat,   id::kNavLon,      id::kNavVel,  id::kNavAtt,
                                id::kNavRates, id::kNavAccel, id::kNavAttSigma, id::kNavSigma};
constexpr size_t kNavFrames = sizeof(kNavIds) / sizeof(kNavIds[0]);
/// Threat and track frames are sent once per threat / track, with a slot number.
constexpr unsigned kMaxThreatSlots = 4;
constexpr unsigned kMaxTrackSlots = 8;

}  // namespace dsaa::can
