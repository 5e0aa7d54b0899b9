// MAVLink v2 frames: encoding (with payload truncation, CRC_EXTRA and optional signing) and a
// streaming parser that resynchronises on garbage and says why each bad packet was dropped.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "dsaa/mavlink/bytes.hpp"
#include "dsaa/mavlink/messages.hpp"
#include "dsaa/mavlink/signing.hpp"

namespace dsaa::mavlink {

constexpr uint8_t kMagicV2 = 0xFD;
constexpr uint8_t kMagicV1 = 0xFE;
constexpr size_t kHeaderLength = 10;     // magic .. msgid[3]
constexpr size_t kChecksumLength = 2;
constexpr size_t kSignatureLength = 13;  // link id, timestamp[6], signature[6]
constexpr uint8_t kIncompatSigned = 0x01;

struct Signature {
  uint8_t link_id = 0;
  uint64_t timestamp = 0;  // [10 us since 2015-01-01]
  SignatureValue value{};
};

/// One decoded frame. `payload` is as received (possibly truncated); `raw` the whole frame.
struct Frame {
  uint8_t incompat_flags = 0;
  uint8_t compat_flags = 0;
  uint8_t seq = 0;
  uint8_t sysid = 0;
  uint8_t compid = 0;
  uint32_t msgid = 0;
  Bytes payload;
  uint16_t checksum = 0;
  std::optional<Signature> signature;
  Bytes raw;
};

/// Payload length after MAVLink v2 truncation of trailing zero bytes (never below 1).
size_t truncated_length(const Bytes& payload);

/// Signing parameters of an encoder.
struct SigningParams {
  SecretKey key{};
  uint8_t link_id = 0;
};

/// Encodes frames for one (system id, component id) with its own sequence counter.
class Encoder {
 public:
  Encoder(uint8_t sysid, uint8_t compid) : sysid_(sysid), compid_(compid) {}
  void enable_signing(const SigningParams& p) { signing_ = p; }
  bool signing() const { return signing_.has_value(); }
  uint8_t next_seq() const { return seq_; }

  /// Encodes a full-length payload of a known message id; throws std::invalid_argument for an
  /// unknown id or a payload longer than the message allows. `sign_timestamp` is used when
  /// signing is on (raised to stay strictly increasing, as the specification requires).
  Bytes encode(uint32_t msgid, const Bytes& payload, uint64_t sign_timestamp = 0);

  template <class Msg>
  Bytes encode(const Msg& m, uint64_t sign_timestamp = 0) {
    return encode(Msg::kId, m.pack(), sign_timestamp);
  }

 private:
  uint8_t sysid_, compid_;
  uint8_t seq_ = 0;
  std::optional<SigningParams> signing_;
  uint64_t last_timestamp_ = 0;
};

/// Why the parser dropped bytes.
enum class ParseError {
  kGarbage,            // bytes before a start-of-frame marker (incl. MAVLink v1 frames)
  kUnsupportedFlags,   // incompat_flags has a bit this implementation does not understand
  kUnknownMessage,     // message id not in the table: its CRC cannot be checked
  kLengthTooLong,      // payload length above the message's maximum
  kEmptyPayload,       // payload length 0: MAVLink 2 never truncates a payload's first byte
  kBadChecksum,        // CRC over header + payload + CRC_EXTRA does not match
  kTruncated           // end of datagram inside a frame
};
const char* to_string(ParseError e);

struct ParseEvent {
  std::optional<Frame> frame;  // a good frame, or
  ParseError error = ParseError::kGarbage;
  std::string reason;          // for errors: what was wrong, with the numbers
  size_t dropped_bytes = 0;
};

/// Byte-stream parser. Feed any chunking of the stream; each good frame or error is returned.
/// After a bad candidate frame it drops only the start marker and rescans, so a good frame
/// hidden after garbage or a corrupt frame is still found.
class Parser {
 public:
  std::vector<ParseEvent> feed(const uint8_t* data, size_t n);
  std::vector<ParseEvent> feed(const Bytes& b) { return feed(b.data(), b.size()); }
  /// Ends the stream (e.g. the end of a UDP datagram): a partial frame is reported and dropped.
  std::vector<ParseEvent> flush();

 private:
  void scan(std::vector<ParseEvent>& out);
  void report_garbage(std::vector<ParseEvent>& out);
  Bytes buf_;
  size_t garbage_ = 0;
};

}  // namespace dsaa::mavlink
