#include "dsaa/tracking/nav_history.hpp"

#include <dsaa/core/units.hpp>

#include <gtest/gtest.h>

using namespace dsaa::tracking;
using dsaa::core::deg_to_rad;

namespace {
NavSample sample(int64_t t, double heading_deg, Vec3 acc = Vec3::Zero()) {
  NavSample s;
  s.t_ns = t;
  s.attitude.heading_rad = deg_to_rad(heading_deg);
  s.attitude.sigma_rad = Vec3::Constant(0.001);
  s.accel_ned_mps2 = acc;
  return s;
}
}  // namespace

TEST(NavHistory, InterpolatesAttitudeAcrossNorth) {
  NavHistory h;
  ASSERT_TRUE(h.add(sample(1'000'000'000, 359)));
  ASSERT_TRUE(h.add(sample(1'100'000'000, 3)));
  Attitude a;
  ASSERT_TRUE(h.attitude_at(1'025'000'000, a));
  EXPECT_NEAR(a.heading_rad, deg_to_rad(0), 1e-9);
  ASSERT_TRUE(h.attitude_at(1'075'000'000, a));
  EXPECT_NEAR(a.heading_rad, deg_to_rad(2), 1e-9);
}

TEST(NavHistory, RefusesBadSamplesAndFarTimes) {
  NavHistory h(10.0, 0.1);
  Attitude a;
  EXPECT_FALSE(h.attitude_at(5, a));
  NavSample bad = sample(1'000'000'000, 0);
  bad.attitude.pitch_rad = std::nan("");
  const Status s = h.add(bad);
  EXPECT_FALSE(s);
  EXPECT_NE(s.reason.find("attitude"), std::string::npos);
  ASSERT_TRUE(h.add(sample(1'000'000'000, 0)));
  EXPECT_FALSE(h.add(sample(1'000'000'000, 0)));  // not newer
  EXPECT_TRUE(h.attitude_at(1'050'000'000, a));   // inside the extrapolation allowance
  const Status far = h.attitude_at(1'500'000'000, a);
  EXPECT_FALSE(far);
  EXPECT_NE(far.reason.find("no navigation data"), std::string::npos);
}

TEST(NavHistory, OwnshipDeltaOfConstantAccelerationAndAdditivity) {
  NavHistory h;
  // 2 m/s^2 east from t = 1 s, then 1 m/s^2 north from t = 2 s.
  ASSERT_TRUE(h.add(sample(1'000'000'000, 0, Vec3(0, 2, 0))));
  ASSERT_TRUE(h.add(sample(2'000'000'000, 0, Vec3(1, 0, 0))));
  const OwnshipDelta d = h.delta(1'000'000'000, 2'000'000'000);
  EXPECT_NEAR(d.dv.y(), -2.0, 1e-12);
  EXPECT_NEAR(d.dp.y(), -1.0, 1e-12);  // -a t^2 / 2
  // Over [1.5, 3]: east 0.5 s of 2 m/s^2 then north 1 s of 1 m/s^2.
  const OwnshipDelta e = h.delta(1'500'000'000, 3'000'000'000);
  EXPECT_NEAR(e.dv.y(), -1.0, 1e-12);
  EXPECT_NEAR(e.dv.x(), -1.0, 1e-12);
  EXPECT_NEAR(e.dp.y(), -(0.5 * 0.25 * 2 + 1.0 * 1.0), 1e-12);  // displacement then carried 1 s
  EXPECT_NEAR(e.dp.x(), -0.5, 1e-12);
  // Split at 2.3 s: delta(a, c) = delta(a, b) + dv(a, b) (c - b) + delta(b, c).
  const OwnshipDelta a = h.delta(1'500'000'000, 2'300'000'000), b = h.delta(2'300'000'000, 3'000'000'000);
  EXPECT_LT((e.dp - (a.dp + a.dv * 0.7 + b.dp)).norm(), 1e-12);
  EXPECT_LT((e.dv - (a.dv + b.dv)).norm(), 1e-12);
}
