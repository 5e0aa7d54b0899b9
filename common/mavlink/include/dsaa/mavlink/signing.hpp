// MAVLink v2 message signing: a 13-byte trailer (link id, 48-bit timestamp in 10 us units since
// 2015-01-01 00:00 UTC, and the first 6 bytes of
// SHA-256(secret_key[32] + header[10] + payload + crc[2] + link_id[1] + timestamp[6])).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <tuple>

#include "dsaa/mavlink/bytes.hpp"

namespace dsaa::mavlink {

using SecretKey = std::array<uint8_t, 32>;
using SignatureValue = std::array<uint8_t, 6>;

constexpr int64_t kSigningEpochUnixNs = 1420070400LL * 1000000000LL;  // 2015-01-01T00:00:00Z
constexpr uint64_t kSigningTimestampMax = (1ULL << 48) - 1;

/// SHA-256 of a byte string (OpenSSL EVP).
std::array<uint8_t, 32> sha256(const uint8_t* data, size_t n);

/// The secret key as QGroundControl and Mission Planner derive it: SHA-256 of the passphrase.
SecretKey key_from_passphrase(const std::string& passphrase);

/// Parses 64 hex digits into a key; nullopt when the text is not exactly that.
std::optional<SecretKey> key_from_hex(const std::string& hex);

/// Signing timestamp (10 us units since 2015-01-01) of a UNIX time in ns; 0 before the epoch.
uint64_t signing_timestamp_from_unix_ns(int64_t unix_ns);

/// The 6-byte signature of a frame: `signed_part` is header + payload + crc (the frame up to
/// the signature), followed by link id and timestamp.
SignatureValue compute_signature(const SecretKey& key, const uint8_t* signed_part, size_t n, uint8_t link_id,
                                 uint64_t timestamp);

/// Accept/reject state of incoming signed frames: signature check plus the specification's
/// replay protection per (system id, component id, link id) stream.
class SignatureVerifier {
 public:
  enum class Verdict { kOk, kUnsigned, kBadSignature, kReplay, kTooOld };
  /// max_age: a new stream whose first timestamp is older than `now - max_age` is refused
  /// (the specification suggests one minute).
  SignatureVerifier(const SecretKey& key, uint64_t max_age_10us = 6000000) : key_(key), max_age_(max_age_10us) {}

  /// Checks a raw frame as received (header through signature). `now` is the local signing
  /// timestamp. On kOk the stream's last timestamp advances.
  Verdict verify(const Bytes& raw_frame, uint64_t now);
  static const char* describe(Verdict v);

 private:
  SecretKey key_;
  uint64_t max_age_;
  std::map<std::tuple<uint8_t, uint8_t, uint8_t>, uint64_t> last_;
};

}  // namespace dsaa::mavlink
