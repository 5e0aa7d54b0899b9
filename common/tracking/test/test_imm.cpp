// Interacting multiple models: the switching matrix, the mixing, the single-model case being
// the plain EKF, and the mode probabilities on a known manoeuvre (straight, 3 m/s^2 turn,
// straight) through the Tracker.
#include "dsaa/tracking/imm.hpp"
#include "dsaa/tracking/tracker.hpp"
#include "dsaa/tracking/validation.hpp"

#include <dsaa/core/frames.hpp>
#include <dsaa/core/units.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace dsaa::tracking;
using dsaa::core::deg_to_rad;

namespace {
constexpr int64_t kT0 = 1'000'000'000'000LL;

NavHistory level_nav(int64_t t0, int64_t t1) {
  NavHistory nav(1000.0, 0.25);
  for (int64_t t = t0; t <= t1; t += 20'000'000) {
    NavSample s;
    s.t_ns = t;
    EXPECT_TRUE(nav.add(s));
  }
  return nav;
}
}  // namespace

TEST(Imm, SwitchingMatrixIsAMarkovChain) {
  const WhiteJerkModel a(0.1), b(1.0), c(5.0);
  // Two modes: closed form of exp(Lambda dt) with exit rates p = 1/20, q = 1/5.
  const Imm two({&a, &b}, {20.0, 5.0}, {0.5, 0.5});
  const double p = 1.0 / 20, q = 1.0 / 5, dt = 3.0, e = std::exp(-(p + q) * dt);
  const Eigen::MatrixXd pi = two.switching(dt);
  EXPECT_NEAR(pi(0, 0), (q + p * e) / (p + q), 1e-12);
  EXPECT_NEAR(pi(1, 1), (p + q * e) / (p + q), 1e-12);
  EXPECT_NEAR(pi(0, 1), 1 - pi(0, 0), 1e-12);
  EXPECT_LT((Eigen::MatrixXd(two.switching(1.0)) * Eigen::MatrixXd(two.switching(2.0)) - pi).norm(), 1e-12);
  // Long run: the stationary distribution, time shares in proportion to the sojourn times.
  EXPECT_NEAR(two.switching(1e4)(0, 0), 20.0 / 25.0, 1e-12);
  EXPECT_NEAR(two.switching(1e4)(1, 0), 20.0 / 25.0, 1e-12);
  // Three modes: rows sum to one, no negative entry, and Pi(t1 + t2) = Pi(t1) Pi(t2).
  const Imm three({&a, &b, &c}, {30.0, 8.0, 3.0}, {1, 1, 1});
  const Eigen::MatrixXd p1 = three.switching(0.7), p2 = three.switching(2.1), p12 = three.switching(2.8);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(p12.row(i).sum(), 1.0, 1e-12);
  EXPECT_GE(p12.minCoeff(), 0.0);
  EXPECT_LT((p1 * p2 - p12).norm(), 1e-12);
  EXPECT_LT((three.switching(0.0) - Eigen::MatrixXd::Identity(3, 3)).norm(), 1e-15);
  EXPECT_THROW(Imm({&a, &b}, {20.0, 0.0}, {0.5, 0.5}), std::invalid_argument);
  EXPECT_THROW(Imm({&a, &b}, {20.0, 5.0}, {0.0, 0.0}), std::invalid_argument);
}

