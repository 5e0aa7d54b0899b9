// Thresholds on the gradient magnitude, thesis 6.1.2: a range-dependent table (about 42 near to
// 39 far on 8-bit intensities) and the adaptive alternative that fits the Rayleigh distribution
// of the window's gradient magnitudes (Voorhees and Poggio) and sets the threshold for a chosen
// per-pixel false-alarm probability: P(g > T) = exp(-T^2 / (2 s^2))  =>  T = s sqrt(-2 ln Pfa).
#pragma once

#include <opencv2/core.hpp>
#include <utility>
#include <vector>

namespace dsaa::vision {

/// Piecewise-linear threshold against range, clamped at the ends of the table.
class RangeThresholdTable {
 public:
  RangeThresholdTable() = default;
  /// (range_m, threshold) pairs; throws std::invalid_argument unless ranges are finite, > 0 and
  /// strictly increasing and thresholds finite and > 0.
  explicit RangeThresholdTable(std::vector<std::pair<double, double>> points);
  /// Threshold at a range; a NaN range (unknown) gives the far-range end of the table.
  double at(double range_m) const;
  double far() const { return points_.back().second; }
  const std::vector<std::pair<double, double>>& points() const { return points_; }

 private:
  std::vector<std::pair<double, double>> points_{{350.0, 42.0}, {3000.0, 39.0}};
};

/// Rayleigh scale s of a set of non-negative magnitudes, estimated robustly from their median
/// (median = s sqrt(2 ln 2)), so the few target pixels do not bias it. Pixels where mask != 0
/// are used (empty mask: all). Returns 0 for an empty set.
double rayleigh_sigma_from_median(const cv::Mat1f& magnitude, const cv::Mat1b& mask = cv::Mat1b());

/// The same from every step-th row and column (a quarter of the work for step 2).
double rayleigh_sigma_from_median(const cv::Mat1f& magnitude, int step);

/// Maximum-likelihood Rayleigh scale: s^2 = sum(g^2) / (2N).
double rayleigh_sigma_ml(const cv::Mat1f& magnitude);

/// T = s sqrt(-2 ln pfa); pfa in (0, 1).
double rayleigh_threshold(double sigma, double false_alarm_probability);

}  // namespace dsaa::vision
