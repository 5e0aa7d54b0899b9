#include "dsaa/vision/horizon.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "dsaa/core/frames.hpp"

namespace dsaa::vision {
namespace {
constexpr double kEarthRadiusM = 6371008.8;

/// NED elevation of the ray through pixel uv of a camera on an aircraft with zero heading.
double ned_elevation(const CameraModel& camera, const core::Mat3& r_nb, const Eigen::Vector2d& uv) {
  const core::Vec3 d = r_nb * camera.pixel_to_brf_ray(uv);
  return std::asin(std::clamp(-d.z(), -1.0, 1.0));
}
}  // namespace

double horizon_dip_rad(double h) {
  if (!std::isfinite(h) || h < 0) return std::numeric_limits<double>::quiet_NaN();
  return std::acos(kEarthRadiusM / (kEarthRadiusM + h));
}

std::optional<double> horizon_offset_px(const CameraModel& camera, const HorizonGeometry& g,
                                        const Eigen::Vector2d& uv) {
  const double dip = horizon_dip_rad(g.height_agl_m);
  if (!std::isfinite(dip) || !std::isfinite(g.pitch_rad) || !std::isfinite(g.roll_rad) || !uv.allFinite())
    return std::nullopt;
  const core::Mat3 r_nb = core::m321(0, g.pitch_rad, g.roll_rad).transpose();  // BRF -> NED
  const double el = ned_elevation(camera, r_nb, uv);
  // The elevation gradient per pixel (central differences) turns the angle into pixels.
  const double du = 0.5 * (ned_elevation(camera, r_nb, uv + Eigen::Vector2d(1, 0)) -
                           ned_elevation(camera, r_nb, uv - Eigen::Vector2d(1, 0)));
  const double dv = 0.5 * (ned_elevation(camera, r_nb, uv + Eigen::Vector2d(0, 1)) -
                           ned_elevation(camera, r_nb, uv - Eigen::Vector2d(0, 1)));
  const double grad = std::hypot(du, dv);
  if (!(grad > 1e-9)) return std::nullopt;
  return (el + dip) / grad;
}

std::optional<double> on_horizon(const CameraModel& camera, const HorizonGeometry& g, const Eigen::Vector2d& uv,
                                 double band_px) {
  if (!(band_px > 0)) return std::nullopt;
  const auto off = horizon_offset_px(camera, g, uv);
  if (off && std::abs(*off) <= band_px) return off;
  return std::nullopt;
}

double pitch_through(const CameraModel& camera, double roll_rad, double height_agl_m, const Eigen::Vector2d& uv) {
  double lo = -0.5, hi = 0.5;
  const auto off = [&](double pitch) { return horizon_offset_px(camera, {pitch, roll_rad, height_agl_m}, uv); };
  const auto a = off(lo), b = off(hi);
  if (!a || !b || (*a > 0) == (*b > 0)) return std::numeric_limits<double>::quiet_NaN();
  // Pitching up moves the horizon down the image: the offset of uv (sky positive) falls.
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    const auto o = off(mid);
    if (!o) return std::numeric_limits<double>::quiet_NaN();
    ((*o > 0) == (*a > 0) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::optional<double> horizon_direction_rad(const CameraModel& camera, const HorizonGeometry& g, const Eigen::Vector2d& uv) {
  const auto o = horizon_offset_px(camera, g, uv);
  const auto ou = horizon_offset_px(camera, g, uv + Eigen::Vector2d(1, 0));
  const auto ov = horizon_offset_px(camera, g, uv + Eigen::Vector2d(0, 1));
  if (!o || !ou || !ov) return std::nullopt;
  // The offset grows towards the sky: the horizon runs perpendicular to its gradient.
  const Eigen::Vector2d grad(*ou - *o, *ov - *o);
  if (!(grad.norm() > 1e-9)) return std::nullopt;
  return std::atan2(grad.x(), -grad.y());
}

std::string horizon_fragment(const CameraModel& camera, const HorizonTest& t, const Eigen::Vector2d& uv,
                             double elongation, double axis_rad, double length_px, double max_span_px) {
  const auto off = on_horizon(camera, t.geometry, uv, t.params.band_px);
  if (!off) return "";
  char why[112];
  if (t.params.min_elongation < 0) {
    std::snprintf(why, sizeof why, "on the horizon: centroid %.1f px from it", *off);
    return why;
  }
  const auto dir = horizon_direction_rad(camera, t.geometry, uv);
  if (!dir) return "";
  const double along = std::abs(std::remainder(axis_rad - *dir, 3.14159265358979323846));
  if (elongation < t.params.min_elongation || along > t.params.max_angle_rad) return "";
  // Within an intruder's span, only a clearly line-like candidate is the horizon.
  if (t.params.span_elongation > t.params.min_elongation && length_px <= max_span_px &&
      elongation < t.params.span_elongation)
    return "";
  std::snprintf(why, sizeof why, "horizon fragment: %.1f px from it, elongation %.1f, %.0f deg from its direction", *off,
                elongation, along * 180.0 / 3.14159265358979323846);
  return why;
}

}  // namespace dsaa::vision
