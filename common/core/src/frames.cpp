#include "dsaa/core/frames.hpp"

#include <cmath>

namespace dsaa::core {

Vec3 geodetic_to_ecef(const Geodetic& g) {
  const double sl = std::sin(g.lat_rad), cl = std::cos(g.lat_rad);
  const double so = std::sin(g.lon_rad), co = std::cos(g.lon_rad);
  const double n = Wgs84::a / std::sqrt(1.0 - Wgs84::e2 * sl * sl);
  return {(n + g.alt_m) * cl * co, (n + g.alt_m) * cl * so, (n * (1.0 - Wgs84::e2) + g.alt_m) * sl};
}

Geodetic ecef_to_geodetic(const Vec3& e) {
  Geodetic g;
  const double p = std::hypot(e.x(), e.y());
  g.lon_rad = std::atan2(e.y(), e.x());
  if (p < 1e-9) {  // on the polar axis
    g.lat_rad = e.z() >= 0 ? M_PI / 2 : -M_PI / 2;
    g.alt_m = std::abs(e.z()) - Wgs84::b;
    return g;
  }
  // Bowring's initial guess, then Newton-like fixed-point iteration on latitude.
  double theta = std::atan2(e.z() * Wgs84::a, p * Wgs84::b);
  double lat = std::atan2(e.z() + Wgs84::ep2 * Wgs84::b * std::pow(std::sin(theta), 3),
                          p - Wgs84::e2 * Wgs84::a * std::pow(std::cos(theta), 3));
  double h = 0;
  for (int i = 0; i < 8; ++i) {
    const double sl = std::sin(lat);
    const double n = Wgs84::a / std::sqrt(1.0 - Wgs84::e2 * sl * sl);
    h = p / std::cos(lat) - n;
    const double next = std::atan2(e.z(), p * (1.0 - Wgs84::e2 * n / (n + h)));
    if (std::abs(next - lat) < 1e-15) {
      lat = next;
      break;
    }
    lat = next;
  }
  const double sl = std::sin(lat), cl = std::cos(lat);
  const double n = Wgs84::a / std::sqrt(1.0 - Wgs84::e2 * sl * sl);
  // Height formula that stays accurate at all latitudes.
  h = p * cl + e.z() * sl - Wgs84::a * Wgs84::a / n;
  g.lat_rad = lat;
  g.alt_m = h;
  return g;
}

Mat3 ecef_to_ned_rotation(double lat, double lon) {
  const double sl = std::sin(lat), cl = std::cos(lat), so = std::sin(lon), co = std::cos(lon);
  Mat3 r;
  r << -sl * co, -sl * so, cl,
       -so,       co,      0.0,
       -cl * co, -cl * so, -sl;
  return r;
}

LocalNed::LocalNed(const Geodetic& origin)
    : origin_(origin),
      origin_ecef_(geodetic_to_ecef(origin)),
      r_en_(ecef_to_ned_rotation(origin.lat_rad, origin.lon_rad)) {}

Vec3 LocalNed::to_ned(const Geodetic& g) const { return ecef_to_ned(geodetic_to_ecef(g)); }
Vec3 LocalNed::ecef_to_ned(const Vec3& ecef) const { return r_en_ * (ecef - origin_ecef_); }
Vec3 LocalNed::ned_to_ecef(const Vec3& ned) const { return origin_ecef_ + r_en_.transpose() * ned; }
Geodetic LocalNed::to_geodetic(const Vec3& ned) const { return ecef_to_geodetic(ned_to_ecef(ned)); }

Mat3 m321(double h, double p, double r) {
  const double cg = std::cos(h), sg = std::sin(h);  // γ heading
  const double cb = std::cos(p), sb = std::sin(p);  // β pitch
  const double ca = std::cos(r), sa = std::sin(r);  // α roll
  Mat3 m;
  m << cb * cg,                    cb * sg,                    -sb,
       -ca * sg + sa * sb * cg,    ca * cg + sa * sb * sg,     sa * cb,
       sa * sg + ca * sb * cg,     -sa * cg + ca * sb * sg,    ca * cb;
  return m;
}

Vec3 m321_to_euler(const Mat3& m) {
  const double pitch = -std::asin(std::clamp(m(0, 2), -1.0, 1.0));
  const double heading = std::atan2(m(0, 1), m(0, 0));
  const double roll = std::atan2(m(1, 2), m(2, 2));
  return {heading, pitch, roll};
}

double true_heading_from_magnetic(double magnetic_heading_rad, double declination_rad) {
  double h = std::fmod(magnetic_heading_rad + declination_rad, 2 * M_PI);
  if (h < 0) h += 2 * M_PI;
  return h;
}

Mat3 camera_alignment(double yaw, double pitch, double roll) { return m321(yaw, pitch, roll); }

Rae cartesian_to_rae(const Vec3& v) {
  Rae r;
  r.range_m = v.norm();
  r.azimuth_rad = std::atan2(v.y(), v.x());
  r.elevation_rad = std::atan2(-v.z(), std::hypot(v.x(), v.y()));
  return r;
}

Vec3 rae_to_cartesian(const Rae& r) { return r.range_m * los_unit(r.azimuth_rad, r.elevation_rad); }

Vec3 los_unit(double az, double el) {
  const double ce = std::cos(el);
  return {ce * std::cos(az), ce * std::sin(az), -std::sin(el)};
}

Eigen::Matrix3d rae_jacobian(const Vec3& v) {
  const double x = v.x(), y = v.y(), z = v.z();
  const double rho2 = x * x + y * y;
  const double rho = std::sqrt(rho2);
  const double r2 = rho2 + z * z;
  const double r = std::sqrt(r2);
  Eigen::Matrix3d j;
  j.row(0) << x / r, y / r, z / r;
  j.row(1) << -y / rho2, x / rho2, 0.0;
  // el = atan2(-z, rho): d/dx = z x / (rho r^2), d/dy = z y / (rho r^2), d/dz = -rho / r^2
  j.row(2) << z * x / (rho * r2), z * y / (rho * r2), -rho / r2;
  return j;
}

Mat3 skew(const Vec3& v) {
  Mat3 s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

}  // namespace dsaa::core
