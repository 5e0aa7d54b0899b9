// The whole detector on synthetic frames drawn with OpenCV: a small aircraft-like blob at a known
// pixel, a horizon line, a saturated image, competing segments, bad inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "dsaa/core/units.hpp"
#include "dsaa/vision/detector.hpp"

using namespace dsaa;
using namespace dsaa::vision;

namespace {

// Fuselage 17 x 3 px and wings 5 x 13 px centred on an integer pixel: symmetric, so the
// weighted edge centroid is the centre exactly.
void draw_aircraft(cv::Mat& img, cv::Point c, double value, int scale = 1) {
  cv::rectangle(img, {c.x - 8 * scale, c.y - 1 * scale}, {c.x + 8 * scale, c.y + 1 * scale},
                cv::Scalar(value), cv::FILLED);
  cv::rectangle(img, {c.x - 2 * scale, c.y - 6 * scale}, {c.x + 2 * scale, c.y + 6 * scale},
                cv::Scalar(value), cv::FILLED);
}

cv::Mat sky(int w = 1280, int h = 960, int level = 170) { return cv::Mat(h, w, CV_8UC1, cv::Scalar(level)); }

}  // namespace

TEST(Detector, FindsAircraftAndReturnsItsAngles) {
  const CameraModel cam = CameraModel::panchromatic_default();
  cv::Mat img = sky();
  const cv::Point truth(900, 300);
  draw_aircraft(img, truth, 60);
  for (Technique t : all_techniques()) {
    DetectorParams p;
    p.technique = t;
    const Detector det(p);
    const Detection d = det.detect(img, cam, {{920, 290}, 800.0, 500.0});
    ASSERT_EQ(d.status, DetectionStatus::Detected) << to_string(t) << ": " << d.reason;
    EXPECT_NEAR(d.centroid_px.x(), truth.x, 0.5) << to_string(t);
    EXPECT_NEAR(d.centroid_px.y(), truth.y, 0.5) << to_string(t);
    const core::Rae rae = core::cartesian_to_rae(cam.pixel_to_brf_ray({truth.x, truth.y}));
    EXPECT_NEAR(d.azimuth_rad, rae.azimuth_rad, 0.5 / 1434.0) << to_string(t);
    EXPECT_NEAR(d.elevation_rad, rae.elevation_rad, 0.5 / 1436.0) << to_string(t);
    EXPECT_GT(d.elevation_rad, 0);  // above the principal point: positive elevation
    EXPECT_GT(d.azimuth_rad, 0);    // right of it: positive azimuth
    // Covariance: about (1 px / f)^2 on the diagonal, symmetric positive definite.
    EXPECT_NEAR(std::sqrt(d.covariance_rad2(0, 0)), 1.0 / 1434.0, 0.25 / 1434.0);
    EXPECT_NEAR(d.covariance_rad2(0, 1), d.covariance_rad2(1, 0), 1e-15);
    EXPECT_GT(d.covariance_rad2.determinant(), 0);
    EXPECT_EQ(d.window.width, 150);
    EXPECT_GE(d.blob_extent_px, 13);
  }
}

TEST(Detector, EmptySkyIsNoDetection) {
  const CameraModel cam = CameraModel::panchromatic_default();
  cv::Mat img = sky();
  cv::Mat noise(img.size(), CV_8UC1);
  cv::RNG(7).fill(noise, cv::RNG::NORMAL, 0, 2);
  img += noise;
  const Detector det(DetectorParams{});
  const Detection d = det.detect(img, cam, {{640, 480}, 2000.0, 500.0});
  EXPECT_EQ(d.status, DetectionStatus::NoDetection) << d.reason;
  EXPECT_DOUBLE_EQ(d.threshold, det.params().segmentation.sobel_table.at(2000.0));
}

TEST(Detector, HorizonIsRejected) {
  // Ground below row 500 (dark) and sky above: the window straddles the horizon, whose edge runs
  // the whole 150 px width, far more than a B737 at 3000 m (1434 * 34.3 / 3000 * 1.5 + 3 = 27 px).
  const CameraModel cam = CameraModel::panchromatic_default();
  cv::Mat img = sky();
  img.rowRange(500, 960).setTo(70);
  const Detection d = Detector(DetectorParams{}).detect(img, cam, {{640, 500}, 3000.0, 500.0});
  EXPECT_EQ(d.status, DetectionStatus::ExtentTooLarge) << d.reason;
  EXPECT_GE(d.blob_extent_px, 149);
  EXPECT_LT(d.span.max_px, 30);
}

