// The avoidance chain's inputs, shared by the service and the batch: config block, own-ship
// kinematics, tracks -> intruders, the nominal-path memory.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "dsaa/avoid/avoidance_inputs.hpp"
#include "dsaa/config/config.hpp"
#include "dsaa/core/units.hpp"

using namespace dsaa;
using namespace dsaa::avoid;

namespace {
TrackInput track(uint64_t id, tracking::TrackStatus s, const Vec3& p, const Vec3& v) {
  TrackInput t;
  t.id = id;
  t.status = s;
  t.rel_position_ned_m = p;
  t.rel_velocity_ned_mps = v;
  t.rel_covariance = Mat6::Identity() * 4.0;
  return t;
}
}  // namespace

TEST(AvoidanceInputs, ConfigBlockReadsEveryKeyAndRefusesUnknownOnes) {
  const auto c = config::Config::from_string(
      "rate_hz: 5\nmode: advisory\nalerting_config: /abs/DO_365B.conf\nstale_after_s: 0.5\nstale_release_s: 3\n"
      "min_track_status: firm\n");
  const auto a = load_avoidance_service_config(c);
  EXPECT_DOUBLE_EQ(a.rate_hz, 5);
  EXPECT_EQ(a.mode, "advisory");
  EXPECT_EQ(a.alerting_config_path, "/abs/DO_365B.conf");
  EXPECT_DOUBLE_EQ(a.stale_after_s, 0.5);
  EXPECT_DOUBLE_EQ(a.stale_release_s, 3);
  EXPECT_FALSE(a.coasting_ok);
  EXPECT_TRUE(load_avoidance_service_config(config::Config::from_string("{}")).coasting_ok);
  EXPECT_THROW(load_avoidance_service_config(config::Config::from_string("min_track_stat: firm\n")), config::ConfigError);
  EXPECT_THROW(load_avoidance_service_config(config::Config::from_string("rate_hz: 500\n")), config::ConfigError);
}

TEST(AvoidanceInputs, RelativeAlertingConfigResolvesAgainstTheConfigFile) {
  const auto dir = std::filesystem::temp_directory_path() / ("dsaa_avoid_inputs_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = (dir / "avoidance.yaml").string();
  std::FILE* f = std::fopen(file.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("avoidance:\n  alerting_config: daidalus/x.conf\n", f);
  std::fclose(f);
  const auto a = load_avoidance_service_config(config::Config::load_file(file).child("avoidance"));
  EXPECT_EQ(a.alerting_config_path, (dir / "daidalus/x.conf").string());
}

TEST(AvoidanceInputs, OwnKinematicsFromVelocity) {
  const auto k = own_kinematics(12.5, {1, 2, -1000}, {30, 30, -3}, 0.8, 0.05, -0.1);
  EXPECT_DOUBLE_EQ(k.time_s, 12.5);
  EXPECT_NEAR(k.speed_mps, std::sqrt(30 * 30 * 2 + 9.0), 1e-12);
  EXPECT_NEAR(k.track_rad, M_PI / 4, 1e-12);
  EXPECT_NEAR(k.flight_path_rad, std::atan2(3.0, std::hypot(30.0, 30.0)), 1e-12);
  EXPECT_DOUBLE_EQ(k.heading_rad, 0.8);
  const auto west = own_kinematics(0, {0, 0, 0}, {0, -10, 0}, 0, 0, 0);
  EXPECT_NEAR(west.track_rad, 1.5 * M_PI, 1e-12);  // wrapped to [0, 2 pi)
}

TEST(AvoidanceInputs, TracksBecomeAbsoluteIntrudersFirmAndCoastingOnly) {
  const auto own = own_kinematics(0, {100, 200, -1000}, {40, 0, 0}, 0, 0, 0);
  std::vector<TrackInput> tracks = {
      track(1, tracking::TrackStatus::Firm, {2000, 0, 0}, {-80, 0, 0}),
      track(2, tracking::TrackStatus::Coasting, {3000, 100, 0}, {-60, 0, 0}),
      track(3, tracking::TrackStatus::Tentative, {1000, 0, 0}, {-60, 0, 0}),
      track(4, tracking::TrackStatus::Deleted, {1000, 0, 0}, {-60, 0, 0}),
      track(5, tracking::TrackStatus::Firm, {core::kNaN, 0, 0}, {-60, 0, 0}),
  };
  tracks[1].rel_covariance(0, 0) = core::kNaN;
  const auto all = intruders_from_tracks(own, tracks, true);
  ASSERT_EQ(all.intruders.size(), 2u);
  EXPECT_EQ(all.not_finite, 1u);
  EXPECT_EQ(all.intruders[0].id, 1u);
  EXPECT_TRUE(all.intruders[0].position_ned_m.isApprox(Vec3(2100, 200, -1000)));
  EXPECT_TRUE(all.intruders[0].velocity_ned_mps.isApprox(Vec3(-40, 0, 0)));
  EXPECT_DOUBLE_EQ(all.intruders[0].covariance(0, 0), 4.0);
  EXPECT_TRUE(all.intruders[1].covariance.isZero());  // non-finite covariance: used without it
  const auto firm = intruders_from_tracks(own, tracks, false);
  ASSERT_EQ(firm.intruders.size(), 1u);
  EXPECT_EQ(firm.intruders[0].id, 1u);
}

TEST(AvoidanceInputs, TheNominalReferencesAreThoseBeforeTheEscape) {
  AvoidanceStep step(default_daidalus_config(), autopilot::AutopilotLimits{}, AvoidanceConfig{});
  EXPECT_FALSE(step.nominal().has_value());
  // Own-ship north at 50 m/s; a head-on intruder at the same altitude closing at 100 m/s.
  Vec3 own_p(0, 0, -1000);
  const Vec3 own_v(50, 0, 0);
  Vec3 in_p(6000, 0, -1000);
  const Vec3 in_v(-50, 0, 0);
  bool escaped = false;
  autopilot::ReferenceSignals before{};
  for (int k = 0; k < 400 && !escaped; ++k) {
    const double t = 0.1 * k;
    // After the escape starts the own-ship turns: its current references differ from the nominal.
    const auto own = own_kinematics(t, own_p, own_v, 0, 0, 0);
    Intruder in;
    in.id = 7;
    in.position_ned_m = in_p;
    in.velocity_ned_mps = in_v;
    const Decision d = step.update(t, own, NAN, {in});
    ASSERT_TRUE(step.nominal().has_value());
    if (d.active) {
      escaped = true;
      before = *step.nominal();
    }
    own_p += own_v * 0.1;
    in_p += in_v * 0.1;
  }
  ASSERT_TRUE(escaped) << "the head-on intruder never triggered an escape";
  EXPECT_NEAR(before.speed_mps, 50, 1e-9);
  EXPECT_NEAR(before.track_rad, 0, 1e-9);
  // During the escape the own-ship flies east: the nominal stays north.
  const auto turned = own_kinematics(50, own_p, Vec3(0, 50, 0), M_PI / 2, 0, 0);
  Intruder in;
  in.id = 7;
  in.position_ned_m = in_p;
  in.velocity_ned_mps = in_v;
  const Decision d = step.update(50, turned, NAN, {in});
  if (d.active) EXPECT_NEAR(step.nominal()->track_rad, 0, 1e-9);
  else EXPECT_NEAR(step.nominal()->track_rad, M_PI / 2, 1e-9);  // released: the current path is nominal again
}
