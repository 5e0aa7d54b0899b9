#include "dsaa/tracking/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace dsaa::tracking;

TEST(Metrics, AngleError) {
  EXPECT_NEAR(angle_error_rad(Vec3(1000, 0, 0), Vec3(1000, 1000, 0)), M_PI / 4, 1e-12);
  EXPECT_NEAR(angle_error_rad(Vec3(1, 0, 0), Vec3(5, 0, 0)), 0.0, 1e-12);
}

TEST(Metrics, OspaHandValues) {
  const std::vector<Vec3> x = {Vec3(0, 0, 0)};
  const std::vector<Vec3> y = {Vec3(3, 4, 0), Vec3(100, 0, 0)};
  // p = 1, c = 10: best pairing distance 5, one unmatched at c: (5 + 10) / 2.
  EXPECT_NEAR(ospa(x, y, 10, 1), 7.5, 1e-12);
  // p = 2: sqrt((25 + 100) / 2).
  EXPECT_NEAR(ospa(x, y, 10, 2), std::sqrt(62.5), 1e-12);
  EXPECT_NEAR(ospa(y, x, 10, 2), std::sqrt(62.5), 1e-12);  // symmetric
  EXPECT_EQ(ospa({}, {}, 10, 1), 0.0);
  EXPECT_EQ(ospa({}, y, 10, 1), 10.0);
  // Optimal, not greedy: pairs (0,0)-(1,0) and (2,0)-(3.5,0): greedy nearest on x0 would pick
  // (1,0) for it anyway; swap check with {0, 2} vs {1.9, 4}: optimal 1.9 + 2 = 3.9 vs 0.1+4.
  const std::vector<Vec3> a = {Vec3(0, 0, 0), Vec3(2, 0, 0)}, b = {Vec3(1.9, 0, 0), Vec3(4, 0, 0)};
  EXPECT_NEAR(ospa(a, b, 100, 1), (1.9 + 2.0) / 2, 1e-12);
}
