// Bit-exact pack/unpack of the catalogue's frames (catalogue.hpp), with range checks that name
// the bad field, the rolling-counter check, and the typed messages the bridge and the FCC
// simulator exchange. No sockets, no DDS: a Frame is plain bytes.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dsaa/can/catalogue.hpp"

namespace dsaa::can {

/// One classic CAN frame as the codec sees it (socket.hpp converts to struct can_frame).
struct Frame {
  uint32_t id = 0;        // 11-bit (or 29-bit when extended)
  bool extended = false;  // 29-bit identifier
  bool remote = false;    // remote transmission request
  uint8_t dlc = 0;
  std::array<uint8_t, 8> data{};
};

/// CRC-8 SAE J1850: poly 0x1D, init 0xFF, final xor 0xFF ("123456789" -> 0x4B).
uint8_t crc8_j1850(const uint8_t* p, size_t n);
/// The CRC a frame of `id` must carry over its bytes 0..6.
uint8_t frame_crc(uint32_t id, const std::array<uint8_t, 8>& data);

/// Raw bits [start, start+len) in Intel order (len <= 64).
uint64_t get_bits(const std::array<uint8_t, 8>& d, unsigned start, unsigned len);
void set_bits(std::array<uint8_t, 8>& d, unsigned start, unsigned len, uint64_t v);

/// Payload signal values of one frame, in FrameDef::signals order (Counter/CRC excluded).
constexpr size_t kMaxSignals = 8;
using Values = std::array<double, kMaxSignals>;

/// Packs `v` into `out` with `counter` and the CRC. Returns "" or the reason, naming the frame
/// and the field ("NAV_ATT.Pitch = 2 rad outside [-1.5708, 1.5708]").
std::string encode(const FrameDef& f, const Values& v, uint8_t counter, Frame& out);

/// Why a received frame was rejected.
enum class Reject {
  kNone,
  kErrorFrame,       // a CAN error frame (CAN_ERR_FLAG): bus errors, bus-off, controller state
  kFormat,           // extended identifier or remote frame: not in the catalogue's format
  kUnknownId,        // identifier not in the catalogue
  kWrongDlc,         // DLC other than 8
  kBadCrc,           // CRC does not match identifier and bytes 0..6
  kOutOfRange,       // a signal's raw value decodes outside its range
  kRepeatedCounter,  // same Counter as the previous frame on this identifier
  kStaleCounter,     // Counter behind the previous one (an old frame)
  kWrongSender,      // a frame this node sends itself, received from the bus
};
const char* to_string(Reject r);

struct Decoded {
  const FrameDef* def = nullptr;
  uint8_t counter = 0;
  Values values{};
  Reject reject = Reject::kNone;
  std::string detail;  // one line naming the frame and what was wrong
};

/// Unpacks and checks format, identifier, DLC, CRC and every signal's range (not the counter).
Decoded decode(const Frame& f);

/// Rolling-counter check per identifier. A step of 1..7 is accepted (steps > 1 count lost
/// frames); 0 is a repeat, 8..15 a stale frame, both rejected. After `resync_ns` without a
/// frame on an identifier any counter is accepted again (sender restart).
class CounterMonitor {
 public:
  explicit CounterMonitor(int64_t resync_ns = 500'000'000) : resync_ns_(resync_ns) {}
  /// Checks and, when accepted, records. `lost` receives the frames missed before this one.
  Reject check(uint32_t id, uint8_t counter, int64_t now_ns, uint32_t& lost);

 private:
  struct Last {
    bool seen = false;
    uint8_t counter = 0;
    int64_t t_ns = 0;
  };
  int64_t resync_ns_;
  std::vector<Last> last_ = std::vector<Last>(0x800);  // per 11-bit identifier
};

/// Counters per identifier on the sending side.
class CounterSource {
 public:
  uint8_t next(uint32_t id) { return static_cast<uint8_t>(c_[id]++ & 0x0F); }

