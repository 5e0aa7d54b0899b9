// Units and angle helpers. Inside DSAA everything is SI and radians; these convert at the edges
// (config loaders, file readers, the GCS link) exactly once.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

namespace dsaa::core {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kRadToDeg = 180.0 / kPi;
constexpr double kFootToMetre = 0.3048;                  // exact (international foot)
constexpr double kNauticalMileToMetre = 1852.0;          // exact
constexpr double kKnotToMps = kNauticalMileToMetre / 3600.0;
constexpr double kFpmToMps = kFootToMetre / 60.0;        // feet per minute
constexpr double kStandardGravity = 9.80665;             // [m/s^2]
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

constexpr double deg_to_rad(double deg) { return deg * kDegToRad; }
constexpr double rad_to_deg(double rad) { return rad * kRadToDeg; }
constexpr double ft_to_m(double ft) { return ft * kFootToMetre; }
constexpr double m_to_ft(double m) { return m / kFootToMetre; }
constexpr double kt_to_mps(double kt) { return kt * kKnotToMps; }
constexpr double mps_to_kt(double mps) { return mps / kKnotToMps; }
constexpr double nmi_to_m(double nmi) { return nmi * kNauticalMileToMetre; }
constexpr double fpm_to_mps(double fpm) { return fpm * kFpmToMps; }

constexpr int64_t kNsPerSecond = 1000000000LL;
constexpr int64_t s_to_ns(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }
constexpr double ns_to_s(int64_t ns) { return static_cast<double>(ns) * 1e-9; }

/// Wraps an angle to [-pi, pi).
inline double wrap_pi(double a) {
  if (!std::isfinite(a)) return a;
  double r = std::fmod(a + kPi, kTwoPi);
  if (r < 0) r += kTwoPi;
  return r - kPi;
}

/// Wraps an angle to [0, 2pi).
inline double wrap_two_pi(double a) {
  if (!std::isfinite(a)) return a;
  double r = std::fmod(a, kTwoPi);
  if (r < 0) r += kTwoPi;
  return r;
}

/// Smallest signed difference a - b, in [-pi, pi).
inline double angle_diff(double a, double b) { return wrap_pi(a - b); }

/// True when every argument is a finite number.
template <typename... T>
inline bool all_finite(T... v) {
  return (std::isfinite(static_cast<double>(v)) && ...);
}

}  // namespace dsaa::core
