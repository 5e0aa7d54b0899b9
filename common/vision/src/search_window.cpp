#include "dsaa/vision/search_window.hpp"

#include <algorithm>
#include <cmath>

namespace dsaa::vision {

Eigen::Vector2i window_size(const WindowParams& p, double range_m, int max_w, int max_h) {
  double scale = 1.0;
  if (std::isfinite(range_m) && range_m > 0 && range_m < p.near_range_m) scale = p.near_range_m / range_m;
  const double w = std::min<double>(max_w, std::round(p.width_px * scale));
  const double h = std::min<double>(max_h, std::round(p.height_px * scale));
  return {static_cast<int>(w), static_cast<int>(h)};
}

Window search_window(const WindowParams& p, const Eigen::Vector2d& cue_uv, double range_m,
                     int image_width, int image_height) {
  if (!cue_uv.allFinite() || image_width <= 0 || image_height <= 0) return {};
  const Eigen::Vector2i s = window_size(p, range_m, image_width, image_height);
  // Pixel centres are integers: the window [x, x+w) is centred on the cue.
  const double left = cue_uv.x() - 0.5 * (s.x() - 1);
  const double top = cue_uv.y() - 0.5 * (s.y() - 1);
  if (left > image_width || top > image_height || left + s.x() < 0 || top + s.y() < 0) return {};
  const int x0 = std::max(0, static_cast<int>(std::lround(left)));
  const int y0 = std::max(0, static_cast<int>(std::lround(top)));
  const int x1 = std::min(image_width, static_cast<int>(std::lround(left)) + s.x());
  const int y1 = std::min(image_height, static_cast<int>(std::lround(top)) + s.y());
  Window w{x0, y0, x1 - x0, y1 - y0};
  if (w.empty()) return {};
  return w;
}

Window search_region(const RegionParams& rp, const WindowParams& wp, const Eigen::Vector2d& cue_uv,
                     const Eigen::Matrix2d& cov_px, double range_m, double focal_px, int image_width,
                     int image_height) {
  if (rp.mode == RegionMode::ThesisWindow) return search_window(wp, cue_uv, range_m, image_width, image_height);
  if (!cue_uv.allFinite() || !cov_px.allFinite() || image_width <= 0 || image_height <= 0) return {};
  // Half-size per axis: k sigma of the marginal pixel spread, plus half the largest intruder at
  // the cue range (its centroid may sit on the k-sigma edge; its pixels must still be inside).
  double target_half = 0;
  if (std::isfinite(range_m) && range_m > 0 && focal_px > 0) target_half = 0.5 * focal_px * rp.target_span_m / range_m;
  const double hw = std::max(rp.min_half_width_px, rp.k_sigma * std::sqrt(std::max(0.0, cov_px(0, 0))) + target_half);
  const double hh = std::max(rp.min_half_height_px, rp.k_sigma * std::sqrt(std::max(0.0, cov_px(1, 1))) + target_half);
  const double left = cue_uv.x() - hw, right = cue_uv.x() + hw;
  const double top = cue_uv.y() - hh, bottom = cue_uv.y() + hh;
  const int x0 = std::max(0, static_cast<int>(std::floor(left + 0.5)));
  const int y0 = std::max(0, static_cast<int>(std::floor(top + 0.5)));
  const int x1 = std::min(image_width, static_cast<int>(std::floor(right + 0.5)) + 1);
  const int y1 = std::min(image_height, static_cast<int>(std::floor(bottom + 0.5)) + 1);
  if (x1 <= x0 || y1 <= y0) return {};
  return Window{x0, y0, x1 - x0, y1 - y0};
}

double mahalanobis2(const Eigen::Vector2d& uv, const Eigen::Vector2d& cue_uv, const Eigen::Matrix2d& cov_px) {
  const double det = cov_px.determinant();
  if (!cov_px.allFinite() || !(cov_px(0, 0) > 0) || !(det > 0)) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector2d d = uv - cue_uv;
  return d.dot(cov_px.inverse() * d);
}

}  // namespace dsaa::vision
