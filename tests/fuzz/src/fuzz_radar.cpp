// libFuzzer target: the radar plot protocol's stream decoder (common/radar, docs/radar_protocol.md).
//
// Input: one control byte, then the byte stream as it would come off the TCP socket.
//   bit 7 of the control byte: before decoding, write the correct header and payload CRC-32 into
//          every "DSRP" header of the stream, so mutated frames reach the length and field checks
//          instead of stopping at a checksum;
//   bits 0-6: the read size (0: the whole stream in one feed()).
// Checked for every input: no crash, leak or undefined behaviour; every decoded frame passes
// validate() and re-encodes to a frame that decodes to the same bytes; the frames decoded do
// not depend on how the stream was split into reads; after finish() nothing stays buffered.
#include <cstdint>
#include <cstdlib>

#include "fuzz_check.hpp"
#include <cstring>
#include <vector>

#include "dsaa/radar/protocol.hpp"

using namespace dsaa::radar;

namespace {


uint32_t load_u32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 | static_cast<uint32_t>(p[2]) << 16 |
         static_cast<uint32_t>(p[3]) << 24;
}
void store_u32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}

void fix_crcs(std::vector<uint8_t>& s) {
  for (std::size_t i = 0; i + kHeaderSize <= s.size(); ++i) {
    if (std::memcmp(s.data() + i, kMagic, 4) != 0) continue;
    store_u32(s.data() + i + 16, crc32(s.data() + i, 16));
    const uint32_t len = load_u32(s.data() + i + 8);
    if (len <= kMaxPayloadSize && i + kHeaderSize + len + kTrailerSize <= s.size()) {
      store_u32(s.data() + i + kHeaderSize + len, crc32(s.data() + i + kHeaderSize, len));
    }
  }
}

// The frames of a stream read `chunk` bytes at a time (0: all at once), each re-encoded.
std::vector<std::vector<uint8_t>> decode_all(const std::vector<uint8_t>& s, std::size_t chunk) {
  std::vector<std::vector<uint8_t>> frames;
  StreamDecoder d;
  auto drain = [&] {
    while (auto r = d.next()) {
      if (const auto* f = std::get_if<Frame>(&*r)) {
        const bool batch = std::holds_alternative<PlotBatch>(f->message);
        FUZZ_REQUIRE((batch ? validate(std::get<PlotBatch>(f->message)) : validate(std::get<Status>(f->message))).empty());
        frames.push_back(encode(f->message, f->sequence));  // throws (and so crashes) if invalid
      } else {
        const auto& e = std::get<DecodeError>(*r);
        FUZZ_REQUIRE(!e.reason.empty());
        FUZZ_REQUIRE(std::strcmp(to_string(e.kind), "unknown") != 0);
      }
    }
  };
  if (chunk == 0) chunk = s.size() ? s.size() : 1;
  for (std::size_t off = 0; off < s.size(); off += chunk) {
    d.feed(s.data() + off, std::min(chunk, s.size() - off));
    drain();
  }
  (void)d.finish();
  FUZZ_REQUIRE(d.buffered() == 0);
  FUZZ_REQUIRE(!d.next());
  return frames;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const uint8_t ctl = data[0];
  std::vector<uint8_t> stream(data + 1, data + size);
  if (ctl & 0x80) fix_crcs(stream);
  const auto whole = decode_all(stream, 0);
  if ((ctl & 0x7F) != 0) FUZZ_REQUIRE(decode_all(stream, ctl & 0x7F) == whole);
  // Round trip: each frame, re-encoded, decodes on its own to exactly itself.
  for (const auto& f : whole) {
    const auto again = decode_all(f, 0);
    FUZZ_REQUIRE(again.size() == 1 && again[0] == f);
  }
  return 0;
}
