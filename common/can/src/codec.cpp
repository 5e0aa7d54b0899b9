#include "dsaa/can/codec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace dsaa::can {

namespace {

std::string fmt(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

uint64_t mask(unsigned len) { return len >= 64 ? ~uint64_t{0} : ((uint64_t{1} << len) - 1); }

std::string field(const FrameDef& f, const Signal& s) { return std::string(f.name) + "." + s.name; }

// Packs one physical value; "" or the reason.
std::string pack_signal(const FrameDef& f, const Signal& s, double v, std::array<uint8_t, 8>& d) {
  uint64_t raw;
  if (std::isnan(v) && s.has_none) {
    raw = mask(s.length);
  } else {
    if (!std::isfinite(v)) return field(f, s) + " is not finite (" + fmt(v) + ")";
    if (s.clamp) {
      v = std::clamp(v, s.min, s.max);
    } else if (v < s.min || v > s.max) {
      return field(f, s) + " = " + fmt(v) + (*s.unit ? std::string(" ") + s.unit : "") + " outside [" + fmt(s.min) + ", " +
             fmt(s.max) + "]";
    }
    const long long r = std::llround((v - s.offset) / s.scale);
    raw = static_cast<uint64_t>(r) & mask(s.length);
  }
  set_bits(d, s.start, s.length, raw);
  return {};
}

double unpack_signal(const Signal& s, const std::array<uint8_t, 8>& d) {
  const uint64_t raw = get_bits(d, s.start, s.length);
  if (s.has_none && raw == mask(s.length)) return std::nan("");
  if (s.is_signed) {
    const uint64_t sign = uint64_t{1} << (s.length - 1);
    const int64_t v = static_cast<int64_t>((raw ^ sign)) - static_cast<int64_t>(sign);
    return static_cast<double>(v) * s.scale + s.offset;
  }
  return static_cast<double>(raw) * s.scale + s.offset;
}

size_t payload_count(const FrameDef& f) { return f.signals.size() - 2; }

}  // namespace

namespace {
// CRC-8 SAE J1850 by table (one lookup per byte).
struct Crc8Table {
  uint8_t t[256];
  Crc8Table() {
    for (int i = 0; i < 256; ++i) {
      uint8_t c = static_cast<uint8_t>(i);
      for (int b = 0; b < 8; ++b) c = static_cast<uint8_t>((c & 0x80) ? ((c << 1) ^ 0x1D) : (c << 1));
      t[i] = c;
    }
  }
};
const Crc8Table kCrc8;
}  // namespace

uint8_t crc8_j1850(const uint8_t* p, size_t n) {
  uint8_t crc = 0xFF;
  for (size_t i = 0; i < n; ++i) crc = kCrc8.t[crc ^ p[i]];
  return static_cast<uint8_t>(crc ^ 0xFF);
}

uint8_t frame_crc(uint32_t frame_id, const std::array<uint8_t, 8>& data) {
  uint8_t buf[9] = {static_cast<uint8_t>(frame_id & 0xFF), static_cast<uint8_t>((frame_id >> 8) & 0xFF)};
  std::copy(data.begin(), data.begin() + 7, buf + 2);
  return crc8_j1850(buf, 9);
}

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "Intel-order signals are read as one little-endian word");

uint64_t get_bits(const std::array<uint8_t, 8>& d, unsigned start, unsigned len) {
  uint64_t all;
  std::memcpy(&all, d.data(), 8);
  return (all >> start) & mask(len);
}

void set_bits(std::array<uint8_t, 8>& d, unsigned start, unsigned len, uint64_t v) {
  uint64_t all;
  std::memcpy(&all, d.data(), 8);
  const uint64_t m = mask(len) << start;
  all = (all & ~m) | ((v << start) & m);
  std::memcpy(d.data(), &all, 8);
}

