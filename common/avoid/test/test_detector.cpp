#include "dsaa/avoid/detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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

// --- WCV_TAUMOD_SUM (WCV_TAUMOD_SUM.java) ---------------------------------------------------
namespace {
Detector non_coop_sum() {
  return Detector("nc_sum", DetectorKind::kWcvTaumodSum, {670.56, 670.56, 137.16, 0, 0});
}
}  // namespace

TEST(DetectorSum, WithoutErrorsEqualsTaumod) {
  const Detector a = non_coop(), b = non_coop_sum();
  for (double y : {0.0, 300.0, 700.0, 2000.0})
    for (double z : {0.0, -120.0, -200.0}) {
      const Vec3 s(6000, y, z), v(-100, 0, 2);
      const auto ia = a.conflict_interval(s, v, 0, 180);
      const auto ib = b.conflict_interval_sum(s, v, 0, 180, SumErrors{});
      EXPECT_EQ(ia.conflict(), ib.conflict());
      if (ia.conflict()) EXPECT_DOUBLE_EQ(ia.time_in_s, ib.time_in_s);
      EXPECT_EQ(a.violation(s, v), b.violation_sum(s, v, SumErrors{}));
    }
}

TEST(DetectorSum, PositionErrorsGrowTheVolume) {
  const Detector d = non_coop_sum();
  // 50 m outside DMOD, stationary: violated only when the position may be 60 m closer.
  const Vec3 s(720.56, 0, 0), v = Vec3::Zero();
  EXPECT_FALSE(d.violation(s, v));
  EXPECT_FALSE(d.violation_sum(s, v, {40, 0, 0, 0}));
  EXPECT_TRUE(d.violation_sum(s, v, {60, 0, 0, 0}));
  // 20 m above ZTHR: violated when the altitude may be 30 m off.
  const Vec3 sv(100, 0, -(137.16 + 20));
  EXPECT_FALSE(d.violation_sum(sv, v, {0, 10, 0, 0}));
  EXPECT_TRUE(d.violation_sum(sv, v, {0, 30, 0, 0}));
  // Other detectors ignore the errors (Detection3D defaults).
  EXPECT_FALSE(non_coop().violation_sum(s, v, {60, 0, 0, 0}));
}

TEST(DetectorSum, VelocityErrorsCatchANominalMiss) {
  const Detector d = non_coop_sum();
  // 800 m miss > DMOD nominally; with 10 m/s of velocity error the track may bend 5.7 deg.
  const Vec3 s(5000, 800, 0), v(-100, 0, 0);
  EXPECT_FALSE(d.conflict(s, v, 0, 180));
  EXPECT_FALSE(d.conflict_interval_sum(s, v, 0, 180, {0, 0, 1, 0}).conflict());
  const auto ci = d.conflict_interval_sum(s, v, 0, 180, {0, 0, 10, 0});
  ASSERT_TRUE(ci.conflict());
  EXPECT_GT(ci.time_in_s, 30.0);
  EXPECT_LT(ci.time_in_s, 50.0);
}

TEST(DetectorSum, UncertaintyAlertsEarlier) {
  const Detector d = non_coop_sum();
  const Vec3 s(5000, 0, 0), v(-100, 0, 0);
  const double nominal = d.conflict_interval(s, v, 0, 180).time_in_s;
  EXPECT_NEAR(nominal, (5000 - 670.56) / 100, 1e-9);
  const auto ci = d.conflict_interval_sum(s, v, 0, 180, {100, 10, 5, 1});
  ASSERT_TRUE(ci.conflict());
  // The adverse contour state: 100 m closer, 5 m/s faster -> (4900 - 670.56) / 105 s.
  EXPECT_NEAR(ci.time_in_s, (4900 - 670.56) / 105, 0.5);
  EXPECT_LT(ci.time_in_s, nominal - 2);
  // It leaves later: the slowest speed 95 m/s through DMOD + 100 m.
  EXPECT_GT(ci.time_out_s, d.conflict_interval(s, v, 0, 180).time_out_s);
  // Vertically: 160 m apart, closing at 1 m/s, 10 m/s of climb error reaches ZTHR soon.
  EXPECT_FALSE(d.conflict(Vec3(5000, 0, -160), v, 0, 20));
  EXPECT_TRUE(d.conflict_interval_sum(Vec3(5000, 0, -160), v, 0, 60, {0, 0, 0, 10}).conflict());
}

// --- CDCylinder (CD3D.java) and TCAS3D -------------------------------------------------------
TEST(Detector, CylinderInterval) {
  const Detector c("cd3d", DetectorKind::kCdCylinder, {9260, 9260, 304.8, 0, 0});
  EXPECT_EQ(std::string(detector_kind_name(c.kind())), "CDCylinder");
  const auto ci = c.conflict_interval(Vec3(20000, 0, 0), Vec3(-100, 0, 0), 0, 180);
  ASSERT_TRUE(ci.conflict());
  EXPECT_NEAR(ci.time_in_s, (20000 - 9260) / 100.0, 1e-9);
  EXPECT_NEAR(ci.time_out_s, 180, 1e-9);
  EXPECT_FALSE(c.conflict(Vec3(20000, 0, -400), Vec3(-100, 0, 0), 0, 180));  // H 1000 ft
  EXPECT_TRUE(c.conflict(Vec3(20000, 0, -400), Vec3(-100, 0, 2), 0, 180));   // climbs into it
  EXPECT_TRUE(c.violation(Vec3(9000, 0, 300), Vec3::Zero()));
  EXPECT_FALSE(c.violation(Vec3(9260, 0, 0), Vec3::Zero()));  // strict, as CD3D
}

TEST(Detector, TcasUsesTheOwnshipSensitivityLevel) {
  auto level = [](double ceiling_ft, double tau, double dmod_nmi, double zthr_ft) {
    TcasLevel l;
    l.ceiling_alt_m = ceiling_ft * 0.3048;
    l.table = {dmod_nmi * 1852, dmod_nmi * 1852, zthr_ft * 0.3048, tau, tau};
    return l;
  };
  const Detector t("ra", {level(0, 0, 0, 0), level(1000, 20, 0.3, 850), level(2350, 25, 0.33, 850),
                          {std::numeric_limits<double>::infinity(),
                           {1.1 * 1852, 1.1 * 1852, 850 * 0.3048, 48, 48}}},
                   true);
  EXPECT_EQ(t.tcas_sensitivity_level(500 * 0.3048), 2);
  EXPECT_EQ(t.tcas_sensitivity_level(30000 * 0.3048), 4);
  EXPECT_EQ(t.tcas_sensitivity_level(Detector::kNoAltitude), 3);
  // Head-on 5 km at 100 m/s: tau reaches 20 s late, 48 s at once.
  const Vec3 s(5000, 0, 0), v(-100, 0, 0);
  EXPECT_FALSE(t.conflict(s, v, 0, 25, 500 * 0.3048));
  EXPECT_TRUE(t.conflict(s, v, 0, 25, 30000 * 0.3048));
  EXPECT_TRUE(t.conflict(s, v, 0, 40, 500 * 0.3048));
}
