#include "dsaa/daa/unit_strings.hpp"

#include <gtest/gtest.h>

using dsaa::daa::Dimension;
using dsaa::daa::parse_unit;

TEST(DaaUnits, KnownUnitsConvertToSi) {
  // Exact definitions: 1 ft = 0.3048 m, 1 nmi = 1852 m, 1 knot = 1852/3600 m/s.
  EXPECT_DOUBLE_EQ(parse_unit("[ft]")->to_si, 0.3048);
  EXPECT_DOUBLE_EQ(parse_unit("[nmi]")->to_si, 1852.0);
  EXPECT_DOUBLE_EQ(parse_unit("[NM]")->to_si, 1852.0);
  EXPECT_DOUBLE_EQ(parse_unit("[knot]")->to_si, 1852.0 / 3600.0);
  EXPECT_DOUBLE_EQ(parse_unit("kts")->to_si, 1852.0 / 3600.0);
  EXPECT_DOUBLE_EQ(parse_unit("[fpm]")->to_si, 0.3048 / 60.0);
  EXPECT_DOUBLE_EQ(parse_unit("[ft/min]")->to_si, 0.3048 / 60.0);
  EXPECT_DOUBLE_EQ(parse_unit("[ m/s ]")->to_si, 1.0);
  EXPECT_DOUBLE_EQ(parse_unit("[deg]")->to_si, 3.14159265358979323846 / 180.0);
  EXPECT_DOUBLE_EQ(parse_unit("[rad]")->to_si, 1.0);
  EXPECT_DOUBLE_EQ(parse_unit("[min]")->to_si, 60.0);
  EXPECT_DOUBLE_EQ(parse_unit("[km]")->to_si, 1000.0);
  EXPECT_DOUBLE_EQ(parse_unit("[deg/s]")->to_si, 3.14159265358979323846 / 180.0);
  EXPECT_DOUBLE_EQ(parse_unit("[G]")->to_si, 9.80665);
  EXPECT_EQ(parse_unit("unitless")->dimension, Dimension::kNone);
  EXPECT_EQ(parse_unit("[fpm]")->dimension, Dimension::kSpeed);
  EXPECT_EQ(parse_unit("[kts]")->name, "knot");
}

TEST(DaaUnits, UnknownUnitIsRejected) {
  EXPECT_FALSE(parse_unit("[furlong]").has_value());
  EXPECT_FALSE(parse_unit("[m/s/s/s]").has_value());
}

TEST(DaaUnits, RoundTrip) {
  const auto kt = *parse_unit("knot");
  EXPECT_NEAR(dsaa::daa::from_si(dsaa::daa::to_si(250.0, kt), kt), 250.0, 1e-12);
  EXPECT_NEAR(dsaa::daa::to_si(250.0, kt), 128.6111111111, 1e-9);
}