std::string encode(const FrameDef& f, const Values& v, uint8_t counter, Frame& out) {
  out = Frame{};
  out.id = f.id;
  out.dlc = kDlc;
  for (size_t i = 0; i < payload_count(f); ++i)
    if (auto e = pack_signal(f, f.signals[i], v[i], out.data); !e.empty()) return e;
  set_bits(out.data, kCounterStart, kCounterLength, counter & 0x0F);
  out.data[7] = frame_crc(f.id, out.data);
  return {};
}

const char* to_string(Reject r) {
  switch (r) {
    case Reject::kNone: return "ok";
    case Reject::kErrorFrame: return "error_frame";
    case Reject::kFormat: return "format";
    case Reject::kUnknownId: return "unknown_id";
    case Reject::kWrongDlc: return "wrong_dlc";
    case Reject::kBadCrc: return "bad_crc";
    case Reject::kOutOfRange: return "out_of_range";
    case Reject::kRepeatedCounter: return "repeated_counter";
    case Reject::kStaleCounter: return "stale_counter";
    case Reject::kWrongSender: return "wrong_sender";
  }
  return "?";
}

Decoded decode(const Frame& f) {
  Decoded d;
  char idbuf[16] = "";
  if (f.extended || f.remote || !find_frame(f.id) || f.dlc != kDlc) std::snprintf(idbuf, sizeof idbuf, "0x%03X", f.id);
  if (f.extended || f.remote) {
    d.reject = Reject::kFormat;
    d.detail = std::string("frame ") + idbuf + (f.extended ? " has a 29-bit identifier" : " is a remote frame");
    return d;
  }
  d.def = find_frame(f.id);
  if (!d.def) {
    d.reject = Reject::kUnknownId;
    d.detail = std::string("identifier ") + idbuf + " is not in the catalogue";
    return d;
  }
  const FrameDef& def = *d.def;
  if (f.dlc != kDlc) {
    d.reject = Reject::kWrongDlc;
    d.detail = std::string(def.name) + " (" + idbuf + ") has DLC " + std::to_string(f.dlc) + ", expected 8";
    return d;
  }
  const uint8_t want = frame_crc(f.id, f.data);
  if (f.data[7] != want) {
    d.reject = Reject::kBadCrc;
    char b[64];
    std::snprintf(b, sizeof b, " CRC 0x%02X, expected 0x%02X", f.data[7], want);
    d.detail = std::string(def.name) + b;
    return d;
  }
  d.counter = static_cast<uint8_t>(get_bits(f.data, kCounterStart, kCounterLength));
  for (size_t i = 0; i < payload_count(def); ++i) {
    const Signal& s = def.signals[i];
    const double v = unpack_signal(s, f.data);
    d.values[i] = v;
    if (!std::isnan(v) && (v < s.min - s.scale / 2 || v > s.max + s.scale / 2)) {
      d.reject = Reject::kOutOfRange;
      d.detail = field(def, s) + " = " + fmt(v) + " outside [" + fmt(s.min) + ", " + fmt(s.max) + "]";
      return d;
    }
  }
  return d;
}

Reject CounterMonitor::check(uint32_t frame_id, uint8_t counter, int64_t now_ns, uint32_t& lost) {
  lost = 0;
  Last& last = last_[frame_id & 0x7FF];
  if (!last.seen || now_ns - last.t_ns > resync_ns_) {
    last = Last{true, counter, now_ns};
    return Reject::kNone;
  }
  const unsigned step = (counter - last.counter) & 0x0F;
  if (step == 0) return Reject::kRepeatedCounter;
  if (step >= 8) return Reject::kStaleCounter;
  lost = step - 1;
  last = Last{true, counter, now_ns};
  return Reject::kNone;
}

