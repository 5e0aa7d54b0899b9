// Metric functions on hand-made inputs with hand-computed answers.
#include <gtest/gtest.h>

#include <cmath>

#include "dsaa/core/units.hpp"
#include "dsaa/evaluation/metrics.hpp"

using namespace dsaa;
using namespace dsaa::evaluation;

namespace {
constexpr double kDeg = M_PI / 180.0;
Kinematics at(double n, double e, double d, double vn = 0, double ve = 0, double vd = 0, double heading = 0) {
  Kinematics k;
  k.position_ned_m = {n, e, d};
  k.velocity_ned_mps = {vn, ve, vd};
  k.heading_rad = heading;
  return k;
}
/// Own-ship at the origin heading north; intruder 1 at (1000, 0, 0) still.
TruthTrack head_on(double t0 = 0, double t1 = 10) {
  std::vector<TruthFrame> f;
  for (int i = 0; i <= 10; ++i) {
    TruthFrame fr;
    fr.t_s = t0 + (t1 - t0) * i / 10.0;
    fr.ownship = at(0, 0, 0);
    fr.intruders[1] = at(1000, 0, 0);
    f.push_back(fr);
  }
  return TruthTrack(f);
}
}  // namespace

TEST(Metrics, TruthLosInBrfFromAttitudeAndRelativePosition) {
  // Heading east: an intruder 1000 m east and 100 m up is dead ahead, 5.7106 deg up.
  TruthFrame f;
  f.t_s = 0;
  f.ownship = at(0, 0, 0, 0, 0, 0, M_PI / 2);
  f.intruders[7] = at(0, 1000, -100);
  TruthFrame g = f;
  g.t_s = 1;
  TruthTrack tt({f, g});
  auto l = tt.los(7, 0.5);
  ASSERT_TRUE(l);
  EXPECT_NEAR(l->azimuth_rad, 0.0, 1e-12);
  EXPECT_NEAR(l->elevation_rad, std::atan2(100.0, 1000.0), 1e-12);
  EXPECT_NEAR(l->range_m, std::sqrt(1000.0 * 1000 + 100 * 100), 1e-9);
  EXPECT_FALSE(tt.los(7, 1.5));  // outside the span
  EXPECT_FALSE(tt.los(8, 0.5));  // unknown intruder
}

TEST(Metrics, TruthInterpolatesBetweenSamples) {
  TruthFrame a, b;
  a.t_s = 0;
  b.t_s = 1;
  a.ownship = b.ownship = at(0, 0, 0);
  a.intruders[1] = at(1000, 1000, 0);
  b.intruders[1] = at(1000, 2000, 0);
  TruthTrack tt({b, a});  // any order
  auto l = tt.los(1, 0.5);
  ASSERT_TRUE(l);
  EXPECT_NEAR(l->azimuth_rad, std::atan2(1500.0, 1000.0), 1e-12);
  EXPECT_NEAR(l->elevation_rad, 0.0, 1e-12);
  // Non-finite frames are dropped, not propagated.
  TruthFrame bad = a;
  bad.t_s = 0.5;
  bad.ownship.position_ned_m.x() = NAN;
  TruthTrack t2({a, bad, b});
  EXPECT_EQ(t2.frames().size(), 2u);
}

TEST(Metrics, AngularDistanceAndErrorStats) {
  EXPECT_NEAR(angular_distance(0, 0, 0.01, 0), 0.01, 1e-12);
  EXPECT_NEAR(angular_distance(0, 0, 0, -0.02), 0.02, 1e-12);
  EXPECT_NEAR(angular_distance(M_PI - 0.01, 0, -M_PI + 0.01, 0), 0.02, 1e-12);  // across +-pi
  const auto s = error_stats({1, 2, 3, 4, NAN});
  EXPECT_EQ(s.n, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.std, std::sqrt(5.0 / 3.0), 1e-12);
  EXPECT_NEAR(s.rms, std::sqrt(7.5), 1e-12);
  EXPECT_DOUBLE_EQ(s.max_abs, 4);
  EXPECT_EQ(error_stats({}).n, 0u);
  // Azimuth errors wrap: 179.9 deg measured vs -179.9 deg truth is -0.2 deg.
  const auto ae = angle_errors({{0, 179.9 * kDeg, 0.01, -179.9 * kDeg, 0.0, 1000}});
  EXPECT_NEAR(ae.azimuth.mean, -0.2 * kDeg, 1e-12);
  EXPECT_NEAR(ae.elevation.mean, 0.01, 1e-12);
}

