// Test-only encounter simulator: own-ship and intruder kinematics on a 20 ms grid, navigation
// samples, and radar / EO measurements with the noise the tests declare. The intruder's
// acceleration follows the filter's white-jerk model (sampled exactly), so Monte Carlo runs
// are model-matched; the own-ship's acceleration is piecewise constant between navigation
// samples, as the filter's known-input integration assumes.
#pragma once

#include "dsaa/tracking/motion_model.hpp"
#include "dsaa/tracking/nav_history.hpp"
#include "dsaa/tracking/validation.hpp"

#include <dsaa/core/frames.hpp>
#include <dsaa/core/units.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace dsaa::tracking::test {

constexpr int64_t kStepNs = 20'000'000;  // 50 Hz navigation grid
constexpr int64_t kT0Ns = 1'000'000'000'000LL;  // an arbitrary epoch (1000 s)

struct Body {
  Vec3 p = Vec3::Zero(), v = Vec3::Zero(), a = Vec3::Zero();
};

struct EncounterSpec {
  Vec3 intruder_p0 = Vec3(3000, 500, -100);   // [m] NED, scenario origin
  Vec3 intruder_v0 = Vec3(-40, -5, 0);        // [m/s]
  double intruder_jerk_psd = 1e-3;            // [m^2/s^5] white-jerk truth
  Vec3 own_v0 = Vec3(40, 0, 0);               // [m/s]
  double own_lateral_accel_mps2 = 0;          // coordinated-turn acceleration (right positive)
  double own_turn_start_s = 10, own_turn_end_s = 25;
  double attitude_sigma_rad = core::deg_to_rad(0.02);
  // The attitude error's nature: false = white, new at every measurement; true = a bias drawn
  // once per run from N(0, attitude_sigma_rad) on each axis and common to every measurement
  // (the navigation's heading / pitch / roll bias, docs/fusion.md "Attitude error is not white").
  bool attitude_error_is_bias = false;
};

class Encounter {
 public:
  /// Three independent random streams (truth, radar, EO) so a run with and a run without EO
  /// answers see the same truth and the same radar noise.
  Encounter(const EncounterSpec& spec, uint32_t seed)
      : spec_(spec), rng_(seed), radar_rng_(seed * 7919u + 1u), eo_rng_(seed * 104729u + 2u), q_(spec.intruder_jerk_psd) {
    intruder_.p = spec.intruder_p0;
    intruder_.v = spec.intruder_v0;
    own_.v = spec.own_v0;
    const double dt = core::ns_to_s(kStepNs);
    const Mat3 qa = q_.axis_noise(dt);
    chol_ = qa.llt().matrixL();
    fa_ = q_.axis_transition(dt);
    update_own_accel();
    if (spec.attitude_error_is_bias) {
      std::normal_distribution<double> n(0, spec.attitude_sigma_rad);
      attitude_bias_ = Vec3(n(rng_), n(rng_), n(rng_));
    }
  }

  int64_t t_ns() const { return t_; }
  const Body& own() const { return own_; }
  const Body& intruder() const { return intruder_; }

  /// True relative state [p_rel, v_rel, a_int].
  Vec9 relative() const {
    Vec9 x;
    x << intruder_.p - own_.p, intruder_.v - own_.v, intruder_.a;
    return x;
  }

  /// Navigation attitude (heading along the velocity, level, roll of the coordinated turn).
  Attitude nav_attitude() const {
    Attitude a;
    a.heading_rad = core::wrap_two_pi(std::atan2(own_.v.y(), own_.v.x()));
    a.pitch_rad = 0.0;
    a.roll_rad = std::atan2(current_lateral_, core::kStandardGravity);
    a.sigma_rad = Vec3::Constant(spec_.attitude_sigma_rad);
    return a;
  }

  NavSample nav_sample() const {
    NavSample s;
    s.t_ns = t_;
    s.attitude = nav_attitude();
    s.accel_ned_mps2 = own_.a;
    s.position_ned_m = own_.p;
    s.velocity_ned_mps = own_.v;
    return s;
  }