Decoded FrameChecker::check(const Frame& f, int64_t now_ns, uint32_t& lost) {
  lost = 0;
  Decoded d = decode(f);
  if (d.reject == Reject::kNone && d.def->sender == self_) {
    d.reject = Reject::kWrongSender;
    d.detail = std::string(d.def->name) + " is sent by " + to_string(self_) + " itself, received from the bus";
  }
  if (d.reject == Reject::kNone) {
    d.reject = counters_.check(f.id, d.counter, now_ns, lost);
    if (d.reject != Reject::kNone)
      d.detail = std::string(d.def->name) + " Counter " + std::to_string(d.counter) +
                 (d.reject == Reject::kRepeatedCounter ? " repeats the previous frame's" : " is behind the previous frame's");
  }
  if (d.reject != Reject::kNone) {
    ++rejects_[d.reject];
    return d;
  }
  ++accepted_;
  lost_ += lost;
  return d;
}

uint64_t FrameChecker::rejected(Reject r) const {
  auto it = rejects_.find(r);
  return it == rejects_.end() ? 0 : it->second;
}

uint64_t FrameChecker::rejected_total() const {
  uint64_t n = 0;
  for (const auto& [r, c] : rejects_) n += c;
  return n;
}

// ---- typed -----------------------------------------------------------------------------

std::string encode_nav(const NavData& n, uint8_t counter, NavFrames& out) {
  const Values v[kNavFrames] = {
      {static_cast<double>(n.sample_time_us)},
      {n.lat_rad, n.alt_m},
      {n.lon_rad, n.valid ? 1.0 : 0.0, n.declination_rad},
      {n.vel_ned_mps[0], n.vel_ned_mps[1], n.vel_ned_mps[2]},
      {n.heading_rad, n.pitch_rad, n.roll_rad},
      {n.rates_radps[0], n.rates_radps[1], n.rates_radps[2]},
      {n.accel_mps2[0], n.accel_mps2[1], n.accel_mps2[2]},
      {n.att_sigma_rad[0], n.att_sigma_rad[1], n.att_sigma_rad[2]},
      {n.pos_sigma_m[0], n.pos_sigma_m[1], n.pos_sigma_m[2], n.vel_sigma_mps[0], n.vel_sigma_mps[1], n.vel_sigma_mps[2]},
  };
  for (size_t i = 0; i < kNavFrames; ++i)
    if (auto e = encode(*find_frame(kNavIds[i]), v[i], counter, out[i]); !e.empty()) return e;
  return {};
}

std::optional<NavData> NavAssembler::add(const Decoded& d) {
  if (!d.def || d.reject != Reject::kNone) return std::nullopt;
  size_t k = kNavFrames;
  for (size_t i = 0; i < kNavFrames; ++i)
    if (kNavIds[i] == d.def->id) k = i;
  if (k == kNavFrames) return std::nullopt;
  if (counter_ && *counter_ != d.counter) {
    for (const auto& p : parts_)
      if (p) {
        ++incomplete_;
        break;
      }
    parts_ = {};
  }
  counter_ = d.counter;
  parts_[k] = d;
  for (const auto& p : parts_)
    if (!p) return std::nullopt;
  const auto v = [&](size_t frame, size_t sig) { return parts_[frame]->values[sig]; };
  NavData n;
  n.sample_time_us = static_cast<int64_t>(v(0, 0));
  n.lat_rad = v(1, 0);
  n.alt_m = v(1, 1);
  n.lon_rad = v(2, 0);
  n.valid = v(2, 1) != 0;
  n.declination_rad = v(2, 2);
  for (size_t i = 0; i < 3; ++i) {
    n.vel_ned_mps[i] = v(3, i);
    n.rates_radps[i] = v(5, i);
    n.accel_mps2[i] = v(6, i);
    n.att_sigma_rad[i] = v(7, i);
    n.pos_sigma_m[i] = v(8, i);
    n.vel_sigma_mps[i] = v(8, 3 + i);
  }
  n.heading_rad = v(4, 0);
  n.pitch_rad = v(4, 1);
  n.roll_rad = v(4, 2);
  parts_ = {};
  counter_.reset();
  return n;
}

