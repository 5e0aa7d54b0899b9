#include "dsaa/vision/camera_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dsaa/core/units.hpp"

namespace dsaa::vision {

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("CameraModel: " + what);
}
}  // namespace

CameraModel::CameraModel(int width, int height, Intrinsics k, Distortion d, core::Mat3 r)
    : width_(width), height_(height), k_(k), d_(d), r_bc_(r) {
  require(width >= 1 && height >= 1, "image size must be >= 1 x 1 (got " + std::to_string(width) +
                                         " x " + std::to_string(height) + ")");
  require(core::all_finite(k.fx, k.fy, k.cx, k.cy, k.skew), "intrinsics must be finite");
  require(k.fx > 0 && k.fy > 0, "focal lengths must be > 0");
  require(core::all_finite(d.k1, d.k2, d.p1, d.p2, d.k3), "distortion coefficients must be finite");
  require(r.allFinite(), "alignment must be finite");
  require((r * r.transpose() - core::Mat3::Identity()).cwiseAbs().maxCoeff() < 1e-6 &&
              r.determinant() > 0,
          "alignment must be a proper rotation matrix");
}

const std::set<std::string>& CameraModel::config_keys() {
  static const std::set<std::string> keys{"width_px", "height_px", "fx_px", "fy_px", "cx_px",
                                          "cy_px",    "skew",      "k1",    "k2",    "p1",
                                          "p2",       "k3",        "alignment"};
  return keys;
}

CameraModel CameraModel::from_config(const config::Config& c) {
  const int w = static_cast<int>(c.get_range("width_px", 1, 100000));
  const int h = static_cast<int>(c.get_range("height_px", 1, 100000));
  Intrinsics k{c.get_range("fx_px", 1, 1e6), c.get_range("fy_px", 1, 1e6),
               c.get_range("cx_px", -1e5, 1e5), c.get_range("cy_px", -1e5, 1e5),
               c.get_range("skew", -1, 1, 0.0)};
  Distortion d{c.get_range("k1", -10, 10, 0.0), c.get_range("k2", -10, 10, 0.0),
               c.get_range("p1", -1, 1, 0.0), c.get_range("p2", -1, 1, 0.0),
               c.get_range("k3", -10, 10, 0.0)};
  core::Mat3 r = core::Mat3::Identity();
  if (auto a = c.optional_child("alignment")) {
    a->check_keys({"yaw_deg", "pitch_deg", "roll_deg"});
    r = core::camera_alignment(a->get_angle("yaw_deg", 0.0), a->get_angle("pitch_deg", 0.0),
                               a->get_angle("roll_deg", 0.0));
  }
  try {
    return CameraModel(w, h, k, d, r);
  } catch (const std::invalid_argument& e) {
    c.fail("", e.what());
  }
}

CameraModel CameraModel::panchromatic_default() {
  // Thesis table 3.4: fc = [1434.115; 1436.389], cc = [643.563; 473.611], alpha_c = 0,
  // kc = [-0.240; 0.201; 0.001; 0.002; 0.000].
  return CameraModel(1280, 960, Intrinsics{1434.115, 1436.389, 643.563, 473.611, 0.0},
                     Distortion{-0.240, 0.201, 0.001, 0.002, 0.000}, core::Mat3::Identity());
}

CameraModel CameraModel::from_fov(int width, int height, double fov_h, double fov_v,
                                  core::Mat3 r) {
  require(core::all_finite(fov_h, fov_v) && fov_h > 0 && fov_h < core::kPi && fov_v > 0 &&
              fov_v < core::kPi,
          "field of view must lie in (0, pi)");
  // Edges at -0.5 and width-0.5, principal point at the centre of that span.
  const double fx = 0.5 * width / std::tan(0.5 * fov_h);
  const double fy = 0.5 * height / std::tan(0.5 * fov_v);
  return CameraModel(width, height, Intrinsics{fx, fy, 0.5 * (width - 1), 0.5 * (height - 1), 0.0},
                     Distortion{}, r);
}

Eigen::Vector2d CameraModel::distort_normalized(const Eigen::Vector2d& xn) const {
  const double x = xn.x(), y = xn.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d_.k1 + r2 * (d_.k2 + r2 * d_.k3));
  const double dx = 2.0 * d_.p1 * x * y + d_.p2 * (r2 + 2.0 * x * x);
  const double dy = d_.p1 * (r2 + 2.0 * y * y) + 2.0 * d_.p2 * x * y;
  return {x * radial + dx, y * radial + dy};
}

