#include "dsaa/radar/protocol.hpp"

#include <array>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "dsaa/core/units.hpp"

namespace dsaa::radar {
namespace {

constexpr std::array<uint32_t, 256> make_crc_table() {
  std::array<uint32_t, 256> t{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}
constexpr auto kCrcTable = make_crc_table();

// Little-endian writer/reader.
class Writer {
 public:
  explicit Writer(std::vector<uint8_t>& out) : out_(out) {}
  void u8(uint8_t v) { out_.push_back(v); }
  void u16(uint16_t v) { put(v, 2); }
  void u32(uint32_t v) { put(v, 4); }
  void i64(int64_t v) { put(static_cast<uint64_t>(v), 8); }
  void f32(double v) {
    const float f = static_cast<float>(v);
    uint32_t bits;
    std::memcpy(&bits, &f, 4);
    u32(bits);
  }

 private:
  void put(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  std::vector<uint8_t>& out_;
};

class Reader {
 public:
  Reader(const uint8_t* p, std::size_t n) : p_(p), n_(n) {}
  uint8_t u8() { return static_cast<uint8_t>(get(1)); }
  uint16_t u16() { return static_cast<uint16_t>(get(2)); }
  uint32_t u32() { return static_cast<uint32_t>(get(4)); }
  int64_t i64() { return static_cast<int64_t>(get(8)); }
  double f32() {
    const uint32_t bits = u32();
    float f;
    std::memcpy(&f, &bits, 4);
    return static_cast<double>(f);
  }

 private:
  uint64_t get(int n) {
    if (off_ + static_cast<std::size_t>(n) > n_) throw std::out_of_range("read past payload");
    uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<uint64_t>(p_[off_ + i]) << (8 * i);
    off_ += static_cast<std::size_t>(n);
    return v;
  }
  const uint8_t* p_;
  std::size_t n_;
  std::size_t off_ = 0;
};

uint32_t load_u32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
         static_cast<uint32_t>(p[2]) << 16 | static_cast<uint32_t>(p[3]) << 24;
}

// Appends "name = value not in [lo, hi]" when v is NaN or outside [lo, hi]; lo_open makes
// the lower bound exclusive.
bool check(std::ostringstream& os, const char* name, double v, double lo, double hi,
           bool lo_open = false) {
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
  if (!ok) os << name << " = " << v << " not in " << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
  return ok;
}

std::string validate_plot(const Plot& p) {
  using L = PlotLimits;
  std::ostringstream os;
  constexpr double pi = core::kPi;
  // Angles travel as binary32: pi rounds up to 3.14159274, so allow that rounding.
  constexpr double pi32 = static_cast<double>(static_cast<float>(pi));
  constexpr double half_pi32 = static_cast<double>(static_cast<float>(pi / 2));
  if (p.sample_time_ns < 0) {
    os << "sample_time_ns = " << p.sample_time_ns << " not >= 0";
    return os.str();
  }
  // Stops at the first bad field, so the reason names exactly one.
  (void)(check(os, "range_m", p.range_m, 0, L::kMaxRangeM) &&
         check(os, "azimuth_rad", p.azimuth_rad, -pi32, pi32) &&
         check(os, "elevation_rad", p.elevation_rad, -half_pi32, half_pi32) &&
         check(os, "range_rate_mps", p.range_rate_mps, -L::kMaxRangeRateMps, L::kMaxRangeRateMps) &&
         check(os, "snr_db", p.snr_db, L::kMinSnrDb, L::kMaxSnrDb) &&
         check(os, "range_sigma_m", p.range_sigma_m, 0, L::kMaxRangeSigmaM, true) &&
         check(os, "azimuth_sigma_rad", p.azimuth_sigma_rad, 0, L::kMaxAngleSigmaRad, true) &&
         check(os, "elevation_sigma_rad", p.elevation_sigma_rad, 0, L::kMaxAngleSigmaRad, true) &&
         check(os, "range_rate_sigma_mps", p.range_rate_sigma_mps, 0, L::kMaxRangeRateSigmaMps, true));
  return os.str();
}

std::size_t payload_size(MessageType t, std::size_t plots) {
  return t == MessageType::PlotBatch ? kPlotBatchFixedSize + plots * kPlotSize : kStatusSize;
}

void encode_payload(Writer& w, const PlotBatch& b) {
  w.u32(b.scan_id);
  w.i64(b.scan_start_ns);
  w.i64(b.scan_end_ns);
  w.u16(static_cast<uint16_t>(b.plots.size()));
  w.u16(0);
  for (const Plot& p : b.plots) {
    w.u32(p.plot_id);
    w.i64(p.sample_time_ns);
    w.f32(p.range_m);
    w.f32(p.azimuth_rad);
    w.f32(p.elevation_rad);
    w.f32(p.range_rate_mps);
    w.f32(p.snr_db);
    w.f32(p.range_sigma_m);
    w.f32(p.azimuth_sigma_rad);
    w.f32(p.elevation_sigma_rad);
    w.f32(p.range_rate_sigma_mps);
  }
}

void encode_payload(Writer& w, const Status& s) {
  w.i64(s.radar_time_ns);
  w.u8(static_cast<uint8_t>(s.state));
  w.u8(s.transmitting ? 1 : 0);
  w.u16(0);
  w.f32(s.scan_period_s);
  w.u32(s.scans_completed);
  w.u32(s.fault_bits);
}

// Decodes and validates a payload whose CRC and length already passed.
std::variant<Message, std::string> decode_payload(MessageType t, const uint8_t* p, std::size_t n) {
  Reader r(p, n);
  if (t == MessageType::PlotBatch) {
    PlotBatch b;
    b.scan_id = r.u32();
    b.scan_start_ns = r.i64();
    b.scan_end_ns = r.i64();
    const uint16_t count = r.u16();
    const uint16_t reserved = r.u16();
    if (reserved != 0) return std::string("plot batch reserved field is ") + std::to_string(reserved);
    if (count > kMaxPlotsPerBatch || payload_size(t, count) != n) {
      return "plot_count " + std::to_string(count) + " does not match payload_length " + std::to_string(n);
    }
    b.plots.resize(count);
    for (Plot& q : b.plots) {
      q.plot_id = r.u32();
      q.sample_time_ns = r.i64();
      q.range_m = r.f32();
      q.azimuth_rad = r.f32();
      q.elevation_rad = r.f32();
      q.range_rate_mps = r.f32();
      q.snr_db = r.f32();
      q.range_sigma_m = r.f32();
      q.azimuth_sigma_rad = r.f32();
      q.elevation_sigma_rad = r.f32();
      q.range_rate_sigma_mps = r.f32();
    }
    std::string why = validate(b);
    if (!why.empty()) return why;
    return Message{std::move(b)};
  }
  Status s;
  s.radar_time_ns = r.i64();
  const uint8_t state = r.u8();
  const uint8_t tx = r.u8();
  const uint16_t reserved = r.u16();
  s.scan_period_s = r.f32();
  s.scans_completed = r.u32();
  s.fault_bits = r.u32();
  if (state > static_cast<uint8_t>(RadarState::Fault)) return "state = " + std::to_string(state) + " not in [0, 3]";
  if (tx > 1) return "transmitting = " + std::to_string(tx) + " not 0 or 1";
  if (reserved != 0) return "status reserved field is " + std::to_string(reserved);
  s.state = static_cast<RadarState>(state);
  s.transmitting = tx == 1;
  std::string why = validate(s);
  if (!why.empty()) return why;
  return Message{s};
}

}  // namespace

const char* to_string(FrameError e) {
  switch (e) {
    case FrameError::BadMagic: return "bad_magic";
    case FrameError::BadVersion: return "bad_version";
    case FrameError::BadType: return "bad_type";
    case FrameError::BadLength: return "bad_length";
    case FrameError::HeaderChecksum: return "header_checksum";
    case FrameError::PayloadChecksum: return "payload_checksum";
    case FrameError::Truncated: return "truncated";
    case FrameError::BadField: return "bad_field";
  }
  return "unknown";
}

uint32_t crc32(const uint8_t* data, std::size_t n, uint32_t crc) {
  crc = ~crc;
  for (std::size_t i = 0; i < n; ++i) crc = kCrcTable[(crc ^ data[i]) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

std::string validate(const PlotBatch& b) {
  std::ostringstream os;
  if (b.plots.size() > kMaxPlotsPerBatch) {
    os << "plot batch has " << b.plots.size() << " plots, more than " << kMaxPlotsPerBatch;
  } else if (b.scan_start_ns < 0) {
    os << "scan_start_ns = " << b.scan_start_ns << " not >= 0";
  } else if (b.scan_end_ns < b.scan_start_ns) {
    os << "scan_end_ns = " << b.scan_end_ns << " before scan_start_ns = " << b.scan_start_ns;
  } else {
    for (std::size_t i = 0; i < b.plots.size(); ++i) {
      const std::string why = validate_plot(b.plots[i]);
      if (!why.empty()) {
        os << "plot " << i << ": " << why;
        break;
      }
    }
  }
  return os.str();
}

std::string validate(const Status& s) {
  std::ostringstream os;
  if (s.radar_time_ns < 0) {
    os << "radar_time_ns = " << s.radar_time_ns << " not >= 0";
  } else if (static_cast<uint8_t>(s.state) > static_cast<uint8_t>(RadarState::Fault)) {
    os << "state = " << static_cast<int>(s.state) << " not in [0, 3]";
  } else {
    check(os, "scan_period_s", s.scan_period_s, 0, 60, true);
  }
  return os.str();
}

std::vector<uint8_t> encode(const Message& m, uint32_t sequence) {
  const bool batch = std::holds_alternative<PlotBatch>(m);
  const MessageType type = batch ? MessageType::PlotBatch : MessageType::Status;
  const std::string why = batch ? validate(std::get<PlotBatch>(m)) : validate(std::get<Status>(m));
  if (!why.empty()) throw std::invalid_argument("radar protocol encode: " + why);
  const std::size_t len = payload_size(type, batch ? std::get<PlotBatch>(m).plots.size() : 0);

  std::vector<uint8_t> out;
  out.reserve(kHeaderSize + len + kTrailerSize);
  Writer w(out);
  for (uint8_t c : kMagic) w.u8(c);
  w.u8(kProtocolVersion);
  w.u8(static_cast<uint8_t>(type));
  w.u16(0);
  w.u32(static_cast<uint32_t>(len));
  w.u32(sequence);
  w.u32(crc32(out.data(), 16));
  if (batch) {
    encode_payload(w, std::get<PlotBatch>(m));
  } else {
    encode_payload(w, std::get<Status>(m));
  }
  w.u32(crc32(out.data() + kHeaderSize, len));
  return out;
}

// ---------------------------------------------------------------------------------------------

void StreamDecoder::feed(const uint8_t* data, std::size_t n) {
  // Compact before growing, so the buffer stays bounded by one frame plus one read.
  if (pos_ > 0 && (pos_ >= 4096 || pos_ * 2 >= buf_.size())) {
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(pos_));
    pos_ = 0;
  }
  buf_.insert(buf_.end(), data, data + n);
}

bool StreamDecoder::header_valid_at(std::size_t pos) const {
  if (buf_.size() - pos < kHeaderSize) return false;
  const uint8_t* h = buf_.data() + pos;
  return std::memcmp(h, kMagic, 4) == 0 && crc32(h, 16) == load_u32(h + 16);
}

// Offset of the first position >= from where a frame could start: the magic, or a proper
// prefix of it at the very end of the buffer. buf_.size() if none.
std::size_t StreamDecoder::find_frame_start(std::size_t from) const {
  const std::size_t n = buf_.size();
  for (std::size_t i = from; i < n; ++i) {
    if (buf_[i] != kMagic[0]) continue;
    const std::size_t avail = std::min<std::size_t>(4, n - i);
    if (std::memcmp(buf_.data() + i, kMagic, avail) == 0) return i;
  }
  return n;
}

std::optional<DecodeError> StreamDecoder::skip_garbage() {
  const std::size_t start = find_frame_start(pos_);
  garbage_run_ += start - pos_;
  pos_ = start;
  // A run of garbage is reported once, when it ends at a full magic (find_frame_start stops
  // only there or at a magic prefix at the buffer end) or when it grows past kGarbageReport.
  const bool at_magic = buf_.size() - pos_ >= 4;
  if (garbage_run_ == 0 || !(at_magic || garbage_run_ >= kGarbageReportBytes)) return std::nullopt;
  const std::size_t skipped = garbage_run_;
  garbage_run_ = 0;
  if (resyncing_) return std::nullopt;  // these bytes belong to the frame already reported
  resyncing_ = true;
  return DecodeError{FrameError::BadMagic, "skipped " + std::to_string(skipped) + " bytes without a frame magic",
                     skipped};
}

std::optional<StreamDecoder::Result> StreamDecoder::next() {
  for (;;) {
    if (auto e = skip_garbage()) return *e;
    const std::size_t avail = buf_.size() - pos_;
    if (avail < kHeaderSize) return std::nullopt;
    const uint8_t* h = buf_.data() + pos_;

    // A header-level error drops one byte (the magic's first) and resynchronises from there.
    auto header_error = [&](FrameError kind, std::string why) -> Result {
      pos_ += 1;
      resyncing_ = true;
      return DecodeError{kind, std::move(why), 1};
    };
    if (crc32(h, 16) != load_u32(h + 16)) return header_error(FrameError::HeaderChecksum, "header CRC mismatch");
    const uint8_t version = h[4];
    const uint8_t type = h[5];
    const uint16_t reserved = static_cast<uint16_t>(h[6] | h[7] << 8);
    const uint32_t len = load_u32(h + 8);
    const uint32_t seq = load_u32(h + 12);
    if (version != kProtocolVersion) {
      return header_error(FrameError::BadVersion, "version " + std::to_string(version) + ", expected " +
                                                      std::to_string(kProtocolVersion));
    }
    if ((type != static_cast<uint8_t>(MessageType::PlotBatch) && type != static_cast<uint8_t>(MessageType::Status)) ||
        reserved != 0) {
      return header_error(FrameError::BadType, "message type " + std::to_string(type) + ", reserved " +
                                                   std::to_string(reserved));
    }
    const auto mtype = static_cast<MessageType>(type);
    const bool len_ok = mtype == MessageType::PlotBatch
                            ? len >= kPlotBatchFixedSize && len <= kMaxPayloadSize && (len - kPlotBatchFixedSize) % kPlotSize == 0
                            : len == kStatusSize;
    if (!len_ok) {
      return header_error(FrameError::BadLength,
                          std::string(len > kMaxPayloadSize ? "oversized: " : "") + "payload_length " +
                              std::to_string(len) + " invalid for message type " + std::to_string(type));
    }
    const std::size_t total = kHeaderSize + len + kTrailerSize;

    // A valid header of a new frame inside this one means this frame was cut short. Only
    // headers lying wholly inside this frame's extent count: each is then decidable once the
    // frame is complete, so the outcome never depends on how the stream was split into reads
    // (a frame complete in the buffer is never decoded while a header inside it is still
    // undecided). A new frame starting in this one's last 19 bytes fails the payload CRC
    // instead, and the resynchronisation finds it all the same.
    const std::size_t scan_end = std::min(avail, total);
    for (std::size_t i = find_frame_start(pos_ + 4); i < pos_ + scan_end && i + kHeaderSize <= pos_ + total;
         i = find_frame_start(i + 1)) {
      if (header_valid_at(i)) {
        const std::size_t skipped = i - pos_;
        pos_ = i;
        resyncing_ = false;
        return DecodeError{FrameError::Truncated,
                           "frame seq " + std::to_string(seq) + " cut after " + std::to_string(skipped) + " of " +
                               std::to_string(total) + " bytes",
                           skipped};
      }
      if (buf_.size() - i < kHeaderSize) break;  // can't tell yet; wait for more bytes
    }
    if (avail < total) return std::nullopt;

    const uint8_t* payload = h + kHeaderSize;
    if (crc32(payload, len) != load_u32(payload + len)) {
      return header_error(FrameError::PayloadChecksum, "payload CRC mismatch in frame seq " + std::to_string(seq));
    }
    std::variant<Message, std::string> decoded;
    try {
      decoded = decode_payload(mtype, payload, len);
    } catch (const std::exception& e) {  // lengths are checked above; this is a safety net
      decoded = std::string("payload decode failed: ") + e.what();
    }
    pos_ += total;
    resyncing_ = false;
    if (auto* why = std::get_if<std::string>(&decoded)) {
      return DecodeError{FrameError::BadField, "frame seq " + std::to_string(seq) + ": " + *why, total};
    }
    return Frame{seq, std::move(std::get<Message>(decoded))};
  }
}

std::optional<DecodeError> StreamDecoder::finish() {
  const std::size_t left = buf_.size() - pos_;
  const std::size_t garbage = garbage_run_;
  garbage_run_ = 0;
  const bool frame_start = left > 0 && find_frame_start(pos_) == pos_;
  const bool was_resyncing = resyncing_;
  buf_.clear();
  pos_ = 0;
  resyncing_ = false;
  if (frame_start) {
    return DecodeError{FrameError::Truncated, "stream ended inside a frame (" + std::to_string(left) + " bytes)",
                       left};
  }
  if (was_resyncing || left + garbage == 0) return std::nullopt;
  return DecodeError{FrameError::BadMagic,
                     "stream ended with " + std::to_string(left + garbage) + " bytes without a frame magic",
                     left + garbage};
}

}  // namespace dsaa::radar