TEST(Detector, SpeckTooSmallAtShortRange) {
  // At 500 m a P92 spans 1434 * 9.3 * C / 500 ~ 26 px; a 2 x 2 speck is noise.
  const CameraModel cam = CameraModel::panchromatic_default();
  cv::Mat img = sky();
  cv::rectangle(img, {640, 480}, {641, 481}, cv::Scalar(40), cv::FILLED);
  const Detection d = Detector(DetectorParams{}).detect(img, cam, {{640, 480}, 500.0, 500.0});
  EXPECT_EQ(d.status, DetectionStatus::ExtentTooSmall) << d.reason;
  EXPECT_GT(d.span.min_px, 10);
}

TEST(Detector, SunGlare) {
  const CameraModel cam = CameraModel::panchromatic_default();
  cv::Mat img = sky();
  img.rowRange(0, 200).setTo(255);  // 200 / 960 = 20.8 % saturated
  draw_aircraft(img, {640, 480}, 60);
  const Detection d = Detector(DetectorParams{}).detect(img, cam, {{640, 480}, 2000.0, 500.0});
  EXPECT_EQ(d.status, DetectionStatus::SunGlare);
  EXPECT_NEAR(d.saturated_fraction, 200.0 / 960.0, 1e-12);
  // Below 15 % the detector runs: 100 / 960 = 10.4 %.
  cv::Mat img2 = sky();
  img2.rowRange(0, 100).setTo(255);
  draw_aircraft(img2, {640, 480}, 60);
  EXPECT_EQ(Detector(DetectorParams{}).detect(img2, cam, {{640, 480}, 2000.0, 500.0}).status,
            DetectionStatus::Detected);
}

TEST(Detector, ComparableSegmentCompetes) {
  const CameraModel cam = CameraModel::panchromatic_default();
  cv::Mat img = sky();
  draw_aircraft(img, {600, 480}, 60);
  draw_aircraft(img, {680, 480}, 62);  // an equal rival 80 px away
  const Detection d = Detector(DetectorParams{}).detect(img, cam, {{640, 480}, 1500.0, 500.0});
  EXPECT_EQ(d.status, DetectionStatus::ComparableSegment) << d.reason;
  DetectorParams p;
  p.competitor_check = false;
  EXPECT_EQ(Detector(p).detect(img, cam, {{640, 480}, 1500.0, 500.0}).status, DetectionStatus::Detected);
}

TEST(Detector, ThermalSixteenBit) {
  // IR camera 320 x 240, 24 x 18 deg, 14-bit counts: a hot target 3000 counts over 6000.
  const CameraModel ir = CameraModel::from_fov(320, 240, core::deg_to_rad(24), core::deg_to_rad(18));
  cv::Mat img(240, 320, CV_16UC1, cv::Scalar(6000));
  draw_aircraft(img, {200, 100}, 9000);
  DetectorParams p;
  p.technique = Technique::EdgeLabelingRayleigh;
  const Detection d = Detector(p).detect(img, ir, {{190, 110}, 1000.0, 500.0});
  ASSERT_EQ(d.status, DetectionStatus::Detected) << d.reason;
  EXPECT_NEAR(d.centroid_px.x(), 200, 0.5);
  EXPECT_NEAR(d.centroid_px.y(), 100, 0.5);
  // Saturation for 16-bit uses the 14-bit full scale.
  img.rowRange(0, 48).setTo(16383);  // 20 %
  EXPECT_EQ(Detector(p).detect(img, ir, {{190, 110}, 1000.0, 500.0}).status, DetectionStatus::SunGlare);
}

TEST(Detector, BadInputsGetAStatus) {
  const CameraModel cam = CameraModel::panchromatic_default();
  const Detector det(DetectorParams{});
  const Cue ok{{640, 480}, 1000.0, 0.0};
  EXPECT_EQ(det.detect(cv::Mat(), cam, ok).status, DetectionStatus::BadInput);
  EXPECT_EQ(det.detect(cv::Mat(960, 1280, CV_8UC3), cam, ok).status, DetectionStatus::BadInput);
  const Detection small = det.detect(cv::Mat(480, 640, CV_8UC1, cv::Scalar(0)), cam, ok);
  EXPECT_EQ(small.status, DetectionStatus::BadInput);
  EXPECT_NE(small.reason.find("640x480"), std::string::npos) << small.reason;
  EXPECT_EQ(det.detect(sky(), cam, {{core::kNaN, 480}, 1000.0, 0.0}).status, DetectionStatus::BadInput);
  EXPECT_EQ(det.detect(sky(), cam, {{640, 480}, -5.0, 0.0}).status, DetectionStatus::BadInput);
  EXPECT_EQ(det.detect(sky(), cam, {{640, 480}, 1000.0, core::kNaN}).status, DetectionStatus::BadInput);
  EXPECT_EQ(det.detect(sky(), cam, {{-500, 480}, 1000.0, 0.0}).status, DetectionStatus::OutOfImage);
}

