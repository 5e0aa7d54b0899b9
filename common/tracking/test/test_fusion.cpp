// Radar-only versus fused accuracy on the same run (same truth, same radar noise), and the
// radar-to-AHRS misalignment estimate of a chasing test (thesis 5.2, 5.3).
#include "run.hpp"

#include <dsaa/config/config.hpp>
#include <dsaa/core/stats.hpp>

#include <gtest/gtest.h>

#include <cmath>

using namespace dsaa::tracking;
using namespace dsaa::tracking::test;
using dsaa::core::deg_to_rad;
using dsaa::core::rad_to_deg;

namespace {
struct Errors {
  double rms_angle_rad = 0, rms_position_m = 0, mean_ospa_m = 0;
  std::size_t n = 0;
};

Errors errors_after(const RunResult& r, int from_step) {
  Errors e;
  double sa = 0, sp = 0, so = 0;
  for (const RunSample& s : r.samples) {
    if (s.step < from_step) continue;
    const Vec3 est = s.est.position(), truth = s.truth.head<3>();
    sa += std::pow(angle_error_rad(est, truth), 2);
    sp += (est - truth).squaredNorm();
    so += ospa({est}, {truth}, 500, 2);
    ++e.n;
  }
  if (e.n) {
    e.rms_angle_rad = std::sqrt(sa / double(e.n));
    e.rms_position_m = std::sqrt(sp / double(e.n));
    e.mean_ospa_m = so / double(e.n);
  }
  return e;
}

EncounterSpec approach() {
  EncounterSpec s;
  s.intruder_p0 = Vec3(4000, 800, -150);
  s.intruder_v0 = Vec3(-10, -10, 0);
  s.own_v0 = Vec3(40, 0, 0);
  s.intruder_jerk_psd = 1e-2;
  return s;
}
/// FLARE chases the intruder, which flies a little faster (thesis 5.3).
EncounterSpec chase_spec() {
  EncounterSpec chase;
  chase.own_v0 = Vec3(40, 0, 0);
  chase.intruder_p0 = Vec3(800, 40, -30);
  chase.intruder_v0 = Vec3(42, 0, 0);
  chase.intruder_jerk_psd = 1e-4;
  return chase;
}
}  // namespace

TEST(Fusion, EoAnswersCutTheAngularErrorFiveTimes) {
  // Radar 1 Hz, 20 m, 1.7 deg; EO at 5 Hz with 0.1 deg; attitude 0.02 deg.
  TrackerConfig cfg;
  cfg.jerk_psd_m2ps5 = 1e-2;
  cfg.eo_request_rate_hz = 5;
  cfg.estimate_radar_bias = false;
  RunOptions radar_only;
  radar_only.eo = false;
  const RunOptions fused;
  double worst_ratio = 1e9;
  for (uint32_t seed : {11u, 12u, 13u}) {
    const RunResult a = run_encounter(approach(), seed, cfg, radar_only);
    const RunResult b = run_encounter(approach(), seed, cfg, fused);
    const Errors ea = errors_after(a, 15 * 50), eb = errors_after(b, 15 * 50);
    ASSERT_GT(ea.n, 200u);
    ASSERT_GT(eb.n, 200u);
    EXPECT_GT(b.counters.eo_fused, 150u);
    const double ratio = ea.rms_angle_rad / eb.rms_angle_rad;
    std::printf("seed %u: angle RMS radar-only %.3f deg, fused %.4f deg (x%.1f); position RMS %.1f m vs %.1f m; "
                "OSPA(c=500,p=2) %.1f m vs %.1f m; EO fused %llu, outside gate %llu\n",
                seed, rad_to_deg(ea.rms_angle_rad), rad_to_deg(eb.rms_angle_rad), ratio, ea.rms_position_m,
                eb.rms_position_m, ea.mean_ospa_m, eb.mean_ospa_m, (unsigned long long)b.counters.eo_fused,
                (unsigned long long)b.counters.eo_outside_gate);
    worst_ratio = std::min(worst_ratio, ratio);
    EXPECT_LT(eb.rms_position_m, ea.rms_position_m);
  }
  EXPECT_GE(worst_ratio, 5.0);
}

