// EO acquisition (docs/fusion.md "EO acquisition", thesis 6.2): a track without EO lock fuses
// an EO answer only when the next answer corroborates it, so a single false fix inside a wide
// radar-only gate cannot collapse the angular covariance onto a false feature.
#include "dsaa/tracking/metrics.hpp"
#include "dsaa/tracking/tracker.hpp"

#include "sim.hpp"

#include <dsaa/core/units.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace dsaa::tracking;
using namespace dsaa::tracking::test;
using dsaa::core::deg_to_rad;
using dsaa::core::rad_to_deg;

namespace {
constexpr double kSr = 20, kSa = 0.0297;  // radar 20 m, 1.7 deg
const double kEoSigma = deg_to_rad(0.1);

TrackerConfig config(bool acquisition) {
  TrackerConfig c;
  c.bias_min_samples = 1000000;
  c.eo_acquisition = acquisition;
  return c;
}

/// A tracker with one firm radar-only track (4 scans of 1.7 deg plots) on an intruder 3 km out.
struct Fixture {
  Encounter enc;
  Tracker tr;
  uint32_t id = 0;
  Fixture(bool acquisition, uint32_t seed) : enc(EncounterSpec{}, seed), tr(config(acquisition)) {
    EXPECT_TRUE(tr.add_nav(enc.nav_sample()));
    for (int s = 0; s < 4; ++s) {
      step(50);
      RadarScanInput scan;
      scan.t_ns = enc.t_ns();
      scan.plots.push_back(enc.radar_plot(kSr, kSa, kSa));
      tr.process_scan(scan);
    }
    EXPECT_EQ(tr.firm_count(), 1u);
    id = track().id;
  }
  void step(int n) {
    for (int k = 0; k < n; ++k) {
      enc.step();
      EXPECT_TRUE(tr.add_nav(enc.nav_sample()));
    }
  }
  TrackReport track() { return tr.report(enc.t_ns()).at(0); }
  EoAnswerInput truth_fix() { return enc.eo_answer(id, kEoSigma); }
  /// A false fix (cloud edge, ground blob) `offset` to the right of the target in azimuth.
  EoAnswerInput false_fix(double offset_rad) {
    EoAnswerInput a = enc.eo_answer(id, kEoSigma);
    a.azimuth_rad += offset_rad;
    return a;
  }
  /// Track azimuth minus the true azimuth [rad].
  double azimuth_error() {
    const TrackReport r = track();
    return r.azimuth_rad - enc.true_rae_brf(enc.nav_attitude()).azimuth_rad;
  }
};

/// An offset 2.2 predicted sigmas off (d2 ~ 4.8 < 9.2: inside the 99 % EO gate), at least 3 deg.
double inside_gate_offset(Fixture& f) {
  const double sigma = f.track().azimuth_sigma_rad;
  return std::max(2.2 * sigma, deg_to_rad(3.0));
}
}  // namespace

TEST(EoAcquisition, SingleFalseFixInsideTheGateIsNotFused) {
  Fixture f(true, 1);
  const TrackReport before = f.track();
  const double offset = inside_gate_offset(f);
  std::printf("radar-only track: azimuth sigma %.2f deg; false fix %.2f deg off\n",
              rad_to_deg(before.azimuth_sigma_rad), rad_to_deg(offset));
  ASSERT_GT(before.azimuth_sigma_rad, deg_to_rad(1.2));  // a wide radar-only gate
  const Status s = f.tr.process_eo(f.false_fix(offset));
  EXPECT_TRUE(s) << s.reason;  // inside the gate: held, not refused
  EXPECT_NE(s.reason.find("held"), std::string::npos) << s.reason;
  EXPECT_EQ(f.tr.counters().eo_outside_gate, 0u);
  EXPECT_EQ(f.tr.counters().eo_fused, 0u);
  const TrackReport after = f.track();
  EXPECT_EQ(after.eo_updates, 0u);
  EXPECT_LT((after.state.x - before.state.x).norm(), 1e-9);
  EXPECT_FALSE(after.eo_locked);
  // No corroborating answer within the window: dropped at the next scan, with a reason.
  f.step(50);
  RadarScanInput scan;
  scan.t_ns = f.enc.t_ns();
  scan.plots.push_back(f.enc.radar_plot(kSr, kSa, kSa));
  f.tr.process_scan(scan);
  EXPECT_EQ(f.tr.counters().eo_uncorroborated, 1u);
  EXPECT_EQ(f.tr.counters().rejected.at("eo_uncorroborated"), 1u);
  EXPECT_EQ(f.tr.counters().eo_fused, 0u);
}

TEST(EoAcquisition, WithoutTheRuleTheFalseFixCollapsesTheCovariance) {
  // The damage the rule prevents (thesis 6.2): fused at once, the fix pulls the track by about
  // the offset and the angular sigma falls from radar level to a fraction of a degree.
  Fixture f(false, 1);
  const double offset = inside_gate_offset(f);
  ASSERT_TRUE(f.tr.process_eo(f.false_fix(offset)));
  const TrackReport r = f.track();
  EXPECT_EQ(r.eo_updates, 1u);
  EXPECT_LT(r.azimuth_sigma_rad, deg_to_rad(0.5));
  EXPECT_GT(std::abs(f.azimuth_error()), 0.6 * offset);
}

