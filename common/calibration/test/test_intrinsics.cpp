// Intrinsic calibration: OpenCV's reference set (opencv_left, read in place), chessboards drawn
// through a known lens model (skew included), the LM refinement against calibrateCamera, and the
// refusals (too few views, bad board strings, unreadable files).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "dsaa/calibration/intrinsics.hpp"
#include "dsaa/calibration/simulation.hpp"

namespace cal = dsaa::calibration;
namespace fs = std::filesystem;
using dsaa::vision::CameraModel;

namespace {

// The shared data folder; DSAA_SHARED_DATA in the environment overrides the build's (a worktree
// whose ../shared is elsewhere).
const std::string kLeft =
    std::string(std::getenv("DSAA_SHARED_DATA") ? std::getenv("DSAA_SHARED_DATA") : DSAA_SHARED_DATA) +
    "/calibration/opencv_left";

std::vector<cal::ViewDetection> detect_all(const std::string& dir, const cal::Board& b,
                                           cal::DetectorChoice c = cal::DetectorChoice::Auto) {
  std::vector<cal::ViewDetection> v;
  for (const auto& f : cal::list_images(dir)) v.push_back(cal::detect_board_file(f, b, c));
  return v;
}

// A 640 x 480 camera with strong barrel distortion, tangential terms and a small skew.
CameraModel synthetic_camera(double skew) {
  return CameraModel(640, 480, {540.0, 536.0, 322.5, 241.0, skew}, {-0.28, 0.09, 0.0012, -0.0007, 0.0},
                     dsaa::core::Mat3::Identity());
}

std::vector<cal::ViewDetection> synthetic_views(const CameraModel& cam, const cal::Board& b, int n, unsigned seed) {
  std::mt19937 rng(seed);
  cal::ChessboardLook look;
  std::vector<cal::ViewDetection> views;
  for (const auto& pose : cal::chessboard_poses(cam, b, n, look.margin_squares, rng)) {
    auto v = cal::detect_board(cal::render_chessboard(cam, b, pose, look, rng), b, cal::DetectorChoice::Auto, 0);
    v.file = "view" + std::to_string(views.size());
    views.push_back(v);
  }
  return views;
}

}  // namespace

TEST(Intrinsics, OpenCvReferenceSet) {
  if (!fs::exists(kLeft)) GTEST_SKIP() << "reference set " << kLeft << " is absent: test skipped";
  const cal::Board b = cal::parse_board("9x6", 25);
  const auto views = detect_all(kLeft, b);
  ASSERT_EQ(views.size(), 13u);
  for (const auto& v : views) EXPECT_TRUE(v.usable()) << v.file << ": " << v.message;
  cal::IntrinsicOptions opt;
  opt.fix_aspect = true;
  opt.zero_skew = true;
  const auto r = cal::calibrate_intrinsics(views, b, opt);
  // Reference (OpenCV's sample on this set): fx = fy = 535.916, RMS 0.393 px.
  EXPECT_NEAR(r.k.fx, 535.916, 0.005 * 535.916);
  EXPECT_DOUBLE_EQ(r.k.fx, r.k.fy);
  EXPECT_NEAR(r.rms_px, 0.393, 0.05);
  EXPECT_NEAR(r.k.cx, 342.283, 3 * r.k_sigma.cx);
  EXPECT_NEAR(r.k.cy, 235.571, 3 * r.k_sigma.cy);
  EXPECT_NEAR(r.d.k1, -0.26637, 3 * r.d_sigma.k1);
  EXPECT_EQ(r.solver, "opencv");
  // Every free parameter has a finite standard error > 0; the fixed skew has 0.
  for (double s : {r.k_sigma.fx, r.k_sigma.fy, r.k_sigma.cx, r.k_sigma.cy, r.d_sigma.k1, r.d_sigma.k2, r.d_sigma.p1,
                   r.d_sigma.p2, r.d_sigma.k3})
    EXPECT_TRUE(std::isfinite(s) && s > 0) << s;
  EXPECT_EQ(r.k_sigma.skew, 0.0);
  // left02 is the reference's worst view (1.18 px); it alone is flagged.
  ASSERT_EQ(r.views.size(), 13u);
  for (const auto& v : r.views) {
    EXPECT_EQ(v.outlier, fs::path(v.file).filename() == "left02.jpg") << v.file << " " << v.rms_px;
    EXPECT_TRUE(v.used);
  }
  EXPECT_NEAR(r.views[1].rms_px, 1.18, 0.1);

  opt.drop_outliers = true;
  const auto d = cal::calibrate_intrinsics(views, b, opt);
  EXPECT_FALSE(d.views[1].used);
  EXPECT_LT(d.rms_px, r.rms_px - 0.1);
  EXPECT_NEAR(d.k.fx, 535.916, 0.005 * 535.916);

  // The YAML's model block is what CameraModel::from_config reads.
  const auto c = dsaa::config::Config::from_string(cal::intrinsics_yaml(r, b, opt));
  const CameraModel m = CameraModel::from_config(c.child("model"));
  EXPECT_NEAR(m.intrinsics().fx, r.k.fx, 1e-6);
  EXPECT_NEAR(m.distortion().k3, r.d.k3, 1e-9);
}

