// Reference frames (docs/architecture.md, "Frames"):
//  - WGS84 geodetic (lat, lon [rad], height above ellipsoid [m]) <-> ECEF [m]
//  - ECEF <-> local NED (north-east-down) about a geodetic origin
//  - NED -> BRF by M321(heading, pitch, roll), thesis eq. 3.3 (BRF: X nose, Y right wing, Z down)
//  - BRF -> CRF by a camera alignment matrix (CRF axes as BRF, X along the boresight)
//  - range/azimuth/elevation <-> Cartesian in any of these frames: azimuth = atan2(y, x),
//    elevation positive up = atan2(-z, hypot(x, y)).
#pragma once

#include <Eigen/Dense>

namespace dsaa::core {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// WGS84 ellipsoid constants (NIMA TR8350.2).
struct Wgs84 {
  static constexpr double a = 6378137.0;                // semi-major axis [m]
  static constexpr double f = 1.0 / 298.257223563;      // flattening [-]
  static constexpr double b = a * (1.0 - f);            // semi-minor axis [m]
  static constexpr double e2 = f * (2.0 - f);           // first eccentricity squared [-]
  static constexpr double ep2 = e2 / (1.0 - e2);        // second eccentricity squared [-]
};

/// Geodetic position on WGS84.
struct Geodetic {
  double lat_rad = 0;  // [rad] [@range -pi/2, pi/2]
  double lon_rad = 0;  // [rad] [@range -pi, pi]
  double alt_m = 0;    // [m] height above the ellipsoid
};

Vec3 geodetic_to_ecef(const Geodetic& g);
/// Exact to < 1e-9 m for heights between -10 km and 1000 km (iterative, converges in < 6 steps).
Geodetic ecef_to_geodetic(const Vec3& ecef);

/// Rotation ECEF -> NED at a geodetic latitude/longitude.
Mat3 ecef_to_ned_rotation(double lat_rad, double lon_rad);

/// A local tangent-plane NED frame fixed at a geodetic origin.
class LocalNed {
 public:
  LocalNed() = default;
  explicit LocalNed(const Geodetic& origin);
  const Geodetic& origin() const { return origin_; }
  Vec3 to_ned(const Geodetic& g) const;
  Vec3 ecef_to_ned(const Vec3& ecef) const;
  Geodetic to_geodetic(const Vec3& ned) const;
  Vec3 ned_to_ecef(const Vec3& ned) const;
  /// Rotates a vector (velocity, a difference) from ECEF to this NED frame (no translation).
  Vec3 rotate_to_ned(const Vec3& v_ecef) const { return r_en_ * v_ecef; }

 private:
  Geodetic origin_{};
  Vec3 origin_ecef_ = Vec3::Zero();
  Mat3 r_en_ = Mat3::Identity();  // ECEF -> NED
};

/// M321(heading γ, pitch β, roll α): NED -> BRF direction cosine matrix, thesis eq. 3.3.
Mat3 m321(double heading_rad, double pitch_rad, double roll_rad);

/// A BRF direction seen at attitude `from` (its NED -> BRF matrix, m321), expressed in the BRF
/// at attitude `to` (same NED direction): to * from^T * v. eo_detection moves a cue from the
/// request's BRF into the BRF of the (older) frame it searches.
inline Vec3 rebase_brf(const Vec3& v_brf, const Mat3& from_ned_to_brf, const Mat3& to_ned_to_brf) {
  return to_ned_to_brf * (from_ned_to_brf.transpose() * v_brf);
}

/// Euler angles (heading, pitch, roll) of an NED -> BRF matrix, the inverse of m321.
Vec3 m321_to_euler(const Mat3& m);

/// True heading from an AHRS magnetic heading: thesis 3.2.2 adds the magnetic declination
/// (positive east).
double true_heading_from_magnetic(double magnetic_heading_rad, double declination_rad);

/// Camera alignment: BRF -> CRF. The alignment matrix is built from the camera's mounting
/// angles (yaw, pitch, roll of the boresight with respect to BRF), with the same M321 law.
Mat3 camera_alignment(double yaw_rad, double pitch_rad, double roll_rad);

/// Range, azimuth and elevation of a Cartesian vector in the frame it is expressed in.
struct Rae {
  double range_m = 0;
  double azimuth_rad = 0;    // atan2(y, x), [-pi, pi]
  double elevation_rad = 0;  // atan2(-z, hypot(x, y)), positive up, [-pi/2, pi/2]
};

Rae cartesian_to_rae(const Vec3& v);
Vec3 rae_to_cartesian(const Rae& r);
/// Unit line of sight for an azimuth/elevation pair.
Vec3 los_unit(double azimuth_rad, double elevation_rad);

/// Jacobian d(range, az, el)/d(x, y, z) at v (v must not be the origin).
Eigen::Matrix3d rae_jacobian(const Vec3& v);

/// Skew-symmetric cross-product matrix [v]x.
Mat3 skew(const Vec3& v);

}  // namespace dsaa::core
