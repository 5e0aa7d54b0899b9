#include "dsaa/autopilot/ownship_autopilot.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "dsaa/config/config.hpp"
#include "dsaa/core/units.hpp"

using namespace dsaa;
using autopilot::AutopilotLimits;
using autopilot::OwnshipAutopilot;
using autopilot::ReferenceSignals;
using core::Vec3;

namespace {

constexpr double kG = 9.80665;

AutopilotLimits wide_turn_limits() {
  AutopilotLimits l;
  l.max_turn_rate_rad_s = 1.0;  // bank limit dominates
  l.max_bank_rad = core::deg_to_rad(30);
  return l;
}

void run(OwnshipAutopilot& ap, double duration_s, double dt = 0.01) {
  const int n = static_cast<int>(std::lround(duration_s / dt));
  for (int i = 0; i < n; ++i) ap.step(dt);
}

}  // namespace

TEST(OwnshipAutopilot, StraightLevelFlight) {
  OwnshipAutopilot ap;
  ap.reset(0.0, Vec3(0, 0, -1000), Vec3(50, 0, 0));
  run(ap, 10.0);
  EXPECT_NEAR(ap.state().time_s, 10.0, 1e-9);
  EXPECT_NEAR((ap.state().position_ned_m - Vec3(500, 0, -1000)).norm(), 0.0, 1e-6);
  EXPECT_NEAR(ap.state().roll_rad, 0.0, 1e-12);
}

TEST(OwnshipAutopilot, CoordinatedTurnAtBankLimit) {
  // V = 50 m/s, bank 30 deg: omega = g tan30 / V = 0.113243 rad/s, radius V/omega = 441.53 m.
  OwnshipAutopilot ap(wide_turn_limits());
  ap.reset(0.0, Vec3::Zero(), Vec3(50, 0, 0));
  ap.command({50, 0, core::kPi / 2});  // turn right to east
  const double omega = kG * std::tan(core::deg_to_rad(30)) / 50.0;
  const double radius = 50.0 / omega;
  ap.step(0.01);
  EXPECT_NEAR(ap.state().turn_rate_rad_s, omega, 1e-9);
  EXPECT_NEAR(ap.state().roll_rad, core::deg_to_rad(30), 1e-9);
  const double t_turn = (core::kPi / 2) / omega;  // 13.871 s
  run(ap, t_turn + 0.02 - 0.01);
  EXPECT_NEAR(ap.state().track_rad, core::kPi / 2, 1e-12);
  // After the quarter circle the aircraft is at (R, R) plus < 2 steps of eastward flight.
  const Vec3 p = ap.state().position_ned_m;
  EXPECT_NEAR(p.x(), radius, 0.05);
  EXPECT_NEAR(p.y(), radius, 1.1);
  EXPECT_NEAR(ap.state().roll_rad, 0.0, 1e-12);
  EXPECT_NEAR(ap.state().velocity_ned_mps.y(), 50.0, 1e-9);
}

TEST(OwnshipAutopilot, TurnRateLimitAndShortestWay) {
  AutopilotLimits l;  // 6 deg/s dominates bank 30 deg at 50 m/s (6.49 deg/s)
  OwnshipAutopilot ap(l);
  ap.reset(0.0, Vec3::Zero(), Vec3(50 * std::cos(core::deg_to_rad(350)),
                                    50 * std::sin(core::deg_to_rad(350)), 0));
  ap.command({50, 0, core::deg_to_rad(10)});
  ap.step(0.1);
  EXPECT_NEAR(ap.state().turn_rate_rad_s, l.max_turn_rate_rad_s, 1e-12);  // right, the short way
  run(ap, 3.3, 0.1);  // 20 deg at 6 deg/s = 3.33 s: 34 steps, the last one partial
  EXPECT_NEAR(ap.state().track_rad, core::deg_to_rad(10), 1e-9);
  ap.step(0.1);
  EXPECT_NEAR(ap.state().roll_rad, 0.0, 1e-12);
}

TEST(OwnshipAutopilot, ClimbCappedByClimbRate) {
  // V = 50, climb-rate cap 7.5 m/s -> gamma_max = asin(0.15) = 0.150568 rad; gamma rate
  // 2.5/50 = 0.05 rad/s -> ramp 3.0114 s gaining V(1 - cos(gamma_max))/0.05 = 11.32 m; then
  // 7.5 m/s for the rest of 20 s.
  OwnshipAutopilot ap;
  ap.reset(0.0, Vec3::Zero(), Vec3(50, 0, 0));
  ap.command({50, 0.3, 0});
  run(ap, 20.0);
  const double gmax = std::asin(0.15);
  const double t_ramp = gmax / 0.05;
  const double h = 50 * (1 - std::cos(gmax)) / 0.05 + 7.5 * (20.0 - t_ramp);
  EXPECT_NEAR(ap.state().flight_path_rad, gmax, 1e-12);
  EXPECT_NEAR(-ap.state().position_ned_m.z(), h, 0.05);
  EXPECT_NEAR(-ap.state().velocity_ned_mps.z(), 7.5, 1e-9);
  EXPECT_NEAR(ap.state().pitch_rad, gmax, 1e-12);
}