 private:
  std::map<uint32_t, uint32_t> c_;
};

/// The receive pipeline of one node: decode, refuse the node's own identifiers, check the
/// counter; counts accepted frames, lost frames (counter gaps) and rejects by reason.
class FrameChecker {
 public:
  explicit FrameChecker(Node self, int64_t resync_ns = 500'000'000) : self_(self), counters_(resync_ns) {}
  /// The decoded frame; reject != kNone says why it is refused. `lost` counts frames missed.
  Decoded check(const Frame& f, int64_t now_ns, uint32_t& lost);
  uint64_t accepted() const { return accepted_; }
  uint64_t lost() const { return lost_; }
  uint64_t rejected(Reject r) const;
  uint64_t rejected_total() const;
  /// Counts an error frame (they have no catalogue entry).
  void count_error_frame() { ++rejects_[Reject::kErrorFrame]; }

 private:
  Node self_;
  CounterMonitor counters_;
  uint64_t accepted_ = 0, lost_ = 0;
  std::map<Reject, uint64_t> rejects_;
};

// ---- typed messages -------------------------------------------------------------------

/// One navigation solution (FCC -> RTT), nine frames.
struct NavData {
  int64_t sample_time_us = 0;
  bool valid = false;
  double lat_rad = 0, lon_rad = 0, alt_m = 0;
  double declination_rad = 0;
  std::array<double, 3> vel_ned_mps{};
  double heading_rad = 0, pitch_rad = 0, roll_rad = 0;
  std::array<double, 3> rates_radps{};
  std::array<double, 3> accel_mps2{};
  std::array<double, 3> att_sigma_rad{};  // heading, pitch, roll
  std::array<double, 3> pos_sigma_m{};
  std::array<double, 3> vel_sigma_mps{};
};
using NavFrames = std::array<Frame, kNavFrames>;
/// All nine frames with one counter. Returns "" or the first bad field.
std::string encode_nav(const NavData& n, uint8_t counter, NavFrames& out);

/// Collects NAV frames; returns the solution when all nine frames of one counter value arrived.
class NavAssembler {
 public:
  std::optional<NavData> add(const Decoded& d);
  /// Incomplete solutions dropped because a newer counter started before they completed.
  uint64_t incomplete() const { return incomplete_; }

 private:
  std::array<std::optional<Decoded>, kNavFrames> parts_{};
  std::optional<uint8_t> counter_;
  uint64_t incomplete_ = 0;
};

struct ManeuverData {
  unsigned mode = 0;  // AvoidMode
  bool active = false;
  unsigned alert_level = 0;
  double speed_mps = 0, flight_path_rad = 0, track_rad = 0;
  uint32_t track_id = 0;
  double predicted_miss_m = 0;  // NaN: none
};
std::string encode_maneuver(const ManeuverData& m, uint8_t counter, std::array<Frame, 2>& out);
/// From the decoded MNVR_CMD and MNVR_INFO frames.
ManeuverData decode_maneuver(const Decoded& cmd, const Decoded& info);

struct StatusData {
  unsigned track_count = 0, threat_count = 0, max_alert = 0, avoid_mode = 0;
  bool cmd_active = false, nav_ok = false;
};
std::string encode_status(const StatusData& s, uint8_t counter, Frame& out);
StatusData decode_status(const Decoded& d);

struct ThreatData {
  unsigned slot = 0, alert_level = 0;
  bool bubble = false;
  uint32_t track_id = 0;
  double time_to_violation_s = 0;  // NaN: none
  double hmd_m = 0, hsep_m = 0, vsep_m = 0, tcpa_s = 0;
};
std::string encode_threat(const ThreatData& t, uint8_t counter_threat, uint8_t counter_geom, std::array<Frame, 2>& out);
ThreatData decode_threat(const Decoded& threat, const Decoded& geom);

struct TrackData {
  unsigned slot = 0, status = 0, sensors = 0;
  uint32_t track_id = 0;
  double range_m = 0, range_sigma_m = 0, azimuth_rad = 0, elevation_rad = 0, range_rate_mps = 0;
};
std::string encode_track(const TrackData& t, uint8_t counter_track, uint8_t counter_angles, std::array<Frame, 2>& out);
TrackData decode_track(const Decoded& track, const Decoded& angles);

}  // namespace dsaa::can
