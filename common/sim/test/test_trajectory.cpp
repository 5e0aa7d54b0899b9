#include <gtest/gtest.h>

#include <cmath>

#include "dsaa/core/units.hpp"
#include "dsaa/sim/trajectory.hpp"

using namespace dsaa;
using namespace dsaa::sim;

TEST(ScriptedTrajectory, StraightLine) {
  ScriptedTrajectory t(Vec3(100, 200, -900), 40.0, core::deg_to_rad(90), 0.0, {}, 100);
  const auto k = t.at(25.0);
  EXPECT_NEAR(k.position_ned_m.x(), 100.0, 1e-9);
  EXPECT_NEAR(k.position_ned_m.y(), 200.0 + 1000.0, 1e-6);
  EXPECT_NEAR(k.position_ned_m.z(), -900.0, 1e-9);
  EXPECT_NEAR(k.heading_rad, core::deg_to_rad(90), 1e-12);
  EXPECT_NEAR(k.roll_rad, 0.0, 1e-12);
}

// A constant-rate turn is a circle of radius V/omega; bank = atan(V omega / g).
TEST(ScriptedTrajectory, CoordinatedTurnIsACircle) {
  const double v = 40, omega = core::deg_to_rad(3);
  ScriptedTrajectory t(Vec3::Zero(), v, 0.0, 0.0, {{60.0, omega, 0, 0}}, 100);
  const double r = v / omega;  // 763.9 m
  // Centre of a right turn from heading north at the origin: (0, r).
  for (double s : {5.0, 17.3, 30.0, 59.0}) {
    const auto k = t.at(s);
    EXPECT_NEAR((k.position_ned_m - Vec3(0, r, 0)).norm(), r, 1e-3) << s;
    EXPECT_NEAR(core::angle_diff(k.heading_rad, omega * s), 0.0, 1e-6);
    EXPECT_NEAR(k.roll_rad, std::atan(v * omega / core::kStandardGravity), 1e-6);  // 12.05 deg
  }
  EXPECT_NEAR(core::rad_to_deg(t.at(10).roll_rad), 12.05, 0.01);
  // After the segment: straight and level again.
  EXPECT_NEAR(t.at(80).roll_rad, 0.0, 1e-9);
}

TEST(ScriptedTrajectory, ClimbAndAcceleration) {
  ScriptedTrajectory t(Vec3::Zero(), 30.0, 0.0, 0.0, {{10.0, 0, 5.0, 1.0}}, 30);
  const auto k = t.at(10.0);
  EXPECT_NEAR(-k.position_ned_m.z(), 50.0, 1e-6);
  EXPECT_NEAR(k.position_ned_m.x(), 30 * 10 + 0.5 * 1.0 * 100, 1e-3);
  EXPECT_NEAR(t.at(5).pitch_rad, std::atan2(5.0, 35.0), 1e-3);
  EXPECT_THROW(ScriptedTrajectory(Vec3::Zero(), -1, 0, 0, {}, 10), std::invalid_argument);
  EXPECT_THROW(ScriptedTrajectory(Vec3::Zero(), 10, 0, 0, {{0.0, 0, 0, 0}}, 10), std::invalid_argument);
}

// Hermite interpolation reproduces a cubic exactly: p(t) = t^3, v = 3t^2.
TEST(SampledTrajectory, ExactOnCubic) {
  std::vector<Sample> s;
  for (int i = 0; i <= 10; ++i) {
    const double t = i;
    s.push_back({t, Vec3(t * t * t, 2 * t, 0), Vec3(3 * t * t, 2, 0)});
  }
  SampledTrajectory tr(s);
  const auto k = tr.at(4.3);
  EXPECT_NEAR(k.position_ned_m.x(), std::pow(4.3, 3), 1e-9);
  EXPECT_NEAR(k.velocity_ned_mps.x(), 3 * 4.3 * 4.3, 1e-9);
  EXPECT_NEAR(k.accel_ned_mps2.x(), 6 * 4.3, 1e-9);
  EXPECT_NEAR(k.position_ned_m.y(), 8.6, 1e-12);
  // Extrapolation at constant velocity outside the record.
  EXPECT_NEAR(tr.at(12).position_ned_m.x(), 1000 + 300 * 2, 1e-9);
  EXPECT_THROW(SampledTrajectory({{0, Vec3::Zero(), Vec3::Zero()}, {0, Vec3::Zero(), Vec3::Zero()}}), std::invalid_argument);
  EXPECT_THROW(SampledTrajectory({{0, Vec3::Zero(), Vec3::Zero()}, {1, Vec3(NAN, 0, 0), Vec3::Zero()}}), std::invalid_argument);
}

// A real record (NRC intercepts: 10 Hz, coordinates quantised to 1e-6 deg, ~0.11 m) has
// positions and velocities that disagree by tenths of a m/s. The attitude must follow the
// smooth recorded velocities: a level turn at 3 deg/s and 40 m/s banks atan(v w / g) = 12.1
// deg, steadily, however the positions jitter. (Differentiating the position spline twice gave
// a roll of +-45 deg from one sample to the next.)
TEST(SampledTrajectory, AttitudeFollowsTheVelocitiesNotThePositionJitter) {
  const double v = 40, w = core::deg_to_rad(3), dt = 0.1;
  std::vector<Sample> s;
  uint32_t lcg = 12345;
  auto jitter = [&] {  // uniform in +-0.06 m: a coordinate quantised to 0.11 m
    lcg = lcg * 1664525u + 1013904223u;
    return (static_cast<double>(lcg >> 8) / 16777216.0 - 0.5) * 0.11;
  };
  for (int i = 0; i <= 300; ++i) {
    const double t = i * dt, trk = w * t;
    const Vec3 p(v / w * std::sin(trk) + jitter(), v / w * (1 - std::cos(trk)) + jitter(), -1000);
    s.push_back({t, p, Vec3(v * std::cos(trk), v * std::sin(trk), 0)});
  }
  SampledTrajectory tr(s);
  const double bank = std::atan(v * w / core::kStandardGravity);
  double worst = 0;
  for (double t = 1.0; t < 29.0; t += 0.013) {
    const auto k = tr.at(t);
    worst = std::max(worst, std::abs(k.roll_rad - bank));
    EXPECT_NEAR(k.accel_ned_mps2.norm(), v * w, 0.05) << "t " << t;
    EXPECT_NEAR(k.pitch_rad, 0, 1e-9);
  }
  EXPECT_LT(core::rad_to_deg(worst), 0.1);
  // Positions and velocities still equal the record at the sample times.
  EXPECT_NEAR((tr.at(12.0).position_ned_m - s[120].position_ned_m).norm(), 0, 1e-9);
  EXPECT_NEAR((tr.at(12.0).velocity_ned_mps - s[120].velocity_ned_mps).norm(), 0, 1e-9);
}