TEST(Imm, OneModelIsThePlainEkf) {
  const WhiteJerkModel m(0.5);
  const Imm imm(m);
  const Predictor pred(m);
  const NavHistory nav = level_nav(kT0, kT0 + 3'000'000'000LL);
  GaussianState s;
  s.t_ns = kT0;
  s.x << 2000, 300, -50, -40, 5, 0, 0.1, 0, 0;
  s.P = Mat9::Identity() * 50;
  const int64_t t = kT0 + 1'500'000'000LL;
  const ImmState p = imm.predict(imm.initial(s), t, nav);
  const GaussianState q = pred.predict(s, t, nav);
  EXPECT_EQ((p.combined.x - q.x).norm(), 0.0);
  EXPECT_EQ((p.combined.P - q.P).norm(), 0.0);
  EXPECT_TRUE(p.modes.empty());
  const Detection d = make_radar_detection(t, 1950, 0.16, -0.02, 20, 0.03, 0.03);
  const AttitudeFrame f{Attitude{}};
  ImmState u;
  ASSERT_TRUE(imm.update(p, d, f, u));
  const GaussianState v = Updater::update(q, Updater::innovate(q, d, f));
  EXPECT_EQ((u.combined.x - v.x).norm(), 0.0);
  EXPECT_EQ((u.combined.P - v.P).norm(), 0.0);
}

TEST(AttitudeFloor, RaisesThePositionAcrossTheLineOfSightToTheAttitudeSigma) {
  // Level own-ship, intruder 2000 m north: a heading error turns the line of sight east, a pitch
  // error turns it down, roll (about the north axis) does nothing to it.
  const AttitudeFrame f{Attitude{0, 0, 0, Vec3(deg_to_rad(0.2), deg_to_rad(0.1), deg_to_rad(0.1))}};
  GaussianState s;
  s.x << 2000, 0, 0, -40, 0, 0, 0, 0, 0;
  s.P = Mat9::Identity() * 0.01;
  s.P(0, 3) = s.P(3, 0) = 0.005;
  const Mat9 before = s.P;
  apply_attitude_floor(s, f);
  const double east = 2000 * deg_to_rad(0.2), down = 2000 * deg_to_rad(0.1);
  EXPECT_NEAR(s.P(1, 1), east * east, 1e-6 * east * east);
  EXPECT_NEAR(s.P(2, 2), down * down, 1e-6 * down * down);
  EXPECT_NEAR(s.P(0, 0), 0.01, 1e-9);  // along the line of sight: untouched
  EXPECT_EQ((s.P.bottomRightCorner<6, 6>() - before.bottomRightCorner<6, 6>()).norm(), 0.0);
  EXPECT_EQ((s.P.topRightCorner<3, 6>() - before.topRightCorner<3, 6>()).norm(), 0.0);
  EXPECT_EQ(Eigen::LLT<Mat9>(s.P).info(), Eigen::Success);
  // A covariance already above the floor is left as it is; no attitude sigma, no floor.
  GaussianState wide = s;
  wide.P = Mat9::Identity() * 1e4;
  const Mat9 w0 = wide.P;
  apply_attitude_floor(wide, f);
  EXPECT_EQ((wide.P - w0).norm(), 0.0);
  GaussianState exact = s;
  exact.P = before;
  apply_attitude_floor(exact, AttitudeFrame{Attitude{}});
  EXPECT_EQ((exact.P - before).norm(), 0.0);
}

TEST(AttitudeFloor, ManyPreciseAnglesCannotAverageTheAttitudeAway) {
  // 50 EO angles of 0.005 deg at 2 km with a 0.2 deg heading sigma: without the floor the east
  // variance shrinks as if the attitude error were new each time; with it, it stays at the
  // attitude's (2000 m x 0.2 deg)^2.
  const WhiteJerkModel m(0.5);
  const NavHistory nav = level_nav(kT0, kT0 + 30'000'000'000LL);
  const AttitudeFrame f{Attitude{0, 0, 0, Vec3(deg_to_rad(0.2), deg_to_rad(0.1), deg_to_rad(0.1))}};
  Imm plain(m), floored(m);
  floored.set_attitude_floor(true);
  EXPECT_TRUE(floored.attitude_floor());
  GaussianState s;
  s.t_ns = kT0;
  s.x << 2000, 0, 0, 0, 0, 0, 0, 0, 0;
  s.P = Mat9::Identity() * 100;
  ImmState a = plain.initial(s), b = floored.initial(s);
  const Eigen::Matrix2d r = Eigen::Matrix2d::Identity() * std::pow(deg_to_rad(0.005), 2);
  for (int i = 1; i <= 50; ++i) {
    const int64_t t = kT0 + i * 200'000'000LL;
    const Detection d = make_eo_detection(t, 0.0, 0.0, r, i);
    ImmState ua, ub;
    ASSERT_TRUE(plain.update(plain.predict(a, t, nav), d, f, ua));
    ASSERT_TRUE(floored.update(floored.predict(b, t, nav), d, f, ub));
    a = ua;
    b = ub;
  }
  const double east = 2000 * deg_to_rad(0.2);
  EXPECT_LT(a.combined.P(1, 1), 0.3 * east * east);
  EXPECT_GE(b.combined.P(1, 1), (1 - 1e-9) * east * east);
}

TEST(RangeRate, ScalarUpdateAlongTheLineOfSight) {
  // Intruder 1000 m north closing at 50 m/s; velocity prior 50 m/s per axis. A rate of -60 m/s
  // with sigma 1 m/s sets the north velocity near -60 and its sigma near 1; east and down stay.
  GaussianState s;
  s.x << 1000, 0, 0, -50, 0, 0, 0, 0, 0;
  s.P = Mat9::Identity() * 100;
  s.P.block<3, 3>(3, 3) = Mat3::Identity() * 2500;
  GaussianState u = s;
  double ll = 1;
  ASSERT_TRUE(Updater::update_range_rate(u, -60, 1.0, 10.83, &ll));
  EXPECT_NEAR(u.x(3), -60 * 2500.0 / 2501.0 - 50 / 2501.0, 1e-9);
  EXPECT_NEAR(u.P(3, 3), 2500.0 / 2501.0, 1e-9);
  EXPECT_NEAR(u.P(4, 4), 2500.0, 1e-9);
  EXPECT_NEAR(u.P(5, 5), 2500.0, 1e-9);
  EXPECT_NEAR(ll, -0.5 * 100 / 2501.0 - 0.5 * std::log(2 * dsaa::core::kPi * 2501.0), 1e-12);
  EXPECT_EQ(Eigen::LLT<Mat9>(u.P).info(), Eigen::Success);
  // An innovation outside the gate, a rate at the origin or a bad variance: nothing changes.
  GaussianState g = s;
  g.P.block<3, 3>(3, 3) = Mat3::Identity();
  EXPECT_FALSE(Updater::update_range_rate(g, +500, 1.0, 10.83, &ll));
  EXPECT_EQ(ll, 0.0);
  EXPECT_EQ(g.x(3), -50.0);
  GaussianState o = s;
  o.x.head<3>().setZero();
  EXPECT_FALSE(Updater::update_range_rate(o, -60, 1.0, 10.83));
  EXPECT_FALSE(Updater::update_range_rate(o = s, -60, 0.0, 10.83));
  EXPECT_FALSE(Updater::update_range_rate(o = s, std::nan(""), 1.0, 10.83));
  // Across the line of sight the rate depends on the position through (v - h u) / r: an
  // east velocity makes the rate sensitive to the east position.
  GaussianState c = s;
  c.x(4) = 30;
  GaussianState cu = c;
  ASSERT_TRUE(Updater::update_range_rate(cu, -50, 1.0, 10.83));
  EXPECT_LT(cu.P(1, 1), c.P(1, 1));
}

TEST(RangeRate, PlotValidation) {
  RadarPlotInput p;
  p.t_ns = 1;
  p.range_m = 1000;
  p.range_sigma_m = 10;
  p.azimuth_sigma_rad = p.elevation_sigma_rad = 0.03;
  EXPECT_TRUE(validate_plot(p, 10, 10000));  // no rate: fine
  p.range_rate_mps = -80;
  p.range_rate_sigma_mps = 1;
  EXPECT_TRUE(validate_plot(p, 10, 10000));
  std::string cls;
  p.range_rate_mps = 700;
  const Status s = validate_plot(p, 10, 10000, &cls);
  EXPECT_FALSE(s);
  EXPECT_NE(s.reason.find("range rate"), std::string::npos);
  EXPECT_EQ(cls, "range_rate");
  p.range_rate_mps = -80;
  p.range_rate_sigma_mps = std::nan("");
  EXPECT_FALSE(validate_plot(p, 10, 10000, &cls));
  EXPECT_EQ(cls, "sigma");
}

TEST(Imm, MixingWeighsTheModesByTheirSwitchingProbabilities) {
  // Two identical models, modes 10 m apart in north: the mixing alone separates them. Mode j
  // starts from x0_j = sum_i mu_i|j x_i, and the combined prediction keeps the mean of the
  // mixture: 10 m x P(mode 2) = 2 m north.
  const WhiteJerkModel m(0.2);
  const Imm imm({&m, &m}, {10.0, 4.0}, {0.8, 0.2});
  const NavHistory nav = level_nav(kT0, kT0 + 2'000'000'000LL);
  GaussianState a;
  a.t_ns = kT0;
  a.x.setZero();
  a.x(0) = 3000;
  a.P = Mat9::Identity();
  GaussianState b = a;
  b.x(0) = 3010;
  ImmState s;
  s.modes = {a, b};
  s.mu = {0.8, 0.2};
  s.combined = a;
  s.combined.x(0) = 3002;
  const int64_t t = kT0 + 1'000'000'000LL;
  const ImmState p = imm.predict(s, t, nav);
  const Eigen::MatrixXd pi = imm.switching(1.0);
  for (int j = 0; j < 2; ++j) {
    const double c = pi(0, j) * 0.8 + pi(1, j) * 0.2;
    EXPECT_NEAR(p.mu[std::size_t(j)], c, 1e-12);
    const double mu2 = pi(1, j) * 0.2 / c;  // P(was mode 2 | is mode j)
    EXPECT_NEAR(p.modes[std::size_t(j)].x(0), 3000 + 10 * mu2, 1e-9);
  }
  EXPECT_NEAR(p.combined.x(0), 3002, 1e-9);
  // The spread of the means enters the combined covariance: 10^2 * 0.8 * 0.2 = 16 m^2.
  const GaussianState one = Predictor(m).predict(a, t, nav);
  EXPECT_NEAR(p.combined.P(0, 0), one.P(0, 0) + 16.0, 1e-9);
}

namespace {
/// Own-ship north at 40 m/s, level; an intruder 2.5 km ahead flying west at 50 m/s: straight
/// for 40 s, a level 3 m/s^2 turn to the right for 20 s, then straight again. Returns the
/// manoeuvre-mode probability and the position error of the firm track, once per scan.
struct ManeuverRun {
  std::vector<double> p_maneuver, pos_err;  // index = scan (second)
};
ManeuverRun fly_maneuver(const TrackerConfig& cfg, uint32_t seed) {
  Tracker tr(cfg);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 1);
  const double sr = 10, sa = deg_to_rad(0.5);
  Vec3 own(0, 0, 0), own_v(40, 0, 0), p(2500, 1500, -100), v(0, -50, 0);
  ManeuverRun out;
  int64_t t = kT0;
  NavSample s0;
  s0.t_ns = t;
  s0.velocity_ned_mps = own_v;
  s0.position_ned_m = own;
  EXPECT_TRUE(tr.add_nav(s0));
  for (int scan = 1; scan <= 100; ++scan) {
    for (int k = 0; k < 50; ++k) {
      const double dt = 0.02, ts = dsaa::core::ns_to_s(t - kT0);
      // Turn to the right: acceleration 3 m/s^2 perpendicular to the velocity.
      const Vec3 a = (ts >= 40 && ts < 60) ? Vec3(Vec3(-v.y(), v.x(), 0).normalized() * 3.0) : Vec3(Vec3::Zero());
      p += v * dt + 0.5 * a * dt * dt;
      v += a * dt;
      own += own_v * dt;
      t += 20'000'000;
      NavSample s;
      s.t_ns = t;
      s.position_ned_m = own;
      s.velocity_ned_mps = own_v;
      EXPECT_TRUE(tr.add_nav(s));
    }
    const dsaa::core::Rae r = dsaa::core::cartesian_to_rae(p - own);
    RadarScanInput in;
    in.scan_id = uint32_t(scan);
    in.t_ns = t;
    in.plots.push_back({uint64_t(scan), t, r.range_m + sr * n(rng), r.azimuth_rad + sa * n(rng),
                        r.elevation_rad + sa * n(rng), sr, sa, sa});
    tr.process_scan(in);
    double pm = std::nan(""), err = std::nan("");
    for (const auto& rep : tr.report(t))
      if (rep.status == TrackStatus::Firm) {
        pm = rep.mode_probability.size() > 1 ? rep.mode_probability[1] : 0.0;
        err = (rep.state.position() - (p - own)).norm();
      }
    out.p_maneuver.push_back(pm);
    out.pos_err.push_back(err);
  }
  return out;
}

TrackerConfig maneuver_config() {
  TrackerConfig c;
  c.bias_min_samples = 1000000;
  c.init_accel_sigma_mps2 = 0.5;
  c.init_velocity_sigma_mps = 50;
  c.init_vertical_velocity_sigma_mps = 5;
  c.motion_model = "imm";
  MotionModelConfig quiet, turn;
  quiet.model = turn.model = "singer";
  quiet.singer_tau_s = 2;
  quiet.singer_sigma_accel_mps2 = 0.5;
  quiet.mean_sojourn_s = 30;
  turn.singer_tau_s = 5;
  turn.singer_sigma_accel_mps2 = 4;
  turn.mean_sojourn_s = 10;
  c.imm_modes = {quiet, turn};
  return c;
}

double mean_over(const std::vector<double>& v, int from, int to) {
  double s = 0;
  int n = 0;
  for (int i = from; i < to; ++i)
    if (std::isfinite(v[std::size_t(i)])) {
      s += v[std::size_t(i)];
      ++n;
    }
  return n ? s / n : std::nan("");
}
double rms_over(const std::vector<double>& v, int from, int to) {
  std::vector<double> sq;
  for (int i = from; i < to; ++i) sq.push_back(v[std::size_t(i)] * v[std::size_t(i)]);
  return std::sqrt(mean_over(sq, 0, int(sq.size())));
}
}  // namespace

TEST(Imm, ManeuverModeRisesInTheTurnAndTheImmFollowsItBetter) {
  const TrackerConfig imm = maneuver_config();
  TrackerConfig quiet_only = imm;  // the quiet mode alone
  quiet_only.motion_model = "singer";
  quiet_only.singer_tau_s = 2;
  quiet_only.singer_sigma_accel_mps2 = 0.5;
  TrackerConfig turn_only = imm;   // the manoeuvring mode alone
  turn_only.motion_model = "singer";
  turn_only.singer_tau_s = 5;
  turn_only.singer_sigma_accel_mps2 = 4;
  double p_straight = 0, p_turn = 0, p_after = 0;
  double e_imm_turn = 0, e_quiet_turn = 0, e_imm_straight = 0, e_turn_straight = 0;
  const int runs = 6;
  for (uint32_t seed = 1; seed <= uint32_t(runs); ++seed) {
    const ManeuverRun a = fly_maneuver(imm, seed), q = fly_maneuver(quiet_only, seed), m = fly_maneuver(turn_only, seed);
    p_straight += mean_over(a.p_maneuver, 15, 40) / runs;  // scans 16-40: straight, converged
    p_turn += mean_over(a.p_maneuver, 45, 60) / runs;      // the turn, 5 s after it began
    p_after += mean_over(a.p_maneuver, 80, 100) / runs;    // straight again, 20 s after it ended
    e_imm_turn += rms_over(a.pos_err, 42, 62) / runs;
    e_quiet_turn += rms_over(q.pos_err, 42, 62) / runs;
    e_imm_straight += rms_over(a.pos_err, 15, 40) / runs;
    e_turn_straight += rms_over(m.pos_err, 15, 40) / runs;
  }
  std::printf("manoeuvre-mode probability: straight %.3f, turn %.3f, after %.3f\n", p_straight, p_turn, p_after);

  std::printf("position RMS in the turn: IMM %.1f m, quiet model alone %.1f m; straight: IMM %.1f m, "
              "manoeuvring model alone %.1f m\n", e_imm_turn, e_quiet_turn, e_imm_straight, e_turn_straight);
  // A 3 m/s^2 turn moves the intruder 1.5 m off the quiet prediction in a 1 s scan, against
  // 22 m of plot noise across the line of sight: the evidence builds over several scans, and
  // the probability settles near 0.4 in the turn (4x the straight-line value), not at 1.
  EXPECT_LT(p_straight, 0.15);
  EXPECT_GT(p_turn, 0.3);
  EXPECT_GT(p_turn, 3 * p_straight);
  EXPECT_LT(p_after, 0.15);
  EXPECT_LT(e_imm_turn, 0.8 * e_quiet_turn);       // the quiet model lags the turn
  EXPECT_LT(e_imm_straight, 0.9 * e_turn_straight); // the manoeuvring model is noisy on a straight line
}

// The heading split (TrackerConfig::heading_white_sigma_deg): the white part in R, the
// correlated part in the reported covariance, the drift as a walk of the line of sight.
TEST(HeadingSplit, NavHistoryGivesTheWhitePartAndTheCorrelatedRest) {
  NavHistory nav(10.0, 0.25);
  NavSample s;
  s.t_ns = kT0;
  s.attitude.sigma_rad = Vec3(deg_to_rad(0.224), deg_to_rad(0.141), deg_to_rad(0.01));
  ASSERT_TRUE(nav.add(s));
  Attitude a;
  Vec3 corr;
  ASSERT_TRUE(nav.attitude_at(kT0, a));
  EXPECT_EQ((a.sigma_rad - s.attitude.sigma_rad).norm(), 0.0);  // no split: all of it is white
  ASSERT_TRUE(nav.correlated_attitude_sigma_at(kT0, corr));
  EXPECT_EQ(corr.norm(), 0.0);
  EXPECT_FALSE(nav.splits_attitude_sigma());
  nav.set_white_heading_sigma(deg_to_rad(0.02));
  ASSERT_TRUE(nav.attitude_at(kT0, a));
  EXPECT_NEAR(a.sigma_rad(0), deg_to_rad(0.02), 1e-15);
  EXPECT_EQ(a.sigma_rad(1), s.attitude.sigma_rad(1));  // pitch and roll stay whole
  EXPECT_EQ(a.sigma_rad(2), s.attitude.sigma_rad(2));
  ASSERT_TRUE(nav.correlated_attitude_sigma_at(kT0, corr));
  EXPECT_NEAR(corr(0), deg_to_rad(std::sqrt(0.224 * 0.224 - 0.02 * 0.02)), 1e-12);
  EXPECT_EQ(corr(1), 0.0);
  EXPECT_EQ(corr(2), 0.0);
  nav.set_white_heading_sigma(deg_to_rad(0.5));  // above the navigation's sigma: all white
  ASSERT_TRUE(nav.correlated_attitude_sigma_at(kT0, corr));
  EXPECT_EQ(corr.norm(), 0.0);
  EXPECT_FALSE(nav.correlated_attitude_sigma_at(kT0 + 5'000'000'000LL, corr));  // out of reach
}

TEST(HeadingSplit, TheCorrelatedErrorTurnsPositionAndVelocityTogether) {
  // Intruder 2000 m north closing at 40 m/s: a heading error moves the position east by 2000
  // sigma and the velocity west by 40 sigma, fully correlated; pitch moves them up / down.
  const AttitudeFrame f{Attitude{}};
  const double sh = deg_to_rad(0.2), sp = deg_to_rad(0.1);
  GaussianState s;
  s.x << 2000, 0, 0, -40, 0, 0, 0, 0, 0;
  s.P = Mat9::Identity();
  const Mat9 before = s.P;
  add_attitude_error(s, f, Vec3(sh, sp, 0));
  const Mat9 d = s.P - before;
  EXPECT_NEAR(d(1, 1), std::pow(2000 * sh, 2), 1e-9);
  EXPECT_NEAR(d(4, 4), std::pow(40 * sh, 2), 1e-9);
  EXPECT_NEAR(d(1, 4), -2000 * 40 * sh * sh, 1e-9);  // the same rotation: correlation -1
  EXPECT_NEAR(d(2, 2), std::pow(2000 * sp, 2), 1e-9);
  EXPECT_NEAR(d(0, 0), 0.0, 1e-12);  // along the line of sight nothing
  EXPECT_EQ(d.bottomRows<3>().norm() + d.rightCols<3>().norm(), 0.0);  // acceleration untouched
  EXPECT_EQ(Eigen::LLT<Mat9>(s.P).info(), Eigen::Success);
}

TEST(HeadingSplit, TheDriftWalksThePredictionHorizontallyAcrossTheLineOfSight) {
  const WhiteJerkModel m(0.5);
  const NavHistory nav = level_nav(kT0, kT0 + 10'000'000'000LL);
  GaussianState s;
  s.t_ns = kT0;
  s.x << 3000, 0, -400, 0, 0, 0, 0, 0, 0;  // north and 400 m up
  s.P = Mat9::Identity();
  Predictor plain(m), walk(m);
  const double psd = 2 * std::pow(deg_to_rad(0.1), 2) / 20.0;
  walk.set_angle_walk_psd(psd);
  const int64_t t1 = kT0 + 2'000'000'000LL;
  const GaussianState a = plain.predict(s, t1, nav), b = walk.predict(s, t1, nav);
  const Mat9 d = b.P - a.P;
  const double across = psd * 3000.0 * 3000.0 * 2.0;  // the horizontal range turns, east
  EXPECT_NEAR(d(1, 1), across, 1e-9 * across);
  EXPECT_NEAR(d.norm(), across, 1e-9 * across);  // nothing north, nothing vertical
  EXPECT_EQ((a.x - b.x).norm(), 0.0);
  // predict_position (gating) equals predict's position block.
  Vec3 p;
  Mat3 pp;
  walk.predict_position(s, t1, nav, p, pp);
  EXPECT_LT((pp - b.P.topLeftCorner<3, 3>()).norm(), 1e-9);
}