TEST(Detector, ConfigKeysAreValidated) {
  const auto c = config::Config::from_string(
      "technique: canny\nwindow_width_px: 120\nsobel_threshold_table:\n"
      "  - {range_m: 500, threshold: 42}\n  - {range_m: 2500, threshold: 39}\n"
      "span: {max_wingspan_m: 40}\n", "eo.yaml");
  const DetectorParams p = detector_params_from_config(c);
  EXPECT_EQ(p.technique, Technique::Canny);
  EXPECT_EQ(p.window.width_px, 120);
  EXPECT_DOUBLE_EQ(p.segmentation.sobel_table.at(1500), 40.5);
  EXPECT_DOUBLE_EQ(p.span.max_wingspan_m, 40);
  auto expect_error = [](const std::string& yaml, const std::string& key) {
    try {
      detector_params_from_config(config::Config::from_string(yaml, "eo.yaml"));
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_error("technique: optical_flow\n", "technique");
  expect_error("sobel_treshold_table: []\n", "sobel_treshold_table");  // typo caught
  expect_error("sobel_threshold_table:\n  - {range_m: 900, threshold: 40}\n  - {range_m: 500, threshold: 41}\n",
               "sobel_threshold_table");
  expect_error("morphology_kernel_px: 4\n", "morphology_kernel_px");
  expect_error("span: {tolerance: 2}\n", "span.tolerance");
}

TEST(Detector, BorderSegmentsAreBackgroundWhenEnabled) {
  // A tree line rising from the bottom of the window and a small aircraft above it: the tree
  // blob is larger, so the thesis rule (largest edge) picks it; with border segments ignored the
  // aircraft is found. Ground alone in the window is BorderClutter.
  const CameraModel cam = CameraModel::panchromatic_default();
  cv::Mat img = sky();
  cv::rectangle(img, {600, 505}, {700, 960}, cv::Scalar(60), cv::FILLED);
  draw_aircraft(img, {650, 470}, 60);
  DetectorParams p;
  p.span_filter = false;
  p.competitor_check = false;
  const Cue cue{{650, 480}, 1500.0, 500.0};
  const Detection thesis = Detector(p).detect(img, cam, cue);
  ASSERT_EQ(thesis.status, DetectionStatus::Detected);
  EXPECT_GT(thesis.centroid_px.y(), 500);  // the tree line
  p.ignore_border_segments = true;
  const Detection d = Detector(p).detect(img, cam, cue);
  ASSERT_EQ(d.status, DetectionStatus::Detected) << d.reason;
  EXPECT_NEAR(d.centroid_px.x(), 650, 0.5);
  EXPECT_NEAR(d.centroid_px.y(), 470, 0.5);
  cv::Mat ground = sky();
  ground.rowRange(500, 960).setTo(60);
  EXPECT_EQ(Detector(p).detect(ground, cam, cue).status, DetectionStatus::BorderClutter);
}

TEST(Detector, StrongestSelectionPrefersContrast) {
  // Two blobs of equal size: one faint (contrast 50), one strong (contrast 110). Largest ties on
  // pixels; strongest takes the one with the larger gradient sum.
  const CameraModel cam = CameraModel::panchromatic_default();
  cv::Mat img = sky();
  draw_aircraft(img, {610, 480}, 120);
  draw_aircraft(img, {670, 480}, 60);
  DetectorParams p;
  p.competitor_check = false;
  p.selection = Selection::Strongest;
  const Detection d = Detector(p).detect(img, cam, {{640, 480}, 1500.0, 500.0});
  ASSERT_EQ(d.status, DetectionStatus::Detected);
  EXPECT_NEAR(d.centroid_px.x(), 670, 0.5);
  // With the competitor check on, the faint one (about half the gradient sum) still competes at 0.3.
  p.competitor_check = true;
  p.comparable_ratio = 0.3;
  EXPECT_EQ(Detector(p).detect(img, cam, {{640, 480}, 1500.0, 500.0}).status, DetectionStatus::ComparableSegment);
}

TEST(Detector, PresmoothingSuppressesPixelNoise) {
  // Salt noise of isolated single pixels passes the Sobel threshold unsmoothed; a 1 px Gaussian
  // pre-filter spreads each over ~9 pixels below the threshold, and the 5 x 5 target remains.
  const CameraModel ir = CameraModel::from_fov(320, 240, core::deg_to_rad(24), core::deg_to_rad(18));
  cv::Mat img(240, 320, CV_8UC1, cv::Scalar(100));
  for (int i = 0; i < 60; ++i) img.at<uchar>(60 + (i * 37) % 120, 80 + (i * 53) % 160) = 160;
  cv::rectangle(img, {158, 118}, {162, 122}, cv::Scalar(200), cv::FILLED);
  DetectorParams p;
  p.span_filter = false;
  p.competitor_check = true;
  const Cue cue{{160, 120}, std::nan(""), 500.0};
  const Detection noisy = Detector(p).detect(img, ir, cue);
  EXPECT_GE(noisy.blob_count, 20);  // every salt pixel in the window is its own edge ring
  const cv::Mat1f raw = Detector(p).window_image(img, {100, 100, 20, 20});
  p.presmooth_sigma_px = 1.0;
  const Detector smooth(p);
  const cv::Mat1f blurred = smooth.window_image(img, {100, 100, 20, 20});
  cv::Scalar m0, s0, m1, s1;
  cv::meanStdDev(raw, m0, s0);
  cv::meanStdDev(blurred, m1, s1);
  EXPECT_LE(s1[0], s0[0]);
  const Detection d = smooth.detect(img, ir, cue);
  ASSERT_EQ(d.status, DetectionStatus::Detected) << d.reason;
  EXPECT_NEAR(d.centroid_px.x(), 160, 0.5);
  EXPECT_NEAR(d.centroid_px.y(), 120, 0.5);
  EXPECT_LT(5 * d.blob_count, noisy.blob_count);
}

TEST(Detector, DeployedConfigLoads) {
  const auto c = config::Config::load_file(std::string(DSAA_DEPLOY_DIR) + "/config/eo_detection.yaml");
  const DetectorParams vis = detector_params_from_config(c.child("detector"));
  const DetectorParams ir = detector_params_from_config(c.child("detector_thermal"), vis);
  EXPECT_EQ(vis.selection, Selection::Strongest);
  EXPECT_TRUE(ir.ignore_border_segments);  // inherited from the visible block
  EXPECT_DOUBLE_EQ(ir.presmooth_sigma_px, 0.7);
  EXPECT_DOUBLE_EQ(vis.presmooth_sigma_px, 0.0);
  EXPECT_GT(ir.clutter_ring_px, 0);  // the local clutter test is on for both
  EXPECT_GT(ir.max_clutter_fraction, 0);
  EXPECT_LT(ir.max_clutter_fraction, 1);
}

TEST(Detector, LocalClutterRingByHand) {
  // A 5 x 5 dark square on clean sky: its Sobel edge is the 7 x 7 box around it less the flat
  // 3 x 3 centre (40 px). A single dark pixel 3 columns right of that box lights its 8 neighbours
  // (|Mx| + |My| = 2 x 110 = 220 > 39), a fragment of 8 px below min_blob_pixels = 9, so it is
  // no blob but it is edge in the ring: ring of 4 px = 15 x 15 - 7 x 7 = 176 px, 8 of them edge.
  const CameraModel cam = CameraModel::panchromatic_default();
  cv::Mat img = sky();
  cv::rectangle(img, {640, 480}, {644, 484}, cv::Scalar(60), cv::FILLED);
  img.at<uchar>(482, 648) = 60;
  const Cue cue{{642, 482}, core::kNaN, 500.0};
  for (Technique t : {Technique::EdgeLabeling, Technique::EdgeLabelingRayleigh}) {
    DetectorParams p;
    p.technique = t;
    p.segmentation.rayleigh_min_threshold = 39;  // flat sky: the floor is the threshold
    p.min_blob_pixels = 9;
    const Detection off = Detector(p).detect(img, cam, cue);  // test off by default
    ASSERT_EQ(off.status, DetectionStatus::Detected) << off.reason;
    EXPECT_EQ(off.clutter_fraction, 0.0);
    EXPECT_EQ(off.blob_pixels, 40);
    p.clutter_ring_px = 4;
    p.max_clutter_fraction = 0.05;
    const Detection d = Detector(p).detect(img, cam, cue);
    ASSERT_EQ(d.status, DetectionStatus::Detected) << d.reason;
    EXPECT_DOUBLE_EQ(d.clutter_fraction, 8.0 / 176.0) << to_string(t);
    p.max_clutter_fraction = 0.04;
    const Detection r = Detector(p).detect(img, cam, cue);
    EXPECT_EQ(r.status, DetectionStatus::BorderClutter) << to_string(t);
    EXPECT_NE(r.reason.find("clutter"), std::string::npos) << r.reason;
    // A ring of 1 px does not reach the speck's edge pixels (3 columns away): no clutter.
    p.clutter_ring_px = 1;
    EXPECT_EQ(Detector(p).detect(img, cam, cue).clutter_fraction, 0.0);
  }
  const DetectorParams c = detector_params_from_config(
      config::Config::from_string("clutter_ring_px: 6\nmax_clutter_fraction: 0.1\n", "eo.yaml"));
  EXPECT_EQ(c.clutter_ring_px, 6);
  EXPECT_DOUBLE_EQ(c.max_clutter_fraction, 0.1);
  EXPECT_THROW(detector_params_from_config(config::Config::from_string("max_clutter_fraction: 2\n", "eo.yaml")),
               config::ConfigError);
}
