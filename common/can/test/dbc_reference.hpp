// Packing and unpacking straight from a DBC signal definition (Intel order: bit k of the
// signal is frame bit start + k, bit (start + k) % 8 of byte (start + k) / 8), written
// independently of the codec so tests can check the codec against the file.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "dsaa/can/dbc.hpp"

namespace dsaa::can::reference {

inline double unpack(const DbcSignal& s, const std::array<uint8_t, 8>& d) {
  uint64_t raw = 0;
  for (unsigned k = 0; k < s.length; ++k) {
    const unsigned b = s.start + k;
    raw |= static_cast<uint64_t>((d[b / 8] >> (b % 8)) & 1u) << k;
  }
  if (s.values.count(static_cast<long long>(raw)) && s.values.at(static_cast<long long>(raw)) == "none") return std::nan("");
  double v = static_cast<double>(raw);
  if (s.is_signed && (raw >> (s.length - 1)) & 1u) v -= std::ldexp(1.0, static_cast<int>(s.length));
  return v * s.scale + s.offset;
}

inline void pack(const DbcSignal& s, double physical, std::array<uint8_t, 8>& d) {
  const long long r = std::llround((physical - s.offset) / s.scale);
  const uint64_t raw = static_cast<uint64_t>(r);
  for (unsigned k = 0; k < s.length; ++k) {
    const unsigned b = s.start + k;
    d[b / 8] = static_cast<uint8_t>((d[b / 8] & ~(1u << (b % 8))) | (((raw >> k) & 1u) << (b % 8)));
  }
}

}  // namespace dsaa::can::reference
