// Little-endian byte packing for MAVLink payloads (MAVLink is little-endian on the wire).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace dsaa::mavlink {

using Bytes = std::vector<uint8_t>;

/// Appends fields to a payload in wire order.
class Writer {
 public:
  explicit Writer(size_t reserve = 64) { buf_.reserve(reserve); }
  Writer& u8(uint8_t v) { buf_.push_back(v); return *this; }
  Writer& i8(int8_t v) { return u8(static_cast<uint8_t>(v)); }
  Writer& u16(uint16_t v) { return le(v, 2); }
  Writer& i16(int16_t v) { return le(static_cast<uint16_t>(v), 2); }
  Writer& u32(uint32_t v) { return le(v, 4); }
  Writer& i32(int32_t v) { return le(static_cast<uint32_t>(v), 4); }
  Writer& f32(float v) {
    uint32_t u;
    std::memcpy(&u, &v, 4);
    return le(u, 4);
  }
  /// A char[n] field: the string, zero-padded (not necessarily zero-terminated when full).
  Writer& chars(const std::string& s, size_t n) {
    for (size_t i = 0; i < n; ++i) buf_.push_back(i < s.size() ? static_cast<uint8_t>(s[i]) : 0);
    return *this;
  }
  const Bytes& bytes() const { return buf_; }
  Bytes take() { return std::move(buf_); }

 private:
  Writer& le(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) buf_.push_back(static_cast<uint8_t>(v >> (8 * i)));
    return *this;
  }
  Bytes buf_;
};

/// Reads fields from a payload zero-extended to the message's full length (MAVLink v2 payload
/// truncation drops trailing zero bytes; the receiver restores them).
class Reader {
 public:
  Reader(const Bytes& payload, size_t full_length) : buf_(payload) {
    if (buf_.size() < full_length) buf_.resize(full_length, 0);
  }
  uint8_t u8() { return buf_[pos_++]; }
  int8_t i8() { return static_cast<int8_t>(u8()); }
  uint16_t u16() { return static_cast<uint16_t>(le(2)); }
  int16_t i16() { return static_cast<int16_t>(le(2)); }
  uint32_t u32() { return static_cast<uint32_t>(le(4)); }
  int32_t i32() { return static_cast<int32_t>(le(4)); }
  float f32() {
    const uint32_t u = static_cast<uint32_t>(le(4));
    float f;
    std::memcpy(&f, &u, 4);
    return f;
  }
  std::string chars(size_t n) {
    std::string s;
    for (size_t i = 0; i < n; ++i) {
      const char c = static_cast<char>(buf_[pos_ + i]);
      if (c == '\0') break;
      s.push_back(c);
    }
    pos_ += n;
    return s;
  }

 private:
  uint64_t le(int n) {
    uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<uint64_t>(buf_[pos_ + i]) << (8 * i);
    pos_ += n;
    return v;
  }
  Bytes buf_;
  size_t pos_ = 0;
};

/// Field visitor that writes: `Msg::visit(msg, io)` lists the fields once, in wire order, for
/// both directions.
class PackIo {
 public:
  PackIo& operator()(uint8_t v) { w_.u8(v); return *this; }
  PackIo& operator()(int8_t v) { w_.i8(v); return *this; }
  PackIo& operator()(uint16_t v) { w_.u16(v); return *this; }
  PackIo& operator()(int16_t v) { w_.i16(v); return *this; }
  PackIo& operator()(uint32_t v) { w_.u32(v); return *this; }
  PackIo& operator()(int32_t v) { w_.i32(v); return *this; }
  PackIo& operator()(float v) { w_.f32(v); return *this; }
  PackIo& chars(const std::string& s, size_t n) { w_.chars(s.substr(0, n), n); return *this; }
  Bytes take() { return w_.take(); }

 private:
  Writer w_;
};

/// Field visitor that reads a (zero-extended) payload into the fields.
class UnpackIo {
 public:
  UnpackIo(const Bytes& payload, size_t full_length) : r_(payload, full_length) {}
  UnpackIo& operator()(uint8_t& v) { v = r_.u8(); return *this; }
  UnpackIo& operator()(int8_t& v) { v = r_.i8(); return *this; }
  UnpackIo& operator()(uint16_t& v) { v = r_.u16(); return *this; }
  UnpackIo& operator()(int16_t& v) { v = r_.i16(); return *this; }
  UnpackIo& operator()(uint32_t& v) { v = r_.u32(); return *this; }
  UnpackIo& operator()(int32_t& v) { v = r_.i32(); return *this; }
  UnpackIo& operator()(float& v) { v = r_.f32(); return *this; }
  UnpackIo& chars(std::string& s, size_t n) { s = r_.chars(n); return *this; }

 private:
  Reader r_;
};

}  // namespace dsaa::mavlink