TEST(Intrinsics, BothDetectorsReportedPerView) {
  if (!fs::exists(kLeft)) GTEST_SKIP() << "reference set " << kLeft << " is absent: test skipped";
  const cal::Board b = cal::parse_board("9x6", 25);
  int classic = 0, sector = 0;
  for (const auto& v : detect_all(kLeft, b)) {
    classic += v.classic;
    sector += v.sector;
    EXPECT_EQ(v.used, v.classic ? "classic" : v.sector ? "sector" : "");
    EXPECT_EQ(v.corners.size(), v.usable() ? 54u : 0u);
  }
  EXPECT_EQ(classic, 13);
  EXPECT_GE(sector, 11);
  // The sector-based detector alone: its views calibrate too, close to the classic result.
  const auto sb = detect_all(kLeft, b, cal::DetectorChoice::Sector);
  for (const auto& v : sb) EXPECT_FALSE(v.classic);
  cal::IntrinsicOptions opt;
  opt.fix_aspect = opt.zero_skew = true;
  const auto r = cal::calibrate_intrinsics(sb, b, opt);
  for (const auto& v : r.views) EXPECT_EQ(v.detector, "sector");
  EXPECT_NEAR(r.k.fx, 535.916, 0.01 * 535.916);
}

TEST(Intrinsics, RecoversASyntheticLensWithSkew) {
  const CameraModel truth = synthetic_camera(0.004);
  const cal::Board b = cal::parse_board("9x6", 25);
  const auto views = synthetic_views(truth, b, 10, 7);
  for (const auto& v : views) ASSERT_TRUE(v.usable()) << v.file << ": " << v.message;
  cal::IntrinsicOptions opt;  // skew free, aspect free
  const auto r = cal::calibrate_intrinsics(views, b, opt);
  EXPECT_EQ(r.solver, "opencv+lm");
  EXPECT_LT(r.rms_px, 0.1);
  const auto& k = truth.intrinsics();
  const auto& d = truth.distortion();
  auto within = [](double est, double ref, double sigma, const char* what) {
    EXPECT_GT(sigma, 0) << what;
    EXPECT_LT(std::abs(est - ref), 5 * sigma) << what << " " << est << " vs " << ref << " (sigma " << sigma << ")";
  };
  within(r.k.fx, k.fx, r.k_sigma.fx, "fx");
  within(r.k.fy, k.fy, r.k_sigma.fy, "fy");
  within(r.k.cx, k.cx, r.k_sigma.cx, "cx");
  within(r.k.cy, k.cy, r.k_sigma.cy, "cy");
  within(r.k.skew, k.skew, r.k_sigma.skew, "skew");
  within(r.d.k1, d.k1, r.d_sigma.k1, "k1");
  within(r.d.k2, d.k2, r.d_sigma.k2, "k2");
  within(r.d.p1, d.p1, r.d_sigma.p1, "p1");
  within(r.d.p2, d.p2, r.d_sigma.p2, "p2");
  EXPECT_NEAR(r.k.fx, k.fx, 0.002 * k.fx);
  // The skew is resolved: more than 4 sigma from zero.
  EXPECT_GT(r.k.skew / r.k_sigma.skew, 4);
}

