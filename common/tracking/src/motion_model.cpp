#include "dsaa/tracking/motion_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dsaa::tracking {

namespace {
Mat9 expand(const Mat3& a, const Vec3& axis_scale) {
  // State layout [pN pE pD vN vE vD aN aE aD]: element (i, j) of the axis matrix couples
  // derivative orders i and j on each of the three axes.
  Mat9 m = Mat9::Zero();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m.block<3, 3>(3 * i, 3 * j) = a(i, j) * Mat3(axis_scale.asDiagonal());
  return m;
}
}  // namespace

MotionModel::MotionModel(double vertical_noise_scale) : axis_scale_(1.0, 1.0, vertical_noise_scale) {
  if (!(vertical_noise_scale > 0) || !std::isfinite(vertical_noise_scale))
    throw std::invalid_argument("MotionModel: vertical noise scale must be > 0");
}

Mat9 MotionModel::transition(double dt_s) const { return expand(axis_transition(dt_s), Vec3::Ones()); }
Mat9 MotionModel::noise(double dt_s) const { return expand(axis_noise(dt_s), axis_scale_); }

WhiteJerkModel::WhiteJerkModel(double q, double vertical_noise_scale) : MotionModel(vertical_noise_scale), q_(q) {
  if (!(q > 0) || !std::isfinite(q)) throw std::invalid_argument("WhiteJerkModel: jerk PSD must be > 0");
}

Mat3 WhiteJerkModel::axis_transition(double t) const {
  Mat3 f;
  f << 1, t, 0.5 * t * t, 0, 1, t, 0, 0, 1;
  return f;
}

Mat3 WhiteJerkModel::axis_noise(double t) const {
  const double t2 = t * t, t3 = t2 * t, t4 = t3 * t, t5 = t4 * t;
  Mat3 q;
  q << t5 / 20, t4 / 8, t3 / 6,
       t4 / 8, t3 / 3, t2 / 2,
       t3 / 6, t2 / 2, t;
  return q_ * q;
}

SingerModel::SingerModel(double tau_s, double sigma_a, double vertical_noise_scale) : MotionModel(vertical_noise_scale) {
  if (!(tau_s > 0) || !std::isfinite(tau_s)) throw std::invalid_argument("SingerModel: tau must be > 0");
  if (!(sigma_a > 0) || !std::isfinite(sigma_a)) throw std::invalid_argument("SingerModel: sigma_accel must be > 0");
  alpha_ = 1.0 / tau_s;
  q_ = 2.0 * sigma_a * sigma_a * alpha_;
}

Mat3 SingerModel::axis_transition(double t) const {
  const double a = alpha_;
  const double e = std::exp(-a * t);
  Mat3 f;
  // (a t - 1 + e^{-a t}) / a^2 and (1 - e^{-a t}) / a, with expm1 to keep digits for a t << 1.
  f << 1, t, (std::expm1(-a * t) + a * t) / (a * a),
       0, 1, -std::expm1(-a * t) / a,
       0, 0, e;
  return f;
}

Mat3 SingerModel::axis_noise(double t) const {
  // Q = q * int_0^t phi(s) phi(s)^T ds with phi(s) = F(s) e3 (the response to a jerk impulse):
  // phi = ((e^{-as} - 1 + as) / a^2, (1 - e^{-as}) / a, e^{-as}), one expm1 per node.
  static const double x[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
  static const double w[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
  // Composite 8-point Gauss-Legendre: sub-intervals no longer than tau / 2 keep the
  // exponential well resolved (error far below 1e-12 relative, tested against the closed forms).
  const double a = alpha_;
  const int n = std::clamp(int(std::ceil(2.0 * a * t)), 1, 256);
  const double len = t / n, h = 0.5 * len;
  Mat3 acc = Mat3::Zero();
  for (int m = 0; m < n; ++m) {
    const double mid = (m + 0.5) * len;
    for (int k = 0; k < 4; ++k)
      for (int sgn = -1; sgn <= 1; sgn += 2) {
        const double sv = mid + sgn * h * x[k];
        const double em = std::expm1(-a * sv);
        const Eigen::Vector3d phi((em + a * sv) / (a * a), -em / a, 1.0 + em);
        acc += w[k] * (phi * phi.transpose());
      }
  }
  return q_ * h * acc;
}

}  // namespace dsaa::tracking