std::string encode_maneuver(const ManeuverData& m, uint8_t counter, std::array<Frame, 2>& out) {
  if (auto e = encode(*find_frame(id::kManeuverCmd),
                      {double(m.mode), m.active ? 1.0 : 0.0, double(m.alert_level), m.speed_mps, m.flight_path_rad, m.track_rad},
                      counter, out[0]);
      !e.empty())
    return e;
  return encode(*find_frame(id::kManeuverInfo), {double(m.track_id), m.predicted_miss_m}, counter, out[1]);
}

ManeuverData decode_maneuver(const Decoded& c, const Decoded& i) {
  ManeuverData m;
  m.mode = static_cast<unsigned>(c.values[0]);
  m.active = c.values[1] != 0;
  m.alert_level = static_cast<unsigned>(c.values[2]);
  m.speed_mps = c.values[3];
  m.flight_path_rad = c.values[4];
  m.track_rad = c.values[5];
  m.track_id = static_cast<uint32_t>(i.values[0]);
  m.predicted_miss_m = i.values[1];
  return m;
}

std::string encode_status(const StatusData& s, uint8_t counter, Frame& out) {
  return encode(*find_frame(id::kDaaStatus),
                {double(s.track_count), double(s.threat_count), double(s.max_alert), double(s.avoid_mode),
                 s.cmd_active ? 1.0 : 0.0, s.nav_ok ? 1.0 : 0.0},
                counter, out);
}

StatusData decode_status(const Decoded& d) {
  StatusData s;
  s.track_count = static_cast<unsigned>(d.values[0]);
  s.threat_count = static_cast<unsigned>(d.values[1]);
  s.max_alert = static_cast<unsigned>(d.values[2]);
  s.avoid_mode = static_cast<unsigned>(d.values[3]);
  s.cmd_active = d.values[4] != 0;
  s.nav_ok = d.values[5] != 0;
  return s;
}

std::string encode_threat(const ThreatData& t, uint8_t c1, uint8_t c2, std::array<Frame, 2>& out) {
  if (auto e = encode(*find_frame(id::kThreat),
                      {double(t.slot), double(t.alert_level), t.bubble ? 1.0 : 0.0, double(t.track_id), t.time_to_violation_s, t.hmd_m},
                      c1, out[0]);
      !e.empty())
    return e;
  return encode(*find_frame(id::kThreatGeom), {double(t.slot), t.hsep_m, t.vsep_m, t.tcpa_s}, c2, out[1]);
}

ThreatData decode_threat(const Decoded& a, const Decoded& g) {
  ThreatData t;
  t.slot = static_cast<unsigned>(a.values[0]);
  t.alert_level = static_cast<unsigned>(a.values[1]);
  t.bubble = a.values[2] != 0;
  t.track_id = static_cast<uint32_t>(a.values[3]);
  t.time_to_violation_s = a.values[4];
  t.hmd_m = a.values[5];
  t.hsep_m = g.values[1];
  t.vsep_m = g.values[2];
  t.tcpa_s = g.values[3];
  return t;
}

std::string encode_track(const TrackData& t, uint8_t c1, uint8_t c2, std::array<Frame, 2>& out) {
  if (auto e = encode(*find_frame(id::kTrack),
                      {double(t.slot), double(t.status), double(t.sensors), double(t.track_id), t.range_m, t.range_sigma_m}, c1,
                      out[0]);
      !e.empty())
    return e;
  return encode(*find_frame(id::kTrackAngles), {double(t.slot), t.azimuth_rad, t.elevation_rad, t.range_rate_mps}, c2, out[1]);
}

TrackData decode_track(const Decoded& a, const Decoded& g) {
  TrackData t;
  t.slot = static_cast<unsigned>(a.values[0]);
  t.status = static_cast<unsigned>(a.values[1]);
  t.sensors = static_cast<unsigned>(a.values[2]);
  t.track_id = static_cast<uint32_t>(a.values[3]);
  t.range_m = a.values[4];
  t.range_sigma_m = a.values[5];
  t.azimuth_rad = g.values[1];
  t.elevation_rad = g.values[2];
  t.range_rate_mps = g.values[3];
  return t;
}

}  // namespace dsaa::can
