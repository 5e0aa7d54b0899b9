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
