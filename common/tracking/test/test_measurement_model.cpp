#include "dsaa/tracking/measurement_model.hpp"

#include <dsaa/core/frames.hpp>
#include <dsaa/core/units.hpp>

#include <gtest/gtest.h>

using namespace dsaa::tracking;
using dsaa::core::deg_to_rad;

TEST(MeasurementModel, RadarPredictsBrfRangeAzimuthElevation) {
  // Heading east: a point 1000 m north lies on the left wing: azimuth -90 deg.
  Attitude att;
  att.heading_rad = deg_to_rad(90);
  const MeasVec z = radar_model().predict(Vec3(1000, 0, 0), att);
  ASSERT_EQ(z.size(), 3);
  EXPECT_NEAR(z(0), 1000, 1e-9);
  EXPECT_NEAR(z(1), deg_to_rad(-90), 1e-12);
  EXPECT_NEAR(z(2), 0, 1e-12);
  // 100 m above (NED down negative) at 1000 m ahead north, level heading north.
  const MeasVec e = eo_model().predict(Vec3(1000, 0, -100), Attitude{});
  ASSERT_EQ(e.size(), 2);
  EXPECT_NEAR(e(0), 0, 1e-12);
  EXPECT_NEAR(e(1), std::atan2(100.0, 1000.0), 1e-12);
}

TEST(MeasurementModel, JacobiansMatchFiniteDifferences) {
  Attitude att{deg_to_rad(30), deg_to_rad(5), deg_to_rad(-10), Vec3::Zero()};
  const Vec3 p(2000, 800, -300);
  const MeasJac3 j = radar_model().jacobian_position(p, att);
  for (int k = 0; k < 3; ++k) {
    Vec3 d = Vec3::Zero();
    d(k) = 1e-3;
    const MeasVec num = (radar_model().predict(p + d, att) - radar_model().predict(p - d, att)) / 2e-3;
    EXPECT_LT((num - j.col(k)).norm(), 1e-8);
  }
}

TEST(MeasurementModel, AttitudeJacobianMatchesFiniteDifferences) {
  const Attitude att{deg_to_rad(200), deg_to_rad(-7), deg_to_rad(25), Vec3::Zero()};
  const Vec3 p(-1500, 900, -400);
  const MeasJac3 j = radar_model().jacobian_attitude(p, att);
  for (int k = 0; k < 3; ++k) {
    Attitude lo = att, hi = att;
    double* a = k == 0 ? &lo.heading_rad : k == 1 ? &lo.pitch_rad : &lo.roll_rad;
    double* b = k == 0 ? &hi.heading_rad : k == 1 ? &hi.pitch_rad : &hi.roll_rad;
    *a -= 1e-6;
    *b += 1e-6;
    const MeasVec num = radar_model().residual(radar_model().predict(p, hi), radar_model().predict(p, lo)) / 2e-6;
    EXPECT_LT((num - j.col(k)).norm(), 1e-6) << "column " << k;
  }
  const MeasJac3 je = eo_model().jacobian_attitude(p, att);
  EXPECT_LT((je - j.bottomRows<2>()).norm(), 1e-15);
}

TEST(MeasurementModel, AttitudeInflationOnTheNose) {
  // Target on the nose, level flight: a heading error moves the azimuth one to one and a pitch
  // error the elevation one to one, so R_eff = R + diag(sigma_heading^2, sigma_pitch^2).
  Attitude att;
  att.sigma_rad = Vec3(deg_to_rad(0.2), deg_to_rad(0.1), deg_to_rad(0.3));
  const MeasMat r = MeasMat::Identity(2, 2) * 1e-6;
  const MeasMat re = eo_model().inflated_noise(r, Vec3(1500, 0, 0), att);
  EXPECT_NEAR(re(0, 0), 1e-6 + std::pow(deg_to_rad(0.2), 2), 1e-12);
  EXPECT_NEAR(re(1, 1), 1e-6 + std::pow(deg_to_rad(0.1), 2), 1e-12);
  EXPECT_NEAR(re(0, 1), 0, 1e-12);
  // Range does not depend on attitude.
  const MeasMat rr = radar_model().inflated_noise(MeasMat::Identity(3, 3), Vec3(1500, 0, 0), att);
  EXPECT_NEAR(rr(0, 0), 1.0, 1e-9);
}

TEST(MeasurementModel, ResidualWrapsAzimuth) {
  MeasVec z(2), zh(2);
  z << deg_to_rad(179), 0;
  zh << deg_to_rad(-179), 0;
  EXPECT_NEAR(eo_model().residual(z, zh)(0), deg_to_rad(-2), 1e-12);
}

TEST(MeasurementModel, RadarToNedRoundTrip) {
  Attitude att{deg_to_rad(45), 0, 0, Vec3::Zero()};
  const Detection d = make_radar_detection(1, 2000, deg_to_rad(10), deg_to_rad(3), 20, 0.03, 0.03);
  Vec3 p;
  Mat3 pp;
  radar_to_ned(d, att, p, pp);
  const MeasVec back = radar_model().predict(p, att);
  EXPECT_NEAR(back(0), 2000, 1e-9);
  EXPECT_NEAR(back(1), deg_to_rad(10), 1e-12);
  EXPECT_NEAR(back(2), deg_to_rad(3), 1e-12);
  // The covariance maps back to R: H P H^T = R.
  const MeasJac3 h = radar_model().jacobian_position(p, att);
  const MeasMat rb = h * pp * h.transpose();
  EXPECT_NEAR(rb(0, 0), 400, 1e-6);
  EXPECT_NEAR(rb(1, 1), 0.03 * 0.03, 1e-10);
  EXPECT_NEAR(rb(0, 1), 0, 1e-9);
}