TEST(Metrics, EoScoringCorrectMissedFalseAlarm) {
  const auto tt = head_on();
  auto rq = [](uint64_t id, double az) {
    EoRequestSample r;
    r.request_id = id;
    r.track_id = 1;
    r.t_s = 5.0;
    r.azimuth_rad = az;
    return r;
  };
  auto ans = [](uint64_t id, bool det, double az, double el, bool scoreable = true) {
    EoAnswerSample a;
    a.request_id = id;
    a.t_s = 5.0;
    a.detected = det;
    a.azimuth_rad = az;
    a.elevation_rad = el;
    a.scoreable = scoreable;
    return a;
  };
  const std::vector<EoRequestSample> reqs = {rq(1, 0.01), rq(2, 0.01), rq(3, 0.01), rq(4, 0.01), rq(5, 0.01), rq(6, 1.0)};
  const std::vector<EoAnswerSample> answers = {
      ans(1, true, 0.002, 0.001),      // 0.128 deg from truth: correct
      ans(2, true, 0.02, 0.0),         // 1.15 deg: false alarm
      ans(3, false, NAN, NAN),         // missed
      ans(4, false, NAN, NAN, false),  // out of FOV: not scored
      // 5 unanswered
      ans(6, true, 1.0, 0.0),          // cue 57 deg from any intruder: a detection is false
  };
  const auto sc = score_eo(reqs, answers, tt);
  EXPECT_EQ(sc.correct, 1u);
  EXPECT_EQ(sc.false_alarms, 2u);
  EXPECT_EQ(sc.missed, 1u);
  EXPECT_EQ(sc.not_scored, 1u);
  EXPECT_EQ(sc.unanswered, 1u);
  EXPECT_DOUBLE_EQ(sc.correct_pct(), 25.0);
  EXPECT_DOUBLE_EQ(sc.missed_pct(), 25.0);
  EXPECT_DOUBLE_EQ(sc.false_alarm_pct(), 50.0);
  ASSERT_TRUE(sc.first_detection_range_m);
  EXPECT_NEAR(*sc.first_detection_range_m, 1000.0, 1e-9);
  ASSERT_EQ(sc.correct_angles.size(), 1u);
  EXPECT_NEAR(sc.answers[0].error_rad, std::hypot(0.002, 0.001), 1e-6);
  EXPECT_TRUE(std::isnan(EoScore{}.correct_pct()));
}

TEST(Metrics, LatencyPercentilesAndHistogram) {
  std::vector<double> v;
  for (int i = 1; i <= 100; ++i) v.push_back(i * 1e-3);
  const auto s = latency_stats(v);
  EXPECT_EQ(s.n, 100u);
  EXPECT_NEAR(s.p50, 50.5e-3, 1e-12);  // rank 49.5 of 0..99
  EXPECT_NEAR(s.p90, 90.1e-3, 1e-12);  // rank 89.1
  EXPECT_NEAR(s.p99, 99.01e-3, 1e-12); // rank 98.01
  EXPECT_DOUBLE_EQ(s.max, 100e-3);
  EXPECT_NEAR(s.mean, 50.5e-3, 1e-12);
  const auto h = histogram({0.5, 1.5, 1.7, 9.0, -1.0, NAN}, 0.0, 1.0, 3);
  EXPECT_EQ(h.counts, (std::vector<size_t>{1, 2, 1}));  // 9.0 into the last bin, -1 and NaN out
  EXPECT_EQ(latency_stats({}).n, 0u);
}