TEST(Intrinsics, RefinementMatchesCalibrateCamera) {
  const CameraModel truth = synthetic_camera(0.0);
  const cal::Board b = cal::parse_board("9x6", 25);
  const auto views = synthetic_views(truth, b, 8, 11);
  cal::IntrinsicOptions opt;
  opt.zero_skew = true;
  const auto cv_result = cal::calibrate_intrinsics(views, b, opt);
  ASSERT_EQ(cv_result.solver, "opencv");
  // The LM on the project's pixel law, skew held at 0, started from OpenCV's optimum: the same
  // optimum, and the same standard errors (OpenCV's with the opencv#19803 denominator fixed).
  std::vector<std::vector<cv::Point2f>> corners;
  for (const auto& v : views) corners.push_back(v.corners);
  const auto f = cal::refine_intrinsics(corners, b, views.front().size, cv_result.k, cv_result.d, cv_result.rvecs,
                                        cv_result.tvecs, false, true);
  EXPECT_NEAR(f.rms_px, cv_result.rms_px, 1e-4);
  EXPECT_NEAR(f.k.fx, cv_result.k.fx, 0.05 * cv_result.k_sigma.fx);
  EXPECT_NEAR(f.d.k1, cv_result.d.k1, 0.05 * cv_result.d_sigma.k1);
  EXPECT_EQ(f.k.skew, 0.0);
  EXPECT_EQ(f.k_sigma.skew, 0.0);
  EXPECT_NEAR(f.k_sigma.fx / cv_result.k_sigma.fx, 1.0, 0.03);
  EXPECT_NEAR(f.k_sigma.cx / cv_result.k_sigma.cx, 1.0, 0.03);
  EXPECT_NEAR(f.d_sigma.k1 / cv_result.d_sigma.k1, 1.0, 0.03);
  EXPECT_NEAR(f.d_sigma.p2 / cv_result.d_sigma.p2, 1.0, 0.03);
  // Freeing the skew can only lower the optimum, and only slightly here (the truth has none).
  opt.zero_skew = false;
  const auto lm = cal::calibrate_intrinsics(views, b, opt);
  EXPECT_LE(lm.rms_px, cv_result.rms_px + 1e-6);
  EXPECT_NEAR(lm.k.skew, 0.0, 4 * lm.k_sigma.skew);
  EXPECT_GT(lm.k_sigma.cx, cv_result.k_sigma.cx);  // the skew correlates with cx
}

TEST(Intrinsics, TooFewViewsAndBlankViewsRefused) {
  const CameraModel cam = synthetic_camera(0.0);
  const cal::Board b = cal::parse_board("9x6", 25);
  auto views = synthetic_views(cam, b, 2, 3);
  cal::ViewDetection blank = cal::detect_board(cv::Mat(480, 640, CV_8UC1, cv::Scalar(128)), b);
  EXPECT_FALSE(blank.usable());
  EXPECT_NE(blank.message.find("no 9x6 chessboard"), std::string::npos) << blank.message;
  views.push_back(blank);
  try {
    cal::calibrate_intrinsics(views, b, {});
    FAIL() << "2 usable views accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("at least 3"), std::string::npos) << e.what();
  }
}

TEST(Intrinsics, ReadsEveryImageFormat) {
  const CameraModel cam = synthetic_camera(0.0);
  const cal::Board b = cal::parse_board("9x6", 25);
  std::mt19937 rng(5);
  cal::ChessboardLook look;
  const auto poses = cal::chessboard_poses(cam, b, 4, look.margin_squares, rng);
  const fs::path dir = fs::path(testing::TempDir()) / "calib_formats";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::vector<std::string> names{"a.jpg", "b.PNG", "c.tif", "d.bmp"};
  for (std::size_t i = 0; i < names.size(); ++i)
    ASSERT_TRUE(cv::imwrite((dir / names[i]).string(), cal::render_chessboard(cam, b, poses[i], look, rng)));
  std::ofstream((dir / "notes.txt").string()) << "not an image";
  const auto files = cal::list_images(dir.string());
  ASSERT_EQ(files.size(), 4u);
  for (const auto& f : files) {
    const auto v = cal::detect_board_file(f, b);
    EXPECT_TRUE(v.usable()) << f << ": " << v.message;
  }
  std::ofstream((dir / "broken.png").string()) << "not a png";
  const auto broken = cal::detect_board_file((dir / "broken.png").string(), b);
  EXPECT_FALSE(broken.usable());
  EXPECT_EQ(broken.message, "cannot read the image");
  EXPECT_THROW(cal::list_images((dir / "missing").string()), std::invalid_argument);
}

TEST(Intrinsics, BoardStringsChecked) {
  const auto b = cal::parse_board("9x6", 25);
  EXPECT_EQ(b.cols, 9);
  EXPECT_EQ(b.rows, 6);
  EXPECT_DOUBLE_EQ(b.square_m, 0.025);
  EXPECT_EQ(b.object_points()[10], cv::Point3f(0.025f, 0.025f, 0.f));
  for (const char* bad : {"9", "9x", "x6", "9x6x2", "1x6", "-9x6", "9 x 6"})
    EXPECT_THROW(cal::parse_board(bad, 25), std::invalid_argument) << bad;
  EXPECT_THROW(cal::parse_board("9x6", 0), std::invalid_argument);
  EXPECT_THROW(cal::parse_board("9x6", std::nan("")), std::invalid_argument);
  EXPECT_THROW(cal::parse_detector("fast"), std::invalid_argument);
}
