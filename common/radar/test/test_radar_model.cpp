#include <gtest/gtest.h>

#include <cmath>

#include "dsaa/config/config.hpp"
#include "dsaa/core/stats.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/radar/radar_model.hpp"

using namespace dsaa;
using namespace dsaa::radar;
using core::deg_to_rad;
using core::Vec3;

namespace {

constexpr int64_t kT0 = 1'000'000'000LL;  // 1 s, any positive time

RadarModelConfig no_clutter() {
  RadarModelConfig c;
  c.clutter_plots_per_scan = 0;
  return c;
}

// A target placed at BRF range/azimuth/elevation from a level own-ship heading north at the
// origin (BRF = NED then).
Target target_at(double r, double az, double el, uint32_t id = 1) {
  Target t;
  t.id = id;
  t.position_ned_m = core::rae_to_cartesian({r, az, el});
  return t;
}

}  // namespace

// Pd = exp(-T / (1 + s)), T = -ln(1e-6) = 13.8155, s50 = T / ln 2 - 1 = 18.9316 (hand values).
TEST(RadarModel, DetectionProbabilityCurve) {
  RadarModel m(no_clutter(), 1);
  EXPECT_NEAR(m.detection_probability(5000, 1.0), 0.5, 1e-12);
  EXPECT_NEAR(m.detection_probability(2500, 1.0), 0.955558, 1e-6);
  EXPECT_NEAR(m.detection_probability(8000, 1.0), 0.028647, 1e-6);
  EXPECT_NEAR(m.detection_probability(10000, 1.0), 0.0017855, 1e-6);
  EXPECT_NEAR(m.mean_snr(5000, 1.0), 18.931569, 1e-5);
  // Radar equation R^4: 16x the RCS is detected as well at twice the range.
  EXPECT_NEAR(m.detection_probability(10000, 16.0), 0.5, 1e-12);
  // Monotone falling with range; zero outside [min_range, max_range].
  double last = 1.0;
  for (double r = 100; r <= 10000; r += 100) {
    const double pd = m.detection_probability(r, 1.0);
    EXPECT_LE(pd, last);
    last = pd;
  }
  EXPECT_EQ(m.detection_probability(40, 1.0), 0.0);
  EXPECT_EQ(m.detection_probability(10001, 100.0), 0.0);
  EXPECT_EQ(m.detection_probability(std::nan(""), 1.0), 0.0);
}

// The simulated detector reproduces the analytic Pd (binomial 4-sigma bounds).
TEST(RadarModel, EmpiricalPdMatchesCurve) {
  RadarModel m(no_clutter(), 2);
  const Ownship own;
  for (double r : {2500.0, 5000.0, 7000.0}) {
    const int n = 20000;
    int hits = 0;
    for (int i = 0; i < n; ++i) hits += m.observe(own, target_at(r, 0.1, 0.0), kT0).has_value() ? 1 : 0;
    const double pd = m.detection_probability(r, 1.0);
    const double tol = 4.0 * std::sqrt(pd * (1 - pd) / n) + 1e-3;
    EXPECT_NEAR(static_cast<double>(hits) / n, pd, tol) << "range " << r;
  }
}