TEST(Metrics, ServedFramesCountRepeatedRendersAndSkippedIds) {
  // Frame 3 repeats the render of frame 2; ids 6 and 7 were never served; 8 has a new render.
  const auto s = served_frame_stats({{1, 10}, {2, 11}, {3, 11}, {4, 12}, {5, 13}, {8, 14}});
  EXPECT_EQ(s.frames, 6u);
  EXPECT_EQ(s.repeated, 1u);
  EXPECT_EQ(s.skipped, 2u);
  const auto fresh = served_frame_stats({{1, 1}, {2, 2}, {3, 3}});
  EXPECT_EQ(fresh.repeated, 0u);
  EXPECT_EQ(fresh.skipped, 0u);
  EXPECT_EQ(served_frame_stats({}).frames, 0u);
}

TEST(Metrics, RadarUsefulPlotsAndClutter) {
  const auto tt = head_on();
  std::vector<RadarPlotSample> plots = {{2.0, 1010, 0.02, -0.01}, {3.0, 4000, 0.0, 0.0}, {4.0, 1000, 0.5, 0.0}};
  const auto r = associate_radar(plots, tt, 200, 5 * kDeg);
  ASSERT_EQ(r.useful.size(), 1u);
  EXPECT_EQ(r.clutter, 2u);
  EXPECT_NEAR(r.useful[0].truth_azimuth_rad, 0.0, 1e-12);
  EXPECT_NEAR(r.useful[0].azimuth_rad, 0.02, 1e-12);
  EXPECT_DOUBLE_EQ(r.useful[0].range_m, 1010.0);
  EXPECT_NEAR(r.useful[0].truth_range_m, 1000.0, 1e-9);
}

TEST(Metrics, NeesAndTrackAccuracy) {
  double cov[36] = {0};
  for (int i = 0; i < 6; ++i) cov[i * 7] = 4.0;
  const double e[6] = {1, 2, 0, 0, 0, 2};
  EXPECT_NEAR(nees6(e, cov), 9.0 / 4.0, 1e-12);
  double bad[36] = {0};
  EXPECT_TRUE(std::isnan(nees6(e, bad)));

  const auto tt = head_on();
  std::vector<TrackSample> tracks;
  for (int i = 0; i < 5; ++i) {
    TrackSample t;
    t.t_s = 1.0 + i;
    t.track_id = 3;
    t.firm = true;
    t.state_ned[0] = 1001;  // 1 m north of truth
    for (int k = 0; k < 6; ++k) t.covariance_ned[k * 7] = 1.0;
    t.azimuth_rad = 0.001;
    tracks.push_back(t);
  }
  const auto acc = track_accuracy(tracks, tt, 500);
  EXPECT_EQ(acc.unassociated, 0u);
  EXPECT_NEAR(acc.position_error_m.mean, 1.0, 1e-12);
  EXPECT_NEAR(acc.velocity_error_mps.mean, 0.0, 1e-12);
  EXPECT_NEAR(acc.nees.mean, 1.0, 1e-12);
  EXPECT_LT(acc.nees_lo, 6.0);
  EXPECT_GT(acc.nees_hi, 6.0);
  EXPECT_NEAR(angle_errors(acc.angles).azimuth.mean, 0.001, 1e-12);
  EXPECT_EQ(track_to_intruder(tracks, tt, 500).at(3), 1u);
  EXPECT_TRUE(track_to_intruder(tracks, tt, 0.5).empty());  // gate smaller than the offset
  EXPECT_TRUE(acc.eo_aided_angles.empty());  // no EO update on any sample

  // EO-aided: samples at t = 1..5 s, EO updates at 1.5 s and 4.9 s -> aided at 2 s (0.5 s
  // after) and 5 s (0.1 s); 3 s and 4 s are 1.5 and 2.5 s after the last one, 1 s has none yet.
  const double last_eo[5] = {std::nan(""), 1.5, 1.5, 1.5, 4.9};
  for (int i = 0; i < 5; ++i) tracks[i].last_eo_s = last_eo[i];
  const auto aided = track_accuracy(tracks, tt, 500, 1.0);
  ASSERT_EQ(aided.eo_aided_angles.size(), 2u);
  EXPECT_DOUBLE_EQ(aided.eo_aided_angles[0].t_s, 2.0);
  EXPECT_DOUBLE_EQ(aided.eo_aided_angles[1].t_s, 5.0);
  EXPECT_EQ(aided.angles.size(), 5u);
}

