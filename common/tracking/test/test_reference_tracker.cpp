// The textbook reference tracker (Stone Soup's standard parts): a straight-line target is
// confirmed on its third plot, tracked with a consistent covariance, coasts and is deleted
// after four missed scans; EO answers and navigation without position are refused.
#include "dsaa/tracking/reference_tracker.hpp"

#include "sim.hpp"

#include <dsaa/core/stats.hpp>
#include <dsaa/core/units.hpp>

#include <gtest/gtest.h>

using namespace dsaa::tracking;
using namespace dsaa::tracking::test;

namespace {
constexpr double kSr = 20, kSa = 0.0297;  // 20 m, 1.7 deg

EncounterSpec straight_line() {
  EncounterSpec s;
  s.intruder_p0 = Vec3(3000, 800, -150);
  s.intruder_v0 = Vec3(-45, -10, 0);
  s.intruder_jerk_psd = 1e-12;  // straight and level
  s.attitude_sigma_rad = 0;     // the textbook model has no attitude term
  return s;
}

struct Flight {
  std::vector<std::size_t> firm;  // firm tracks after each scan
  std::vector<double> nees6, pos_err;  // firm track at each scan after the 10th
  TrackerCounters counters;
};

/// `hits` scans at 1 Hz (false: no plot), the reference tracker fed as the batch chain feeds it.
Flight fly(const std::vector<bool>& hits, uint32_t seed, const ReferenceTrackerConfig& cfg = {}) {
  ReferenceTracker tr(cfg);
  Encounter enc(straight_line(), seed);
  EXPECT_TRUE(tr.add_nav(enc.nav_sample()));
  Flight f;
  for (std::size_t s = 0; s < hits.size(); ++s) {
    for (int k = 0; k < 50; ++k) {
      enc.step();
      EXPECT_TRUE(tr.add_nav(enc.nav_sample()));
    }
    RadarScanInput in;
    in.scan_id = uint32_t(s + 1);
    in.t_ns = enc.t_ns();
    if (hits[s]) in.plots.push_back(enc.radar_plot(kSr, kSa, kSa));
    EXPECT_TRUE(tr.process_scan(in).status.ok);
    std::size_t firm = 0;
    for (const TrackReport& r : tr.report(enc.t_ns() + 100'000'000)) {  // reported 0.1 s later
      if (r.status != TrackStatus::Firm && r.status != TrackStatus::Coasting) continue;
      ++firm;
      if (s < 10 || r.status != TrackStatus::Firm) continue;
      // Truth 0.1 s later: straight line.
      Vec9 truth = enc.relative();
      truth.segment<3>(0) += 0.1 * truth.segment<3>(3);
      GaussianState six = r.state;
      six.P.bottomRightCorner<3, 3>() = Mat3::Identity();  // the zero acceleration block
      Vec9 err = six.x - truth;
      err.tail<3>().setZero();
      f.nees6.push_back(dsaa::core::nees(err.head<6>(), six.P.topLeftCorner<6, 6>()));
      f.pos_err.push_back(err.head<3>().norm());
    }
    f.firm.push_back(firm);
  }
  f.counters = tr.counters();
  return f;
}
}  // namespace

TEST(ReferenceTracker, StraightLineTargetIsConfirmedOnItsThirdPlotAndTracked) {
  const Flight f = fly(std::vector<bool>(40, true), 3);
  EXPECT_EQ(f.firm[0], 0u);
  EXPECT_EQ(f.firm[1], 0u);
  EXPECT_EQ(f.firm[2], 1u);  // MultiMeasurementInitiator min_points 3 (the first plot counts)
  for (std::size_t s = 2; s < f.firm.size(); ++s) EXPECT_EQ(f.firm[s], 1u) << "scan " << s;
  EXPECT_EQ(f.counters.tracks_initiated, 1u);
  EXPECT_EQ(f.counters.tracks_confirmed, 1u);
  double sq = 0;
  for (double e : f.pos_err) sq += e * e;
  const double rms = std::sqrt(sq / double(f.pos_err.size()));
  EXPECT_LT(rms, 60.0);  // plots are 90 m across at 3 km: the filter averages them
}

TEST(ReferenceTracker, CovarianceIsConsistentOnAStraightLine) {
  // 30 runs: a straight line is the limit of the filter's constant-velocity model (q = 1 is
  // then cautious), so the mean 6-dof NEES lies at or below 6 and far from overconfidence.
  double sum = 0;
  std::size_t n = 0;
  for (uint32_t seed = 1; seed <= 30; ++seed) {
    const Flight f = fly(std::vector<bool>(40, true), 100 + seed);
    for (double v : f.nees6) {
      sum += v;
      ++n;
    }
  }
  ASSERT_GT(n, 500u);
  const double mean = sum / double(n);
  std::printf("reference tracker, straight line: mean 6-dof NEES %.2f over %zu samples\n", mean, n);
  EXPECT_GT(mean, 2.0);
  EXPECT_LT(mean, 7.0);
}

