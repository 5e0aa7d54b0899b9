#include <gtest/gtest.h>

#include "dsaa/core/stats.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/sim/nav_errors.hpp"

using namespace dsaa;
using namespace dsaa::sim;

// Across many runs (seeds), attitude errors have zero mean and the declared sigma; the AHRS
// heading is magnetic, true heading = magnetic + declination.
TEST(NavErrors, StatisticsMatchDeclaredSigmas) {
  NavErrorConfig cfg;
  KinematicState truth;
  truth.heading_rad = core::deg_to_rad(30);
  truth.pitch_rad = core::deg_to_rad(2);
  truth.velocity_ned_mps = Vec3(40, 0, 0);
  core::RunningStats heading, pitch, north;
  double declared_h = 0, declared_p = 0, declared_n = 0;
  for (uint64_t seed = 1; seed <= 2000; ++seed) {
    NavErrorModel m(cfg, seed);
    const NavMeasurement x = m.measure(truth, 0.0);
    heading.add(core::angle_diff(x.magnetic_heading_rad + cfg.magnetic_declination_rad, truth.heading_rad));
    pitch.add(x.pitch_rad - truth.pitch_rad);
    north.add(x.position_ned_m.x());
    declared_h = x.attitude_sigma_rad.x();
    declared_p = x.attitude_sigma_rad.y();
    declared_n = x.position_sigma_ned_m.x();
  }
  EXPECT_NEAR(heading.mean(), 0.0, 3 * declared_h / std::sqrt(2000.0));
  EXPECT_NEAR(heading.stddev() / declared_h, 1.0, 0.1);
  EXPECT_NEAR(pitch.stddev() / declared_p, 1.0, 0.1);
  EXPECT_NEAR(north.stddev() / declared_n, 1.0, 0.1);
}

// Level unaccelerated flight: the accelerometers read -g on the body z axis.
TEST(NavErrors, SpecificForceLevelFlight) {
  NavErrorConfig cfg;
  cfg.accel_white_sigma_mps2 = 0;
  NavErrorModel m(cfg, 1);
  KinematicState truth;
  truth.velocity_ned_mps = Vec3(40, 0, 0);
  const auto x = m.measure(truth, 0);
  EXPECT_NEAR(x.accel_body_mps2.z(), -core::kStandardGravity, 1e-9);
  EXPECT_NEAR(x.accel_body_mps2.x(), 0.0, 1e-9);
}

// The Gauss-Markov errors are correlated over their time constant, not white.
TEST(NavErrors, GaussMarkovCorrelation) {
  NavErrorConfig cfg;
  cfg.attitude_white_sigma_rad = 0;
  NavErrorModel m(cfg, 5);
  KinematicState truth;
  double prev = m.measure(truth, 0).pitch_rad;
  double max_jump = 0;
  for (int i = 0; i < 500; ++i) {
    const double p = m.measure(truth, 0.02).pitch_rad;
    max_jump = std::max(max_jump, std::abs(p - prev));
    prev = p;
  }
  // Per 20 ms step the GM increment sigma is sigma*sqrt(2 dt/tau) = 0.1 deg * 0.045.
  EXPECT_LT(max_jump, core::deg_to_rad(0.1) * 0.045 * 5);
}
