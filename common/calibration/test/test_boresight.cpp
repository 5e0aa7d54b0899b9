// Boresight alignment: Davenport's q-method against analytic rotations (exact, then noisy with
// the error shrinking as N^-1/2 and matching the predicted covariance), the refusals, the
// surveyed-observation chain (ECEF -> NED -> BRF with the declination), the CSV, and the
// accuracy prediction against thesis tables 3.6-3.7.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "dsaa/calibration/boresight.hpp"
#include "dsaa/calibration/simulation.hpp"
#include "dsaa/core/stats.hpp"
#include "dsaa/core/units.hpp"

namespace cal = dsaa::calibration;
namespace core = dsaa::core;
using core::deg_to_rad;

namespace {

// Small rotation taking `est` to `truth`, as a vector [rad].
core::Vec3 rotation_error(const core::Mat3& est, const core::Mat3& truth) {
  const Eigen::AngleAxisd aa(truth * est.transpose());
  return aa.angle() * aa.axis();
}

core::Vec3 random_unit_in_cone(std::mt19937& rng, double half_angle) {
  std::uniform_real_distribution<double> u(-1, 1);
  for (;;) {
    const core::Vec3 v(1, u(rng) * std::tan(half_angle), u(rng) * std::tan(half_angle));
    if (v.allFinite()) return v.normalized();
  }
}

// Perturbs a unit vector by an isotropic tangential error of sigma per axis.
core::Vec3 perturb(const core::Vec3& v, double sigma, std::mt19937& rng) {
  std::normal_distribution<double> n(0, sigma);
  const core::Vec3 a = v.unitOrthogonal(), b = v.cross(a);
  return (v + n(rng) * a + n(rng) * b).normalized();
}

const core::Mat3 kTruth = core::camera_alignment(deg_to_rad(-12.3), deg_to_rad(2.1), deg_to_rad(0.8));

}  // namespace

TEST(Boresight, ExactRotationRecovered) {
  std::mt19937 rng(1);
  std::vector<cal::VectorPair> pairs;
  for (int i = 0; i < 5; ++i) {
    const core::Vec3 brf = random_unit_in_cone(rng, deg_to_rad(20));
    pairs.push_back({kTruth * brf, brf, 1e-3});
  }
  const auto a = cal::davenport_q_method(pairs);
  EXPECT_LT(rotation_error(a.brf_to_crf, kTruth).norm(), 1e-12);
  EXPECT_NEAR(a.yaw_rad, deg_to_rad(-12.3), 1e-12);
  EXPECT_NEAR(a.pitch_rad, deg_to_rad(2.1), 1e-12);
  EXPECT_NEAR(a.roll_rad, deg_to_rad(0.8), 1e-12);
  EXPECT_LT(a.residual_rms_rad, 1e-12);
  EXPECT_LT((a.q.toRotationMatrix() - kTruth).norm(), 1e-12);
  // Two non-parallel vectors are enough.
  pairs.resize(2);
  EXPECT_LT(rotation_error(cal::davenport_q_method(pairs).brf_to_crf, kTruth).norm(), 1e-12);
}

TEST(Boresight, NoisyErrorShrinksAsInverseSqrtNAndMatchesCovariance) {
  std::mt19937 rng(2);
  const double sigma = 1e-3;
  constexpr int kTrials = 400;
  double rms[2];
  const int sizes[2] = {8, 32};
  for (int s = 0; s < 2; ++s) {
    double sum2 = 0, chi2 = 0, nees = 0;
    for (int t = 0; t < kTrials; ++t) {
      std::vector<cal::VectorPair> pairs;
      for (int i = 0; i < sizes[s]; ++i) {
        const core::Vec3 brf = random_unit_in_cone(rng, deg_to_rad(25));
        pairs.push_back({perturb(kTruth * brf, sigma, rng), brf, sigma});
      }
      const auto a = cal::davenport_q_method(pairs);
      const core::Vec3 e = rotation_error(a.brf_to_crf, kTruth);
      sum2 += e.squaredNorm();
      nees += core::nees(e, a.covariance);  // normalised estimation error squared, mean 3
      chi2 += a.chi2 / a.dof;                     // mean 1
    }
    rms[s] = std::sqrt(sum2 / kTrials);
    // Means of chi-square variables over 400 trials: standard errors ~0.12 (NEES) and ~0.02.
    EXPECT_NEAR(nees / kTrials, 3.0, 0.5) << "N = " << sizes[s];
    EXPECT_NEAR(chi2 / kTrials, 1.0, 0.1) << "N = " << sizes[s];
  }
  // 4x the observations: half the error (N^-1/2); the RMS ratio's spread here is ~4 %.
  EXPECT_NEAR(rms[0] / rms[1], 2.0, 0.25);
}

