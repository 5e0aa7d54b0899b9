// MAVLink v2 frames encoded by node-mavlink 2.3.0 (independent of this library), printed by
// tests/gcs/make_vectors.mjs. The field values used are repeated in each test.
#pragma once

#include <string>

#include "dsaa/mavlink/bytes.hpp"

namespace dsaa::mavlink::test {

inline Bytes from_hex(const std::string& h) {
  Bytes b;
  for (size_t i = 0; i + 1 < h.size(); i += 2) b.push_back(static_cast<uint8_t>(std::stoi(h.substr(i, 2), nullptr, 16)));
  return b;
}

inline const char* kHeartbeat = "fd0900000701010000007856341201000104037aea";
inline const char* kAttitude = "fd1c00000801011e000040e20100cdcccc3dcdcc4cbd0000c03f0ad7233c0ad7a3bc8fc2f53c3c99";
inline const char* kGlobalPositionInt =
    "fd1c0000090101210000881300008023ad18601048017451120040420f008813d4fe1900282302ab";
inline const char* kCommandLong =
    "fd20000003ffbe4c00000000004000000000000000000000000000000000000000000000000024790101fa79";
inline const char* kCommandAck = "fd0a00000a01014d00002479000000000000ffbe38ea";
inline const char* kStatustext = "fd1000000b0101fd00000472616461723a2044454752414445449250";
inline const char* kAdsbVehicle =
    "fd2600000c0101f600002a00000020aaae180097490120d61300786970176aff1f0000000144534141343200000000015a81";
inline const char* kCollision = "fd1300000d0101f700002a0000000000cc410000f0c100001643000202144b";
inline const char* kSysStatus =
    "fd1f00000e0101010000200020042000200420002000fa00ffffffff0c0003000000000000000000ff0731";
inline const char* kSigningKey = "6d9ece19905a489262d734c418ee5867af1df119771d1c2ddf84088e8eb40d96";  // SHA-256("dsaa-test")
inline const char* kCommandLongSigned =
    "fd20010004ffbe4c00000000004000000000000000000000000000000000000000000000000024790101b61b05081a99be1c007f1d3f5f1775";

}  // namespace dsaa::mavlink::test
