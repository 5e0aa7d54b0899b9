#include "dsaa/vision/thresholds.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dsaa::vision {

RangeThresholdTable::RangeThresholdTable(std::vector<std::pair<double, double>> points)
    : points_(std::move(points)) {
  if (points_.empty()) throw std::invalid_argument("threshold table: needs at least one point");
  for (size_t i = 0; i < points_.size(); ++i) {
    const auto& [r, t] = points_[i];
    if (!std::isfinite(r) || r <= 0) throw std::invalid_argument("threshold table: range must be finite and > 0");
    if (!std::isfinite(t) || t <= 0) throw std::invalid_argument("threshold table: threshold must be finite and > 0");
    if (i > 0 && r <= points_[i - 1].first)
      throw std::invalid_argument("threshold table: ranges must increase strictly");
  }
}

double RangeThresholdTable::at(double range_m) const {
  if (!std::isfinite(range_m)) return far();
  if (range_m <= points_.front().first) return points_.front().second;
  if (range_m >= points_.back().first) return points_.back().second;
  for (size_t i = 1; i < points_.size(); ++i) {
    if (range_m <= points_[i].first) {
      const auto& [r0, t0] = points_[i - 1];
      const auto& [r1, t1] = points_[i];
      return t0 + (t1 - t0) * (range_m - r0) / (r1 - r0);
    }
  }
  return far();
}

double rayleigh_sigma_from_median(const cv::Mat1f& magnitude, const cv::Mat1b& mask) {
  std::vector<float> v;
  v.reserve(magnitude.total());
  for (int r = 0; r < magnitude.rows; ++r) {
    const float* m = magnitude[r];
    const uchar* k = mask.empty() ? nullptr : mask[r];
    for (int c = 0; c < magnitude.cols; ++c)
      if (!k || k[c]) v.push_back(m[c]);
  }
  if (v.empty()) return 0.0;
  auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
  return *mid / std::sqrt(2.0 * std::log(2.0));
}

double rayleigh_sigma_from_median(const cv::Mat1f& magnitude, int step) {
  if (step <= 1) return rayleigh_sigma_from_median(magnitude);
  std::vector<float> v;
  v.reserve(magnitude.total() / (step * step) + 1);
  for (int r = 0; r < magnitude.rows; r += step) {
    const float* m = magnitude[r];
    for (int c = 0; c < magnitude.cols; c += step) v.push_back(m[c]);
  }
  if (v.empty()) return 0.0;
  auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
  return *mid / std::sqrt(2.0 * std::log(2.0));
}

double rayleigh_sigma_ml(const cv::Mat1f& magnitude) {
  if (magnitude.empty()) return 0.0;
  double s2 = 0;
  for (int r = 0; r < magnitude.rows; ++r) {
    const float* m = magnitude[r];
    for (int c = 0; c < magnitude.cols; ++c) s2 += double(m[c]) * m[c];
  }
  return std::sqrt(s2 / (2.0 * magnitude.total()));
}

double rayleigh_threshold(double sigma, double pfa) {
  if (!(pfa > 0 && pfa < 1)) throw std::invalid_argument("rayleigh_threshold: false-alarm probability must lie in (0, 1)");
  return sigma * std::sqrt(-2.0 * std::log(pfa));
}

}  // namespace dsaa::vision
