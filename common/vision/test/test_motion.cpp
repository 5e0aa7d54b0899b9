#include "dsaa/vision/motion.hpp"

#include <gtest/gtest.h>

#include "dsaa/core/units.hpp"

using namespace dsaa;
using namespace dsaa::vision;

namespace {
constexpr int64_t kS = 1000000000;
AttitudeSample att(int64_t t, double h_deg, double p_deg = 0, double r_deg = 0) {
  return {t, core::deg_to_rad(h_deg), core::deg_to_rad(p_deg), core::deg_to_rad(r_deg)};
}
}  // namespace

TEST(AttitudeHistory, InterpolatesAcrossNorthAndHoldsOnlyNearItsEnds) {
  AttitudeHistory h(5.0, 0.1);
  EXPECT_FALSE(h.at(0).has_value());
  ASSERT_TRUE(h.add(att(10 * kS, 350, 2, -170)));
  ASSERT_TRUE(h.add(att(11 * kS, 10, 4, 170)));
  const auto mid = h.at(10 * kS + kS / 2);
  ASSERT_TRUE(mid.has_value());
  EXPECT_NEAR(core::rad_to_deg(mid->heading_rad), 0.0, 1e-9);                       // through north
  EXPECT_NEAR(core::rad_to_deg(mid->pitch_rad), 3.0, 1e-9);
  EXPECT_NEAR(std::abs(core::rad_to_deg(mid->roll_rad)), 180.0, 1e-9);              // through +-180
  EXPECT_TRUE(h.at(11 * kS + kS / 20).has_value());                                  // 50 ms past: held
  EXPECT_FALSE(h.at(11 * kS + kS / 5).has_value());                                  // 200 ms past: unknown
  EXPECT_FALSE(h.at(9 * kS).has_value());
  EXPECT_FALSE(h.add(att(10 * kS, 0)));                                              // older than the newest
  EXPECT_FALSE(h.add({12 * kS, core::kNaN, 0, 0}));                                  // not finite
  EXPECT_EQ(h.size(), 2u);
}

TEST(AttitudeHistory, KeepsItsSpan) {
  AttitudeHistory h(1.0, 0.1);
  for (int i = 0; i <= 50; ++i) ASSERT_TRUE(h.add(att(i * kS / 10, i)));  // 5 s at 10 Hz
  EXPECT_LE(h.size(), 12u);
  EXPECT_TRUE(h.at(4 * kS).has_value());
  EXPECT_FALSE(h.at(2 * kS).has_value());
}

TEST(RebaseLos, ATurnMovesTheCueTheOtherWay) {
  // A target dead ahead at the cue time; the own-ship has yawed 5 deg right by the frame time:
  // in the frame it lies 5 deg left. Pitching up 3 deg puts a level target 3 deg low.
  const core::Vec3 ahead(1, 0, 0);
  const auto yawed = core::cartesian_to_rae(rebase_los(ahead, att(0, 30), att(0, 35)));
  EXPECT_NEAR(core::rad_to_deg(yawed.azimuth_rad), -5.0, 1e-9);
  EXPECT_NEAR(core::rad_to_deg(yawed.elevation_rad), 0.0, 1e-9);
  const auto pitched = core::cartesian_to_rae(rebase_los(ahead, att(0, 30), att(0, 30, 3)));
  EXPECT_NEAR(core::rad_to_deg(pitched.elevation_rad), -3.0, 1e-9);
  // Same attitude: unchanged.
  const core::Vec3 v = core::los_unit(0.2, -0.1);
  EXPECT_LT((rebase_los(v, att(0, 12, 3, 20), att(0, 12, 3, 20)) - v).norm(), 1e-12);
}
