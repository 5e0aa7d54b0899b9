#include "dsaa/mavlink/crc.hpp"

#include <gtest/gtest.h>

#include <string>

using namespace dsaa::mavlink;

TEST(MavlinkCrc, CatalogueCheckValue) {
  // CRC-16/MCRF4XX check value from the CRC catalogue (reveng): "123456789" -> 0x6F91.
  const std::string s = "123456789";
  EXPECT_EQ(crc_calculate(reinterpret_cast<const uint8_t*>(s.data()), s.size()), 0x6F91);
}

TEST(MavlinkCrc, EmptyIsInitialValue) { EXPECT_EQ(crc_calculate(nullptr, 0), 0xFFFF); }

TEST(MavlinkCrc, AccumulateIsIncremental) {
  const std::string s = "123456789";
  const auto* p = reinterpret_cast<const uint8_t*>(s.data());
  const uint16_t part = crc_accumulate(p + 4, 5, crc_calculate(p, 4));
  EXPECT_EQ(part, 0x6F91);
}
