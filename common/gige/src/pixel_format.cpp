#include "dsaa/gige/pixel_format.hpp"

namespace dsaa::gige {

namespace {
struct Entry {
  PixelFormat format;
  const char* name;
  uint32_t code;
  std::size_t bytes;
};
// PFNC codes: GigE Vision 2.0 / GenICam PFNC 1.0 (identical to Aravis' ARV_PIXEL_FORMAT_*).
constexpr Entry kTable[] = {
    {PixelFormat::Mono8, "Mono8", 0x01080001u, 1},
    {PixelFormat::BayerRG8, "BayerRG8", 0x01080009u, 1},
    {PixelFormat::Mono16, "Mono16", 0x01100007u, 2},
};
}  // namespace

const char* to_string(PixelFormat f) {
  for (const auto& e : kTable)
    if (e.format == f) return e.name;
  return "?";
}

std::optional<PixelFormat> parse_pixel_format(std::string_view name) {
  for (const auto& e : kTable)
    if (name == e.name) return e.format;
  return std::nullopt;
}

uint32_t pfnc_code(PixelFormat f) {
  for (const auto& e : kTable)
    if (e.format == f) return e.code;
  return 0;
}

std::optional<PixelFormat> from_pfnc_code(uint32_t code) {
  for (const auto& e : kTable)
    if (e.code == code) return e.format;
  return std::nullopt;
}

std::size_t bytes_per_pixel(PixelFormat f) {
  for (const auto& e : kTable)
    if (e.format == f) return e.bytes;
  return 0;
}

std::string supported_pixel_formats() {
  std::string s;
  for (const auto& e : kTable) {
    if (!s.empty()) s += ", ";
    s += e.name;
  }
  return s;
}

}  // namespace dsaa::gige
