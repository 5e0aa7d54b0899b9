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

}  // namespace dsaa::vision