TEST(OwnshipAutopilot, SpeedChangeAtAccelerationLimitAndClamp) {
  OwnshipAutopilot ap;  // accel 1 m/s^2, max 80 m/s
  ap.reset(0.0, Vec3::Zero(), Vec3(50, 0, 0));
  ap.command({60, 0, 0});
  run(ap, 10.0);
  EXPECT_NEAR(ap.state().speed_mps, 60.0, 1e-9);
  EXPECT_NEAR(ap.state().position_ned_m.x(), 550.0, 1e-6);  // 50*10 + 0.5*1*10^2
  ap.command({200, 0, 0});                                   // beyond max_speed 80
  run(ap, 40.0);
  EXPECT_NEAR(ap.state().speed_mps, 80.0, 1e-9);
  ap.command({0, 0, 0});  // below min_speed 25
  run(ap, 80.0);
  EXPECT_NEAR(ap.state().speed_mps, 25.0, 1e-9);
}

TEST(OwnshipAutopilot, ReleaseReturnsToNominal) {
  OwnshipAutopilot ap;
  ap.reset(0.0, Vec3::Zero(), Vec3(0, 50, 0));  // east
  ap.command({50, 0, 0});                      // north
  run(ap, 30.0);
  EXPECT_NEAR(ap.state().track_rad, 0.0, 1e-9);
  EXPECT_TRUE(ap.commanded());
  ap.release();
  EXPECT_FALSE(ap.commanded());
  run(ap, 30.0);
  EXPECT_NEAR(ap.state().track_rad, core::kPi / 2, 1e-9);
}

TEST(OwnshipAutopilot, RouteFollowing) {
  OwnshipAutopilot ap;
  ap.reset(0.0, Vec3(0, 0, -1000), Vec3(50, 0, 0));
  ap.set_route({Vec3(3000, 0, -1000), Vec3(3000, 3000, -1100)}, 50.0, 200.0);
  double min_d = 1e9;
  for (int i = 0; i < 2000 && ap.active_waypoint() < 2; ++i) {
    ap.step(0.1);
    min_d = std::min(min_d, (ap.state().position_ned_m.head<2>() - Vec3(3000, 3000, 0).head<2>())
                                .norm());
  }
  EXPECT_EQ(ap.active_waypoint(), 2u);
  EXPECT_LT(min_d, 200.0);
  EXPECT_NEAR(ap.state().position_ned_m.z(), -1100.0, 15.0);
}

TEST(OwnshipAutopilot, BadInputIsRejected) {
  OwnshipAutopilot ap;
  ap.reset(0.0, Vec3::Zero(), Vec3(50, 0, 0));
  EXPECT_THROW(ap.command({core::kNaN, 0, 0}), std::invalid_argument);
  EXPECT_THROW(ap.command({50, 0, INFINITY}), std::invalid_argument);
  EXPECT_THROW(ap.step(0.0), std::invalid_argument);
  EXPECT_THROW(ap.step(core::kNaN), std::invalid_argument);
  EXPECT_THROW(ap.reset(0.0, Vec3(core::kNaN, 0, 0), Vec3(1, 0, 0)), std::invalid_argument);
  AutopilotLimits bad;
  bad.max_speed_mps = 10;  // below min_speed 25
  EXPECT_THROW(OwnshipAutopilot{bad}, std::invalid_argument);
}

TEST(OwnshipAutopilot, LimitsFromYaml) {
  const auto c = config::Config::from_string(
      "min_speed_mps: 20\nmax_speed_mps: 60\nmax_bank_deg: 25\nmax_climb_rate_mps: 5\n", "ap.yaml");
  const auto l = autopilot::load_limits(c);
  EXPECT_DOUBLE_EQ(l.min_speed_mps, 20);
  EXPECT_DOUBLE_EQ(l.max_speed_mps, 60);
  EXPECT_NEAR(l.max_bank_rad, core::deg_to_rad(25), 1e-15);
  EXPECT_DOUBLE_EQ(l.max_climb_rate_mps, 5);
  try {
    autopilot::load_limits(config::Config::from_string("max_bank_degs: 25\n", "ap.yaml"));
    FAIL() << "typo accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("max_bank_degs"), std::string::npos) << e.what();
  }
  EXPECT_THROW(autopilot::load_limits(
                   config::Config::from_string("min_speed_mps: 50\nmax_speed_mps: 40\n", "ap.yaml")),
               config::ConfigError);
}

TEST(OwnshipAutopilot, RouteSequencedDuringCommand) {
  OwnshipAutopilot ap;
  ap.reset(0.0, Vec3::Zero(), Vec3(50, 0, 0));
  ap.set_route({Vec3(2000, 0, 0), Vec3(4000, 0, 0), Vec3(6000, 0, 0)}, 50.0, 100.0);
  ap.command({50, 0, core::kPi / 4});  // 45 deg off the route for 60 s: ~(2100, 2050)
  run(ap, 60.0, 0.1);
  EXPECT_GT(ap.state().position_ned_m.x(), 2000.0);
  EXPECT_EQ(ap.active_waypoint(), 1u);  // the first waypoint's end plane was passed
  ap.release();
  const Vec3 d = Vec3(4000, 0, 0) - ap.state().position_ned_m;
  EXPECT_NEAR(ap.nominal_reference().track_rad, std::atan2(d.y(), d.x()), 1e-9);
  run(ap, 60.0, 0.1);
  EXPECT_GE(ap.active_waypoint(), 2u);
}
