#include "dsaa/render/atmosphere.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dsaa::render {

double horizon_dip_rad(double h) {
  if (!std::isfinite(h) || h < 0)
    throw std::invalid_argument("horizon_dip_rad: height above ground must be finite and >= 0 (got " +
                                std::to_string(h) + ")");
  return std::acos(kEarthRadiusM / (kEarthRadiusM + h));
}

double ground_intersection_m(double h, double el) { return ground_intersection_sin_m(h, std::sin(el)); }

double ground_intersection_sin_m(double h, double sin_el) {
  // Earth centre at distance R + h straight below; ray t * d with d_down = -sin(el).
  const double r = kEarthRadiusM + h;
  const double b = -sin_el * r;  // d . c
  double disc = b * b - (2.0 * kEarthRadiusM * h + h * h);
  if (disc < 0 && disc > -1e-9 * b * b) disc = 0;  // grazing ray, rounding
  if (b <= 0 || disc < 0) return -1.0;
  return b - std::sqrt(disc);
}

double Haze::sigma_per_m(double altitude_m) const {
  return 3.912 / sea_level_visibility_m * std::exp(-altitude_m / scale_height_m);
}

double Haze::transmittance(double h1, double h2, double range) const {
  if (!std::isfinite(range) || range < 0)
    throw std::invalid_argument("Haze::transmittance: altitudes and range must be finite, range >= 0");
  return path(h1, h2).transmittance(range);
}

HazePath Haze::path(double h1, double h2) const {
  if (!std::isfinite(h1) || !std::isfinite(h2))
    throw std::invalid_argument("Haze::transmittance: altitudes and range must be finite, range >= 0");
  if (!(sea_level_visibility_m > 0) || !(scale_height_m > 0))
    throw std::invalid_argument("Haze: visibility and scale height must be > 0");
  HazePath p;
  p.sigma0 = 3.912 / sea_level_visibility_m;
  const double dh = h2 - h1;
  if (std::abs(dh) < 1e-6 * scale_height_m) {
    p.mean_profile = std::exp(-0.5 * (h1 + h2) / scale_height_m);
  } else {
    p.mean_profile = scale_height_m * (std::exp(-h1 / scale_height_m) - std::exp(-h2 / scale_height_m)) / dh;
  }
  return p;
}

double HazePath::transmittance(double range) const { return std::exp(-sigma0 * range * mean_profile); }

double sky_brightness_temperature_k(double t_air, double eps_zenith, double el) {
  if (!(el > 0)) return t_air;
  const double cos_z = std::sin(el);
  const double eps = 1.0 - std::pow(1.0 - eps_zenith, 1.0 / cos_z);
  return t_air * std::pow(eps, 0.25);
}

}  // namespace dsaa::render