TEST(EoAcquisition, TwoConsistentTrueFixesAreFused) {
  Fixture f(true, 2);
  EXPECT_TRUE(f.tr.process_eo(f.truth_fix()));
  EXPECT_EQ(f.tr.counters().eo_held, 1u);
  f.step(10);  // 0.2 s: the next cue
  const Status s = f.tr.process_eo(f.truth_fix());
  EXPECT_TRUE(s) << s.reason;
  EXPECT_EQ(f.tr.counters().eo_corroborated, 1u);
  EXPECT_EQ(f.tr.counters().eo_fused, 2u);
  const TrackReport r = f.track();
  EXPECT_EQ(r.eo_updates, 2u);
  EXPECT_TRUE(r.eo_locked);
  EXPECT_LT(r.azimuth_sigma_rad, deg_to_rad(0.3));
  EXPECT_LT(std::abs(f.azimuth_error()), deg_to_rad(0.4));
  // Locked: fused at once from now on, while answers keep coming.
  for (int k = 0; k < 10; ++k) {
    f.step(10);
    EXPECT_TRUE(f.tr.process_eo(f.truth_fix()));
  }
  EXPECT_EQ(f.tr.counters().eo_fused, 12u);
  EXPECT_EQ(f.tr.counters().eo_held, 1u);
}

TEST(EoAcquisition, AlternatingFalseAndTrueFixesDoNotCorruptTheTrack) {
  // A persistent false feature 3+ deg off, answered every other cue (5 Hz), for 4 s. The
  // track is compared with the same run without any EO answer (same truth, same radar noise).
  Fixture none(true, 3);
  std::vector<double> reference;
  for (int k = 0; k < 20; ++k) {
    none.step(10);
    reference.push_back(none.azimuth_error());
  }
  for (bool acquisition : {true, false}) {
    Fixture f(acquisition, 3);
    const double offset = inside_gate_offset(f);
    double worst = 0;
    for (int k = 0; k < 20; ++k) {
      f.step(10);
      f.tr.process_eo(k % 2 == 0 ? f.false_fix(offset) : f.truth_fix());
      worst = std::max(worst, std::abs(f.azimuth_error() - reference[std::size_t(k)]));
    }
    std::printf("acquisition %s: %lu fused, %lu uncorroborated, track moved up to %.2f deg from radar-only "
                "(offset %.2f)\n",
                acquisition ? "on" : "off", (unsigned long)f.tr.counters().eo_fused,
                (unsigned long)f.tr.counters().eo_uncorroborated, rad_to_deg(worst), rad_to_deg(offset));
    if (acquisition) {
      EXPECT_EQ(f.tr.counters().eo_fused, 0u);
      EXPECT_GE(f.tr.counters().eo_uncorroborated, 18u);
      EXPECT_LT(worst, 1e-9);  // untouched: exactly the radar-only track
    } else {
      EXPECT_GT(worst, 0.35 * offset);  // the test can fail: without the rule the track is dragged
    }
  }
}

TEST(EoAcquisition, TrueFixesAfterAFalseOneStillAcquire) {
  // A false fix first, then true answers: the false one is dropped (disagrees), the true ones
  // corroborate each other and lock the track on the target.
  Fixture f(true, 4);
  f.tr.process_eo(f.false_fix(inside_gate_offset(f)));
  for (int k = 0; k < 3; ++k) {
    f.step(10);
    f.tr.process_eo(f.truth_fix());
  }
  EXPECT_EQ(f.tr.counters().eo_uncorroborated, 1u);
  EXPECT_EQ(f.tr.counters().eo_corroborated, 1u);
  EXPECT_EQ(f.tr.counters().eo_fused, 3u);  // the corroborated pair, then one locked
  EXPECT_TRUE(f.track().eo_locked);
  EXPECT_LT(std::abs(f.azimuth_error()), deg_to_rad(0.4));
}

TEST(EoAcquisition, RadarPersistentlyOutsideTheGateDropsTheLock) {
  Fixture f(true, 5);
  f.tr.process_eo(f.truth_fix());
  f.step(10);
  f.tr.process_eo(f.truth_fix());
  ASSERT_TRUE(f.track().eo_locked);
  // EO keeps being fused at 5 Hz; the radar plots now come 12 deg off (outside the gate).
  for (int s = 0; s < 3; ++s) {
    for (int k = 0; k < 5; ++k) {
      f.step(10);
      f.tr.process_eo(f.truth_fix());
    }
    RadarScanInput scan;
    scan.t_ns = f.enc.t_ns();
    RadarPlotInput p = f.enc.radar_plot(kSr, kSa, kSa);
    p.azimuth_rad += deg_to_rad(12);
    scan.plots.push_back(p);
    f.tr.process_scan(scan);
  }
  EXPECT_EQ(f.tr.counters().eo_lock_dropped, 1u);
  f.step(10);
  const Status s = f.tr.process_eo(f.truth_fix());
  EXPECT_FALSE(s);
  EXPECT_NE(s.reason.find("radar"), std::string::npos) << s.reason;
  EXPECT_FALSE(f.tr.report(f.enc.t_ns()).at(0).eo_locked);
}