TEST(Metrics, EoAidedSamplesArePairedWithTheRadarOnlyTrackAtTheSameInstants) {
  const auto tt = head_on();
  // Fused track 3: 1 m north and 0.5 m/s east of the truth at t = 1..5 s, EO-aided at 2..4 s
  // (updates at 1.8, 2.9 and 3.5 s). Radar-only tracks 7 (20 m, 4 m/s off, firm at 1..4 s) and
  // 8 (30 m, 6 m/s off at 3 s: the closer 7 counts). No radar-only sample at 5 s.
  auto sample = [](double t, uint32_t id, double dn, double ve, double last_eo) {
    TrackSample s;
    s.t_s = t;
    s.track_id = id;
    s.firm = true;
    const auto truth_n = 1000.0;  // head_on(): the intruder's relative north position is tested below
    s.state_ned[0] = truth_n + dn;
    s.state_ned[4] = ve;
    for (int k = 0; k < 6; ++k) s.covariance_ned[k * 7] = 1.0;
    s.last_eo_s = last_eo;
    return s;
  };
  ASSERT_TRUE(tt.los(1, 1.0));
  ASSERT_NEAR(tt.los(1, 1.0)->rel_position_ned_m.x(), 1000.0, 1e-9);
  ASSERT_NEAR(tt.los(1, 4.0)->rel_position_ned_m.x(), 1000.0, 1e-9);
  ASSERT_NEAR(tt.los(1, 1.0)->rel_velocity_ned_mps.norm(), 0.0, 1e-9);
  std::vector<TrackSample> fused, radar;
  const double eo[5] = {std::nan(""), 1.8, 2.9, 3.5, 3.5};
  for (int i = 0; i < 5; ++i) fused.push_back(sample(1.0 + i, 3, 1, 0.5, eo[i]));
  for (int i = 0; i < 4; ++i) radar.push_back(sample(1.0 + i, 7, 20, 4, std::nan("")));
  radar.push_back(sample(3.0, 8, 30, 6, std::nan("")));
  TrackSample tentative = sample(4.0, 9, 0, 0, std::nan(""));
  tentative.firm = false;  // only firm samples count
  radar.push_back(tentative);
  const auto pa = eo_aided_against_radar_only(fused, radar, tt, 500, 1.0);
  // Aided: 2 s (0.2 s after), 3 s (0.1 s), 4 s (0.5 s); 5 s is 1.5 s after and 1 s has none.
  ASSERT_EQ(pa.pairs, 3u);
  EXPECT_NEAR(pa.fused_position_m.rms, 1.0, 1e-9);
  EXPECT_NEAR(pa.fused_velocity_mps.rms, 0.5, 1e-9);
  EXPECT_NEAR(pa.radar_only_position_m.rms, 20.0, 1e-9);
  EXPECT_NEAR(pa.radar_only_velocity_mps.rms, 4.0, 1e-9);
  // A radar-only track following nobody within the gate pairs with nothing.
  EXPECT_EQ(eo_aided_against_radar_only(fused, radar, tt, 10, 1.0).pairs, 0u);
  const auto acc = track_accuracy(fused, tt, 500, 1.0);
  EXPECT_EQ(acc.eo_aided_nees.n, 3u);
  EXPECT_NEAR(acc.eo_aided_nees.mean, 1.0 + 0.25, 1e-9);
}