// Errors against truth: mean ~0 and sigma within 5 % of the configured figures.
TEST(RadarModel, MeasurementErrorStatistics) {
  RadarModel m(no_clutter(), 3);
  const auto& c = m.config();
  Ownship own;
  own.heading_rad = deg_to_rad(30);
  own.pitch_rad = deg_to_rad(5);
  own.roll_rad = deg_to_rad(-10);
  own.velocity_ned_mps = Vec3(40, 20, 0);
  const core::Mat3 brf_to_ned = core::m321(own.heading_rad, own.pitch_rad, own.roll_rad).transpose();
  core::RunningStats er, ea, ee, erd;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    // Truth range spread over many 20 m cells so quantisation error is uniform.
    const double r = 1000.0 + 0.0537 * i;
    const double az = deg_to_rad(-60.0 + 0.006 * i), el = deg_to_rad(-5.0 + 0.0005 * i);
    Target t;
    t.position_ned_m = brf_to_ned * core::rae_to_cartesian({r, az, el});
    t.velocity_ned_mps = Vec3(-50, 10, 2);
    const auto g = RadarModel::geometry(own, t);
    ASSERT_NEAR(g.rae.range_m, r, 1e-6);
    ASSERT_NEAR(g.rae.azimuth_rad, az, 1e-9);
    ASSERT_NEAR(g.rae.elevation_rad, el, 1e-9);
    const auto p = m.observe(own, t, kT0);
    if (!p) continue;
    er.add(p->range_m - r);
    ea.add(core::angle_diff(p->azimuth_rad, az));
    ee.add(p->elevation_rad - el);
    erd.add(p->range_rate_mps - g.range_rate_mps);
    EXPECT_DOUBLE_EQ(p->range_sigma_m, c.range_sigma_m());
    EXPECT_DOUBLE_EQ(p->azimuth_sigma_rad, deg_to_rad(1.7));
  }
  ASSERT_GT(er.count(), 19000u);  // Pd ~ 0.9996 at 1-2 km
  const double k = 4.0 / std::sqrt(static_cast<double>(er.count()));
  EXPECT_NEAR(er.mean(), 0.0, k * 7.64);
  EXPECT_NEAR(er.stddev(), std::sqrt(25.0 + 400.0 / 12.0), 0.05 * 7.64);  // 7.64 m by hand
  EXPECT_NEAR(ea.mean(), 0.0, k * deg_to_rad(1.7));
  EXPECT_NEAR(ea.stddev(), deg_to_rad(1.7), 0.05 * deg_to_rad(1.7));
  EXPECT_NEAR(ee.mean(), 0.0, k * deg_to_rad(1.7));
  EXPECT_NEAR(ee.stddev(), deg_to_rad(1.7), 0.05 * deg_to_rad(1.7));
  EXPECT_NEAR(erd.mean(), 0.0, k * 1.0);
  EXPECT_NEAR(erd.stddev(), 1.0, 0.05);
}

// Range rate by hand: head-on closure of 100 m/s + 50 m/s along the line of sight.
TEST(RadarModel, RangeRateGeometry) {
  Ownship own;
  own.velocity_ned_mps = Vec3(50, 0, 0);
  Target t;
  t.position_ned_m = Vec3(3000, 0, 0);
  t.velocity_ned_mps = Vec3(-100, 30, 0);
  const auto g = RadarModel::geometry(own, t);
  EXPECT_NEAR(g.range_rate_mps, -150.0, 1e-12);
  // Heading east: a target due east is dead ahead in BRF.
  own.heading_rad = deg_to_rad(90);
  t.position_ned_m = Vec3(0, 2000, -100);
  const auto g2 = RadarModel::geometry(own, t);
  EXPECT_NEAR(g2.rae.azimuth_rad, 0.0, 1e-12);
  EXPECT_NEAR(g2.rae.elevation_rad, std::atan2(100.0, 2000.0), 1e-12);
}

TEST(RadarModel, FieldOfRegardLimits) {
  RadarModel m(no_clutter(), 4);
  EXPECT_TRUE(m.in_field_of_regard(deg_to_rad(109.9), deg_to_rad(14.9)));
  EXPECT_TRUE(m.in_field_of_regard(deg_to_rad(-109.9), deg_to_rad(-14.9)));
  EXPECT_FALSE(m.in_field_of_regard(deg_to_rad(110.1), 0));
  EXPECT_FALSE(m.in_field_of_regard(0, deg_to_rad(-15.1)));
  const Ownship own;
  int inside = 0, outside = 0;
  for (int i = 0; i < 200; ++i) {
    inside += m.observe(own, target_at(1000, deg_to_rad(109.5), deg_to_rad(14.5)), kT0).has_value();
    outside += m.observe(own, target_at(1000, deg_to_rad(110.5), 0), kT0).has_value();
    outside += m.observe(own, target_at(1000, deg_to_rad(-110.5), 0), kT0).has_value();
    outside += m.observe(own, target_at(1000, 0, deg_to_rad(15.5)), kT0).has_value();
    outside += m.observe(own, target_at(1000, 0, deg_to_rad(-15.5)), kT0).has_value();
    outside += m.observe(own, target_at(30, 0, 0), kT0).has_value();      // blind range
    outside += m.observe(own, target_at(10500, 0, 0), kT0).has_value();   // beyond max range
  }
  EXPECT_GT(inside, 190);
  EXPECT_EQ(outside, 0);
  // The FOR is in BRF: pitched up 10 deg, a target 20 deg above the NED horizon is at 10 deg.
  Ownship pitched;
  pitched.pitch_rad = deg_to_rad(10);
  int seen = 0;
  for (int i = 0; i < 50; ++i) seen += m.observe(pitched, target_at(1000, 0, deg_to_rad(20)), kT0).has_value();
  EXPECT_GT(seen, 45);
}

