#include "dsaa/tracking/motion_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace dsaa::tracking;

TEST(WhiteJerk, TransitionAndNoiseMatchHandValues) {
  const WhiteJerkModel m(2.0);
  const Mat3 f = m.axis_transition(2.0);
  EXPECT_DOUBLE_EQ(f(0, 1), 2.0);
  EXPECT_DOUBLE_EQ(f(0, 2), 2.0);  // t^2 / 2
  EXPECT_DOUBLE_EQ(f(1, 2), 2.0);
  const Mat3 q = m.axis_noise(2.0);
  // q * [t^5/20 t^4/8 t^3/6; t^3/3 t^2/2; t] at t = 2, q = 2.
  EXPECT_DOUBLE_EQ(q(0, 0), 2.0 * 32.0 / 20.0);
  EXPECT_DOUBLE_EQ(q(0, 1), 2.0 * 16.0 / 8.0);
  EXPECT_DOUBLE_EQ(q(0, 2), 2.0 * 8.0 / 6.0);
  EXPECT_DOUBLE_EQ(q(1, 1), 2.0 * 8.0 / 3.0);
  EXPECT_DOUBLE_EQ(q(1, 2), 2.0 * 4.0 / 2.0);
  EXPECT_DOUBLE_EQ(q(2, 2), 2.0 * 2.0);
  // The 9x9 layout puts axis element (i, j) on block (i, j) times I3.
  const Mat9 q9 = m.noise(2.0);
  EXPECT_DOUBLE_EQ(q9(1, 4), q(0, 1));
  EXPECT_DOUBLE_EQ(q9(2, 5), q(0, 1));
  EXPECT_DOUBLE_EQ(q9(1, 3), 0.0);
}

template <typename M>
void expect_composable(const M& m, double t1, double t2) {
  const Mat3 f2 = m.axis_transition(t2);
  const Mat3 whole = m.axis_noise(t1 + t2);
  const Mat3 split = f2 * m.axis_noise(t1) * f2.transpose() + m.axis_noise(t2);
  EXPECT_LT((whole - split).norm(), 1e-10 * whole.norm()) << m.name();
  const Mat3 fw = m.axis_transition(t1 + t2), fs = f2 * m.axis_transition(t1);
  EXPECT_LT((fw - fs).norm(), 1e-12 * fw.norm()) << m.name();
}

TEST(MotionModels, SplitPredictionEqualsOneStep) {
  expect_composable(WhiteJerkModel(0.7), 0.3, 1.1);
  expect_composable(SingerModel(15.0, 2.0), 0.3, 1.1);
  expect_composable(SingerModel(1.0, 2.0), 2.5, 4.0);
}

TEST(Singer, MatchesClosedFormAccelerationTerms) {
  // Exact, well-conditioned closed forms (Singer 1970) for the acceleration rows:
  //   q33 = sigma^2 (1 - e^{-2aT}),  q23 = sigma^2 (1 - e^{-aT})^2 / a  with a = 1/tau.
  const double tau = 5.0, sigma = 3.0, a = 1.0 / tau, T = 2.0;
  const Mat3 q = SingerModel(tau, sigma).axis_noise(T);
  EXPECT_NEAR(q(2, 2), sigma * sigma * (1 - std::exp(-2 * a * T)), 1e-12);
  EXPECT_NEAR(q(1, 2), sigma * sigma * std::pow(1 - std::exp(-a * T), 2) / a, 1e-12);
  // Stationary: for T >> tau the acceleration variance tends to sigma^2.
  EXPECT_NEAR(SingerModel(0.5, sigma).axis_noise(20.0)(2, 2), sigma * sigma, 1e-9);
}

TEST(Singer, LongTimeConstantTendsToWhiteJerk) {
  // With the PSD q = 2 sigma^2 / tau held fixed, tau -> infinity gives the Wiener acceleration.
  const double q = 0.4, tau = 1e6;
  const SingerModel s(tau, std::sqrt(q * tau / 2));
  const WhiteJerkModel w(q);
  const Mat3 qs = s.axis_noise(1.5), qw = w.axis_noise(1.5);
  EXPECT_LT((qs - qw).norm(), 1e-5 * qw.norm());
  EXPECT_LT((s.axis_transition(1.5) - w.axis_transition(1.5)).norm(), 1e-5);
}

TEST(MotionModels, RefuseBadParameters) {
  EXPECT_THROW(WhiteJerkModel(0.0), std::invalid_argument);
  EXPECT_THROW(WhiteJerkModel(std::nan("")), std::invalid_argument);
  EXPECT_THROW(SingerModel(-1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(SingerModel(1.0, 0.0), std::invalid_argument);
}

TEST(Singer, QuadratureMatchesEveryClosedFormTerm) {
  // Singer (1970) closed forms, well conditioned at a T = 0.4 (they cancel for a T << 1, where
  // the quadrature is needed): q = 2 sigma^2 a is the jerk PSD.
  const double tau = 5.0, sigma = 3.0, a = 1.0 / tau, T = 2.0, q = 2 * sigma * sigma * a;
  const double e1 = std::exp(-a * T), e2 = std::exp(-2 * a * T), x = a * T;
  Mat3 c;
  c(0, 0) = q / (2 * std::pow(a, 5)) * (1 - e2 + 2 * x + 2 * x * x * x / 3 - 2 * x * x - 4 * x * e1);
  c(0, 1) = q / (2 * std::pow(a, 4)) * (e2 + 1 - 2 * e1 + 2 * x * e1 - 2 * x + x * x);
  c(0, 2) = q / (2 * std::pow(a, 3)) * (1 - e2 - 2 * x * e1);
  c(1, 1) = q / (2 * std::pow(a, 3)) * (4 * e1 - 3 - e2 + 2 * x);
  c(1, 2) = q / (2 * a * a) * (e2 + 1 - 2 * e1);
  c(2, 2) = q / (2 * a) * (1 - e2);
  const Mat3 m = SingerModel(tau, sigma).axis_noise(T);
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) EXPECT_NEAR(m(i, j), c(i, j), 1e-9 * std::abs(c(i, j))) << i << j;
}

TEST(MotionModels, VerticalNoiseScaleActsOnTheDownAxisOnly) {
  const SingerModel m(2.0, 0.5, 0.1);
  const Mat9 q = m.noise(1.0);
  const Mat3 a = m.axis_noise(1.0);
  EXPECT_DOUBLE_EQ(q(0, 0), a(0, 0));        // north position
  EXPECT_DOUBLE_EQ(q(1, 1), a(0, 0));        // east
  EXPECT_DOUBLE_EQ(q(2, 2), 0.1 * a(0, 0));  // down
  EXPECT_DOUBLE_EQ(q(5, 8), 0.1 * a(1, 2));  // down velocity-acceleration
  EXPECT_DOUBLE_EQ(m.transition(1.0)(2, 5), 1.0);  // the transition is not scaled
  EXPECT_THROW(WhiteJerkModel(1.0, 0.0), std::invalid_argument);
}
