#include <gtest/gtest.h>

#include <cmath>

#include "dsaa/core/stats.hpp"

using namespace dsaa::core;

TEST(Stats, RunningMeanAndStd) {
  RunningStats s;
  for (double x : {2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0}) s.add(x);
  EXPECT_DOUBLE_EQ(s.mean(), 5.0);
  EXPECT_NEAR(s.variance(), 32.0 / 7.0, 1e-12);  // sample variance
  EXPECT_EQ(s.min(), 2.0);
  EXPECT_EQ(s.max(), 9.0);
}

TEST(Stats, Percentile) {
  EXPECT_DOUBLE_EQ(percentile({1, 2, 3, 4, 5}, 50), 3.0);
  EXPECT_DOUBLE_EQ(percentile({1, 2, 3, 4}, 50), 2.5);
  EXPECT_DOUBLE_EQ(percentile({10}, 99), 10.0);
  EXPECT_TRUE(std::isnan(percentile({}, 50)));
}

// Published chi-square table values.
TEST(Stats, Chi2Quantiles) {
  EXPECT_NEAR(chi2_quantile(0.95, 1), 3.841, 1e-3);
  EXPECT_NEAR(chi2_quantile(0.99, 2), 9.210, 1e-3);
  EXPECT_NEAR(chi2_quantile(0.95, 3), 7.815, 1e-3);
  // scipy.stats.chi2.ppf: 19.0228, 2.7004, 985.0320 (100-run NEES bounds for 9 states).
  EXPECT_NEAR(chi2_quantile(0.975, 9), 19.023, 0.05);
  EXPECT_NEAR(chi2_quantile(0.025, 9), 2.700, 0.05);
  EXPECT_NEAR(chi2_quantile(0.975, 900), 985.032, 0.05);
}

TEST(Stats, NeesHandValuesAndRefusals) {
  Eigen::Matrix<double, 9, 9> p = Eigen::Matrix<double, 9, 9>::Identity() * 4.0;
  Eigen::Matrix<double, 9, 1> e = Eigen::Matrix<double, 9, 1>::Zero();
  e(0) = 2.0;  // error 2 with variance 4 -> 1
  e(4) = 6.0;  // error 6 with variance 4 -> 9
  EXPECT_NEAR(nees(e, p), 10.0, 1e-12);
  EXPECT_NEAR(nees(e.head<3>(), p.topLeftCorner<3, 3>()), 1.0, 1e-12);
  // The symmetric part counts: an antisymmetric addition changes nothing.
  Eigen::Matrix2d q;
  q << 4, 1, -1, 4;
  EXPECT_NEAR(nees(Eigen::Vector2d(2, 0), q), 1.0, 1e-12);
  EXPECT_TRUE(std::isnan(nees(e, Eigen::Matrix<double, 9, 9>::Zero().eval())));  // not positive definite
  p(3, 3) = std::nan("");
  EXPECT_TRUE(std::isnan(nees(e, p)));
  EXPECT_TRUE(std::isnan(nees(Eigen::Vector2d(std::nan(""), 0), Eigen::Matrix2d::Identity().eval())));
}
