#include "dsaa/avoid/detector.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace dsaa::avoid;
using dsaa::core::Vec3;

namespace {
constexpr double kFt = 0.3048;

Detector non_coop() { return Detector("nc", DetectorKind::kWcvTaumod, {2200 * kFt, 2200 * kFt, 450 * kFt, 0, 0}); }
Detector phase1(DetectorKind k = DetectorKind::kWcvTaumod) {
  return Detector("p1", k, {0.66 * 1852, 0.66 * 1852, 450 * kFt, 35, 0});
}
}  // namespace

TEST(Detector, NonCoopCylinderHeadOn) {
  // Range 5000 m closing 100 m/s with 100 m lateral offset; DMOD 670.56 m.
  // Entry when x = sqrt(670.56^2 - 100^2) = 663.06 m -> t = 43.369 s; exit at t = 56.631 s.
  const Detector d = non_coop();
  const Vec3 s(5000, 100, 0), v(-100, 0, 0);
  const auto ci = d.conflict_interval(s, v, 0, 180);
  const double x = std::sqrt(670.56 * 670.56 - 100 * 100);
  ASSERT_TRUE(ci.conflict());
  EXPECT_NEAR(ci.time_in_s, (5000 - x) / 100, 1e-9);
  EXPECT_NEAR(ci.time_out_s, (5000 + x) / 100, 1e-9);
  EXPECT_FALSE(d.conflict(s, v, 0, 43.0));
  EXPECT_TRUE(d.conflict(s, v, 0, 44.0));
  EXPECT_FALSE(d.violation(s, v));
  EXPECT_TRUE(d.violation(Vec3(600, 100, 0), v));
  // 460 ft vertical separation and level: never in violation.
  EXPECT_FALSE(d.conflict(Vec3(5000, 100, -460 * kFt), v, 0, 180));
}

TEST(Detector, TaumodEntryPhaseI) {
  // Head-on s = 10000 m, closure 100 m/s, DTHR D = 1222.32 m, TTHR 35 s: taumod <= 35 when
  // x^2 - 3500 x - D^2 <= 0 -> x <= (3500 + sqrt(3500^2 + 4 D^2)) / 2.
  const Detector d = phase1();
  const double D = 0.66 * 1852;
  const double x_in = (3500 + std::sqrt(3500.0 * 3500 + 4 * D * D)) / 2;
  const auto ci = d.conflict_interval(Vec3(10000, 0, 0), Vec3(-100, 0, 0), 0, 180);
  ASSERT_TRUE(ci.conflict());
  EXPECT_NEAR(ci.time_in_s, (10000 - x_in) / 100, 1e-9);
  EXPECT_NEAR(ci.time_out_s, (10000 + D) / 100, 1e-9);
  // Instantaneous: at x_in + 1 m not yet, at x_in - 1 m yes.
  EXPECT_FALSE(d.violation(Vec3(x_in + 1, 0, 0), Vec3(-100, 0, 0)));
  EXPECT_TRUE(d.violation(Vec3(x_in - 1, 0, 0), Vec3(-100, 0, 0)));
  EXPECT_NEAR(d.horizontal_tvar(Vec2(x_in, 0), Vec2(-100, 0)), 35.0, 1e-9);
}

TEST(Detector, HmdFilter) {
  const Detector d = phase1();
  // Passing 1300 m abeam (> DTHR 1222 m): taumod would be small but the pair stays clear.
  EXPECT_FALSE(d.conflict(Vec3(10000, 1300, 0), Vec3(-100, 0, 0), 0, 180));
  EXPECT_TRUE(d.conflict(Vec3(10000, 1000, 0), Vec3(-100, 0, 0), 0, 180));
  // An HMD* smaller than DMOD filters a 1000 m pass while inside-DMOD still counts.
  const Detector h("h", DetectorKind::kWcvTaumod, {1222.32, 900, 137.16, 35, 0});
  EXPECT_FALSE(h.conflict(Vec3(10000, 1000, 0), Vec3(-100, 0, 0), 0, 180));
  EXPECT_TRUE(h.violation(Vec3(0, 1000, 0), Vec3(-100, 0, 0)));
}

