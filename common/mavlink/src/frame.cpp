#include "dsaa/mavlink/frame.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "dsaa/mavlink/crc.hpp"

namespace dsaa::mavlink {

size_t truncated_length(const Bytes& payload) {
  size_t n = payload.size();
  while (n > 1 && payload[n - 1] == 0) --n;
  return n;
}

Bytes Encoder::encode(uint32_t msgid, const Bytes& payload, uint64_t sign_timestamp) {
  const auto info = message_info(msgid);
  if (!info) throw std::invalid_argument("mavlink encode: unknown message id " + std::to_string(msgid));
  if (payload.size() > info->max_length) {
    throw std::invalid_argument("mavlink encode: payload of " + std::string(info->name) + " is " +
                                std::to_string(payload.size()) + " bytes, maximum " +
                                std::to_string(info->max_length));
  }
  const size_t len = truncated_length(payload);
  Bytes out;
  out.reserve(kHeaderLength + len + kChecksumLength + kSignatureLength);
  out.push_back(kMagicV2);
  out.push_back(static_cast<uint8_t>(len));
  out.push_back(signing_ ? kIncompatSigned : 0);
  out.push_back(0);  // compat flags
  out.push_back(seq_++);
  out.push_back(sysid_);
  out.push_back(compid_);
  out.push_back(static_cast<uint8_t>(msgid));
  out.push_back(static_cast<uint8_t>(msgid >> 8));
  out.push_back(static_cast<uint8_t>(msgid >> 16));
  out.insert(out.end(), payload.begin(), payload.begin() + static_cast<std::ptrdiff_t>(len));
  uint16_t crc = crc_calculate(out.data() + 1, out.size() - 1);  // header after the magic + payload
  crc = crc_accumulate(info->crc_extra, crc);
  out.push_back(static_cast<uint8_t>(crc));
  out.push_back(static_cast<uint8_t>(crc >> 8));
  if (signing_) {
    uint64_t ts = std::min(sign_timestamp, kSigningTimestampMax);
    if (ts <= last_timestamp_) ts = last_timestamp_ + 1;
    last_timestamp_ = ts;
    const SignatureValue sig = compute_signature(signing_->key, out.data(), out.size(), signing_->link_id, ts);
    out.push_back(signing_->link_id);
    for (int i = 0; i < 6; ++i) out.push_back(static_cast<uint8_t>(ts >> (8 * i)));
    out.insert(out.end(), sig.begin(), sig.end());
  }
  return out;
}

const char* to_string(ParseError e) {
  switch (e) {
    case ParseError::kGarbage: return "garbage";
    case ParseError::kUnsupportedFlags: return "unsupported_flags";
    case ParseError::kUnknownMessage: return "unknown_message";
    case ParseError::kLengthTooLong: return "length_too_long";
    case ParseError::kEmptyPayload: return "empty_payload";
    case ParseError::kBadChecksum: return "bad_checksum";
    case ParseError::kTruncated: return "truncated";
  }
  return "?";
}

std::vector<ParseEvent> Parser::feed(const uint8_t* data, size_t n) {
  buf_.insert(buf_.end(), data, data + n);
  std::vector<ParseEvent> out;
  scan(out);
  return out;
}

std::vector<ParseEvent> Parser::flush() {
  std::vector<ParseEvent> out;
  scan(out);
  report_garbage(out);
  if (!buf_.empty()) {
    ParseEvent ev;
    ev.error = ParseError::kTruncated;
    ev.dropped_bytes = buf_.size();
    ev.reason = "stream ended " + std::to_string(buf_.size()) + " bytes into a frame";
    out.push_back(std::move(ev));
    buf_.clear();
  }
  return out;
}

void Parser::report_garbage(std::vector<ParseEvent>& out) {
  if (garbage_ == 0) return;
  ParseEvent ev;
  ev.error = ParseError::kGarbage;
  ev.dropped_bytes = garbage_;
  ev.reason = std::to_string(garbage_) + " bytes outside any MAVLink v2 frame (no 0xFD start marker)";
  out.push_back(std::move(ev));
  garbage_ = 0;
}

void Parser::scan(std::vector<ParseEvent>& out) {
  size_t pos = 0;
  auto reject = [&](ParseError e, std::string reason) {
    report_garbage(out);
    ParseEvent ev;
    ev.error = e;
    ev.dropped_bytes = 1;  // only the start marker: rescan from the next byte
    ev.reason = std::move(reason);
    out.push_back(std::move(ev));
    pos += 1;
  };
  while (pos < buf_.size()) {
    if (buf_[pos] != kMagicV2) {
      ++garbage_;
      ++pos;
      continue;
    }
    if (buf_.size() - pos < kHeaderLength) break;
    const uint8_t* h = buf_.data() + pos;
    const uint8_t len = h[1];
    const uint8_t incompat = h[2];
    const uint32_t msgid = h[7] | (static_cast<uint32_t>(h[8]) << 8) | (static_cast<uint32_t>(h[9]) << 16);
    if ((incompat & ~kIncompatSigned) != 0) {
      std::ostringstream os;
      os << "incompat_flags 0x" << std::hex << int(incompat) << " has unsupported bits";
      reject(ParseError::kUnsupportedFlags, os.str());
      continue;
    }
    const auto info = message_info(msgid);
    if (!info) {
      reject(ParseError::kUnknownMessage, "message id " + std::to_string(msgid) + " unknown, CRC cannot be checked");
      continue;
    }
    if (len > info->max_length) {
      reject(ParseError::kLengthTooLong, std::string(info->name) + " payload length " + std::to_string(len) +
                                             " above maximum " + std::to_string(info->max_length));
      continue;
    }
    if (len == 0) {  // fuzz finding: a zero-length frame with a good CRC was taken as a message
      reject(ParseError::kEmptyPayload,
             std::string(info->name) + " payload length 0: MAVLink 2 never truncates a payload's first byte");
      continue;
    }
    const size_t total = kHeaderLength + len + kChecksumLength + ((incompat & kIncompatSigned) ? kSignatureLength : 0);
    if (buf_.size() - pos < total) break;
    uint16_t crc = crc_calculate(h + 1, kHeaderLength - 1 + len);
    crc = crc_accumulate(info->crc_extra, crc);
    const uint16_t got = static_cast<uint16_t>(h[kHeaderLength + len] | (h[kHeaderLength + len + 1] << 8));
    if (crc != got) {
      std::ostringstream os;
      os << info->name << " seq " << int(h[4]) << ": checksum 0x" << std::hex << got << " expected 0x" << crc;
      reject(ParseError::kBadChecksum, os.str());
      continue;
    }
    report_garbage(out);
    Frame f;
    f.incompat_flags = incompat;
    f.compat_flags = h[3];
    f.seq = h[4];
    f.sysid = h[5];
    f.compid = h[6];
    f.msgid = msgid;
    f.payload.assign(h + kHeaderLength, h + kHeaderLength + len);
    f.checksum = got;
    if (incompat & kIncompatSigned) {
      const uint8_t* s = h + kHeaderLength + len + kChecksumLength;
      Signature sig;
      sig.link_id = s[0];
      for (int i = 0; i < 6; ++i) sig.timestamp |= static_cast<uint64_t>(s[1 + i]) << (8 * i);
      std::copy(s + 7, s + 13, sig.value.begin());
      f.signature = sig;
    }
    f.raw.assign(h, h + total);
    ParseEvent ev;
    ev.frame = std::move(f);
    out.push_back(std::move(ev));
    pos += total;
  }
  buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(pos));
}

}  // namespace dsaa::mavlink