TEST(Fusion, RangeRateCutsTheRadarOnlyVelocityErrorAlongTheLineOfSight) {
  // The same plots with a 1 m/s Doppler range rate, fused or not (fuse_range_rate), radar only:
  // along the line of sight the velocity comes from the rate instead of differenced ranges
  // (20 m at 1 Hz); across it nothing changes. 8 seeds, after 15 s.
  TrackerConfig off;
  off.fuse_range_rate = false;
  TrackerConfig on = off;
  on.fuse_range_rate = true;
  RunOptions opt;
  opt.eo = false;
  opt.radar_range_rate_sigma_mps = 1.0;
  double along_off = 0, along_on = 0, nees_on = 0;
  std::size_t n_off = 0, n_on = 0;
  for (uint32_t seed = 1; seed <= 8; ++seed) {
    for (const bool fuse : {false, true}) {
      const RunResult r = run_encounter(approach(), seed, fuse ? on : off, opt);
      for (const RunSample& s : r.samples) {
        if (s.step < 15 * 50) continue;
        const Vec3 u = s.truth.head<3>().normalized();
        const double e = u.dot(s.est.velocity() - s.truth.segment<3>(3));
        if (fuse) {
          along_on += e * e;
          ++n_on;
          nees_on += dsaa::core::nees(Eigen::Matrix<double, 1, 1>(e), Eigen::Matrix<double, 1, 1>(u.dot(s.est.P.block<3, 3>(3, 3) * u)));
        } else {
          along_off += e * e;
          ++n_off;
        }
      }
    }
  }
  ASSERT_GT(n_off, 200u);
  ASSERT_GT(n_on, 200u);
  const double rms_off = std::sqrt(along_off / double(n_off)), rms_on = std::sqrt(along_on / double(n_on));
  std::printf("velocity along the line of sight, RMS: without the rate %.2f m/s, with it %.2f m/s; its NEES %.2f\n",
              rms_off, rms_on, nees_on / double(n_on));
  EXPECT_LT(3 * rms_on, rms_off);
  EXPECT_LT(rms_on, 1.5);  // the rate's 1 m/s, plus the drift between the 1 Hz plots
  EXPECT_GT(nees_on / double(n_on), 0.3);  // 1 dof: consistent within a factor of 3
  EXPECT_LT(nees_on / double(n_on), 3.0);
}

TEST(Fusion, ChasingTestEstimatesRadarMisalignment) {
  // FLARE chases the intruder, which flies a little faster (thesis 5.3): 10 minutes of
  // smooth relative motion. The radar is misaligned by +1.0 deg in azimuth, -0.6 deg in
  // elevation with respect to the AHRS; the cameras are aligned.
  const EncounterSpec chase = chase_spec();
  TrackerConfig cfg;
  cfg.jerk_psd_m2ps5 = 1e-4;
  cfg.bias_min_samples = 100;
  RunOptions o;
  o.duration_s = 600;
  o.radar_bias_az_rad = deg_to_rad(1.0);
  o.radar_bias_el_rad = deg_to_rad(-0.6);
  const RunResult r = run_encounter(chase, 5, cfg, o);
  const BiasEstimate& b = r.bias;
  std::printf("bias estimate az %.3f +- %.3f deg (true 1.0), el %.3f +- %.3f deg (true -0.6), %zu residuals\n",
              rad_to_deg(b.azimuth_rad), rad_to_deg(b.azimuth_sigma_rad), rad_to_deg(b.elevation_rad),
              rad_to_deg(b.elevation_sigma_rad), b.samples);
  ASSERT_TRUE(b.valid);
  EXPECT_GT(b.samples, 400u);
  EXPECT_LT(b.azimuth_sigma_rad, deg_to_rad(0.12));
  EXPECT_NEAR(b.azimuth_rad, deg_to_rad(1.0), 3 * b.azimuth_sigma_rad + deg_to_rad(0.02));
  EXPECT_NEAR(b.elevation_rad, deg_to_rad(-0.6), 3 * b.elevation_sigma_rad + deg_to_rad(0.02));
  // Without misalignment the estimate is compatible with zero.
  o.radar_bias_az_rad = o.radar_bias_el_rad = 0;
  const RunResult z = run_encounter(chase, 5, cfg, o);
  EXPECT_NEAR(z.bias.azimuth_rad, 0, 3 * z.bias.azimuth_sigma_rad + deg_to_rad(0.02));
  EXPECT_NEAR(z.bias.elevation_rad, 0, 3 * z.bias.elevation_sigma_rad + deg_to_rad(0.02));
}

