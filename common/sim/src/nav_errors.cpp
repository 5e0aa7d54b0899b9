#include "dsaa/sim/nav_errors.hpp"

#include <cmath>

#include "dsaa/config/config.hpp"
#include "dsaa/core/units.hpp"

namespace dsaa::sim {

NavErrorConfig load_nav_errors(const config::Config& c) {
  c.check_keys({"attitude_bias_sigma_deg", "heading_bias_sigma_deg", "attitude_gm_sigma_deg", "attitude_gm_tau_s",
                "attitude_white_sigma_deg", "magnetic_declination_deg", "gps_horizontal_sigma_m", "gps_vertical_sigma_m",
                "gps_tau_s", "gps_white_sigma_m", "velocity_white_sigma_mps", "gyro_white_sigma_deg_s",
                "accel_white_sigma_mps2"});
  NavErrorConfig n;
  auto deg = [&](const std::string& k, double def_rad) {
    return c.has(k) ? core::deg_to_rad(c.get_range(k, 0, 20)) : def_rad;
  };
  n.attitude_bias_sigma_rad = deg("attitude_bias_sigma_deg", n.attitude_bias_sigma_rad);
  n.heading_bias_sigma_rad = deg("heading_bias_sigma_deg", n.heading_bias_sigma_rad);
  n.attitude_gm.sigma = deg("attitude_gm_sigma_deg", n.attitude_gm.sigma);
  n.attitude_gm.tau_s = c.get_positive("attitude_gm_tau_s", n.attitude_gm.tau_s);
  n.attitude_white_sigma_rad = deg("attitude_white_sigma_deg", n.attitude_white_sigma_rad);
  n.magnetic_declination_rad = c.has("magnetic_declination_deg") ? core::deg_to_rad(c.get_range("magnetic_declination_deg", -180, 180))
                                                                 : n.magnetic_declination_rad;
  n.gps_horizontal_gm.sigma = c.get_range("gps_horizontal_sigma_m", 0, 1000, n.gps_horizontal_gm.sigma);
  n.gps_vertical_gm.sigma = c.get_range("gps_vertical_sigma_m", 0, 1000, n.gps_vertical_gm.sigma);
  n.gps_horizontal_gm.tau_s = n.gps_vertical_gm.tau_s = c.get_positive("gps_tau_s", n.gps_horizontal_gm.tau_s);
  n.gps_white_sigma_m = c.get_range("gps_white_sigma_m", 0, 100, n.gps_white_sigma_m);
  n.velocity_white_sigma_mps = c.get_range("velocity_white_sigma_mps", 0, 100, n.velocity_white_sigma_mps);
  n.gyro_white_sigma_radps = c.has("gyro_white_sigma_deg_s") ? core::deg_to_rad(c.get_range("gyro_white_sigma_deg_s", 0, 100))
                                                             : n.gyro_white_sigma_radps;
  n.accel_white_sigma_mps2 = c.get_range("accel_white_sigma_mps2", 0, 100, n.accel_white_sigma_mps2);
  return n;
}

NavErrorModel::NavErrorModel(const NavErrorConfig& cfg, uint64_t seed) : cfg_(cfg), rng_(seed) {
  att_bias_ = Vec3(cfg_.heading_bias_sigma_rad * n01_(rng_), cfg_.attitude_bias_sigma_rad * n01_(rng_),
                   cfg_.attitude_bias_sigma_rad * n01_(rng_));
  // Gauss-Markov states start in their stationary distribution.
  att_gm_ = Vec3(n01_(rng_), n01_(rng_), n01_(rng_)) * cfg_.attitude_gm.sigma;
  gps_gm_ = Vec3(cfg_.gps_horizontal_gm.sigma * n01_(rng_), cfg_.gps_horizontal_gm.sigma * n01_(rng_),
                 cfg_.gps_vertical_gm.sigma * n01_(rng_));
}

double NavErrorModel::gm_step(double x, const GaussMarkov& gm, double dt) {
  if (dt <= 0 || gm.sigma <= 0) return x;
  const double phi = std::exp(-dt / gm.tau_s);
  return phi * x + gm.sigma * std::sqrt(1.0 - phi * phi) * n01_(rng_);
}

NavMeasurement NavErrorModel::measure(const KinematicState& truth, double dt) {
  for (int i = 0; i < 3; ++i) att_gm_[i] = gm_step(att_gm_[i], cfg_.attitude_gm, dt);
  gps_gm_.x() = gm_step(gps_gm_.x(), cfg_.gps_horizontal_gm, dt);
  gps_gm_.y() = gm_step(gps_gm_.y(), cfg_.gps_horizontal_gm, dt);
  gps_gm_.z() = gm_step(gps_gm_.z(), cfg_.gps_vertical_gm, dt);
  auto w = [&](double s) { return s * n01_(rng_); };

  NavMeasurement m;
  const Vec3 att_err = att_bias_ + att_gm_ + Vec3(w(cfg_.attitude_white_sigma_rad), w(cfg_.attitude_white_sigma_rad),
                                                  w(cfg_.attitude_white_sigma_rad));
  m.magnetic_heading_rad = core::wrap_two_pi(truth.heading_rad - cfg_.magnetic_declination_rad + att_err[0]);
  m.pitch_rad = truth.pitch_rad + att_err[1];
  m.roll_rad = truth.roll_rad + att_err[2];
  m.position_ned_m = truth.position_ned_m + gps_gm_ + Vec3(w(cfg_.gps_white_sigma_m), w(cfg_.gps_white_sigma_m), w(cfg_.gps_white_sigma_m));
  m.velocity_ned_mps = truth.velocity_ned_mps + Vec3(w(cfg_.velocity_white_sigma_mps), w(cfg_.velocity_white_sigma_mps),
                                                     w(cfg_.velocity_white_sigma_mps));
  m.body_rates_radps = truth.body_rates_radps + Vec3(w(cfg_.gyro_white_sigma_radps), w(cfg_.gyro_white_sigma_radps),
                                                     w(cfg_.gyro_white_sigma_radps));
  // Specific force: body-frame acceleration minus gravity (NED gravity is +g down).
  const core::Mat3 c_bn = core::m321(truth.heading_rad, truth.pitch_rad, truth.roll_rad);
  const Vec3 f_ned = truth.accel_ned_mps2 - Vec3(0, 0, core::kStandardGravity);
  m.accel_body_mps2 = c_bn * f_ned + Vec3(w(cfg_.accel_white_sigma_mps2), w(cfg_.accel_white_sigma_mps2), w(cfg_.accel_white_sigma_mps2));

  const double hs = std::sqrt(cfg_.heading_bias_sigma_rad * cfg_.heading_bias_sigma_rad +
                              cfg_.attitude_gm.sigma * cfg_.attitude_gm.sigma +
                              cfg_.attitude_white_sigma_rad * cfg_.attitude_white_sigma_rad);
  const double as = std::sqrt(cfg_.attitude_bias_sigma_rad * cfg_.attitude_bias_sigma_rad +
                              cfg_.attitude_gm.sigma * cfg_.attitude_gm.sigma +
                              cfg_.attitude_white_sigma_rad * cfg_.attitude_white_sigma_rad);
  m.attitude_sigma_rad = Vec3(hs, as, as);
  const double ph = std::hypot(cfg_.gps_horizontal_gm.sigma, cfg_.gps_white_sigma_m);
  m.position_sigma_ned_m = Vec3(ph, ph, std::hypot(cfg_.gps_vertical_gm.sigma, cfg_.gps_white_sigma_m));
  m.velocity_sigma_ned_mps = Vec3::Constant(cfg_.velocity_white_sigma_mps);
  first_ = false;
  return m;
}

}  // namespace dsaa::sim

namespace dsaa::sim {

NavSolution form_solution(const NavMeasurement& m, const core::LocalNed& frame, double declination_rad) {
  NavSolution s;
  s.position_ned_m = m.position_ned_m;
  s.geodetic = frame.to_geodetic(m.position_ned_m);
  s.velocity_ned_mps = m.velocity_ned_mps;
  s.heading_rad = core::true_heading_from_magnetic(m.magnetic_heading_rad, declination_rad);
  s.pitch_rad = m.pitch_rad;
  s.roll_rad = m.roll_rad;
  s.magnetic_declination_rad = declination_rad;
  s.body_rates_radps = m.body_rates_radps;
  s.accel_body_mps2 = m.accel_body_mps2;
  s.position_sigma_ned_m = m.position_sigma_ned_m;
  s.velocity_sigma_ned_mps = m.velocity_sigma_ned_mps;
  s.attitude_sigma_rad = m.attitude_sigma_rad;
  return s;
}

}  // namespace dsaa::sim
