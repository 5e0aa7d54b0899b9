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

TEST(Rayleigh, EveryStepthPixelEstimatesTheSameScale) {
  // Rayleigh samples of scale 5 over 300 x 300 pixels: every 2nd row and column (22500 of them)
  // gives the scale within 3 %; step 1 is the full estimate exactly.
  cv::Mat1f g(300, 300);
  cv::RNG rng(11);
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) g(r, c) = static_cast<float>(5.0 * std::sqrt(-2.0 * std::log(1.0 - rng.uniform(0.0, 1.0))));
  const double full = rayleigh_sigma_from_median(g);
  EXPECT_NEAR(full, 5.0, 0.1);
  EXPECT_DOUBLE_EQ(rayleigh_sigma_from_median(g, 1), full);
  EXPECT_NEAR(rayleigh_sigma_from_median(g, 2), 5.0, 0.15);
  EXPECT_NEAR(rayleigh_sigma_from_median(g, 3), 5.0, 0.2);
  // The sample is every step-th pixel: a value only at odd rows is never seen with step 2.
  cv::Mat1f odd(10, 10, 0.f);
  for (int r = 1; r < 10; r += 2) odd.row(r).setTo(7.f);
  EXPECT_DOUBLE_EQ(rayleigh_sigma_from_median(odd, 2), 0.0);
  EXPECT_GT(rayleigh_sigma_from_median(odd), 0.0);
  EXPECT_EQ(rayleigh_sigma_from_median(cv::Mat1f(), 2), 0.0);
}