TEST(Fusion, CorrectingTheMisalignmentRemovesTheRadarOnlyBias) {
  // Chase with EO for 300 s (the estimate converges), then EO stops: with correction the
  // radar-only track keeps the right azimuth, without it the track drifts to the bias.
  const EncounterSpec chase = chase_spec();
  const double bias = deg_to_rad(1.5);
  double mean_err[2] = {0, 0};
  for (int correct = 0; correct < 2; ++correct) {
    TrackerConfig cfg;
    cfg.jerk_psd_m2ps5 = 1e-4;
    cfg.bias_min_samples = 100;
    cfg.correct_radar_bias = correct == 1;
    Encounter enc(chase, 9);
    Tracker tr(cfg);
    tr.add_nav(enc.nav_sample());
    dsaa::core::RunningStats err;
    for (int k = 1; k <= 450 * 50; ++k) {
      enc.step();
      tr.add_nav(enc.nav_sample());
      if (k % 50 == 0) {
        RadarScanInput s;
        s.t_ns = enc.t_ns();
        s.plots.push_back(enc.radar_plot(20, deg_to_rad(1.7), deg_to_rad(1.7), bias, 0));
        tr.process_scan(s);
      }
      if (k < 300 * 50)
        for (const EoCue& c : tr.eo_cues(enc.t_ns())) tr.process_eo(enc.eo_answer(c.track_id, deg_to_rad(0.1)));
      if (k > 360 * 50 && k % 5 == 0 && tr.track_count() == 1) {
        const TrackReport rep = tr.report(enc.t_ns())[0];
        err.add(rep.azimuth_rad - enc.true_rae_brf(enc.nav_attitude()).azimuth_rad);
      }
    }
    ASSERT_GT(err.count(), 100u);
    mean_err[correct] = err.mean();
  }
  std::printf("radar-only azimuth error after EO stops: uncorrected %.3f deg, corrected %.3f deg (bias 1.5 deg)\n",
              rad_to_deg(mean_err[0]), rad_to_deg(mean_err[1]));
  EXPECT_GT(mean_err[0], deg_to_rad(1.0));
  EXPECT_LT(std::abs(mean_err[1]), deg_to_rad(0.4));
}

namespace {
/// The deployed tracker settings (deploy/config/fusion.yaml), bias estimate off.
TrackerConfig deployed() {
  TrackerConfig c = load_tracker_config(
      dsaa::config::Config::load_file(std::string(DSAA_DEPLOY_DIR) + "/config/fusion.yaml").child("tracker"));
  c.estimate_radar_bias = false;
  return c;
}
/// Mean 6-dof NEES of (p, v) and RMS velocity error over the samples after 15 s.
struct PvStats {
  double nees = 0, vel_rms = 0;
  std::size_t n = 0;
};
PvStats pv_stats(const std::vector<RunResult>& runs) {
  PvStats s;
  for (const RunResult& r : runs)
    for (const RunSample& x : r.samples) {
      if (x.step < 15 * 50) continue;
      const Eigen::Matrix<double, 6, 1> e = x.est.x.head<6>() - x.truth.head<6>();
      const Eigen::Matrix<double, 6, 6> p = x.est.P.topLeftCorner<6, 6>();
      s.nees += dsaa::core::nees(e, p);
      s.vel_rms += e.tail<3>().squaredNorm();
      ++s.n;
    }
  if (s.n) {
    s.nees /= double(s.n);
    s.vel_rms = std::sqrt(s.vel_rms / double(s.n));
  }
  return s;
}
}  // namespace

