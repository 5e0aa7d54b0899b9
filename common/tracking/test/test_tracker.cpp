// Track management: M of N, coasting and deletion, clutter, GNN with crossing intruders,
// EO gating, input validation.
#include "dsaa/tracking/tracker.hpp"

#include "sim.hpp"

#include <dsaa/core/units.hpp>

#include <gtest/gtest.h>

using namespace dsaa::tracking;
using namespace dsaa::tracking::test;
using dsaa::core::deg_to_rad;

namespace {
constexpr double kSr = 20, kSa = 0.0297, kSe = 0.0297;  // radar 20 m, 1.7 deg

/// Steps the encounter and feeds navigation for `steps` grid steps.
void advance(Tracker& tr, Encounter& enc, int steps) {
  for (int k = 0; k < steps; ++k) {
    enc.step();
    ASSERT_TRUE(tr.add_nav(enc.nav_sample()));
  }
}

RadarScanInput scan_at(int64_t t, std::vector<RadarPlotInput> plots = {}) {
  static uint32_t id = 0;
  RadarScanInput s;
  s.scan_id = ++id;
  s.t_ns = t;
  s.plots = std::move(plots);
  return s;
}

/// Runs a hit (true) / miss (false) pattern, one scan per second; returns the statuses seen.
std::vector<std::size_t> run_pattern(Tracker& tr, Encounter& enc, const std::vector<bool>& pattern) {
  std::vector<std::size_t> firm;
  for (bool hit : pattern) {
    advance(tr, enc, 50);
    std::vector<RadarPlotInput> plots;
    if (hit) plots.push_back(enc.radar_plot(kSr, kSa, kSe));
    const ScanResult r = tr.process_scan(scan_at(enc.t_ns(), plots));
    EXPECT_TRUE(r.status.ok) << r.status.reason;
    firm.push_back(tr.firm_count());
  }
  return firm;
}

TrackerConfig quiet_config() {
  TrackerConfig c;
  c.bias_min_samples = 1000000;
  return c;
}
}  // namespace

TEST(Tracker, FirmAfterThreeHitsInARow) {
  Tracker tr(quiet_config());
  Encounter enc(EncounterSpec{}, 1);
  ASSERT_TRUE(tr.add_nav(enc.nav_sample()));
  EXPECT_EQ(run_pattern(tr, enc, {true, true, true}), (std::vector<std::size_t>{0, 0, 1}));
  EXPECT_EQ(tr.track_count(), 1u);
  EXPECT_EQ(tr.counters().tracks_confirmed, 1u);
}

TEST(Tracker, FirmAfterThreeOfFiveWithGaps) {
  Tracker tr(quiet_config());
  Encounter enc(EncounterSpec{}, 2);
  ASSERT_TRUE(tr.add_nav(enc.nav_sample()));
  EXPECT_EQ(run_pattern(tr, enc, {true, false, true, false, true}), (std::vector<std::size_t>{0, 0, 0, 0, 1}));
}

TEST(Tracker, TwoOfFiveIsDeletedNeverFirm) {
  Tracker tr(quiet_config());
  Encounter enc(EncounterSpec{}, 3);
  ASSERT_TRUE(tr.add_nav(enc.nav_sample()));
  EXPECT_EQ(run_pattern(tr, enc, {true, false, false, false, true}), (std::vector<std::size_t>{0, 0, 0, 0, 0}));
  EXPECT_EQ(tr.track_count(), 0u);
  EXPECT_EQ(tr.counters().tracks_deleted, 1u);
  const auto reports = tr.report(enc.t_ns());
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_EQ(reports[0].status, TrackStatus::Deleted);
  EXPECT_TRUE(tr.report(enc.t_ns()).empty());  // reported once
}