TEST(ReferenceTracker, CoastsThenIsDeletedAfterFourMissedScans) {
  std::vector<bool> hits(10, true);
  for (int k = 0; k < 4; ++k) hits.push_back(false);
  const Flight f = fly(hits, 4);
  EXPECT_EQ(f.firm[9], 1u);
  EXPECT_EQ(f.firm[12], 1u);  // three misses: coasting
  EXPECT_EQ(f.firm[13], 0u);  // the fourth: deleted (UpdateTimeStepsDeleter(4))
  EXPECT_EQ(f.counters.tracks_deleted, 1u);
}

TEST(ReferenceTracker, HoldingTrackNeedsThreePlotsWithinItsMissLimit) {
  // Plot, three misses, plot, plot: the holding track survives three misses and is confirmed
  // on its third plot (no M-of-N window in the textbook initiator).
  const Flight f = fly({true, false, false, false, true, true}, 5);
  EXPECT_EQ(f.firm[4], 0u);
  EXPECT_EQ(f.firm[5], 1u);
  // Four misses delete the holding track: the later plots start another one.
  const Flight g = fly({true, false, false, false, false, true, true, true}, 6);
  EXPECT_EQ(g.firm[6], 0u);
  EXPECT_EQ(g.firm[7], 1u);
  EXPECT_EQ(g.counters.tracks_initiated, 2u);
}

TEST(ReferenceTracker, RadarOnlyAndNeedsOwnShipPosition) {
  ReferenceTracker tr;
  NavSample s;
  s.t_ns = kT0Ns;
  const Status no_pos = tr.add_nav(s);  // attitude only
  EXPECT_FALSE(no_pos);
  EXPECT_NE(no_pos.reason.find("position"), std::string::npos);
  EoAnswerInput e;
  e.track_id = 1;
  e.t_ns = kT0Ns;
  const Status eo = tr.process_eo(e);
  EXPECT_FALSE(eo);
  EXPECT_NE(eo.reason.find("radar only"), std::string::npos);
  EXPECT_TRUE(tr.eo_cues(kT0Ns).empty());
  ReferenceTrackerConfig bad;
  bad.min_points = 0;
  EXPECT_THROW(ReferenceTracker{bad}, std::invalid_argument);
}

TEST(ReferenceTracker, ModelMatchedTargetGivesTheChiSquareNees) {
  // Truth drawn from the filter's own model (constant velocity, white acceleration of
  // q = 1 m^2/s^3, sampled exactly on the 20 ms grid): the mean 6-dof NEES of 40 runs lies in
  // the 99 % band of 6 (the samples of one run are correlated, so the band is taken over the
  // 40 run means: 6 +- 2.58 sqrt(2 * 6 / 40) x the correlation allowance 2).
  const double q = 1.0, dt = 0.02;
  Eigen::Matrix2d qa;
  qa << q * dt * dt * dt / 3, q * dt * dt / 2, q * dt * dt / 2, q * dt;
  const Eigen::Matrix2d chol = qa.llt().matrixL();
  double sum = 0;
  int n = 0;
  for (uint32_t seed = 1; seed <= 40; ++seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0, 1);
    ReferenceTracker tr;
    Vec3 p(3000, 800, -150), v(-45, -10, 0);
    int64_t t = kT0Ns;
    auto nav = [&](int64_t tn) {
      NavSample s;
      s.t_ns = tn;
      s.position_ned_m = Vec3::Zero();
      s.velocity_ned_mps = Vec3::Zero();
      EXPECT_TRUE(tr.add_nav(s));
    };
    nav(t);
    for (int scan = 1; scan <= 40; ++scan) {
      for (int k = 0; k < 50; ++k) {
        for (int ax = 0; ax < 3; ++ax) {
          const Eigen::Vector2d w = chol * Eigen::Vector2d(g(rng), g(rng));
          p(ax) += v(ax) * dt + w(0);
          v(ax) += w(1);
        }
        t += 20'000'000;
        nav(t);
      }
      const dsaa::core::Rae r = dsaa::core::cartesian_to_rae(p);
      RadarScanInput in;
      in.scan_id = uint32_t(scan);
      in.t_ns = t;
      in.plots.push_back({uint64_t(scan), t, r.range_m + kSr * g(rng), r.azimuth_rad + kSa * g(rng),
                          r.elevation_rad + kSa * g(rng), kSr, kSa, kSa});
      tr.process_scan(in);
      if (scan < 10) continue;
      for (const TrackReport& rep : tr.report(t)) {
        if (rep.status != TrackStatus::Firm) continue;
        Eigen::Matrix<double, 6, 1> e;
        e << rep.state.position() - p, rep.state.velocity() - v;
        sum += dsaa::core::nees(e, rep.state.P.topLeftCorner<6, 6>());
        ++n;
      }
    }
  }
  ASSERT_GT(n, 1000);
  const double mean = sum / n;
  std::printf("reference tracker, model-matched truth: mean 6-dof NEES %.2f over %d samples\n", mean, n);
  const double half = 2 * 2.58 * std::sqrt(2.0 * 6 / 40);
  EXPECT_GT(mean, 6 - half);
  EXPECT_LT(mean, 6 + half);
}
