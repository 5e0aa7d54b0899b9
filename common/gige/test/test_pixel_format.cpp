#include "dsaa/gige/pixel_format.hpp"

#include <gtest/gtest.h>

using namespace dsaa::gige;

// PFNC codes from the GenICam Pixel Format Naming Convention 2.1, table of mono/Bayer formats:
// Mono8 = 0x01080001, BayerRG8 = 0x01080009, Mono16 = 0x01100007 (bits 16..23 = bits per pixel).
TEST(PixelFormat, PfncCodesMatchTheStandard) {
  EXPECT_EQ(pfnc_code(PixelFormat::Mono8), 0x01080001u);
  EXPECT_EQ(pfnc_code(PixelFormat::BayerRG8), 0x01080009u);
  EXPECT_EQ(pfnc_code(PixelFormat::Mono16), 0x01100007u);
  for (auto f : {PixelFormat::Mono8, PixelFormat::BayerRG8, PixelFormat::Mono16}) {
    EXPECT_EQ(from_pfnc_code(pfnc_code(f)), f);
    EXPECT_EQ(bytes_per_pixel(f) * 8, (pfnc_code(f) >> 16) & 0xff);
  }
}

TEST(PixelFormat, ParsesGenicamNamesOnly) {
  EXPECT_EQ(parse_pixel_format("Mono8"), PixelFormat::Mono8);
  EXPECT_EQ(parse_pixel_format("BayerRG8"), PixelFormat::BayerRG8);
  EXPECT_EQ(parse_pixel_format("Mono16"), PixelFormat::Mono16);
  EXPECT_FALSE(parse_pixel_format("mono8"));
  EXPECT_FALSE(parse_pixel_format("RGB8"));
  EXPECT_FALSE(parse_pixel_format(""));
  EXPECT_FALSE(from_pfnc_code(0x02180014u));  // RGB8: not used by these cameras
  EXPECT_EQ(supported_pixel_formats(), "Mono8, BayerRG8, Mono16");
}
