#include <gtest/gtest.h>

#include "dsaa/core/units.hpp"

using namespace dsaa::core;

TEST(Units, ExactDefinitions) {
  EXPECT_DOUBLE_EQ(ft_to_m(500), 152.4);          // the 500 ft safety bubble
  EXPECT_DOUBLE_EQ(ft_to_m(2200), 670.56);        // DO-365 non-cooperative DMOD
  EXPECT_NEAR(kt_to_mps(500), 257.2222222, 1e-6);  // thesis V_MAX 500 kt ≈ 926 km/h
  EXPECT_NEAR(kt_to_mps(500) * 3.6, 926.0, 0.01);
  EXPECT_DOUBLE_EQ(rad_to_deg(kPi), 180.0);
}

TEST(Units, WrapPi) {
  EXPECT_NEAR(wrap_pi(3 * kPi / 2), -kPi / 2, 1e-15);
  EXPECT_NEAR(wrap_pi(-3 * kPi / 2), kPi / 2, 1e-15);
  EXPECT_NEAR(wrap_pi(kPi), -kPi, 1e-15);
  EXPECT_NEAR(wrap_pi(0.25), 0.25, 1e-15);
  EXPECT_NEAR(wrap_pi(100 * kTwoPi + 0.1), 0.1, 1e-12);
  EXPECT_NEAR(wrap_two_pi(-0.1), kTwoPi - 0.1, 1e-15);
  EXPECT_NEAR(angle_diff(deg_to_rad(359), deg_to_rad(1)), deg_to_rad(-2), 1e-12);
  EXPECT_TRUE(std::isnan(wrap_pi(kNaN)));
}

TEST(Units, AllFinite) {
  EXPECT_TRUE(all_finite(1.0, 2.0f, 3));
  EXPECT_FALSE(all_finite(1.0, kNaN));
  EXPECT_FALSE(all_finite(std::numeric_limits<double>::infinity()));
}

TEST(Units, Nanoseconds) {
  EXPECT_EQ(s_to_ns(1.5), 1500000000LL);
  EXPECT_DOUBLE_EQ(ns_to_s(250000000LL), 0.25);
}
