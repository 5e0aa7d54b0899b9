// The DSAA radar plot protocol (docs/radar_protocol.md): what the Ka-band radar (or radar_sim)
// sends to the tracking computer over TCP. All multi-byte fields are little-endian; floats are
// IEEE-754 binary32/binary64. A frame is
//
//   header (20 bytes) | payload (payload_length bytes) | payload CRC-32 (4 bytes)
//
//   header: magic "DSRP" (0x44 0x53 0x52 0x50) | version u8 | type u8 | reserved u16 (0) |
//           payload_length u32 | sequence u32 | header CRC-32 u32 (over the 16 bytes before it)
//
// CRC-32 is the IEEE 802.3 / zlib CRC (reflected, polynomial 0xEDB88320, init and final xor
// 0xFFFFFFFF); CRC-32("123456789") = 0xCBF43926.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace dsaa::radar {

constexpr uint8_t kMagic[4] = {'D', 'S', 'R', 'P'};
constexpr uint8_t kProtocolVersion = 1;
constexpr std::size_t kHeaderSize = 20;
constexpr std::size_t kTrailerSize = 4;
constexpr std::size_t kMaxPlotsPerBatch = 256;
constexpr std::size_t kPlotBatchFixedSize = 24;  // scan_id, start, end, count, reserved
constexpr std::size_t kPlotSize = 48;
constexpr std::size_t kStatusSize = 24;
/// Largest payload any message type may have; a header announcing more is "oversized".
constexpr std::size_t kMaxPayloadSize = kPlotBatchFixedSize + kMaxPlotsPerBatch * kPlotSize;

enum class MessageType : uint8_t { PlotBatch = 1, Status = 2 };

/// Field ranges enforced by the decoder (and by the encoder, so a sender cannot produce them).
struct PlotLimits {
  static constexpr double kMaxRangeM = 20000.0;
  static constexpr double kMaxRangeRateMps = 600.0;
  static constexpr double kMinSnrDb = -20.0, kMaxSnrDb = 80.0;
  static constexpr double kMaxRangeSigmaM = 1000.0;
  static constexpr double kMaxAngleSigmaRad = 0.5;
  static constexpr double kMaxRangeRateSigmaMps = 100.0;
};

/// One radar detection in the radar's body frame (BRF: X nose, Y right wing, Z down).
struct Plot {
  uint32_t plot_id = 0;          // [-] radar's own plot number
  int64_t sample_time_ns = 0;    // [ns] radar clock when the beam saw it [@range >= 0]
  double range_m = 0;            // [m] [@range 0, 20000]
  double azimuth_rad = 0;        // [rad] [@frame BRF] atan2(y, x) [@range -pi, pi]
  double elevation_rad = 0;      // [rad] [@frame BRF] positive up [@range -pi/2, pi/2]
  double range_rate_mps = 0;     // [m/s] positive opening [@range -600, 600]
  double snr_db = 0;             // [dB] [@range -20, 80]
  double range_sigma_m = 0;      // [m] 1-sigma [@range (0, 1000]]
  double azimuth_sigma_rad = 0;  // [rad] 1-sigma [@range (0, 0.5]]
  double elevation_sigma_rad = 0;    // [rad] 1-sigma [@range (0, 0.5]]
  double range_rate_sigma_mps = 0;   // [m/s] 1-sigma [@range (0, 100]]
};

/// Every plot of one scan (message type 1).
struct PlotBatch {
  uint32_t scan_id = 0;        // [-] scan counter
  int64_t scan_start_ns = 0;   // [ns] radar clock [@range >= 0]
  int64_t scan_end_ns = 0;     // [ns] [@range >= scan_start_ns]
  std::vector<Plot> plots;     // at most kMaxPlotsPerBatch
};

enum class RadarState : uint8_t { Initialising = 0, Standby = 1, Scanning = 2, Fault = 3 };

/// Radar status / heartbeat (message type 2), sent at a fixed period even with no plots.
struct Status {
  int64_t radar_time_ns = 0;   // [ns] radar clock at sending [@range >= 0]
  RadarState state = RadarState::Initialising;
  bool transmitting = false;   // [-] transmitter radiating
  double scan_period_s = 0;    // [s] [@range (0, 60]]
  uint32_t scans_completed = 0;  // [-]
  uint32_t fault_bits = 0;     // [-] vendor fault word, 0 = no fault
};

using Message = std::variant<PlotBatch, Status>;

/// A decoded, validated frame.
struct Frame {
  uint32_t sequence = 0;  // [-] sender frame counter, +1 per frame (wraps); gaps mean lost frames
  Message message;
};

/// Why a frame was rejected.
enum class FrameError : uint8_t {
  BadMagic,         // bytes that do not start a frame (garbage) were skipped
  BadVersion,       // header version is not kProtocolVersion
  BadType,          // unknown message type or non-zero reserved field
  BadLength,        // payload_length above kMaxPayloadSize (oversized) or wrong for the type
  HeaderChecksum,   // header CRC mismatch
  PayloadChecksum,  // payload CRC mismatch
  Truncated,        // frame cut short: a new frame starts inside it, or the stream ended
  BadField,         // NaN or out-of-range field
};
constexpr std::size_t kFrameErrorCount = 8;

/// Short stable name, used for counters and logs: "bad_magic", "bad_version", ...
const char* to_string(FrameError e);

struct DecodeError {
  FrameError kind;
  std::string reason;        // human-readable detail, e.g. "plot 3: range_m = nan not in [0, 20000]"
  std::size_t bytes_skipped;  // bytes dropped for this error
};

/// CRC-32 (IEEE 802.3), `crc` the value to continue from (0 for a fresh CRC).
uint32_t crc32(const uint8_t* data, std::size_t n, uint32_t crc = 0);

/// Validation of decoded values; empty when valid, else the reason.
std::string validate(const PlotBatch& b);
std::string validate(const Status& s);

/// Encodes a frame. Throws std::invalid_argument when the message itself is invalid
/// (validate() not empty, or more than kMaxPlotsPerBatch plots).
std::vector<uint8_t> encode(const Message& m, uint32_t sequence);

/// Streaming decoder. Feed bytes as they come off the socket, then call next() until it
/// returns nothing. After any bad frame it resynchronises on the next magic that begins a
/// frame with a valid header, so one bad frame never costs the frames after it.
class StreamDecoder {
 public:
  using Result = std::variant<Frame, DecodeError>;

  void feed(const uint8_t* data, std::size_t n);
  /// The next decoded frame or error, or nothing when more bytes are needed.
  std::optional<Result> next();
  /// The stream ended (connection closed): a partial frame in the buffer becomes a
  /// Truncated error (or BadMagic for trailing garbage); the decoder is then empty.
  std::optional<DecodeError> finish();
  /// Bytes buffered and not yet decoded.
  std::size_t buffered() const { return buf_.size(); }

 private:
  std::optional<DecodeError> skip_garbage();
  std::size_t find_frame_start(std::size_t from) const;
  bool header_valid_at(std::size_t pos) const;

  std::vector<uint8_t> buf_;
  std::size_t pos_ = 0;       // start of undecoded data in buf_
  bool resyncing_ = false;    // the bytes being skipped belong to an error already reported
  std::size_t garbage_run_ = 0;  // garbage skipped and not yet reported
  static constexpr std::size_t kGarbageReportBytes = 4096;
};

}  // namespace dsaa::radar