// Clutter: Poisson mean 2 exp(-h / 300) at h = 100 m -> 1.4331; plots on the ground, in FOR.
TEST(RadarModel, ClutterCountAndPlacement) {
  RadarModel m(RadarModelConfig{}, 5);
  Ownship own;
  own.height_agl_m = 100;
  own.velocity_ned_mps = Vec3(30, 0, 0);
  EXPECT_NEAR(m.clutter_mean(100), 1.4330626, 1e-6);
  core::RunningStats count;
  core::RunningStats elevation;
  for (int scan = 0; scan < 5000; ++scan) {
    const auto plots = m.clutter(own, kT0);
    count.add(static_cast<double>(plots.size()));
    for (const Plot& p : plots) {
      elevation.add(p.elevation_rad);
      // On the ground: at most 3 km away from 100 m up is below -1.9 deg, plus angle noise.
      EXPECT_LT(p.elevation_rad, deg_to_rad(-1.9 + 5 * 1.7));
      EXPECT_LE(std::abs(p.azimuth_rad), deg_to_rad(110) + 5 * deg_to_rad(1.7));
      EXPECT_LE(p.range_m, 3000 + 40.0);
      EXPECT_GE(p.range_m, 100.0 / std::sin(deg_to_rad(15)) - 40.0);
      EXPECT_LE(p.range_rate_mps, 30.0 + 5.0);  // stationary ground: |rr| <= own speed
    }
  }
  EXPECT_NEAR(count.mean(), 1.4330626, 4 * std::sqrt(1.4330626 / 5000));
  EXPECT_NEAR(count.variance(), 1.4330626, 0.1);  // Poisson: variance = mean
  EXPECT_LT(elevation.mean(), deg_to_rad(-1.9));
  own.height_agl_m = 3500;  // clutter range 3 km can not reach the ground
  for (int i = 0; i < 100; ++i) EXPECT_TRUE(m.clutter(own, kT0).empty());
}

TEST(RadarModel, SeededAndReproducible) {
  Scene s;
  s.time_ns = kT0;
  s.ownship.height_agl_m = 50;
  for (uint32_t i = 0; i < 5; ++i) s.targets.push_back(target_at(1000 + 900 * i, 0.3 * i - 0.6, 0.02, i + 1));
  RadarModel a(RadarModelConfig{}, 99), b(RadarModelConfig{}, 99), c(RadarModelConfig{}, 100);
  bool any_difference = false;
  for (int k = 0; k < 20; ++k) {
    s.time_ns += 1'000'000'000;
    const auto pa = a.snapshot_scan(s), pb = b.snapshot_scan(s), pc = c.snapshot_scan(s);
    ASSERT_EQ(pa.plots.size(), pb.plots.size());
    for (std::size_t i = 0; i < pa.plots.size(); ++i) {
      EXPECT_EQ(pa.plots[i].range_m, pb.plots[i].range_m);
      EXPECT_EQ(pa.plots[i].azimuth_rad, pb.plots[i].azimuth_rad);
    }
    if (pa.plots.size() != pc.plots.size() ||
        (!pa.plots.empty() && pa.plots[0].azimuth_rad != pc.plots[0].azimuth_rad)) {
      any_difference = true;
    }
  }
  EXPECT_TRUE(any_difference);
}