TEST(Detector, VerticalEntryAndExit) {
  // Horizontally co-located and static; intruder 1000 ft above closing at 5 m/s:
  // enters ZTHR 137.16 m at (304.8 - 137.16)/5 = 33.528 s, leaves at (304.8 + 137.16)/5.
  const Detector d = non_coop();
  const auto ci = d.conflict_interval(Vec3(100, 0, -304.8), Vec3(0, 0, 5), 0, 180);
  ASSERT_TRUE(ci.conflict());
  EXPECT_NEAR(ci.time_in_s, 33.528, 1e-9);
  EXPECT_NEAR(ci.time_out_s, 88.392, 1e-9);
  // With B/T window.
  const auto w = d.conflict_interval(Vec3(100, 0, -304.8), Vec3(0, 0, 5), 40, 50);
  EXPECT_NEAR(w.time_in_s, 40, 1e-12);
  EXPECT_NEAR(w.time_out_s, 50, 1e-12);
  // TCOA 20 s: entry at max(ZTHR, 5*20 = 100 m)? ZTHR 137 dominates -> unchanged; TCOA 40 s:
  // act_H = 200 m -> entry (304.8-200)/5 = 20.96 s.
  const Detector t("t", DetectorKind::kWcvTaumod, {670.56, 670.56, 137.16, 0, 40});
  EXPECT_NEAR(t.conflict_interval(Vec3(100, 0, -304.8), Vec3(0, 0, 5), 0, 180).time_in_s, 20.96, 1e-9);
}

TEST(Detector, TcpaDetector) {
  // Head-on 10 km, 100 m/s: tcpa 100, Theta_D entry 87.78 s, tcpa - TTHR = 65 s -> [65, 112.22].
  const Detector d = phase1(DetectorKind::kWcvTcpa);
  const auto ci = d.conflict_interval(Vec3(10000, 0, 0), Vec3(-100, 0, 0), 0, 180);
  ASSERT_TRUE(ci.conflict());
  EXPECT_NEAR(ci.time_in_s, 65.0, 1e-9);
  EXPECT_NEAR(ci.time_out_s, (10000 + 0.66 * 1852) / 100, 1e-9);
  EXPECT_EQ(std::string(detector_kind_name(d.kind())), "WCV_TCPA");
  EXPECT_NEAR(d.horizontal_tvar(Vec2(10000, 0), Vec2(-100, 0)), 100.0, 1e-12);
}

TEST(Detector, ZeroRelativeVelocityAndDiverging) {
  const Detector d = non_coop();
  EXPECT_TRUE(d.conflict(Vec3(500, 0, 0), Vec3::Zero(), 0, 60));
  EXPECT_FALSE(d.conflict(Vec3(800, 0, 0), Vec3::Zero(), 0, 60));
  EXPECT_FALSE(d.conflict(Vec3(1000, 0, 0), Vec3(50, 0, 0), 0, 180));
  // Inside and leaving: interval from now to exit.
  const auto ci = d.conflict_interval(Vec3(500, 0, 0), Vec3(50, 0, 0), 0, 180);
  EXPECT_NEAR(ci.time_in_s, 0.0, 1e-12);
  EXPECT_NEAR(ci.time_out_s, (670.56 - 500) / 50, 1e-9);
}

TEST(Detector, BadParametersAndInput) {
  EXPECT_THROW(Detector("x", DetectorKind::kWcvTaumod, {-1, 0, 1, 0, 0}), std::invalid_argument);
  EXPECT_THROW(Detector("x", DetectorKind::kWcvTaumod, {100, 200, 1, 0, 0}), std::invalid_argument);
  EXPECT_THROW(non_coop().conflict(Vec3(NAN, 0, 0), Vec3::Zero(), 0, 1), std::invalid_argument);
}
