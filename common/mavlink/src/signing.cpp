#include "dsaa/mavlink/signing.hpp"

#include <openssl/evp.h>

#include <stdexcept>

namespace dsaa::mavlink {

std::array<uint8_t, 32> sha256(const uint8_t* data, size_t n) {
  std::array<uint8_t, 32> out{};
  unsigned int len = 0;
  if (EVP_Digest(data, n, out.data(), &len, EVP_sha256(), nullptr) != 1 || len != out.size()) {
    throw std::runtime_error("mavlink signing: OpenSSL EVP_Digest(SHA-256) failed");
  }
  return out;
}

SecretKey key_from_passphrase(const std::string& passphrase) {
  return sha256(reinterpret_cast<const uint8_t*>(passphrase.data()), passphrase.size());
}

std::optional<SecretKey> key_from_hex(const std::string& hex) {
  if (hex.size() != 64) return std::nullopt;
  SecretKey k{};
  auto nib = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  for (size_t i = 0; i < 32; ++i) {
    const int hi = nib(hex[2 * i]), lo = nib(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) return std::nullopt;
    k[i] = static_cast<uint8_t>(hi * 16 + lo);
  }
  return k;
}

uint64_t signing_timestamp_from_unix_ns(int64_t unix_ns) {
  if (unix_ns <= kSigningEpochUnixNs) return 0;
  const uint64_t t = static_cast<uint64_t>(unix_ns - kSigningEpochUnixNs) / 10000ULL;
  return t > kSigningTimestampMax ? kSigningTimestampMax : t;
}

SignatureValue compute_signature(const SecretKey& key, const uint8_t* signed_part, size_t n, uint8_t link_id,
                                 uint64_t timestamp) {
  Bytes buf;
  buf.reserve(key.size() + n + 7);
  buf.insert(buf.end(), key.begin(), key.end());
  buf.insert(buf.end(), signed_part, signed_part + n);
  buf.push_back(link_id);
  for (int i = 0; i < 6; ++i) buf.push_back(static_cast<uint8_t>(timestamp >> (8 * i)));
  const auto h = sha256(buf.data(), buf.size());
  SignatureValue s{};
  for (size_t i = 0; i < s.size(); ++i) s[i] = h[i];
  return s;
}

SignatureVerifier::Verdict SignatureVerifier::verify(const Bytes& raw, uint64_t now) {
  if (raw.size() < 10 + 2 + 13 || (raw[2] & 0x01) == 0) return Verdict::kUnsigned;
  const size_t signed_len = raw.size() - 13;
  const uint8_t link_id = raw[signed_len];
  uint64_t ts = 0;
  for (int i = 0; i < 6; ++i) ts |= static_cast<uint64_t>(raw[signed_len + 1 + i]) << (8 * i);
  const SignatureValue expect = compute_signature(key_, raw.data(), signed_len, link_id, ts);
  for (size_t i = 0; i < expect.size(); ++i) {
    if (expect[i] != raw[signed_len + 7 + i]) return Verdict::kBadSignature;
  }
  const auto stream = std::make_tuple(raw[5], raw[6], link_id);  // sysid, compid, link id
  const auto it = last_.find(stream);
  if (it == last_.end()) {
    if (now > max_age_ && ts < now - max_age_) return Verdict::kTooOld;
    last_[stream] = ts;
    return Verdict::kOk;
  }
  if (ts <= it->second) return Verdict::kReplay;
  it->second = ts;
  return Verdict::kOk;
}

const char* SignatureVerifier::describe(Verdict v) {
  switch (v) {
    case Verdict::kOk: return "signature valid";
    case Verdict::kUnsigned: return "packet is not signed but a signing key is configured";
    case Verdict::kBadSignature: return "signature does not match the configured key";
    case Verdict::kReplay: return "signature timestamp not newer than the stream's last (replay)";
    case Verdict::kTooOld: return "signature timestamp more than the allowed age behind local time";
  }
  return "?";
}

}  // namespace dsaa::mavlink
