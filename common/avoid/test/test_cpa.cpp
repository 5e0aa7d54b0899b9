#include "dsaa/avoid/cpa.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace dsaa::avoid;
using dsaa::core::Vec3;

namespace {
constexpr double kBubble = 500 * 0.3048;  // 152.4 m

Cpa cpa_of(const Vec3& own_p, const Vec3& own_v, const Vec3& in_p, const Vec3& in_v) {
  return compute_cpa(relative_state(own_p, own_v, in_p, in_v));
}
}  // namespace

TEST(Cpa, HeadOn) {
  // Own north at 50 m/s; intruder 5 km ahead, 100 m east, 50 m above, south at 50 m/s.
  const Cpa c = cpa_of(Vec3::Zero(), Vec3(50, 0, 0), Vec3(5000, 100, -50), Vec3(-50, 0, 0));
  EXPECT_NEAR(c.tcpa_s, 50.0, 1e-12);
  EXPECT_NEAR(c.dcpa_m, 100.0, 1e-9);
  EXPECT_NEAR(c.vcpa_m, 50.0, 1e-12);
  EXPECT_NEAR(c.tcpa3d_s, 50.0, 1e-12);
  EXPECT_NEAR(c.dcpa3d_m, std::sqrt(100.0 * 100 + 50 * 50), 1e-9);
  EXPECT_NEAR(c.hsep_m, std::hypot(5000.0, 100.0), 1e-9);
  EXPECT_NEAR(c.vsep_m, 50.0, 1e-12);
  EXPECT_TRUE(c.converging);
  EXPECT_TRUE(bubble_threat(c, kBubble, 120));   // 111.8 m < 152.4 m
  EXPECT_FALSE(bubble_threat(c, kBubble, 40));   // CPA beyond the horizon
}

TEST(Cpa, Crossing) {
  // Own north 50 m/s, intruder east 50 m/s from (3000, -2800): relative v (-50, 50),
  // tcpa = 290000 / 5000 = 58 s, relative position then (100, 100) -> 141.42 m.
  const Cpa c = cpa_of(Vec3::Zero(), Vec3(50, 0, 0), Vec3(3000, -2800, 0), Vec3(0, 50, 0));
  EXPECT_NEAR(c.tcpa_s, 58.0, 1e-12);
  EXPECT_NEAR(c.dcpa_m, std::sqrt(2.0) * 100, 1e-9);
  EXPECT_TRUE(bubble_threat(c, kBubble, 120));
  const Cpa hit = cpa_of(Vec3::Zero(), Vec3(50, 0, 0), Vec3(3000, -3000, 0), Vec3(0, 50, 0));
  EXPECT_NEAR(hit.tcpa_s, 60.0, 1e-12);
  EXPECT_NEAR(hit.dcpa_m, 0.0, 1e-9);
}

TEST(Cpa, Overtaking) {
  // Own 60 m/s north, intruder 1000 m ahead, 200 m east, 40 m/s north: closure 20 m/s.
  const Cpa c = cpa_of(Vec3::Zero(), Vec3(60, 0, 0), Vec3(1000, 200, 0), Vec3(40, 0, 0));
  EXPECT_NEAR(c.tcpa_s, 50.0, 1e-12);
  EXPECT_NEAR(c.dcpa_m, 200.0, 1e-9);
  EXPECT_FALSE(bubble_threat(c, kBubble, 120));  // passes 200 m abeam, outside 152.4 m
}

TEST(Cpa, ParallelSameSpeed) {
  const Cpa c = cpa_of(Vec3::Zero(), Vec3(50, 0, 0), Vec3(0, 300, 0), Vec3(50, 0, 0));
  EXPECT_EQ(c.tcpa_s, 0.0);
  EXPECT_NEAR(c.dcpa_m, 300.0, 1e-12);
  EXPECT_FALSE(c.converging);
  EXPECT_FALSE(bubble_threat(c, kBubble, 120));
}

TEST(Cpa, ParallelOppositeWithOffset) {
  const Cpa c = cpa_of(Vec3::Zero(), Vec3(50, 0, 0), Vec3(2000, 300, 0), Vec3(-50, 0, 0));
  EXPECT_NEAR(c.tcpa_s, 20.0, 1e-12);
  EXPECT_NEAR(c.dcpa_m, 300.0, 1e-9);
}

TEST(Cpa, ZeroRelativeVelocityInsideBubble) {
  const Cpa c = cpa_of(Vec3::Zero(), Vec3(50, 0, 0), Vec3(100, 0, -20), Vec3(50, 0, 0));
  EXPECT_EQ(c.tcpa_s, 0.0);
  EXPECT_EQ(c.tcpa3d_s, 0.0);
  EXPECT_NEAR(c.dcpa3d_m, std::hypot(100.0, 20.0), 1e-12);
  EXPECT_TRUE(bubble_threat(c, kBubble, 120));  // already inside
}