TEST(Boresight, DegenerateInputsRefusedWithAReason) {
  auto reason = [](const std::vector<cal::VectorPair>& p) {
    try {
      cal::davenport_q_method(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const core::Vec3 x = core::Vec3::UnitX(), y = core::Vec3::UnitY();
  EXPECT_NE(reason({}).find("at least 2 non-parallel"), std::string::npos);
  EXPECT_NE(reason({{x, x, 1e-3}}).find("at least 2 non-parallel"), std::string::npos);
  // Parallel and antiparallel lines of sight leave the roll about them free.
  EXPECT_NE(reason({{x, x, 1e-3}, {2 * x, 3 * x, 1e-3}, {-x, -x, 1e-3}}).find("parallel in the CRF"),
            std::string::npos);
  EXPECT_NE(reason({{x, x, 1e-3}, {y, x, 1e-3}}).find("parallel in the BRF"), std::string::npos);
  const core::Vec3 nan(std::nan(""), 0, 1);
  EXPECT_NE(reason({{x, x, 1e-3}, {nan, y, 1e-3}}).find("observation 2: a line of sight is not finite"),
            std::string::npos);
  EXPECT_NE(reason({{x, x, 1e-3}, {y, core::Vec3::Zero(), 1e-3}}).find("zero vector"), std::string::npos);
  EXPECT_NE(reason({{x, x, 0.0}, {y, y, 1e-3}}).find("sigma"), std::string::npos);
  EXPECT_NE(reason({{x, x, std::nan("")}, {y, y, 1e-3}}).find("sigma"), std::string::npos);
  EXPECT_EQ(reason({{x, x, 1e-3}, {y, y, 1e-3}}), "accepted");
}

TEST(Boresight, SurveyedObservationsGiveTheAlignment) {
  // A camera yawed, pitched and rolled; an aircraft pitched and rolled, heading from magnetic
  // north with a 3 deg east declination; error-free measurements: the chain must be exact.
  const dsaa::vision::CameraModel cam(1280, 960, {1434.1, 1436.4, 643.6, 473.6, 0.0},
                                      {-0.24, 0.201, 0.001, 0.002, 0.0}, kTruth);
  cal::ErrorModel none;
  none.gps_sigma_m = none.gps_ppm = none.pixel_sigma_px = 0;
  std::mt19937 rng(3);
  const core::Geodetic site{deg_to_rad(40.89), deg_to_rad(14.29), 30};
  const auto obs = cal::simulate_boresight(cam, "pan", site, deg_to_rad(30), deg_to_rad(1.2), deg_to_rad(-0.7),
                                           deg_to_rad(3), 4.0, 12, none, rng);
  ASSERT_EQ(obs.size(), 12u);
  // Through the CSV and back.
  std::stringstream csv;
  cal::write_observations(csv, obs);
  const auto back = cal::read_observations(csv, "obs.csv");
  ASSERT_EQ(back.size(), obs.size());
  cal::ErrorModel e;  // the thesis budget for the weights
  std::vector<cal::VectorPair> pairs;
  for (const auto& o : back) pairs.push_back(cal::line_of_sight(o, cam, e));
  const auto a = cal::davenport_q_method(pairs);
  EXPECT_LT(rotation_error(a.brf_to_crf, kTruth).norm(), 1e-8);
  // Forgetting the declination turns the BRF by 3 deg about the vertical: a wrong alignment.
  auto no_decl = back;
  for (auto& o : no_decl) o.declination_rad = 0;
  pairs.clear();
  for (const auto& o : no_decl) pairs.push_back(cal::line_of_sight(o, cam, e));
  EXPECT_GT(rotation_error(cal::davenport_q_method(pairs).brf_to_crf, kTruth).norm(), deg_to_rad(2.5));
  // An observation off the image or on top of the camera is refused, naming its line.
  auto off = back.front();
  off.u_px = 5000;
  EXPECT_THROW(cal::line_of_sight(off, cam, e), std::invalid_argument);
  off = back.front();
  off.target_ecef = off.camera_ecef;
  try {
    cal::line_of_sight(off, cam, e);
    FAIL();
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("line 2"), std::string::npos) << ex.what();
  }
}

TEST(Boresight, CsvErrorsNameLineAndColumn) {
  const std::string header =
      "camera,target_x_m,target_y_m,target_z_m,camera_x_m,camera_y_m,camera_z_m,heading_deg,pitch_deg,roll_deg,"
      "declination_deg,u_px,v_px\n";
  auto reason = [](const std::string& text) {
    std::istringstream in(text);
    try {
      cal::read_observations(in, "obs.csv");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(reason(header + "# a comment\n\npan,1,2,3,4,5,6,7,8,9,10,11,12\n"), "accepted");
  // Columns in any order.
  EXPECT_EQ(reason("v_px,u_px,declination_deg,roll_deg,pitch_deg,heading_deg,camera_z_m,camera_y_m,camera_x_m,"
                   "target_z_m,target_y_m,target_x_m,camera\n12,11,10,9,8,7,6,5,4,3,2,1,pan\n"),
            "accepted");
  EXPECT_NE(reason(header + "pan,1,2,3,4,5,6,7,8,9,10,11,nan\n").find("obs.csv:2: column 'v_px'"),
            std::string::npos);
  EXPECT_NE(reason(header + "pan,1,2,3,4,5,6,7,8,9,10,eleven,12\n").find("'eleven' is not a number"),
            std::string::npos);
  EXPECT_NE(reason(header + "pan,1,2,3\n").find("obs.csv:2: has 4 fields"), std::string::npos);
  EXPECT_NE(reason("camera,target_x_m\n").find("lacks column 'target_y_m'"), std::string::npos);
  EXPECT_NE(reason(header.substr(0, header.size() - 1) + ",extra\n").find("unknown column 'extra'"),
            std::string::npos);
  EXPECT_NE(reason("").find("no header"), std::string::npos);
  // The optional image column: with it the pixels may wait for measure-targets, not one of them alone.
  const std::string survey = header.substr(0, header.find(",u_px")) + ",image\n";
  EXPECT_EQ(reason(survey + "pan,1,2,3,4,5,6,7,8,9,10,targets/target_01.png\n"), "accepted");
  EXPECT_EQ(reason(header.substr(0, header.size() - 1) + ",image\npan,1,2,3,4,5,6,7,8,9,10,11,12,t.png\n"), "accepted");
  EXPECT_NE(reason(survey + "pan,1,2,3,4,5,6,7,8,9,10,\n").find("column 'image' is empty"), std::string::npos);
  EXPECT_NE(reason(header.substr(0, header.find(",v_px")) + "\n").find("lacks column 'v_px'"), std::string::npos);
  EXPECT_NE(reason(header.substr(0, header.find(",v_px")) + ",image\n").find("only one of u_px, v_px"),
            std::string::npos);
}

TEST(Boresight, SurveyWithImagesRoundTripsAndWaitsForItsPixels) {
  const dsaa::vision::CameraModel cam(1280, 960, {1434.1, 1436.4, 643.6, 473.6, 0.0},
                                      {-0.24, 0.201, 0.001, 0.002, 0.0}, kTruth);
  cal::ErrorModel e;
  std::mt19937 rng(8);
  const core::Geodetic site{deg_to_rad(40.89), deg_to_rad(14.29), 30};
  std::vector<core::Vec3> truth;
  auto obs = cal::simulate_boresight(cam, "pan", site, 0.5, 0.01, 0.02, deg_to_rad(3), 4.0, 6, e, rng, &truth);
  ASSERT_EQ(truth.size(), obs.size());
  for (std::size_t i = 0; i < obs.size(); ++i) {
    // truth_crf: the target seen through the camera's alignment.
    const auto uv = cam.project_crf(truth[i]);
    ASSERT_TRUE(uv);
    EXPECT_LT(std::hypot(uv->x() - obs[i].u_px, uv->y() - obs[i].v_px), 6 * e.pixel_sigma_px);
    obs[i].image = "t" + std::to_string(i) + ".png";
  }
  std::stringstream with_pixels;
  cal::write_observations(with_pixels, obs);
  const auto back = cal::read_observations(with_pixels, "obs.csv");
  ASSERT_EQ(back.size(), obs.size());
  EXPECT_EQ(back[2].image, "t2.png");
  EXPECT_DOUBLE_EQ(back[2].u_px, obs[2].u_px);
  obs[1].u_px = obs[1].v_px = NAN;  // one unmeasured: the survey is written without pixels
  std::stringstream survey;
  cal::write_observations(survey, obs);
  EXPECT_EQ(survey.str().find("u_px"), std::string::npos);
  const auto unmeasured = cal::read_observations(survey, "survey.csv");
  try {
    cal::line_of_sight(unmeasured[0], cam, e);
    FAIL() << "an unmeasured observation accepted";
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("image t0.png not measured"), std::string::npos) << ex.what();
  }
}

TEST(Boresight, PredictionReproducesThesisTable37) {
  // Thesis table 3.6: GPS 3 mm + 1 ppm, IFOV 0.041 deg visible, 0.074 deg IR; table 3.7 for the
  // IR cameras' 24 x 18 deg field and both IFOVs, rounded to the millimetre. The table's FOV
  // widths are 0.05 % short of 2 d tan(FOV / 2) (they match it with pi taken as 3.14): compared
  // to 0.06 % plus the rounding.
  const cal::ErrorModel e;
  const double d[5] = {2, 4, 5, 10, 20};
  const double ir_w[5] = {0.850, 1.700, 2.124, 4.249, 8.498}, ir_h[5] = {0.633, 1.266, 1.583, 3.166, 6.332};
  const double vis_ifov[5] = {0.001, 0.003, 0.004, 0.007, 0.014}, ir_ifov[5] = {0.003, 0.005, 0.006, 0.013, 0.026};
  for (int i = 0; i < 5; ++i) {
    const auto ir = cal::predict_accuracy(deg_to_rad(24), deg_to_rad(18), deg_to_rad(0.074), d[i], 12, e);
    EXPECT_NEAR(ir.fov_width_m, ir_w[i], 0.0006 * ir_w[i] + 0.0005) << d[i];
    EXPECT_NEAR(ir.fov_height_m, ir_h[i], 0.0006 * ir_h[i] + 0.0005) << d[i];
    EXPECT_NEAR(ir.ifov_length_m, ir_ifov[i], 0.0006) << d[i];
    const auto vis = cal::predict_accuracy(deg_to_rad(48.6), deg_to_rad(37.6), deg_to_rad(0.041), d[i], 12, e);
    EXPECT_NEAR(vis.ifov_length_m, vis_ifov[i], 0.0006) << d[i];
    EXPECT_NEAR(vis.gps_sigma_m, 0.003 + 1e-6 * d[i], 1e-12);
  }
  // Thesis 3.2.3: the GPS error equals the visible IFOV near 4 m, so a line of sight there is
  // sqrt(1 + 2) IFOV; far away the pixel dominates.
  const auto at4 = cal::predict_accuracy(deg_to_rad(48.6), deg_to_rad(37.6), deg_to_rad(0.041), 4.19, 12, e);
  EXPECT_NEAR(at4.los_sigma_rad / deg_to_rad(0.041), std::sqrt(3.0), 0.02);
  // N^-1/2: four times the targets, half the pointing error.
  const auto n12 = cal::predict_accuracy(deg_to_rad(24), deg_to_rad(18), deg_to_rad(0.074), 4, 12, e);
  const auto n48 = cal::predict_accuracy(deg_to_rad(24), deg_to_rad(18), deg_to_rad(0.074), 4, 48, e);
  EXPECT_NEAR(n12.pointing_sigma_rad / n48.pointing_sigma_rad, 2.0, 0.1);
  EXPECT_NEAR(n12.roll_sigma_rad / n48.roll_sigma_rad, 2.0, 0.15);
  // The roll about the boresight is the weakest axis of a narrow field.
  EXPECT_GT(n12.roll_sigma_rad, 2 * n12.yaw_sigma_rad);
  EXPECT_EQ(n12.grid_cols * n12.grid_rows, 12);
  EXPECT_EQ(n12.grid_cols, 4);
  EXPECT_THROW(cal::predict_accuracy(deg_to_rad(24), deg_to_rad(18), deg_to_rad(0.074), 4, 1, e), std::invalid_argument);
  EXPECT_THROW(cal::predict_accuracy(deg_to_rad(24), deg_to_rad(18), deg_to_rad(0.074), -4, 12, e), std::invalid_argument);
}

TEST(Boresight, PredictionHoldsForASimulatedSession) {
  // Many sessions with the thesis's error budget: the recovered alignment's error has the
  // predicted spread (normalised error squared mean 3).
  const dsaa::vision::CameraModel cam = dsaa::vision::CameraModel::from_fov(320, 240, deg_to_rad(24), deg_to_rad(18), kTruth);
  const cal::ErrorModel e;
  std::mt19937 rng(4);
  const core::Geodetic site{deg_to_rad(40.89), deg_to_rad(14.29), 30};
  double nees = 0;
  constexpr int kSessions = 200;
  for (int s = 0; s < kSessions; ++s) {
    const auto obs = cal::simulate_boresight(cam, "ir", site, deg_to_rad(200), 0.01, -0.02, deg_to_rad(3), 4.0, 20, e, rng);
    std::vector<cal::VectorPair> pairs;
    for (const auto& o : obs) pairs.push_back(cal::line_of_sight(o, cam, e));
    const auto a = cal::davenport_q_method(pairs);
    const core::Vec3 err = rotation_error(a.brf_to_crf, kTruth);
    nees += core::nees(err, a.covariance);
  }
  EXPECT_NEAR(nees / kSessions, 3.0, 0.7);
}

TEST(Boresight, AlignmentYamlLoadsAsACameraModel) {
  const dsaa::vision::CameraModel cam(1280, 960, {1434.1, 1436.4, 643.6, 473.6, 0.0}, {-0.24, 0.201, 0.001, 0.002, 0.0},
                                      core::Mat3::Identity());
  std::vector<cal::VectorPair> pairs;
  std::mt19937 rng(5);
  for (int i = 0; i < 6; ++i) {
    const core::Vec3 brf = random_unit_in_cone(rng, deg_to_rad(20));
    pairs.push_back({kTruth * brf, brf, 1e-3});
  }
  const auto a = cal::davenport_q_method(pairs);
  const auto c = dsaa::config::Config::from_string(cal::alignment_yaml(cam, a, 6, "pan"));
  const auto m = dsaa::vision::CameraModel::from_config(c.child("model"));
  EXPECT_LT(rotation_error(m.alignment(), kTruth).norm(), 1e-7);  // 6 significant digits in degrees
  EXPECT_NEAR(m.intrinsics().fx, 1434.1, 1e-9);
  EXPECT_GT(c.child("alignment_sigma_deg").get<double>("pointing_deg"), 0);
}
