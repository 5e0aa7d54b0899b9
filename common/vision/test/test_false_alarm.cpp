// Sun presence detector and the intruder span band with haze attenuation (eq. 6.1).
#include <gtest/gtest.h>

#include <cmath>

#include "dsaa/vision/false_alarm.hpp"

using namespace dsaa::vision;

TEST(SunPresence, SaturatedFraction) {
  cv::Mat1b img(100, 100, uchar(120));
  img(cv::Rect(0, 0, 40, 40)).setTo(255);  // 1600 of 10000 pixels
  EXPECT_DOUBLE_EQ(saturated_fraction(img, 255), 0.16);
  cv::Mat_<uint16_t> ir(100, 100, uint16_t(8000));
  ir(cv::Rect(0, 0, 10, 100)).setTo(16383);
  EXPECT_DOUBLE_EQ(saturated_fraction(ir, 16383), 0.10);
  EXPECT_TRUE(std::isnan(saturated_fraction(cv::Mat(), 255)));
  EXPECT_TRUE(std::isnan(saturated_fraction(cv::Mat3b(4, 4), 255)));
}

TEST(SpanBand, HazeAttenuationByHand) {
  SpanParams p;  // sigma_v0 = 3.9e-4 1/m, H = 1200 m
  // sigma_v(1200) = 3.9e-4 / e = 1.43473e-4; C_R(2000 m) = exp(-0.286946) = 0.750552.
  EXPECT_NEAR(haze_attenuation_coefficient(p, 1200), 1.4347298e-4, 1e-10);
  EXPECT_NEAR(attenuated_length_factor(p, 2000, 1200), 0.7505523, 1e-7);
  EXPECT_DOUBLE_EQ(attenuated_length_factor(p, 0, 0), 1.0);
  EXPECT_LT(haze_attenuation_coefficient(p, 3000), haze_attenuation_coefficient(p, 500));
}

TEST(SpanBand, P92ToB737AtRange) {
  // f = 1434.115 px, R = 2000 m, h = 1200 m, C = 0.7505523:
  // min = f 9.3 C / R (1 - 0.5) = 2.50258 px; max = f 34.3 C / R (1 + 0.5) + 3 = 30.68983 px.
  SpanParams p;
  const Window w{0, 0, 150, 100};
  const SpanBand b = expected_span_px(p, 1434.115, 2000, 1200, w);
  EXPECT_NEAR(b.min_px, 2.50258, 1e-4);
  EXPECT_NEAR(b.max_px, 30.68983, 1e-4);
  // Close in, the upper bound is capped by the window (0.8 * 150 = 120 px).
  EXPECT_NEAR(expected_span_px(p, 1434.115, 100, 0, w).max_px, 120.0, 1e-9);
  // Unknown range: [min_extent_px, 0.8 * larger side].
  const SpanBand u = expected_span_px(p, 1434.115, std::nan(""), 0, w);
  EXPECT_DOUBLE_EQ(u.min_px, 2.0);
  EXPECT_DOUBLE_EQ(u.max_px, 120.0);
}