TEST(Tracker, FirmTrackCoastsThenIsDeletedAfterMaxMisses) {
  TrackerConfig c = quiet_config();
  c.max_misses_firm = 3;
  Tracker tr(c);
  Encounter enc(EncounterSpec{}, 4);
  ASSERT_TRUE(tr.add_nav(enc.nav_sample()));
  run_pattern(tr, enc, {true, true, true, true});
  ASSERT_EQ(tr.firm_count(), 1u);
  run_pattern(tr, enc, {false});
  auto r = tr.report(enc.t_ns());
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].status, TrackStatus::Coasting);
  EXPECT_EQ(r[0].consecutive_misses, 1u);
  run_pattern(tr, enc, {false});
  EXPECT_EQ(tr.track_count(), 1u);
  run_pattern(tr, enc, {false});
  EXPECT_EQ(tr.track_count(), 0u);
}

TEST(Tracker, CovarianceGrowthDeletes) {
  TrackerConfig c = quiet_config();
  c.max_misses_firm = 50;
  c.max_position_sigma_m = 200;
  Tracker tr(c);
  Encounter enc(EncounterSpec{}, 5);
  ASSERT_TRUE(tr.add_nav(enc.nav_sample()));
  run_pattern(tr, enc, {true, true, true, true, true});
  ASSERT_EQ(tr.firm_count(), 1u);
  int scans = 0;
  while (tr.track_count() > 0 && scans < 40) {
    run_pattern(tr, enc, {false});
    ++scans;
  }
  EXPECT_EQ(tr.track_count(), 0u);
  EXPECT_LT(scans, 40);
  EXPECT_GT(scans, 1);  // not on the first miss: the covariance had to grow
}

TEST(Tracker, ClutterDoesNotMakeFirmTracks) {
  Tracker tr(quiet_config());
  Encounter enc(EncounterSpec{}, 6);
  ASSERT_TRUE(tr.add_nav(enc.nav_sample()));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> range(500, 10000), az(-deg_to_rad(60), deg_to_rad(60)),
      el(-deg_to_rad(15), deg_to_rad(15));
  auto clutter = [&](int n) {
    std::vector<RadarPlotInput> v;
    for (int i = 0; i < n; ++i) {
      RadarPlotInput p;
      p.plot_id = uint64_t(1000 + i);
      p.t_ns = enc.t_ns();
      p.range_m = range(rng);
      p.azimuth_rad = az(rng);
      p.elevation_rad = el(rng);
      p.range_sigma_m = kSr;
      p.azimuth_sigma_rad = kSa;
      p.elevation_sigma_rad = kSe;
      v.push_back(p);
    }
    return v;
  };
  // A burst of 300 false plots in one scan (300 tentative tracks), then 10 scans with a
  // background of 3 false plots each. (Two consecutive bursts of 300 can confirm a few false
  // tracks: 1.7 deg plots give two-plot velocities too poor to keep the gates small; see
  // docs/fusion.md.)
  advance(tr, enc, 50);
  tr.process_scan(scan_at(enc.t_ns(), clutter(300)));
  EXPECT_EQ(tr.track_count(), 300u);
  for (int s = 0; s < 10; ++s) {
    advance(tr, enc, 50);
    tr.process_scan(scan_at(enc.t_ns(), clutter(3)));
    EXPECT_EQ(tr.firm_count(), 0u) << "scan " << s;
  }
  // Five empty scans clear every tentative track.
  for (int s = 0; s < 5; ++s) {
    advance(tr, enc, 50);
    tr.process_scan(scan_at(enc.t_ns()));
  }
  EXPECT_EQ(tr.track_count(), 0u);
  EXPECT_EQ(tr.counters().tracks_confirmed, 0u);
}

TEST(Tracker, RealIntruderConfirmedInsideClutter) {
  Tracker tr(quiet_config());
  Encounter enc(EncounterSpec{}, 8);
  ASSERT_TRUE(tr.add_nav(enc.nav_sample()));
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> range(500, 10000), az(-1, 1), el(-0.25, 0.25);
  for (int s = 0; s < 6; ++s) {
    advance(tr, enc, 50);
    std::vector<RadarPlotInput> plots{enc.radar_plot(kSr, kSa, kSe)};
    for (int i = 0; i < 3; ++i) {
      RadarPlotInput p = plots[0];
      p.range_m = range(rng);
      p.azimuth_rad = az(rng);
      p.elevation_rad = el(rng);
      plots.push_back(p);
    }
    tr.process_scan(scan_at(enc.t_ns(), plots));
  }
  ASSERT_EQ(tr.firm_count(), 1u);
  for (const auto& r : tr.report(enc.t_ns()))
    if (r.status == TrackStatus::Firm) {
      EXPECT_LT((r.state.position() - enc.relative().head<3>()).norm(), 150.0);
    }
}