// The beam sweeps once per scan: at 50 Hz truth over 10.5 s there are 10 scans, each with at
// most one plot per target, time-stamped when the beam crossed the target.
TEST(RadarModel, ScanSweepOnePlotPerTargetPerScan) {
  RadarModelConfig cfg = no_clutter();
  RadarModel m(cfg, 6);
  Scene s;
  s.targets = {target_at(1500, 0.0, 0.0, 7), target_at(2000, deg_to_rad(-100), 0.0, 8)};
  std::vector<PlotBatch> scans;
  for (int i = 0; i <= 525; ++i) {
    s.time_ns = kT0 + static_cast<int64_t>(i) * 20'000'000;
    if (auto b = m.update(s)) {
      EXPECT_EQ(m.last_tags().size(), b->plots.size());
      scans.push_back(*b);
    }
  }
  ASSERT_EQ(scans.size(), 10u);
  int plots7 = 0;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    const PlotBatch& b = scans[k];
    EXPECT_EQ(b.scan_id, k + 1);
    EXPECT_EQ(b.scan_start_ns, kT0 + static_cast<int64_t>(k) * 1'000'000'000);
    EXPECT_EQ(b.scan_end_ns, b.scan_start_ns + 1'000'000'000);
    EXPECT_LE(b.plots.size(), 2u);
    for (const Plot& p : b.plots) {
      // Azimuth 0 is crossed half-way through the sweep, -100 deg after 10/220 of it.
      const bool is7 = std::abs(p.range_m - 1500) < 60;
      const double frac = is7 ? 0.5 : 10.0 / 220.0;
      EXPECT_NEAR(static_cast<double>(p.sample_time_ns - b.scan_start_ns), frac * 1e9, 20'000'001.0);
      plots7 += is7;
    }
  }
  EXPECT_GE(plots7, 9);
  // Time going backwards is ignored.
  s.time_ns = kT0;
  EXPECT_FALSE(m.update(s).has_value());
}

// Two targets in one 20 m range cell and within the beamwidth give one plot; 10 deg apart, two.
TEST(RadarModel, UnresolvedTargetsMerge) {
  RadarModelConfig cfg = no_clutter();
  cfg.range_noise_sigma_m = 0;
  cfg.azimuth_sigma_rad = cfg.elevation_sigma_rad = deg_to_rad(0.01);
  RadarModel m(cfg, 7);
  Scene close, apart;
  close.time_ns = apart.time_ns = kT0;
  close.targets = {target_at(1005, 0.0, 0.0, 1), target_at(1008, deg_to_rad(1.0), 0.0, 2)};
  apart.targets = {target_at(1005, 0.0, 0.0, 1), target_at(1008, deg_to_rad(10.0), 0.0, 2)};
  int close_plots = 0, apart_plots = 0;
  for (int i = 0; i < 50; ++i) {
    close_plots += static_cast<int>(m.snapshot_scan(close).plots.size());
    apart_plots += static_cast<int>(m.snapshot_scan(apart).plots.size());
  }
  EXPECT_EQ(close_plots, 50);
  EXPECT_EQ(apart_plots, 100);
}

TEST(RadarModel, ConfigFromYaml) {
  const auto c = config::Config::from_string(
      "azimuth_sigma_deg: 2.0\nscan_period_s: 0.5\npd50_range_m: 4000\nclutter_plots_per_scan: 0\n", "radar.yaml");
  const auto r = RadarModelConfig::from_config(c);
  EXPECT_NEAR(r.azimuth_sigma_rad, deg_to_rad(2.0), 1e-15);
  EXPECT_EQ(r.scan_period_s, 0.5);
  EXPECT_EQ(r.pd50_range_m, 4000);
  EXPECT_NEAR(r.elevation_sigma_rad, deg_to_rad(1.7), 1e-15);  // default
  try {
    RadarModelConfig::from_config(config::Config::from_string("scan_period_s: -1\n", "radar.yaml"));
    FAIL() << "negative scan period accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("scan_period_s"), std::string::npos) << e.what();
  }
  EXPECT_THROW(RadarModelConfig::from_config(config::Config::from_string("scan_perod_s: 1\n", "radar.yaml")),
               config::ConfigError);
  EXPECT_THROW(RadarModelConfig::from_config(config::Config::from_string("min_range_m: 500\nmax_range_m: 400\n", "r")),
               config::ConfigError);
  for (const char* bad_yaml : {"azimuth_sigma_deg: 0\n", "azimuth_sigma_deg: .nan\n", "elevation_limit_deg: 95\n",
                               "beamwidth_deg: -1\n"}) {
    try {
      RadarModelConfig::from_config(config::Config::from_string(bad_yaml, "radar.yaml"));
      FAIL() << "accepted " << bad_yaml;
    } catch (const config::ConfigError& e) {
      const std::string key = std::string(bad_yaml).substr(0, std::string(bad_yaml).find(':'));
      EXPECT_NE(std::string(e.what()).find("key '" + key + "'"), std::string::npos) << e.what();
    }
  }
  RadarModelConfig bad;
  bad.azimuth_sigma_rad = std::nan("");
  EXPECT_THROW(RadarModel(bad, 1), std::invalid_argument);
}

// Every plot the model makes passes the protocol's own validation (encode() would throw).
TEST(RadarModel, PlotsAreValidProtocolMessages) {
  RadarModel m(RadarModelConfig{}, 8);
  Scene s;
  s.ownship.height_agl_m = 20;
  s.ownship.velocity_ned_mps = Vec3(50, 0, 0);
  for (uint32_t i = 0; i < 40; ++i) {
    Target t = target_at(60 + 250 * i, deg_to_rad(-110 + 5.5 * i), deg_to_rad(-15 + 0.75 * i), i + 1);
    t.velocity_ned_mps = Vec3(-550, 0, 0);
    s.targets.push_back(t);
  }
  for (int k = 0; k < 50; ++k) {
    s.time_ns = kT0 + k * 1'000'000'000LL;
    const PlotBatch b = m.snapshot_scan(s);
    EXPECT_EQ(validate(b), "");
    EXPECT_NO_THROW(encode(b, 1));
  }
}
