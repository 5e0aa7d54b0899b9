#include "dsaa/vision/false_alarm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dsaa::vision {

double saturated_fraction(const cv::Mat& image, double level) {
  if (image.empty() || image.channels() != 1) return std::numeric_limits<double>::quiet_NaN();
  size_t n = 0;
  if (image.depth() == CV_8U) {
    const int l = static_cast<int>(std::ceil(level));
    for (int r = 0; r < image.rows; ++r) {
      const uchar* p = image.ptr<uchar>(r);
      for (int c = 0; c < image.cols; ++c) n += p[c] >= l;
    }
  } else if (image.depth() == CV_16U) {
    const int l = static_cast<int>(std::ceil(level));
    for (int r = 0; r < image.rows; ++r) {
      const uint16_t* p = image.ptr<uint16_t>(r);
      for (int c = 0; c < image.cols; ++c) n += p[c] >= l;
    }
  } else {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return static_cast<double>(n) / static_cast<double>(image.total());
}

double haze_attenuation_coefficient(const SpanParams& p, double altitude_m) {
  return p.sigma_v0_per_m * std::exp(-std::max(0.0, altitude_m) / p.scale_height_m);
}

double attenuated_length_factor(const SpanParams& p, double range_m, double altitude_m) {
  return std::exp(-haze_attenuation_coefficient(p, altitude_m) * range_m);
}

SpanBand expected_span_px(const SpanParams& p, double focal_px, double range_m, double altitude_m,
                          const Window& window) {
  const double window_limit = p.max_window_fraction * std::max(window.width, window.height);
  if (!std::isfinite(range_m) || range_m <= 0) return {p.min_extent_px, window_limit};
  const double c = attenuated_length_factor(p, range_m, altitude_m);
  const double lo = focal_px * p.min_wingspan_m * c / range_m * (1.0 - p.tolerance);
  const double hi = focal_px * p.max_wingspan_m * c / range_m * (1.0 + p.tolerance) + p.edge_margin_px;
  SpanBand b{std::max(p.min_extent_px, lo), std::min(window_limit, hi)};
  if (b.max_px < b.min_px) b.max_px = b.min_px;
  return b;
}

}  // namespace dsaa::vision
