// Range threshold table and the Rayleigh fit (Voorhees-Poggio), against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "dsaa/vision/thresholds.hpp"

using namespace dsaa::vision;

TEST(RangeThresholdTable, InterpolatesAndClamps) {
  const RangeThresholdTable t({{350, 42}, {3000, 39}});
  EXPECT_DOUBLE_EQ(t.at(350), 42);
  EXPECT_DOUBLE_EQ(t.at(100), 42);
  EXPECT_DOUBLE_EQ(t.at(3000), 39);
  EXPECT_DOUBLE_EQ(t.at(9000), 39);
  EXPECT_DOUBLE_EQ(t.at(1675), 40.5);  // half way
  EXPECT_DOUBLE_EQ(t.at(std::nan("")), 39);
  EXPECT_THROW(RangeThresholdTable({{1000, 40}, {500, 41}}), std::invalid_argument);
  EXPECT_THROW(RangeThresholdTable({{1000, std::nan("")}}), std::invalid_argument);
  EXPECT_THROW(RangeThresholdTable(std::vector<std::pair<double, double>>{}), std::invalid_argument);
}

TEST(Rayleigh, ThresholdForFalseAlarmProbability) {
  // T = s sqrt(-2 ln Pfa): s = 5, Pfa = 1e-8 -> 5 * 6.0697085 = 30.3485426.
  EXPECT_NEAR(rayleigh_threshold(5.0, 1e-8), 30.3485426, 1e-6);
  // Pfa = exp(-1/2) gives T = s.
  EXPECT_NEAR(rayleigh_threshold(2.0, std::exp(-0.5)), 2.0, 1e-12);
  EXPECT_THROW(rayleigh_threshold(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(rayleigh_threshold(1.0, 1.0), std::invalid_argument);
}

TEST(Rayleigh, FitsQuantileSample) {
  // Exact Rayleigh quantiles g_i = s sqrt(-2 ln(1 - (i + 0.5)/N)), s = 5.
  const int n = 10001;
  cv::Mat1f g(1, n);
  for (int i = 0; i < n; ++i) g(0, i) = static_cast<float>(5.0 * std::sqrt(-2.0 * std::log(1.0 - (i + 0.5) / n)));
  EXPECT_NEAR(rayleigh_sigma_from_median(g), 5.0, 1e-5);
  EXPECT_NEAR(rayleigh_sigma_ml(g), 5.0, 0.01);
  // A few large target pixels barely move the median estimate but do move the ML one.
  for (int i = 0; i < 100; ++i) g(0, i) = 400.f;
  EXPECT_NEAR(rayleigh_sigma_from_median(g), 5.0, 0.1);
  EXPECT_GT(rayleigh_sigma_ml(g), 20.0);
  EXPECT_EQ(rayleigh_sigma_from_median(cv::Mat1f()), 0.0);
}