  /// Advances one 20 ms step.
  void step() {
    const double dt = core::ns_to_s(kStepNs);
    own_.p += own_.v * dt + 0.5 * own_.a * dt * dt;
    own_.v += own_.a * dt;
    std::normal_distribution<double> n(0, 1);
    for (int ax = 0; ax < 3; ++ax) {
      Vec3 s(intruder_.p(ax), intruder_.v(ax), intruder_.a(ax));
      s = fa_ * s + chol_ * Vec3(n(rng_), n(rng_), n(rng_));
      intruder_.p(ax) = s(0);
      intruder_.v(ax) = s(1);
      intruder_.a(ax) = s(2);
    }
    t_ += kStepNs;
    update_own_accel();
  }

  /// The true attitude for a measurement: the navigation attitude plus its error.
  Attitude true_attitude(std::mt19937& rng) {
    Attitude a = nav_attitude();
    if (spec_.attitude_error_is_bias) {
      a.heading_rad += attitude_bias_(0);
      a.pitch_rad += attitude_bias_(1);
      a.roll_rad += attitude_bias_(2);
      return a;
    }
    std::normal_distribution<double> n(0, spec_.attitude_sigma_rad);
    a.heading_rad += n(rng);
    a.pitch_rad += n(rng);
    a.roll_rad += n(rng);
    return a;
  }

  core::Rae true_rae_brf(const Attitude& att) const {
    const Vec3 p = (intruder_.p - own_.p);
    return core::cartesian_to_rae(core::m321(att.heading_rad, att.pitch_rad, att.roll_rad) * p);
  }

  /// srr: the range-rate sigma of a Doppler measurement (NaN: the plot has none).
  RadarPlotInput radar_plot(double sr, double sa, double se, double bias_az = 0, double bias_el = 0,
                            double srr = std::numeric_limits<double>::quiet_NaN()) {
    const core::Rae r = true_rae_brf(true_attitude(radar_rng_));
    std::normal_distribution<double> n(0, 1);
    RadarPlotInput p;
    p.plot_id = ++plot_id_;
    p.t_ns = t_;
    p.range_m = r.range_m + sr * n(radar_rng_);
    p.azimuth_rad = core::wrap_pi(r.azimuth_rad + bias_az + sa * n(radar_rng_));
    p.elevation_rad = r.elevation_rad + bias_el + se * n(radar_rng_);
    p.range_sigma_m = sr;
    p.azimuth_sigma_rad = sa;
    p.elevation_sigma_rad = se;
    if (std::isfinite(srr)) {
      const Vec3 rel = intruder_.p - own_.p, rel_v = intruder_.v - own_.v;
      p.range_rate_mps = rel.dot(rel_v) / rel.norm() + srr * n(radar_rng_);
      p.range_rate_sigma_mps = srr;
    }
    return p;
  }

  EoAnswerInput eo_answer(uint32_t track_id, double sigma_rad) {
    const core::Rae r = true_rae_brf(true_attitude(eo_rng_));
    std::normal_distribution<double> n(0, sigma_rad);
    EoAnswerInput e;
    e.track_id = track_id;
    e.t_ns = t_;
    e.azimuth_rad = core::wrap_pi(r.azimuth_rad + n(eo_rng_));
    e.elevation_rad = r.elevation_rad + n(eo_rng_);
    e.covariance_rad2 = Eigen::Matrix2d::Identity() * sigma_rad * sigma_rad;
    return e;
  }

  std::mt19937& rng() { return rng_; }

 private:
  void update_own_accel() {
    const double ts = core::ns_to_s(t_ - kT0Ns);
    current_lateral_ = (ts >= spec_.own_turn_start_s && ts < spec_.own_turn_end_s) ? spec_.own_lateral_accel_mps2 : 0.0;
    // Lateral acceleration perpendicular to the horizontal velocity (right of the track).
    const Vec3 vh(own_.v.x(), own_.v.y(), 0);
    const Vec3 right = vh.norm() > 0 ? Vec3(Vec3(-vh.y(), vh.x(), 0) / vh.norm()) : Vec3(Vec3::Zero());
    own_.a = current_lateral_ * right;
  }

  EncounterSpec spec_;
  std::mt19937 rng_, radar_rng_, eo_rng_;
  WhiteJerkModel q_;
  Mat3 chol_, fa_;
  Body own_, intruder_;
  int64_t t_ = kT0Ns;
  double current_lateral_ = 0;
  uint64_t plot_id_ = 0;
  Vec3 attitude_bias_ = Vec3::Zero();  // spec_.attitude_error_is_bias
};

}  // namespace dsaa::tracking::test
