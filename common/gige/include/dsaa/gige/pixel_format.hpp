// Pixel formats the DSAA cameras use, with their GenICam names and GigE Vision (PFNC) codes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace dsaa::gige {

enum class PixelFormat {
  Mono8,     // panchromatic camera, 8-bit luminance
  BayerRG8,  // colour camera, 8-bit RGGB mosaic
  Mono16,    // thermal IR, 16-bit little-endian container of 14-bit counts
};

/// GenICam / PFNC name, e.g. "Mono8".
const char* to_string(PixelFormat f);
/// Parses a GenICam name ("Mono8", "BayerRG8", "Mono16"); nullopt for anything else.
std::optional<PixelFormat> parse_pixel_format(std::string_view name);
/// The GigE Vision pixel format code (PFNC), e.g. 0x01080001 for Mono8.
uint32_t pfnc_code(PixelFormat f);
/// Inverse of pfnc_code; nullopt for a code this system does not use.
std::optional<PixelFormat> from_pfnc_code(uint32_t code);
std::size_t bytes_per_pixel(PixelFormat f);
/// Comma-separated list of the names parse_pixel_format accepts (for error messages).
std::string supported_pixel_formats();

}  // namespace dsaa::gige