TEST(Metrics, TrueCpaCpaErrorAndAlertTimeline) {
  // Intruder crosses 300 m north, 50 m above, eastbound at 100 m/s: CPA 300 m at t = 10 s.
  std::vector<TruthFrame> f;
  for (int i = 0; i <= 200; ++i) {
    TruthFrame fr;
    fr.t_s = i * 0.1;
    fr.ownship = at(0, 0, 0);
    fr.intruders[1] = at(300, -1000 + 100 * fr.t_s, -50, 0, 100, 0);
    f.push_back(fr);
  }
  TruthTrack tt(f);
  const auto c = true_cpa(tt, 1);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->t_s, 10.0, 1e-9);
  EXPECT_NEAR(c->hmd_m, 300.0, 1e-9);
  EXPECT_NEAR(c->vsep_m, 50.0, 1e-9);
  EXPECT_NEAR(c->min_3d_m, std::hypot(300.0, 50.0), 1e-9);
  std::vector<ThreatSample> th = {{5.0, 9, 2, 5.5, 320.0}, {6.0, 9, 2, 3.5, 290.0}, {12.0, 9, 0, 0.0, 400.0}};
  const auto e = cpa_error(th, tt, {{9, 1}});
  EXPECT_EQ(e.n, 2u);  // the sample after CPA is left out
  EXPECT_NEAR(e.dcpa_error_m.mean, 5.0, 1e-9);    // (+20 - 10) / 2
  EXPECT_NEAR(e.tcpa_error_s.mean, 0.0, 1e-9);    // (+0.5 - 0.5) / 2
  EXPECT_EQ(cpa_error(th, tt, {}).n, 0u);         // no association: no data

  const auto tl = alert_timeline({{3.0, 1}, {1.0, 0}, {2.0, 0}, {4.0, 1}, {5.0, 3}, {6.0, 0}});
  ASSERT_EQ(tl.size(), 4u);
  EXPECT_DOUBLE_EQ(tl[0].t_s, 1.0);
  EXPECT_EQ(tl[1].level, 1);
  EXPECT_DOUBLE_EQ(tl[1].t_s, 3.0);
  EXPECT_EQ(tl[2].level, 3);
  EXPECT_EQ(tl[3].level, 0);
}

TEST(Metrics, GapsInPeriodicTopicsAreFlaggedEventTopicsAreNot) {
  std::map<std::string, std::vector<double>> t;
  // 10 Hz tracks from 0 to 80 s with a hole 20-30 s; navigation 50 Hz until 40 s (then dead);
  // commands: 3 events (not a stream); a 1 Hz topic with one 1.5 s interval (jitter, no gap).
  for (int i = 0; i <= 800; ++i)
    if (i <= 200 || i >= 300) t["dsaa/tracks"].push_back(i * 0.1);
  for (int i = 0; i <= 2000; ++i) t["dsaa/nav/state"].push_back(i * 0.02);
  t["dsaa/avoid/command"] = {5, 30, 60};
  for (int i = 0; i <= 80; ++i) t["dsaa/radar/plots"].push_back(i == 40 ? 40.5 : i);
  const auto g = topic_gaps(t, 80.0);
  ASSERT_EQ(g.size(), 2u);
  std::map<std::string, TopicGap> by;
  for (const auto& x : g) by[x.topic] = x;
  ASSERT_TRUE(by.count("dsaa/tracks"));
  EXPECT_NEAR(by["dsaa/tracks"].from_s, 20.0, 1e-9);
  EXPECT_NEAR(by["dsaa/tracks"].to_s, 30.0, 1e-9);
  EXPECT_NEAR(by["dsaa/tracks"].median_period_s, 0.1, 1e-9);
  EXPECT_FALSE(by["dsaa/tracks"].until_end);
  ASSERT_TRUE(by.count("dsaa/nav/state"));
  EXPECT_TRUE(by["dsaa/nav/state"].until_end);
  EXPECT_NEAR(by["dsaa/nav/state"].from_s, 40.0, 1e-9);
  EXPECT_TRUE(topic_gaps({{"x", {1, 2, 3}}}, 100).empty());  // too few samples to be a stream
}
