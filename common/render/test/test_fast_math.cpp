// The renderer's vectorisable single-precision functions (sincos included) and its sensor-noise generator
// (src/fast_math.hpp) against libm and the normal distribution.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "../src/fast_math.hpp"

using namespace dsaa::render;

TEST(FastMath, ElementaryFunctionsMatchLibm) {
  double e_exp = 0, e_log = 0, e_cos = 0, e_atan = 0;
  for (int i = 0; i <= 200000; ++i) {
    const double t = i / 200000.0;
    const float x = static_cast<float>(-87.0 + 175.0 * t);
    e_exp = std::max(e_exp, std::abs(fast::exp(x) - std::exp(double(x))) / std::exp(double(x)));
    const float y = static_cast<float>(std::pow(10.0, -37.0 + 38.0 * t));  // 1e-37 .. 10
    e_log = std::max(e_log, std::abs(fast::log(y) - std::log(double(y))) / std::max(1.0, std::abs(std::log(double(y)))));
    const float u = static_cast<float>(t);
    e_cos = std::max(e_cos, std::abs(fast::cos_2pi(u) - std::cos(2 * M_PI * double(u))));
    float c, s;
    fast::sincos_2pi(u, c, s);
    e_cos = std::max({e_cos, std::abs(c - std::cos(2 * M_PI * double(u))), std::abs(s - std::sin(2 * M_PI * double(u)))});
    const double a = M_PI * t;  // angle of (x, y) = (cos a, sin a) at radius 0.001 .. 1
    const double r = 0.001 + t;
    const float ya = static_cast<float>(r * std::sin(a)), xa = static_cast<float>(r * std::cos(a));
    e_atan = std::max(e_atan, std::abs(fast::atan2_upper(ya, xa) - std::atan2(double(ya), double(xa))));
  }
  EXPECT_LT(e_exp, 3e-7);
  EXPECT_LT(e_log, 3e-7);
  EXPECT_LT(e_cos, 3e-7);
  EXPECT_LT(e_atan, 3e-7);
  EXPECT_EQ(fast::atan2_upper(0, 0), 0.0f);
  EXPECT_NEAR(fast::atan2_upper(4.654e-3f, 1.0f), std::atan(double(4.654e-3f)), 1e-9);  // the solar radius
  EXPECT_EQ(fast::exp(-1e9f), fast::exp(-87.3f));                        // clamped, no NaN
  EXPECT_EQ(fast::log(1.0f), 0.0f);
}

TEST(FastMath, PixelNoiseIsStandardNormalAndIndependent) {
  const fast::NoiseKey k5 = fast::noise_key(hash64(1, 5, 0x9015E)), k6 = fast::noise_key(hash64(1, 6, 0x9015E));
  constexpr int n = 1 << 21;  // more than a 1280 x 960 frame
  double s1 = 0, s2 = 0, s4 = 0, right = 0, below = 0, frames = 0, max_abs = 0;
  long beyond3 = 0, beyond4 = 0;
  std::vector<float> z(n);
  for (int i = 0; i < n; ++i) z[i] = fast::pixel_gaussian(k5, static_cast<uint32_t>(i));
  for (int i = 0; i < n; ++i) {
    const double g = z[i];
    s1 += g, s2 += g * g, s4 += g * g * g * g;
    if (i + 1 < n) right += g * z[i + 1];
    if (i + 1280 < n) below += g * z[i + 1280];
    frames += g * fast::pixel_gaussian(k6, static_cast<uint32_t>(i));  // the same pixel, next frame
    beyond3 += std::abs(g) > 3;
    beyond4 += std::abs(g) > 4;
    max_abs = std::max(max_abs, std::abs(g));
  }
  const double se = 1.0 / std::sqrt(double(n));
  EXPECT_NEAR(s1 / n, 0.0, 5 * se);
  EXPECT_NEAR(s2 / n, 1.0, 5 * std::sqrt(2.0) * se);
  EXPECT_NEAR(s4 / n, 3.0, 5 * std::sqrt(96.0) * se);  // normal kurtosis; var(z^4) = 96
  EXPECT_NEAR(right / n, 0.0, 5 * se);                // neighbours along a row
  EXPECT_NEAR(below / n, 0.0, 5 * se);                // neighbours along a column
  EXPECT_NEAR(frames / n, 0.0, 5 * se);               // the same pixel in the next frame
  // Tails: P(|z| > 3) = 2.70e-3, P(|z| > 4) = 6.33e-5.
  EXPECT_NEAR(beyond3 / double(n), 2.70e-3, 5 * std::sqrt(2.70e-3 / n));
  EXPECT_NEAR(beyond4 / double(n), 6.33e-5, 5 * std::sqrt(6.33e-5 / n));
  EXPECT_GT(max_abs, 4.5);
  EXPECT_LE(max_abs, 6.67);
}
