// A surveyed target drawn through the lens model (render_target) and measured (measure_target):
// the centroid against the true projection of the disc's centre, and images with no target, two
// targets, or a target cut by the border refused with the reason.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "dsaa/calibration/simulation.hpp"
#include "dsaa/calibration/targets.hpp"

namespace cal = dsaa::calibration;
using dsaa::core::Vec3;

namespace {

const dsaa::vision::CameraModel& camera() {
  // The panchromatic camera's law (deploy/config/camera_pan.yaml), its strong barrel distortion included.
  static const dsaa::vision::CameraModel cam(1280, 960, {1434.115, 1436.389, 643.563, 473.611, 0.0},
                                             {-0.24, 0.201, 0.001, 0.002, 0.0}, dsaa::core::Mat3::Identity());
  return cam;
}

std::string reason(const cv::Mat& img) {
  try {
    cal::measure_target(img);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEST(Targets, CentroidIsTheCentresProjection) {
  // Targets over 80 % of the field (a session's grid) at 4 m, the session's distance (a 100 mm
  // disc is 36 px), and at 2 m (72 px): the measured centroid against the centre's projection.
  // The disc's image is not symmetric about that point (perspective, and the distortion's
  // curvature across the disc), a bias growing with the disc's size; the noise's share is far
  // smaller.
  std::mt19937 rng(11);
  cal::TargetLook look;
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  double rms[2] = {0, 0}, worst[2] = {0, 0}, noise_sigma = 0;
  for (int k = 0; k < 2; ++k) {
    const double dist = k == 0 ? 4.0 : 2.0;
    double ss = 0;
    int n = 0;
    for (const Vec3& b : cal::target_grid(0.8 * camera().fov_horizontal_rad(), 0.8 * camera().fov_vertical_rad(), 12)) {
      const Vec3 p = dist / b.x() * b + Vec3(0, 0.003 * jitter(rng), 0.003 * jitter(rng));  // sub-pixel offsets
      const auto uv = camera().project_crf(p);
      ASSERT_TRUE(uv);
      const cal::TargetMeasurement m = cal::measure_target(cal::render_target(camera(), p, look, rng));
      const double e = std::hypot(m.u_px - uv->x(), m.v_px - uv->y());
      ss += e * e;
      worst[k] = std::max(worst[k], e);
      noise_sigma = std::max(noise_sigma, m.sigma_px);
      ++n;
      EXPECT_NEAR(m.noise_sigma, look.noise_sigma, 0.25);
      EXPECT_NEAR(m.background, look.plate, 1.0);
      EXPECT_GT(m.roundness, 0.95);
      EXPECT_NEAR(m.diameter_px, look.diameter_m * 1435 / dist, 0.08 * look.diameter_m * 1435 / dist);
    }
    rms[k] = std::sqrt(ss / n);
    std::cout << dist << " m: centroid error RMS " << rms[k] << " px, worst " << worst[k] << " px over " << n
              << " targets\n";
  }
  std::cout << "noise share <= " << noise_sigma << " px\n";
  EXPECT_LT(worst[0], 0.05);
  EXPECT_LT(rms[0], 0.03);
  EXPECT_LT(worst[1], 0.15);
  EXPECT_LT(rms[1], 0.1);
  EXPECT_LT(noise_sigma, 0.01);
  EXPECT_GT(rms[1], 2 * rms[0]);  // the bias grows with the disc's image (about as its size squared)
  EXPECT_GT(rms[0], noise_sigma);
}

TEST(Targets, NoiseMovesTheCentroidAsPredicted) {
  // A dim, noisy target: the scatter of the centroid over noise draws matches sigma_px.
  std::mt19937 rng(4);
  cal::TargetLook look;
  look.disc = 200;
  look.noise_sigma = 6;
  // A 320 x 240 window of the panchromatic lens around its centre keeps the draws quick.
  const dsaa::vision::CameraModel small(320, 240, {1434.115, 1436.389, 160.0, 120.0, 0.0},
                                        {-0.24, 0.201, 0.001, 0.002, 0.0}, dsaa::core::Mat3::Identity());
  const Vec3 p(4, 0.03, -0.02);
  double su = 0, su2 = 0, sig = 0;
  const int n = 25;
  for (int i = 0; i < n; ++i) {
    const auto m = cal::measure_target(cal::render_target(small, p, look, rng));
    su += m.u_px;
    su2 += m.u_px * m.u_px;
    sig += m.sigma_px / n;
  }
  const double sd = std::sqrt(su2 / n - (su / n) * (su / n));
  EXPECT_GT(sd, 0.6 * sig);
  EXPECT_LT(sd, 1.5 * sig);
}

TEST(Targets, RefusedWithAReason) {
  std::mt19937 rng(2);
  cal::TargetLook look;
  cv::Mat blank(960, 1280, CV_8UC1, cv::Scalar(110));
  cv::Mat noise(blank.size(), CV_8UC1);
  cv::randn(noise, 0, 2);
  EXPECT_NE(reason(blank + noise).find("no target"), std::string::npos) << reason(blank + noise);
  // Two targets in one image.
  cv::Mat a = cal::render_target(camera(), Vec3(4, -0.5, 0), look, rng);
  cv::Mat b = cal::render_target(camera(), Vec3(4, 0.5, 0), look, rng);
  cv::Mat two;
  cv::max(a, b, two);
  EXPECT_NE(reason(two).find("2 targets in one image"), std::string::npos) << reason(two);
  // A target cut by the image's border.
  const Vec3 edge = camera().pixel_to_crf_ray({3, 480}) * 4;
  EXPECT_NE(reason(cal::render_target(camera(), edge, look, rng)).find("touches the image border"), std::string::npos);
  // A colour or float image.
  EXPECT_NE(reason(cv::Mat(10, 10, CV_8UC3)).find("grey"), std::string::npos);
  // The file's name in the reason.
  const std::string f = testing::TempDir() + "/two_targets.png";
  cv::imwrite(f, two);
  try {
    cal::measure_target_file(f);
    ADD_FAILURE() << "two targets accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("two_targets.png: 2 targets"), std::string::npos) << e.what();
  }
  EXPECT_THROW(cal::measure_target_file(testing::TempDir() + "/missing.png"), std::invalid_argument);
}
