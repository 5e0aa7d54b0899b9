// Track management: M of N, coasting and deletion, clutter, GNN with crossing intruders,
// EO gating, input validation.
#include "dsaa/tracking/tracker.hpp"

#include "sim.hpp"

#include <dsaa/core/units.hpp>

#include <gtest/gtest.h>

#include <set>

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

/// n false plots at t, uniform over range [500, 10000] m, azimuth +-60 deg, elevation +-15 deg.
std::vector<RadarPlotInput> false_plots(std::mt19937& rng, int64_t t, int n) {
  std::uniform_real_distribution<double> range(500, 10000), az(-deg_to_rad(60), deg_to_rad(60)),
      el(-deg_to_rad(15), deg_to_rad(15));
  std::vector<RadarPlotInput> v;
  for (int i = 0; i < n; ++i) {
    RadarPlotInput p;
    p.plot_id = uint64_t(1000 + i);
    p.t_ns = t;
    p.range_m = range(rng);
    p.azimuth_rad = az(rng);
    p.elevation_rad = el(rng);
    p.range_sigma_m = kSr;
    p.azimuth_sigma_rad = kSa;
    p.elevation_sigma_rad = kSe;
    v.push_back(p);
  }
  return v;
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
  EXPECT_EQ(tr.counters().tracks_deleted, 1u);
  // The fifth plot, taken by the track as its window failed, starts a new tentative track.
  EXPECT_EQ(tr.track_count(), 1u);
  const auto reports = tr.report(enc.t_ns());
  ASSERT_EQ(reports.size(), 2u);
  EXPECT_EQ(reports[0].status, TrackStatus::Tentative);
  EXPECT_EQ(reports[0].radar_updates, 1u);
  EXPECT_EQ(reports[1].status, TrackStatus::Deleted);
  EXPECT_EQ(tr.report(enc.t_ns()).size(), 1u);  // the deleted one is reported once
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
  auto clutter = [&](int n) { return false_plots(rng, enc.t_ns(), n); };
  // Two consecutive bursts of 300 false plots (300 tentative tracks, each with a second plot
  // nearby), then 10 scans with a background of 30 false plots each: nothing confirms (with
  // M of N alone the second burst confirms several; the track score refuses them).
  advance(tr, enc, 50);
  tr.process_scan(scan_at(enc.t_ns(), clutter(300)));
  EXPECT_EQ(tr.track_count(), 300u);
  advance(tr, enc, 50);
  tr.process_scan(scan_at(enc.t_ns(), clutter(300)));
  for (int s = 0; s < 10; ++s) {
    advance(tr, enc, 50);
    tr.process_scan(scan_at(enc.t_ns(), clutter(30)));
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

namespace {
struct ClutterRun {
  uint64_t confirmed = 0;   // tracks ever confirmed
  std::size_t max_firm = 0; // most firm tracks at once
  int intruder_firm_scan = -1;   // scan index at which the intruder's track became firm
  uint64_t scans = 0;
};

/// `scans` radar scans with `per_scan` false plots uniform over range [500, 10000] m, azimuth
/// +-60 deg, elevation +-15 deg (the surveillance volume `dense_config` declares), optionally
/// with one real intruder; counts the confirmations that are not the intruder.
ClutterRun run_dense_clutter(const TrackerConfig& cfg, int scans, int per_scan, uint32_t seed, bool intruder) {
  Tracker tr(cfg);
  Encounter enc(EncounterSpec{}, seed);
  EXPECT_TRUE(tr.add_nav(enc.nav_sample()));
  std::mt19937 rng(seed * 31u + 7u);
  ClutterRun out;
  uint32_t intruder_id = 0;
  for (int s = 0; s < scans; ++s) {
    for (int k = 0; k < 50; ++k) {
      enc.step();
      EXPECT_TRUE(tr.add_nav(enc.nav_sample()));
    }
    std::vector<RadarPlotInput> plots;
    if (intruder) plots.push_back(enc.radar_plot(kSr, kSa, kSe));
    for (const RadarPlotInput& p : false_plots(rng, enc.t_ns(), per_scan)) plots.push_back(p);
    tr.process_scan(scan_at(enc.t_ns(), plots));
    std::size_t firm = 0;
    for (const auto& r : tr.report(enc.t_ns())) {
      if (r.status != TrackStatus::Firm && r.status != TrackStatus::Coasting) continue;
      const bool on_intruder = intruder && (r.state.position() - enc.relative().head<3>()).norm() < 500;
      if (on_intruder && intruder_id == 0) {
        intruder_id = r.id;
        out.intruder_firm_scan = s;
      }
      if (r.id != intruder_id) ++firm;
    }
    out.max_firm = std::max(out.max_firm, firm);
  }
  out.confirmed = tr.counters().tracks_confirmed - (intruder_id != 0 ? 1 : 0);
  out.scans = uint64_t(scans);
  return out;
}

TrackerConfig dense_config() {
  TrackerConfig c = quiet_config();
  c.min_range_m = 500;
  c.max_range_m = 10000;
  c.surveillance_azimuth_deg = 60;
  c.surveillance_elevation_deg = 15;
  return c;
}
}  // namespace

TEST(Tracker, DenseClutterConfirmsNoFalseTrack) {
  // 30 false plots per scan, uniform over the surveillance volume, 3 x 200 scans: with the
  // track score not one false track is confirmed; M of N alone confirms about one per scan.
  uint64_t with_score = 0, without = 0;
  std::size_t max_firm = 0;
  for (uint32_t seed = 1; seed <= 3; ++seed) {
    const ClutterRun r = run_dense_clutter(dense_config(), 200, 30, seed, false);
    with_score += r.confirmed;
    max_firm = std::max(max_firm, r.max_firm);
    TrackerConfig m_of_n = dense_config();
    m_of_n.use_track_score = false;
    without += run_dense_clutter(m_of_n, 200, 30, seed, false).confirmed;
  }
  std::printf("dense clutter, 600 scans x 30 plots: %lu false tracks confirmed with the score, %lu with M of N only\n",
              (unsigned long)with_score, (unsigned long)without);
  EXPECT_EQ(with_score, 0u);
  EXPECT_EQ(max_firm, 0u);
  EXPECT_GT(without, 100u);  // the test can fail: the clutter is dense enough to fool 3 of 5
}

TEST(Tracker, RealIntruderConfirmedInsideDenseClutter) {
  // The same clutter plus one intruder (3 km): confirmed within its first 5 scans (3 of 5),
  // and no other track confirmed. (A run where a clutter plot takes the tentative track's
  // third plot confirms later, on a new track: allowed for 1 seed in 10.)
  int in_time = 0;
  uint64_t others = 0;
  for (uint32_t seed = 1; seed <= 10; ++seed) {
    const ClutterRun r = run_dense_clutter(dense_config(), 20, 30, seed, true);
    EXPECT_GE(r.intruder_firm_scan, 0) << "seed " << seed;
    in_time += r.intruder_firm_scan >= 0 && r.intruder_firm_scan <= 4 ? 1 : 0;
    others += r.confirmed;
  }
  EXPECT_GE(in_time, 9);
  EXPECT_EQ(others, 0u);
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
  // Inside the gate: the track has no EO lock yet, so the first answer is held and the next
  // consistent one (0.2 s later) corroborates it: both are fused.
  const Status held = tr.process_eo(enc.eo_answer(id, deg_to_rad(0.1)));
  EXPECT_TRUE(held);  // not refused, but not fused yet
  EXPECT_NE(held.reason.find("held for corroboration"), std::string::npos) << held.reason;
  EXPECT_EQ(tr.counters().eo_held, 1u);
  EXPECT_EQ(tr.report(enc.t_ns())[0].eo_updates, 0u);
  advance(tr, enc, 10);
  const Status ok = tr.process_eo(enc.eo_answer(id, deg_to_rad(0.1)));
  EXPECT_TRUE(ok) << ok.reason;
  EXPECT_EQ(tr.report(enc.t_ns())[0].eo_updates, 2u);
  EXPECT_EQ(tr.counters().eo_fused, 2u);
  EXPECT_EQ(tr.counters().eo_corroborated, 1u);
  EXPECT_TRUE(tr.report(enc.t_ns())[0].eo_locked);
  // Locked: the next answer is fused at once.
  advance(tr, enc, 10);
  EXPECT_TRUE(tr.process_eo(enc.eo_answer(id, deg_to_rad(0.1))));
  EXPECT_EQ(tr.counters().eo_fused, 3u);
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

namespace {
/// A noise-free plot of the encounter's intruder, elevation offset by `el_offset_rad`.
RadarPlotInput exact_plot(const Encounter& enc, double el_offset_rad = 0) {
  const dsaa::core::Rae r = enc.true_rae_brf(enc.nav_attitude());
  static uint64_t id = 5000;
  return {++id, enc.t_ns(), r.range_m, r.azimuth_rad, r.elevation_rad + el_offset_rad, kSr, kSa, kSe};
}
}  // namespace

// Issue 13 defect (NRC_Intercept16, 95.3 s): a tentative track with one hit in four scans took
// the intruder's plot in the scan its 3-of-5 window failed, died, and the plot started
// nothing, so the intruder was confirmed two scans later than it could be. Now the plot is
// released and starts a new track, firm on the third plot in a row.
TEST(Tracker, PlotOfATentativeTrackFailingItsWindowStartsANewTrack) {
  Tracker tr(quiet_config());
  Encounter enc(EncounterSpec{}, 14);
  ASSERT_TRUE(tr.add_nav(enc.nav_sample()));
  // Hit, three misses, then three hits: the fifth scan's plot is taken by the dying track.
  const std::vector<std::size_t> firm = run_pattern(tr, enc, {true, false, false, false, true, true, true});
  EXPECT_EQ(firm, (std::vector<std::size_t>{0, 0, 0, 0, 0, 0, 1}));  // was firm one scan later
  EXPECT_EQ(tr.counters().plots_released, 1u);
  EXPECT_EQ(tr.counters().tracks_initiated, 2u);
  EXPECT_EQ(tr.counters().tracks_deleted, 1u);
}

// Issue 13 defect (NRC_Intercept4): a track confirmed on three plots, the third 2.9 sigma off
// in elevation at 5 km, took a 50 m/s vertical velocity from it (the relative-velocity prior of
// 80 m/s on every axis lets one plot set the climb rate), lost the next plots and coasted out.
// The velocity gate at confirmation defers it; the intruder-velocity prior (quiet vertically)
// keeps the climb rate small from the start.
TEST(Tracker, ConfirmationRefusesAnImplausibleClimbRate) {
  EncounterSpec spec;
  spec.intruder_p0 = Vec3(5000, 300, -100);
  spec.intruder_v0 = Vec3(-40, 0, 0);
  spec.intruder_jerk_psd = 1e-8;  // a straight, level intruder
  auto fly = [&](const TrackerConfig& cfg, std::vector<double>* vz_at_confirm) {
    Tracker tr(cfg);
    Encounter enc(spec, 15);
    EXPECT_TRUE(tr.add_nav(enc.nav_sample()));
    std::vector<std::size_t> firm;
    for (int s = 0; s < 8; ++s) {
      advance(tr, enc, 50);
      // The third plot 2.9 sigma low in elevation, the others exact.
      tr.process_scan(scan_at(enc.t_ns(), {exact_plot(enc, s == 2 ? -2.9 * kSe : 0.0)}));
      for (const auto& r : tr.report(enc.t_ns()))
        if (r.status == TrackStatus::Firm && vz_at_confirm->empty())
          vz_at_confirm->push_back(r.state.velocity().z() + enc.own().v.z());
      firm.push_back(tr.firm_count());
    }
    return std::make_pair(firm, tr.counters());
  };
  TrackerConfig old_cfg = quiet_config();  // relative-velocity prior, no gate
  std::vector<double> vz_old;
  const auto [firm_old, c_old] = fly(old_cfg, &vz_old);
  ASSERT_FALSE(vz_old.empty());
  EXPECT_GT(std::abs(vz_old.front()), 30.0) << "the defect: a climb rate made of one plot";
  EXPECT_EQ(firm_old[2], 1u);

  TrackerConfig gated = old_cfg;
  gated.confirm_max_vertical_speed_mps = 15;
  std::vector<double> vz_gated;
  const auto [firm_gated, c_gated] = fly(gated, &vz_gated);
  EXPECT_EQ(firm_gated[2], 0u);  // deferred on the third plot
  EXPECT_GE(c_gated.confirm_implausible, 1u);
  ASSERT_FALSE(vz_gated.empty());
  EXPECT_LE(std::abs(vz_gated.front()), 15.0);

  TrackerConfig prior = gated;  // the intruder's own velocity as prior, 5 m/s vertically
  prior.init_velocity_prior = "intruder";
  prior.init_velocity_sigma_mps = 50;
  prior.init_vertical_velocity_sigma_mps = 5;
  std::vector<double> vz_prior;
  const auto [firm_prior, c_prior] = fly(prior, &vz_prior);
  EXPECT_EQ(firm_prior[2], 1u);  // confirmed on the third plot, as 3 of 5 allows
  ASSERT_FALSE(vz_prior.empty());
  EXPECT_LT(std::abs(vz_prior.front()), 5.0);
  EXPECT_EQ(c_prior.confirm_implausible, 0u);
  EXPECT_EQ(c_prior.tracks_initiated, 1u);  // and it keeps the later plots: no second track
  EXPECT_EQ(firm_prior.back(), 1u);
}

TEST(Tracker, TrackIdsStartAtTheConfiguredFirstIdAndNeverUseZero) {
  // The fusion service starts its ids at the wall clock in ms so that a restarted fusion never
  // reuses its predecessor's ids; the counter wraps past 2^32 - 1 to 1, never to 0.
  TrackerConfig c = quiet_config();
  c.first_track_id = UINT32_MAX;
  Tracker tr(c);
  EncounterSpec spec;
  Encounter a(spec, 3);
  spec.intruder_p0 = Vec3(2000, -1500, -100);
  Encounter b(spec, 4);
  tr.add_nav(a.nav_sample());
  for (int i = 0; i < 50; ++i) {
    a.step();
    b.step();
    tr.add_nav(a.nav_sample());
  }
  // Two intruders far apart: two tracks in one scan.
  tr.process_scan(scan_at(a.t_ns(), {a.radar_plot(kSr, kSa, kSe), b.radar_plot(kSr, kSa, kSe)}));
  const auto reports = tr.report(a.t_ns());
  ASSERT_EQ(reports.size(), 2u);
  std::set<uint32_t> ids;
  for (const auto& r : reports) ids.insert(r.id);
  EXPECT_EQ(ids, (std::set<uint32_t>{UINT32_MAX, 1u}));
  TrackerConfig d = quiet_config();
  d.first_track_id = 1734567890u;
  Tracker tr2(d);
  Encounter e(EncounterSpec{}, 5);
  tr2.add_nav(e.nav_sample());
  for (int i = 0; i < 50; ++i) {
    e.step();
    tr2.add_nav(e.nav_sample());
  }
  tr2.process_scan(scan_at(e.t_ns(), {e.radar_plot(kSr, kSa, kSe)}));
  ASSERT_EQ(tr2.report(e.t_ns()).size(), 1u);
  EXPECT_EQ(tr2.report(e.t_ns()).front().id, 1734567890u);
}

// A time base that steps (the time source restarted, a GPS time step): without the rule every
// later sample was refused as "not newer" and tracking stopped for good.
TEST(Tracker, ATimeBaseSteppedBackDropsTracksAndTrackingStartsAgain) {
  Tracker tr(quiet_config());
  Encounter enc(EncounterSpec{}, 1);
  ASSERT_TRUE(tr.add_nav(enc.nav_sample()));
  run_pattern(tr, enc, {true, true, true});
  ASSERT_EQ(tr.firm_count(), 1u);
  const uint32_t old_id = tr.report(enc.t_ns()).at(0).id;
  // 60 s back: ok, with the reason; the track leaves as deleted, once.
  NavSample back = enc.nav_sample();
  back.t_ns -= 60'000'000'000LL;
  const Status st = tr.add_nav(back);
  EXPECT_TRUE(st.ok) << st.reason;
  EXPECT_EQ(st.reason.rfind("time base jumped -60.000 s", 0), 0u) << st.reason;
  EXPECT_EQ(tr.counters().time_jumps, 1u);
  EXPECT_DOUBLE_EQ(tr.counters().last_time_jump_s, -60.0);
  EXPECT_EQ(tr.track_count(), 0u);
  const auto gone = tr.report(back.t_ns);
  ASSERT_EQ(gone.size(), 1u);
  EXPECT_EQ(gone[0].id, old_id);
  EXPECT_EQ(gone[0].status, TrackStatus::Deleted);
  EXPECT_TRUE(tr.report(back.t_ns).empty());
  // The new time base is used from here on: later samples are accepted, a new track is firm
  // with a new id.
  for (int k = 1; k <= 3 * 50; ++k) {
    NavSample n = back;
    n.t_ns += int64_t(k) * 20'000'000;
    ASSERT_TRUE(tr.add_nav(n));
    if (k % 50 == 0) {
      RadarPlotInput p = enc.radar_plot(kSr, kSa, kSe);
      p.t_ns = n.t_ns;
      EXPECT_TRUE(tr.process_scan(scan_at(n.t_ns, {p})).status.ok);
    }
  }
  EXPECT_EQ(tr.firm_count(), 1u);
  EXPECT_GT(tr.report(back.t_ns + 3'000'000'000LL).at(0).id, old_id);
}

TEST(Tracker, SmallBackStepsAreRefusedAndLongGapsOrForwardStepsWithinTheLimitKeepTracks) {
  TrackerConfig c = quiet_config();
  c.time_jump_back_s = 1.0;
  c.time_jump_forward_s = 30.0;
  Tracker tr(c);
  Encounter enc(EncounterSpec{}, 1);
  ASSERT_TRUE(tr.add_nav(enc.nav_sample()));
  run_pattern(tr, enc, {true, true, true});
  ASSERT_EQ(tr.firm_count(), 1u);
  NavSample n = enc.nav_sample();
  n.t_ns -= 500'000'000;  // 0.5 s back: an old sample, refused, tracks kept
  EXPECT_FALSE(tr.add_nav(n));
  EXPECT_EQ(tr.track_count(), 1u);
  n = enc.nav_sample();
  n.t_ns += 10'000'000'000LL;  // a 10 s gap (navigation restarted): not a step
  const Status st = tr.add_nav(n);
  EXPECT_TRUE(st.ok);
  EXPECT_TRUE(st.reason.empty()) << st.reason;
  EXPECT_EQ(tr.track_count(), 1u);
  n.t_ns += 31'000'000'000LL;  // 31 s ahead: a step
  EXPECT_EQ(tr.add_nav(n).reason.rfind("time base jumped +31.000 s", 0), 0u);
  EXPECT_EQ(tr.track_count(), 0u);
  EXPECT_EQ(tr.counters().time_jumps, 1u);
}

TEST(Tracker, HeadingSplitKeepsTheCorrelatedHeadingErrorInTheReportedCovariance) {
  // One plot 2000 m north, navigation heading sigma 0.2 deg. Without the split the whole 0.2
  // deg is in the plot's R; with it only 0.02 deg, and the rest (0.2^2 - 0.02^2) is added to the
  // report: the reported position covariance is the same, the filter's own is smaller.
  auto run = [](double white_deg, Mat3& reported, double& az_sigma) {
    TrackerConfig c = quiet_config();
    c.heading_white_sigma_deg = white_deg;
    Tracker tr(c);
    constexpr int64_t t0 = 1'000'000'000'000LL;
    for (int k = 0; k <= 10; ++k) {
      NavSample s;
      s.t_ns = t0 + k * 20'000'000LL;
      s.attitude.sigma_rad = Vec3(deg_to_rad(0.2), deg_to_rad(0.1), deg_to_rad(0.1));
      ASSERT_TRUE(tr.add_nav(s));
    }
    RadarPlotInput p;
    p.plot_id = 1;
    p.t_ns = t0 + 200'000'000LL;
    p.range_m = 2000;
    p.range_sigma_m = kSr;
    p.azimuth_sigma_rad = kSa;
    p.elevation_sigma_rad = kSe;
    ASSERT_TRUE(tr.process_scan(scan_at(p.t_ns, {p})).status.ok);
    const auto reps = tr.report(p.t_ns);
    ASSERT_EQ(reps.size(), 1u);
    reported = reps[0].state.P.topLeftCorner<3, 3>();
    az_sigma = reps[0].azimuth_sigma_rad;  // the sensors' view: the filter's P, the white heading
  };
  Mat3 whole, split;
  double whole_az = 0, split_az = 0;
  run(-1, whole, whole_az);
  run(0.02, split, split_az);
  EXPECT_LT((split - whole).norm(), 1e-6 * whole.norm());
  // The cue / report angle sigma of the split leaves the correlated heading error out:
  // sqrt(kSa^2 + 0.02^2) twice (plot, white heading) against the whole track's.
  const double w = deg_to_rad(0.02), h = deg_to_rad(0.2);
  EXPECT_NEAR(split_az, std::sqrt(kSa * kSa + 2 * w * w), 1e-6);
  EXPECT_NEAR(whole_az, std::sqrt(kSa * kSa + 2 * h * h), 1e-6);
}