TEST(Tracker, GnnKeepsTwoCrossingIntrudersApart) {
  // Own-ship north at 30 m/s; intruder A 3000 m ahead moving east, B 3100 m ahead moving west:
  // their azimuths cross after 20 s, 100 m apart in range (5 radar sigmas).
  EncounterSpec sa, sb;
  sa.own_v0 = sb.own_v0 = Vec3(30, 0, 0);
  sa.intruder_p0 = Vec3(3000, -600, -100);
  sa.intruder_v0 = Vec3(30, 30, 0);
  sb.intruder_p0 = Vec3(3100, 600, -100);
  sb.intruder_v0 = Vec3(30, -30, 0);
  Encounter a(sa, 21), b(sb, 22);
  Tracker tr(quiet_config());
  ASSERT_TRUE(tr.add_nav(a.nav_sample()));
  uint32_t id_a = 0, id_b = 0;
  for (int s = 0; s < 40; ++s) {
    for (int k = 0; k < 50; ++k) {
      a.step();
      b.step();
      ASSERT_TRUE(tr.add_nav(a.nav_sample()));
    }
    tr.process_scan(scan_at(a.t_ns(), {b.radar_plot(kSr, kSa, kSe), a.radar_plot(kSr, kSa, kSe)}));
    const auto reports = tr.report(a.t_ns());
    if (s < 5) continue;
    ASSERT_EQ(tr.firm_count(), 2u) << "scan " << s;
    for (const auto& r : reports) {
      const double da = (r.state.position() - a.relative().head<3>()).norm();
      const double db = (r.state.position() - b.relative().head<3>()).norm();
      if (s == 5) (da < db ? id_a : id_b) = r.id;
      if (r.id == id_a) {
        EXPECT_LT(da, db) << "swap at scan " << s;
      }
      if (r.id == id_b) {
        EXPECT_LT(db, da) << "swap at scan " << s;
      }
    }
  }
  EXPECT_NE(id_a, 0u);
  EXPECT_NE(id_b, 0u);
  EXPECT_EQ(tr.counters().tracks_initiated, 2u);
}

TEST(Tracker, EoOutsideTheGateIsRejectedInsideIsFused) {
  Tracker tr(quiet_config());
  Encounter enc(EncounterSpec{}, 9);
  ASSERT_TRUE(tr.add_nav(enc.nav_sample()));
  run_pattern(tr, enc, {true, true, true, true, true, true});
  ASSERT_EQ(tr.firm_count(), 1u);
  advance(tr, enc, 10);
  const uint32_t id = tr.report(enc.t_ns())[0].id;
  const TrackReport before = tr.report(enc.t_ns())[0];
  EoAnswerInput far = enc.eo_answer(id, deg_to_rad(0.1));
  far.azimuth_rad += deg_to_rad(8);  // a false alarm well off the track
  const Status s = tr.process_eo(far);
  EXPECT_FALSE(s);
  EXPECT_NE(s.reason.find("outside the gate"), std::string::npos) << s.reason;
  EXPECT_EQ(tr.counters().eo_outside_gate, 1u);
  const TrackReport after = tr.report(enc.t_ns())[0];
  EXPECT_EQ(after.eo_updates, 0u);
  EXPECT_LT((after.state.x - before.state.x).norm(), 1e-9);
  const Status ok = tr.process_eo(enc.eo_answer(id, deg_to_rad(0.1)));
  EXPECT_TRUE(ok) << ok.reason;
  EXPECT_EQ(tr.report(enc.t_ns())[0].eo_updates, 1u);
  EXPECT_EQ(tr.counters().eo_fused, 1u);
}

