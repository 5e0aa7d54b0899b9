// Pinhole camera with the plumb-bob (Brown-Conrady, Bouguet toolbox) distortion model, thesis
// 3.2.1 (tables 3.4-3.5), and the BRF -> CRF alignment of 3.2.2.
//
// Frames: CRF has the BRF axis convention with X along the boresight, Y right (image u), Z down
// (image v). Normalized coordinates are x = Y/X, y = Z/X. Pixel coordinates are 0-based with
// the centre of the top-left pixel at (0, 0); the image covers [-0.5, width-0.5] x
// [-0.5, height-0.5]. Bouguet's pixel law: u = fx (xd + skew yd) + cx, v = fy yd + cy.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <set>
#include <string>

#include "dsaa/config/config.hpp"
#include "dsaa/core/frames.hpp"

namespace dsaa::vision {

struct Intrinsics {
  double fx, fy, cx, cy, skew;  // [px] focal lengths and principal point, skew [-] (alpha_c)
};

struct Distortion {
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;  // [-] plumb bob, Bouguet kc order
};

class CameraModel {
 public:
  /// Throws std::invalid_argument naming the bad parameter (non-finite, size < 1, focal <= 0,
  /// alignment not a rotation).
  CameraModel(int width, int height, Intrinsics k, Distortion d, core::Mat3 alignment_brf_to_crf);

  /// Keys: width_px, height_px, fx_px, fy_px, cx_px, cy_px, skew, k1, k2, p1, p2, k3 (default 0),
  /// alignment: {yaw_deg, pitch_deg, roll_deg} (default boresight on the nose). Throws
  /// config::ConfigError naming the key.
  static CameraModel from_config(const config::Config& c);
  /// Keys accepted by from_config (for check_keys in a larger camera block).
  static const std::set<std::string>& config_keys();
  /// Panchromatic camera of thesis table 3.4, 1280 x 960, boresight on the nose.
  static CameraModel panchromatic_default();
  /// A distortion-free camera with the given field of view (fx, fy derived from it), principal
  /// point at the image centre: e.g. the IR cameras, 24 x 18 deg at 320 x 240 (thesis fig. 3.25).
  static CameraModel from_fov(int width, int height, double fov_h_rad, double fov_v_rad,
                              core::Mat3 alignment_brf_to_crf = core::Mat3::Identity());

  int width() const { return width_; }
  int height() const { return height_; }
  const Intrinsics& intrinsics() const { return k_; }
  const Distortion& distortion() const { return d_; }
  const core::Mat3& alignment() const { return r_bc_; }  // BRF -> CRF

  Eigen::Vector2d distort_normalized(const Eigen::Vector2d& xn) const;
  /// Newton iteration on the distortion law, converged to 1e-12 in normalized units.
  Eigen::Vector2d undistort_normalized(const Eigen::Vector2d& xd) const;

  Eigen::Vector2d normalized_to_pixel(const Eigen::Vector2d& xd) const;
  Eigen::Vector2d pixel_to_normalized(const Eigen::Vector2d& uv) const;  // distorted coordinates

  std::optional<Eigen::Vector2d> project_crf(const core::Vec3& p_crf) const;  // nullopt if X <= 0
  std::optional<Eigen::Vector2d> project_brf(const core::Vec3& p_brf) const;
  core::Vec3 pixel_to_crf_ray(const Eigen::Vector2d& uv) const;  // unit vector
  core::Vec3 pixel_to_brf_ray(const Eigen::Vector2d& uv) const;  // unit vector

  bool in_image(const Eigen::Vector2d& uv, double margin_px = 0) const;
  /// True when the BRF direction projects inside the image (a projection that folds back
  /// through the distortion polynomial far outside the lens's field does not count).
  bool in_fov_brf(double azimuth_rad, double elevation_rad) const;
  /// Angle between the rays through the left and right (top and bottom) image edges at the
  /// principal point's row (column).
  double fov_horizontal_rad() const;
  double fov_vertical_rad() const;

  /// 2x2 Jacobian d(az, el)_BRF / d(u, v) at a pixel, for the measurement covariance.
  Eigen::Matrix2d angle_jacobian(const Eigen::Vector2d& uv) const;

 private:
  int width_, height_;
  Intrinsics k_;
  Distortion d_;
  core::Mat3 r_bc_;
};

}  // namespace dsaa::vision