TEST(Fusion, AttitudeBiasKeepsTheEoAidedNeesInItsBandOnlyWithTheFloor) {
  // The navigation's attitude error is a bias (0.2 deg heading sigma drawn once per run, common
  // to every radar plot and EO answer), which R_eff treats as white: 5 Hz EO angles of 0.02 deg
  // then average it away and the track claims to know the intruder across the line of sight far
  // better than the bias allows (the NRC set's EO-aided NEES of 42). With the attitude floor
  // (deployed) the 6-dof NEES stays near 6; without it, it is far above. 12 seeds.
  EncounterSpec spec = approach();
  spec.attitude_sigma_rad = deg_to_rad(0.2);
  spec.attitude_error_is_bias = true;
  TrackerConfig floor = deployed();
  floor.fuse_range_rate = false;  // the floor alone
  ASSERT_TRUE(floor.attitude_floor);
  TrackerConfig no_floor = floor;
  no_floor.attitude_floor = false;
  RunOptions opt;
  opt.eo_sigma_rad = deg_to_rad(0.02);
  std::vector<RunResult> with, without;
  for (uint32_t seed = 1; seed <= 12; ++seed) {
    with.push_back(run_encounter(spec, seed, floor, opt));
    without.push_back(run_encounter(spec, seed, no_floor, opt));
  }
  const PvStats a = pv_stats(with), b = pv_stats(without);
  std::printf("EO-aided 6-dof NEES with an attitude bias: floor %.2f (%zu samples), no floor %.2f\n", a.nees, a.n, b.nees);
  ASSERT_GT(a.n, 2000u);
  EXPECT_GT(a.nees, 2.0);
  EXPECT_LT(a.nees, 9.0);
  EXPECT_GT(b.nees, 3 * a.nees);
}

TEST(Fusion, RangeRateWithTheDeployedModesCutsTheEoAidedVelocityError) {
  // The deployed IMM with the plots' 1 m/s Doppler range rate (fuse_range_rate, deployed on)
  // against the same IMM without it, EO at 5 Hz: the velocity along the line of sight comes
  // from the rate, the angles from EO, so the velocity error falls, and the 6-dof NEES stays
  // consistent. 8 seeds, after 15 s.
  const TrackerConfig on = deployed();
  ASSERT_TRUE(on.fuse_range_rate);
  TrackerConfig off = on;
  off.fuse_range_rate = false;
  RunOptions opt;
  opt.radar_range_rate_sigma_mps = 1.0;
  opt.eo_sigma_rad = deg_to_rad(0.03);
  std::vector<RunResult> with, without;
  for (uint32_t seed = 1; seed <= 8; ++seed) {
    with.push_back(run_encounter(approach(), seed, on, opt));
    without.push_back(run_encounter(approach(), seed, off, opt));
  }
  const PvStats a = pv_stats(with), b = pv_stats(without);
  std::printf("EO-aided velocity RMS: with the range rate %.2f m/s (NEES %.2f), without %.2f m/s (NEES %.2f)\n",
              a.vel_rms, a.nees, b.vel_rms, b.nees);
  ASSERT_GT(a.n, 1000u);
  EXPECT_LT(a.vel_rms, 0.7 * b.vel_rms);
  EXPECT_GT(a.nees, 2.0);
  EXPECT_LT(a.nees, 9.0);
}