TEST(Cpa, Diverging) {
  // Intruder ahead flying away: CPA is now. The DAIDALUS line DCPA is in the past:
  // t = -(1000*50)/(50^2+10^2) = -19.23 s, |(1000,0) + t (50,10)| = 196.1 m.
  const Cpa c = cpa_of(Vec3::Zero(), Vec3(0, 0, 0), Vec3(1000, 0, 0), Vec3(50, 10, 0));
  EXPECT_EQ(c.tcpa_s, 0.0);
  EXPECT_NEAR(c.dcpa_m, 1000.0, 1e-12);
  EXPECT_FALSE(c.converging);
  EXPECT_FALSE(bubble_threat(c, kBubble, 120));
  const double t = -50000.0 / 2600.0;
  EXPECT_NEAR(horizontal_tcpa(Vec2(1000, 0), Vec2(50, 10)), t, 1e-12);
  EXPECT_NEAR(horizontal_dcpa(Vec2(1000, 0), Vec2(50, 10)), Vec2(1000 + 50 * t, 10 * t).norm(), 1e-9);
  EXPECT_FALSE(taumod(Vec2(1000, 0), Vec2(50, 10), 670).has_value());
}

TEST(Cpa, DcpaSigmaFromCovariance) {
  // Head-on along north, dcpa = east offset at tcpa = 50 s:
  // d dcpa / d s_e = 1, d dcpa / d v_e = tcpa = 50. var(s_e) = 100 m^2, var(v_e) = 0.04 m^2/s^2
  // -> sigma^2 = 100 + 50^2 * 0.04 = 200.
  RelativeState r = relative_state(Vec3::Zero(), Vec3(50, 0, 0), Vec3(5000, 100, 0), Vec3(-50, 0, 0));
  r.covariance(1, 1) = 100;
  r.covariance(4, 4) = 0.04;
  const Cpa c = compute_cpa(r);
  EXPECT_NEAR(c.dcpa_sigma_m, std::sqrt(200.0), 1e-4);
  EXPECT_NEAR(c.vcpa_sigma_m, 0.0, 1e-6);
  // Vertical: var(s_d) = 25 -> vcpa sigma 5.
  r.covariance(2, 2) = 25;
  EXPECT_NEAR(compute_cpa(r).vcpa_sigma_m, 5.0, 1e-4);
  // A 2-sigma conservative bubble test flags a 160 m miss with 14 m sigma.
  RelativeState r2 = r;
  r2.position_ned_m.y() = 160;
  const Cpa c2 = compute_cpa(r2);
  EXPECT_FALSE(bubble_threat(c2, kBubble, 120, 0.0));
  EXPECT_TRUE(bubble_threat(c2, kBubble, 120, 2.0));
}

// On an exact collision course dcpa = 0 and |miss| has a kink: the sigma must still be the
// spread of the miss vector (here the east one, sqrt(200) m as above), not the zero a
// derivative of the norm would give (a bug found by test_avoidance_service's head-on track).
TEST(Cpa, DcpaSigmaOnACollisionCourse) {
  RelativeState r = relative_state(Vec3::Zero(), Vec3(50, 0, 0), Vec3(5000, 0, 0), Vec3(-50, 0, 0));
  r.covariance(1, 1) = 100;
  r.covariance(4, 4) = 0.04;
  const Cpa c = compute_cpa(r);
  EXPECT_NEAR(c.dcpa_m, 0.0, 1e-9);
  EXPECT_NEAR(c.dcpa_sigma_m, std::sqrt(200.0), 1e-3);
  EXPECT_NEAR(c.dcpa3d_sigma_m, std::sqrt(200.0), 1e-3);
}

TEST(Cpa, MissDistancesOverLookahead) {
  // s = (5000, 100), v = (-100, 0): tcpa = 50.
  EXPECT_NEAR(horizontal_hmd(Vec2(5000, 100), Vec2(-100, 0), 180), 100.0, 1e-9);
  EXPECT_NEAR(horizontal_hmd(Vec2(5000, 100), Vec2(-100, 0), 30), std::hypot(2000.0, 100.0), 1e-9);
  EXPECT_NEAR(vertical_vmd(-300, 5, 180), 0.0, 1e-12);   // co-altitude at 60 s
  EXPECT_NEAR(vertical_vmd(-300, 5, 40), 100.0, 1e-12);  // 300 - 200
  EXPECT_NEAR(vertical_vmd(-300, -5, 40), 300.0, 1e-12); // diverging
  EXPECT_NEAR(*taumod(Vec2(5000, 0), Vec2(-100, 0), 1000), (5000.0 * 5000 - 1e6) / 500000, 1e-9);
  EXPECT_NEAR(*time_to_coaltitude(-300, 5), 60.0, 1e-12);
  EXPECT_FALSE(time_to_coaltitude(-300, -5).has_value());
}

TEST(Cpa, NonFiniteInputIsRejected) {
  RelativeState r;
  r.position_ned_m.x() = std::nan("");
  EXPECT_THROW(compute_cpa(r), std::invalid_argument);
  RelativeState q;
  q.covariance(0, 0) = INFINITY;
  EXPECT_THROW(compute_cpa(q), std::invalid_argument);
}