TEST(Tracker, InvalidInputsAreRejectedWithReasons) {
  Tracker tr(quiet_config());
  Encounter enc(EncounterSpec{}, 10);
  ASSERT_TRUE(tr.add_nav(enc.nav_sample()));
  advance(tr, enc, 50);
  RadarPlotInput good = enc.radar_plot(kSr, kSa, kSe);
  RadarPlotInput nan_range = good, bad_az = good, bad_sigma = good;
  nan_range.range_m = std::nan("");
  bad_az.azimuth_rad = 4.0;
  bad_sigma.azimuth_sigma_rad = -1;
  const ScanResult r = tr.process_scan(scan_at(enc.t_ns(), {nan_range, bad_az, bad_sigma, good}));
  EXPECT_EQ(r.plots_rejected, 3u);
  EXPECT_EQ(r.plots_valid, 1u);
  EXPECT_EQ(tr.counters().rejected.at("plot_range"), 1u);
  EXPECT_EQ(tr.counters().rejected.at("plot_azimuth"), 1u);
  EXPECT_EQ(tr.counters().rejected.at("plot_sigma"), 1u);
  std::string cls;
  const Status v = validate_plot(nan_range, 1, 20000, &cls);
  EXPECT_NE(v.reason.find("range"), std::string::npos);
  // A scan older than the previous one.
  EXPECT_FALSE(tr.process_scan(scan_at(enc.t_ns() - 1)).status);
  // EO: NaN angle, unknown track, bad covariance.
  EoAnswerInput e = enc.eo_answer(1, 0.002);
  e.elevation_rad = std::nan("");
  EXPECT_FALSE(tr.process_eo(e));
  EXPECT_EQ(tr.counters().rejected.at("eo_elevation"), 1u);
  EoAnswerInput u = enc.eo_answer(99, 0.002);
  const Status su = tr.process_eo(u);
  EXPECT_FALSE(su);
  EXPECT_NE(su.reason.find("does not exist"), std::string::npos);
  EoAnswerInput c = enc.eo_answer(1, 0.002);
  c.covariance_rad2(0, 0) = -1;
  EXPECT_FALSE(tr.process_eo(c));
  EXPECT_EQ(tr.counters().rejected.at("eo_covariance"), 1u);
  // Navigation.
  NavSample n = enc.nav_sample();
  n.t_ns += 1;
  n.attitude.roll_rad = std::nan("");
  EXPECT_FALSE(tr.add_nav(n));
  // A plot with no navigation at its time.
  RadarPlotInput old = good;
  old.t_ns = good.t_ns + 10'000'000'000LL;
  const ScanResult r2 = tr.process_scan(scan_at(old.t_ns, {old}));
  EXPECT_EQ(r2.plots_rejected, 1u);
  EXPECT_EQ(tr.counters().rejected.at("plot_no_nav"), 1u);
}

TEST(Tracker, EoCuesForFirmTracksAtTheConfiguredRate) {
  TrackerConfig c = quiet_config();
  c.eo_request_rate_hz = 5;
  Tracker tr(c);
  Encounter enc(EncounterSpec{}, 13);
  ASSERT_TRUE(tr.add_nav(enc.nav_sample()));
  run_pattern(tr, enc, {true, true});
  EXPECT_TRUE(tr.eo_cues(enc.t_ns()).empty());  // tentative: no cue
  run_pattern(tr, enc, {true});
  ASSERT_EQ(tr.firm_count(), 1u);
  // Ask every 20 ms for 2 s: 10 cues.
  int cues = 0;
  for (int k = 0; k < 100; ++k) {
    advance(tr, enc, 1);
    for (const EoCue& q : tr.eo_cues(enc.t_ns())) {
      ++cues;
      const dsaa::core::Rae truth = enc.true_rae_brf(enc.nav_attitude());
      EXPECT_NEAR(q.range_m, truth.range_m, 4 * q.range_sigma_m + 1);
      EXPECT_NEAR(q.azimuth_rad, truth.azimuth_rad, 4 * q.azimuth_sigma_rad);
      EXPECT_NEAR(q.elevation_rad, truth.elevation_rad, 4 * q.elevation_sigma_rad);
      EXPECT_GT(q.azimuth_sigma_rad, 0);
    }
  }
  EXPECT_EQ(cues, 10);
}
