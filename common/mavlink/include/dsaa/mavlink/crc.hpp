// CRC-16/MCRF4XX (the "X.25" checksum of MAVLink): poly 0x1021 reflected, init 0xFFFF, no xorout.
#pragma once

#include <cstddef>
#include <cstdint>

namespace dsaa::mavlink {

constexpr uint16_t kCrcInit = 0xFFFF;

/// Folds one byte into a running checksum (MAVLink's crc_accumulate).
constexpr uint16_t crc_accumulate(uint8_t byte, uint16_t crc) {
  uint8_t tmp = static_cast<uint8_t>(byte ^ static_cast<uint8_t>(crc & 0xFF));
  tmp = static_cast<uint8_t>(tmp ^ static_cast<uint8_t>(tmp << 4));
  return static_cast<uint16_t>((crc >> 8) ^ (static_cast<uint16_t>(tmp) << 8) ^
                               (static_cast<uint16_t>(tmp) << 3) ^ (tmp >> 4));
}

inline uint16_t crc_accumulate(const uint8_t* data, size_t n, uint16_t crc) {
  for (size_t i = 0; i < n; ++i) crc = crc_accumulate(data[i], crc);
  return crc;
}

/// Checksum of a whole buffer from the initial value.
inline uint16_t crc_calculate(const uint8_t* data, size_t n) { return crc_accumulate(data, n, kCrcInit); }

}  // namespace dsaa::mavlink
