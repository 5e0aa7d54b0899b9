// Process models of the intruder's acceleration (Stone Soup "transition model" role). Both act
// per NED axis on (position, velocity, acceleration) and are exactly discretised, so
// Q(t1 + t2) = F(t2) Q(t1) F(t2)^T + Q(t2) holds and splitting a prediction in two (as the
// out-of-sequence re-run does) gives the same result as one step.
#pragma once

#include "dsaa/tracking/types.hpp"

#include <memory>
#include <string>

namespace dsaa::tracking {

class MotionModel {
 public:
  /// vertical_noise_scale: the down axis gets this times the horizontal axes' process noise
  /// (aircraft manoeuvre mostly in the horizontal plane: turns, not climbs). 1 = isotropic.
  explicit MotionModel(double vertical_noise_scale = 1.0);
  virtual ~MotionModel() = default;
  /// Per-axis 3x3 transition of (p, v, a) over dt [s] >= 0.
  virtual Mat3 axis_transition(double dt_s) const = 0;
  /// Per-axis 3x3 discrete process noise over dt [s] >= 0 (north and east; down scaled).
  virtual Mat3 axis_noise(double dt_s) const = 0;
  virtual std::string name() const = 0;
  double vertical_noise_scale() const { return axis_scale_(2); }
  /// Noise scale of the N, E, D axes: (1, 1, vertical_noise_scale).
  const Vec3& axis_scale() const { return axis_scale_; }

  /// Full 9x9 transition / noise for the state layout [p(3), v(3), a(3)].
  Mat9 transition(double dt_s) const;
  Mat9 noise(double dt_s) const;

 private:
  Vec3 axis_scale_;
};

/// Wiener-process acceleration (white jerk of power spectral density q [m^2/s^5]).
class WhiteJerkModel final : public MotionModel {
 public:
  explicit WhiteJerkModel(double jerk_psd_m2ps5, double vertical_noise_scale = 1.0);
  Mat3 axis_transition(double dt_s) const override;
  Mat3 axis_noise(double dt_s) const override;
  std::string name() const override { return "white_jerk"; }
  double psd() const { return q_; }

 private:
  double q_;
};

/// Singer model: a' = -a / tau + w, with w white of PSD 2 sigma_a^2 / tau, so the stationary
/// acceleration has standard deviation sigma_a. Q is integrated with composite 16-point Gauss-Legendre
/// quadrature of F(s) G q G^T F(s)^T (the closed form loses all digits for dt << tau).
class SingerModel final : public MotionModel {
 public:
  SingerModel(double tau_s, double sigma_accel_mps2, double vertical_noise_scale = 1.0);
  Mat3 axis_transition(double dt_s) const override;
  Mat3 axis_noise(double dt_s) const override;
  std::string name() const override { return "singer"; }

 private:
  double alpha_;  // 1 / tau [1/s]
  double q_;      // 2 sigma^2 / tau [m^2/s^5]
};

}  // namespace dsaa::tracking
