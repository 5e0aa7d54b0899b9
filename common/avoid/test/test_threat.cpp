#include "dsaa/avoid/threat.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace dsaa::avoid;

namespace {
RelativeState head_on(double range_m, double offset_m = 0) {
  return relative_state(Vec3::Zero(), Vec3(50, 0, 0), Vec3(range_m, offset_m, 0), Vec3(-50, 0, 0));
}
}  // namespace

TEST(ThreatAssessor, HysteresisIsPerIntruder) {
  ThreatAssessor a(default_daidalus_config());  // M of N = 2 of 2, persistence 4 s
  // Intruder 1 at 3 km (warning: entry in 23.3 s), intruder 2 far away.
  // M of N starts with M copies of the first value (MofN.java): alerted at once.
  EXPECT_EQ(a.assess(0.0, 1, head_on(3000)).alert_level, 3);
  EXPECT_EQ(a.assess(0.0, 2, head_on(20000)).alert_level, 0);
  const auto t1 = a.assess(0.5, 1, head_on(2950));
  EXPECT_EQ(t1.raw_alert_level, 3);
  EXPECT_EQ(t1.alert_level, 3);
  EXPECT_EQ(a.assess(0.5, 2, head_on(19950)).alert_level, 0);
  EXPECT_EQ(a.tracked(), 2u);
  // Intruder 1 suddenly clear (raw 0) is held by persistence for 4 s after the raise.
  const auto held = a.assess(1.0, 1, head_on(20000));
  EXPECT_EQ(held.raw_alert_level, 0);
  EXPECT_EQ(held.alert_level, 3);
  a.prune(0.8);  // intruder 2 last seen at 0.5 s
  EXPECT_EQ(a.tracked(), 1u);
}

TEST(ThreatAssessor, QuantitiesAndBubble) {
  ThreatAssessor a(default_daidalus_config());
  RelativeState r = head_on(5000, 100);
  r.covariance(1, 1) = 100;
  const auto t = a.assess(0.0, 7, r);
  EXPECT_EQ(t.alerter, "DWC_Non_Coop");
  EXPECT_NEAR(t.tcpa_s, 50.0, 1e-9);
  EXPECT_NEAR(t.dcpa_m, 100.0, 1e-9);
  EXPECT_NEAR(t.cpa.dcpa_sigma_m, 10.0, 1e-4);
  EXPECT_TRUE(t.bubble_threat);  // 100 m < 152.4 m
  EXPECT_FALSE(a.assess(0.0, 8, head_on(5000, 200)).bubble_threat);
  // Phase I alerter by name: TAUMOD 35 s, DMOD 0.66 nmi -> warning volume entry earlier.
  const auto p = a.assess(0.0, 9, head_on(5000, 100), "DWC_Phase_I");
  EXPECT_EQ(p.alerter, "DWC_Phase_I");
  ASSERT_TRUE(p.time_to_violation_s.has_value());
  EXPECT_LT(*p.time_to_violation_s, *t.time_to_violation_s);
}

// Horizontal.java: past the CPA (tcpa clamped to 0) the DCPA is the current range; the old
// rule (distance to the infinite relative line) gave 447 m here.
TEST(ThreatAssessor, DcpaPastCpaIsCurrentRange) {
  const auto t = assess_state(default_daidalus_config(),
                              default_daidalus_config().alerter("DWC_Non_Coop"),
                              relative_state(Vec3::Zero(), Vec3::Zero(), Vec3(1000, 0, 0),
                                             Vec3(100, 50, 0)),
                              0);
  EXPECT_DOUBLE_EQ(t.tcpa_s, 0.0);
  EXPECT_NEAR(t.dcpa_m, 1000.0, 1e-9);
}

// Daidalus.java modifiedTau: no tau inside DMOD (here 500 m < 670.56 m, converging); the old
// rule returned a negative tau. Outside DMOD it is (DMOD^2 - r^2) / (s.v).
TEST(ThreatAssessor, TaumodEmptyInsideDmod) {
  const DaidalusConfig c = default_daidalus_config();
  const Alerter& nc = c.alerter("DWC_Non_Coop");
  const auto inside = assess_state(
      c, nc, relative_state(Vec3::Zero(), Vec3::Zero(), Vec3(500, 0, 0), Vec3(-100, 0, 0)), 0);
  EXPECT_FALSE(inside.taumod_s.has_value());
  const auto outside = assess_state(
      c, nc, relative_state(Vec3::Zero(), Vec3::Zero(), Vec3(1000, 0, 0), Vec3(-100, 0, 0)), 0);
  ASSERT_TRUE(outside.taumod_s.has_value());
  EXPECT_NEAR(*outside.taumod_s, (670.56 * 670.56 - 1e6) / -1e5, 1e-9);
}

// Issue 15: the truth still threatens well clear while the corrective detector (DWC_Non_Coop
// level 2: DMOD 2200 ft, ZTHR 450 ft) is violated or predicts a violation within 55 s.
TEST(AlertDropouts, TruthThreatAndCounting) {
  const DaidalusConfig c = default_daidalus_config();
  EXPECT_TRUE(threatens_well_clear(c, head_on(5000)));      // entry in 43 s
  EXPECT_FALSE(threatens_well_clear(c, head_on(7000)));     // 63 s > 55 s
  EXPECT_FALSE(threatens_well_clear(c, head_on(5000, 800)));  // misses by 800 m
  EXPECT_TRUE(threatens_well_clear(c, head_on(500)));       // inside
  AlertDropoutCounter n;
  n.update(0, true);   // no alert yet: not a drop-out (a late alert, counted elsewhere)
  n.update(2, true);
  n.update(0, true);   // dropped while threatened: 1
  n.update(3, true);
  n.update(0, false);  // dropped once clear: fine
  n.update(0, true);
  EXPECT_EQ(n.count(), 1);
}

TEST(ThreatAssessor, BadInput) {
  ThreatAssessor a(default_daidalus_config());
  EXPECT_THROW(a.assess(0.0, 1, head_on(5000), "NoSuchAlerter"), AlertingConfigError);
  EXPECT_THROW(a.assess(NAN, 1, head_on(5000)), std::invalid_argument);
  RelativeState r = head_on(5000);
  r.velocity_ned_mps.x() = INFINITY;
  EXPECT_THROW(a.assess(0.0, 1, r), std::invalid_argument);
}