Eigen::Vector2d CameraModel::undistort_normalized(const Eigen::Vector2d& xd) const {
  Eigen::Vector2d x = xd;
  for (int it = 0; it < 50; ++it) {
    const double a = x.x(), b = x.y();
    const double r2 = a * a + b * b;
    const double radial = 1.0 + r2 * (d_.k1 + r2 * (d_.k2 + r2 * d_.k3));
    const double dradial = d_.k1 + r2 * (2.0 * d_.k2 + 3.0 * r2 * d_.k3);  // d radial / d r2
    Eigen::Matrix2d j;
    j(0, 0) = radial + a * dradial * 2 * a + 2 * d_.p1 * b + d_.p2 * 6 * a;
    j(0, 1) = a * dradial * 2 * b + 2 * d_.p1 * a + d_.p2 * 2 * b;
    j(1, 0) = b * dradial * 2 * a + d_.p1 * 2 * a + 2 * d_.p2 * b;
    j(1, 1) = radial + b * dradial * 2 * b + d_.p1 * 6 * b + 2 * d_.p2 * a;
    const Eigen::Vector2d f = distort_normalized(x) - xd;
    const Eigen::Vector2d step = j.partialPivLu().solve(f);
    if (!step.allFinite()) break;
    x -= step;
    if (step.norm() < 1e-13) break;
  }
  return x;
}

Eigen::Vector2d CameraModel::normalized_to_pixel(const Eigen::Vector2d& xd) const {
  return {k_.fx * (xd.x() + k_.skew * xd.y()) + k_.cx, k_.fy * xd.y() + k_.cy};
}

Eigen::Vector2d CameraModel::pixel_to_normalized(const Eigen::Vector2d& uv) const {
  const double yd = (uv.y() - k_.cy) / k_.fy;
  const double xd = (uv.x() - k_.cx) / k_.fx - k_.skew * yd;
  return {xd, yd};
}

std::optional<Eigen::Vector2d> CameraModel::project_crf(const core::Vec3& p) const {
  if (!p.allFinite() || p.x() <= 0) return std::nullopt;
  return normalized_to_pixel(distort_normalized({p.y() / p.x(), p.z() / p.x()}));
}

std::optional<Eigen::Vector2d> CameraModel::project_brf(const core::Vec3& p) const {
  return project_crf(r_bc_ * p);
}

core::Vec3 CameraModel::pixel_to_crf_ray(const Eigen::Vector2d& uv) const {
  const Eigen::Vector2d xn = undistort_normalized(pixel_to_normalized(uv));
  return core::Vec3(1.0, xn.x(), xn.y()).normalized();
}

core::Vec3 CameraModel::pixel_to_brf_ray(const Eigen::Vector2d& uv) const {
  return r_bc_.transpose() * pixel_to_crf_ray(uv);
}

bool CameraModel::in_image(const Eigen::Vector2d& uv, double margin_px) const {
  return uv.allFinite() && uv.x() >= -0.5 + margin_px && uv.x() <= width_ - 0.5 - margin_px &&
         uv.y() >= -0.5 + margin_px && uv.y() <= height_ - 0.5 - margin_px;
}

bool CameraModel::in_fov_brf(double az, double el) const {
  if (!core::all_finite(az, el)) return false;
  const core::Vec3 los = core::los_unit(az, el);
  const auto uv = project_brf(los);
  if (!uv || !in_image(*uv)) return false;
  // Reject fold-back: the pixel must map back onto the same line of sight.
  return pixel_to_brf_ray(*uv).dot(los) > std::cos(1e-6);
}

double CameraModel::fov_horizontal_rad() const {
  const core::Vec3 l = pixel_to_crf_ray({-0.5, k_.cy});
  const core::Vec3 r = pixel_to_crf_ray({width_ - 0.5, k_.cy});
  return std::acos(std::clamp(l.dot(r), -1.0, 1.0));
}

double CameraModel::fov_vertical_rad() const {
  const core::Vec3 t = pixel_to_crf_ray({k_.cx, -0.5});
  const core::Vec3 b = pixel_to_crf_ray({k_.cx, height_ - 0.5});
  return std::acos(std::clamp(t.dot(b), -1.0, 1.0));
}

Eigen::Matrix2d CameraModel::angle_jacobian(const Eigen::Vector2d& uv) const {
  constexpr double h = 1e-3;  // [px] central differences, truncation error ~h^2
  auto angles = [&](const Eigen::Vector2d& p) {
    const core::Rae rae = core::cartesian_to_rae(pixel_to_brf_ray(p));
    return Eigen::Vector2d(rae.azimuth_rad, rae.elevation_rad);
  };
  Eigen::Matrix2d j;
  for (int c = 0; c < 2; ++c) {
    Eigen::Vector2d dp = Eigen::Vector2d::Zero();
    dp[c] = h;
    const Eigen::Vector2d a = angles(uv + dp), b = angles(uv - dp);
    j(0, c) = core::angle_diff(a[0], b[0]) / (2 * h);
    j(1, c) = (a[1] - b[1]) / (2 * h);
  }
  return j;
}

}  // namespace dsaa::vision
