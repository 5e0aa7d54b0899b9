// Navigation sensor error models for the simulated navigation source (thesis 3.2.2):
// an AHRS (Crossbow AHRS400CC: attitude to ~0.1 deg static; heading magnetic, so the
// navigation solution adds the magnetic declination) and a GPS. Each error is a constant bias
// drawn once per run plus a first-order Gauss-Markov process plus white noise, seeded.
#pragma once

#include <limits>

#include <cstdint>
#include <random>

#include "dsaa/sim/trajectory.hpp"

namespace dsaa::config {
class Config;
}

namespace dsaa::sim {

struct GaussMarkov {
  double sigma = 0;  // steady-state 1-sigma
  double tau_s = 1;  // correlation time
};

struct NavErrorConfig {
  double attitude_bias_sigma_rad = 0.0017;     // 0.1 deg per axis (pitch, roll), once per run
  double heading_bias_sigma_rad = 0.0035;      // 0.2 deg
  GaussMarkov attitude_gm{0.0017, 20.0};       // 0.1 deg, 20 s
  double attitude_white_sigma_rad = 0.00035;   // 0.02 deg per sample
  double magnetic_declination_rad = 0.0524;    // 3 deg east (Campania, 2020s)
  GaussMarkov gps_horizontal_gm{1.5, 60.0};    // m
  GaussMarkov gps_vertical_gm{3.0, 60.0};      // m
  double gps_white_sigma_m = 0.3;
  double velocity_white_sigma_mps = 0.05;
  double gyro_white_sigma_radps = 0.002;
  double accel_white_sigma_mps2 = 0.05;
};

/// Keys (all optional, degrees in _deg keys): attitude_bias_sigma_deg, heading_bias_sigma_deg,
/// attitude_gm_sigma_deg, attitude_gm_tau_s, attitude_white_sigma_deg,
/// magnetic_declination_deg, gps_horizontal_sigma_m, gps_vertical_sigma_m, gps_tau_s,
/// gps_white_sigma_m, velocity_white_sigma_mps, gyro_white_sigma_deg_s, accel_white_sigma_mps2.
NavErrorConfig load_nav_errors(const config::Config& c);

/// What the AHRS + GPS report, before the navigation solution is formed.
struct NavMeasurement {
  Vec3 position_ned_m;
  Vec3 velocity_ned_mps;
  double magnetic_heading_rad;  // AHRS heading: true heading - declination (+ error)
  double pitch_rad;
  double roll_rad;
  Vec3 body_rates_radps;
  Vec3 accel_body_mps2;         // specific force in BRF
  // Declared 1-sigma: what the model's statistics are (bias and processes combined).
  Vec3 position_sigma_ned_m;
  Vec3 velocity_sigma_ned_mps;
  Vec3 attitude_sigma_rad;      // heading, pitch, roll
};

class NavErrorModel {
 public:
  NavErrorModel(const NavErrorConfig& cfg, uint64_t seed);
  /// Measures `truth`; `dt_s` is the time since the previous call (0 for the first).
  NavMeasurement measure(const KinematicState& truth, double dt_s);
  const NavErrorConfig& config() const { return cfg_; }

 private:
  double gm_step(double x, const GaussMarkov& gm, double dt);
  NavErrorConfig cfg_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> n01_{0.0, 1.0};
  Vec3 att_bias_, att_gm_;  // heading, pitch, roll
  Vec3 gps_gm_;
  bool first_ = true;
};

}  // namespace dsaa::sim

namespace dsaa::sim {

/// The navigation solution the navigation service publishes: geodetic and scenario-NED
/// position, NED velocity, TRUE heading (AHRS magnetic heading + declination, thesis 3.2.2).
struct NavSolution {
  core::Geodetic geodetic;
  Vec3 position_ned_m;
  Vec3 velocity_ned_mps;
  double heading_rad;  // true, [0, 2pi)
  double pitch_rad;
  double roll_rad;
  double magnetic_declination_rad;
  Vec3 body_rates_radps;
  Vec3 accel_body_mps2;
  Vec3 position_sigma_ned_m;
  Vec3 velocity_sigma_ned_mps;
  Vec3 attitude_sigma_rad;
  /// [m] WGS84 height of the ground under the own-ship, from the source (the simulator: the
  /// encounter's ground); NaN when the source has none.
  double ground_alt_m = std::numeric_limits<double>::quiet_NaN();
};

/// Forms the solution from a measurement in the scenario frame `frame`, adding the declination
/// to the magnetic heading.
NavSolution form_solution(const NavMeasurement& m, const core::LocalNed& frame, double declination_rad);

}  // namespace dsaa::sim
