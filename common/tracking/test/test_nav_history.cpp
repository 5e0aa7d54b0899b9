#include "dsaa/tracking/nav_history.hpp"

#include <dsaa/core/units.hpp>

#include <gtest/gtest.h>

#include <cmath>

using namespace dsaa::tracking;
using dsaa::core::deg_to_rad;
namespace core = dsaa::core;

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

// The attitude eo_detection reads for motion compensation (5 s kept, 0.1 s extrapolation).
TEST(NavHistory, AttitudeThroughNorthAndRollFlipHoldsOnlyNearItsEnds) {
  constexpr int64_t kS = 1000000000;
  auto att = [](int64_t t, double h_deg, double p_deg = 0, double r_deg = 0) {
    NavSample s;
    s.t_ns = t;
    s.attitude.heading_rad = deg_to_rad(h_deg);
    s.attitude.pitch_rad = deg_to_rad(p_deg);
    s.attitude.roll_rad = deg_to_rad(r_deg);
    return s;
  };
  NavHistory h(5.0, 0.1);
  Attitude a;
  EXPECT_FALSE(h.attitude_at(kS, a));
  ASSERT_TRUE(h.add(att(10 * kS, 350, 2, -170)));
  ASSERT_TRUE(h.add(att(11 * kS, 10, 4, 170)));
  ASSERT_TRUE(h.attitude_at(10 * kS + kS / 2, a));
  EXPECT_NEAR(dsaa::core::rad_to_deg(a.heading_rad), 0.0, 1e-9);                   // through north
  EXPECT_NEAR(dsaa::core::rad_to_deg(a.pitch_rad), 3.0, 1e-9);
  EXPECT_NEAR(std::abs(dsaa::core::rad_to_deg(dsaa::core::wrap_pi(a.roll_rad))), 180.0, 1e-9);  // through +-180
  EXPECT_TRUE(h.attitude_at(11 * kS + kS / 20, a));                                 // 50 ms past: held
  EXPECT_FALSE(h.attitude_at(11 * kS + kS / 5, a));                                 // 200 ms past: unknown
  EXPECT_FALSE(h.attitude_at(9 * kS, a));
  EXPECT_FALSE(h.add(att(10 * kS, 0)));                                             // older than the newest
  NavSample nan = att(12 * kS, 0);
  nan.attitude.heading_rad = std::nan("");
  EXPECT_FALSE(h.add(nan));                                                         // not finite
  EXPECT_EQ(h.size(), 2u);

  NavHistory k(1.0, 0.1);
  for (int i = 1; i <= 50; ++i) ASSERT_TRUE(k.add(att(i * kS / 10, i)));  // 5 s at 10 Hz
  EXPECT_LE(k.size(), 12u);
  EXPECT_TRUE(k.attitude_at(4 * kS, a));
  EXPECT_FALSE(k.attitude_at(2 * kS, a));
}

TEST(NavHistory, OwnshipPositionAndVelocityInterpolatedAndExtrapolated) {
  NavHistory h(10.0, 0.25);
  NavSample a, b;
  a.t_ns = 1'000'000'000;
  a.position_ned_m = Vec3(0, 0, -100);
  a.velocity_ned_mps = Vec3(40, 0, 0);
  b.t_ns = 1'020'000'000;
  b.position_ned_m = Vec3(0.8, 0.02, -100);
  b.velocity_ned_mps = Vec3(40, 2, 0);
  ASSERT_TRUE(h.add(a));
  ASSERT_TRUE(h.add(b));
  Vec3 p, v;
  ASSERT_TRUE(h.ownship_at(1'010'000'000, p, v));
  EXPECT_NEAR(p.x(), 0.4, 1e-12);
  EXPECT_NEAR(v.y(), 1.0, 1e-12);
  ASSERT_TRUE(h.ownship_at(1'120'000'000, p, v));  // 0.1 s after the newest: along its velocity
  EXPECT_NEAR(p.x(), 0.8 + 4.0, 1e-9);
  EXPECT_NEAR(p.y(), 0.02 + 0.2, 1e-9);
  EXPECT_FALSE(h.ownship_at(2'000'000'000, p, v));  // beyond the extrapolation margin
  // Attitude-only navigation (the IP side) has no own-ship position: refused with a reason.
  NavHistory att_only;
  NavSample c;
  c.t_ns = 1'000'000'000;
  ASSERT_TRUE(att_only.add(c));
  const Status s = att_only.ownship_at(1'000'000'000, p, v);
  EXPECT_FALSE(s);
  EXPECT_NE(s.reason.find("position"), std::string::npos);
  // Half a vector is refused.
  NavSample d = c;
  d.t_ns = 1'020'000'000;
  d.position_ned_m = Vec3(1, std::nan(""), 0);
  EXPECT_FALSE(att_only.add(d));
}

// The navigation input of the tracker, the same for the fusion service and the batch chain:
// specific force in body axes rotated to NED plus gravity.
TEST(NavHistory, NavSampleFromASolutionAddsGravityToTheRotatedSpecificForce) {
  // Level flight heading east: a body specific force of -g on z (the lift) is no acceleration.
  Attitude east{M_PI / 2, 0, 0, Vec3(0.01, 0.01, 0.02)};
  const NavSample level = make_nav_sample(5, east, Vec3(0, 0, -core::kStandardGravity), Vec3(1, 2, 3), Vec3(0, 50, 0));
  EXPECT_EQ(level.t_ns, 5);
  EXPECT_NEAR(level.accel_ned_mps2.norm(), 0, 1e-12);
  EXPECT_TRUE(level.position_ned_m.isApprox(Vec3(1, 2, 3)));
  EXPECT_TRUE(level.velocity_ned_mps.isApprox(Vec3(0, 50, 0)));
  EXPECT_TRUE(level.attitude.sigma_rad.isApprox(east.sigma_rad));
  // A forward (body x) specific force of 2 m/s^2 while heading east accelerates east.
  const NavSample push = make_nav_sample(5, east, Vec3(2, 0, -core::kStandardGravity), Vec3::Zero(), Vec3::Zero());
  EXPECT_NEAR(push.accel_ned_mps2.x(), 0, 1e-12);
  EXPECT_NEAR(push.accel_ned_mps2.y(), 2, 1e-12);
  EXPECT_NEAR(push.accel_ned_mps2.z(), 0, 1e-12);
  // Banked 30 deg in a level turn: lift g / cos(30) on body -z; the horizontal part turns.
  const double bank = M_PI / 6;
  const NavSample turn = make_nav_sample(5, {0, 0, bank, Vec3::Zero()}, Vec3(0, 0, -core::kStandardGravity / std::cos(bank)),
                                         Vec3::Zero(), Vec3::Zero());
  EXPECT_NEAR(turn.accel_ned_mps2.z(), 0, 1e-9);
  EXPECT_NEAR(turn.accel_ned_mps2.y(), core::kStandardGravity * std::tan(bank), 1e-9);
}
