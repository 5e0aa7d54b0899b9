// The detector's candidate screening (ScreeningParams), the hot-spot stage (HotSpotParams),
// excluded image rectangles and their config keys, on synthetic frames drawn with OpenCV.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "dsaa/core/units.hpp"
#include "dsaa/vision/detector.hpp"

using namespace dsaa;
using namespace dsaa::vision;

namespace {

// Fuselage 17 x 3 px and wings 5 x 13 px centred on c (as test_detector.cpp).
void draw_aircraft(cv::Mat& img, cv::Point c, double value) {
  cv::rectangle(img, {c.x - 8, c.y - 1}, {c.x + 8, c.y + 1}, cv::Scalar(value), cv::FILLED);
  cv::rectangle(img, {c.x - 2, c.y - 6}, {c.x + 2, c.y + 6}, cv::Scalar(value), cv::FILLED);
}

cv::Mat sky() { return cv::Mat(960, 1280, CV_8UC1, cv::Scalar(170)); }

DetectorParams screened() {
  DetectorParams p;
  p.selection = Selection::Strongest;
  p.competitor_check = false;
  p.screening.enabled = true;
  p.screening.seed_ratio = 3;
  p.screening.connect_ratio = 0.35;
  p.screening.contrail = true;
  return p;
}

const Cue kCue{{650, 480}, 1500.0, 500.0};  // thesis window x 575-724, y 430-529

}  // namespace

TEST(Screening, AircraftInSkyIsDetected) {
  const CameraModel cam = CameraModel::panchromatic_default();
  cv::Mat img = sky();
  draw_aircraft(img, {650, 470}, 60);
  const Detection d = Detector(screened()).detect(img, cam, kCue);
  ASSERT_EQ(d.status, DetectionStatus::Detected) << d.reason;
  EXPECT_NEAR(d.centroid_px.x(), 650, 0.5);
  EXPECT_NEAR(d.centroid_px.y(), 470, 0.5);
  EXPECT_FALSE(d.contrail_tip);
  EXPECT_EQ(d.candidates_rejected, 0);
}

TEST(Screening, BlobJoinedToAStructureLeavingTheRegionIsBorderClutter) {
  // A mast of contrast 6 (gradient 24: below the threshold 39-42, above 0.35 x it) from the window's
  // bottom up to the aircraft-like blob: at the threshold the blob is an island, at the low
  // threshold it belongs to the mast.
  const CameraModel cam = CameraModel::panchromatic_default();
  cv::Mat img = sky();
  cv::rectangle(img, {646, 477}, {654, 959}, cv::Scalar(164), cv::FILLED);
  draw_aircraft(img, {650, 470}, 60);
  const Detection d = Detector(screened()).detect(img, cam, kCue);
  EXPECT_EQ(d.status, DetectionStatus::BorderClutter) << d.reason;
  EXPECT_NE(d.reason.find("low threshold"), std::string::npos) << d.reason;
  EXPECT_EQ(d.candidates_rejected, 1);
  // Without connectivity the blob is what the thesis method finds.
  DetectorParams p = screened();
  p.screening.connect_ratio = 0;
  p.screening.contrail = false;
  const Detection island = Detector(p).detect(img, cam, kCue);
  ASSERT_EQ(island.status, DetectionStatus::Detected) << island.reason;
  EXPECT_NEAR(island.centroid_px.y(), 470, 1.0);
}

TEST(Screening, ContrailTipIsTheAircraft) {
  // A white trail 3 px thick (rows 479-481, contrast 30) from beyond the window's left border to
  // x = 640: the line model puts the aircraft at its free end.
  const CameraModel cam = CameraModel::panchromatic_default();
  cv::Mat img = sky();
  cv::rectangle(img, {500, 479}, {640, 481}, cv::Scalar(200), cv::FILLED);
  const Detection d = Detector(screened()).detect(img, cam, kCue);
  ASSERT_EQ(d.status, DetectionStatus::Detected) << d.reason;
  EXPECT_TRUE(d.contrail_tip);
  EXPECT_NEAR(d.centroid_px.x(), 639.5, 2.0);
  EXPECT_NEAR(d.centroid_px.y(), 480, 0.5);
  // Without the line model the trail is a structure leaving the region.
  DetectorParams p = screened();
  p.screening.contrail = false;
  EXPECT_EQ(Detector(p).detect(img, cam, kCue).status, DetectionStatus::BorderClutter);
  // A dark line (a wire, a mast) is not a contrail: min_ridge.
  cv::Mat wire = sky();
  cv::rectangle(wire, {500, 479}, {640, 481}, cv::Scalar(140), cv::FILLED);
  const Detection w = Detector(screened()).detect(wire, cam, kCue);
  EXPECT_FALSE(w.contrail_tip);
  EXPECT_NE(w.status, DetectionStatus::Detected) << w.reason;
}

TEST(Screening, WeakEdgeFailsTheSeedUnlessTheRangeIsKnownAndSeedIsForNoRange) {
  // Contrast 15: gradient peak 60 = 1.5 x the threshold, below the seed 3 x.
  const CameraModel cam = CameraModel::panchromatic_default();
  cv::Mat img = sky();
  draw_aircraft(img, {650, 470}, 155);
  const Detection weak = Detector(screened()).detect(img, cam, kCue);
  EXPECT_EQ(weak.status, DetectionStatus::NoDetection) << weak.reason;
  EXPECT_NE(weak.reason.find("weak edge"), std::string::npos) << weak.reason;
  DetectorParams p = screened();
  p.screening.seed_without_range_only = true;
  EXPECT_EQ(Detector(p).detect(img, cam, kCue).status, DetectionStatus::Detected);  // range 1500 m
  Cue no_range = kCue;
  no_range.range_m = core::kNaN;
  EXPECT_EQ(Detector(p).detect(img, cam, no_range).status, DetectionStatus::NoDetection);
}

TEST(Screening, OffIsTheThesisOrder) {
  // With enabled false the other screening keys change nothing: the same answers as the defaults.
  const CameraModel cam = CameraModel::panchromatic_default();
  DetectorParams off = screened();
  off.screening.enabled = false;
  DetectorParams thesis = screened();
  thesis.screening = ScreeningParams{};
  std::vector<cv::Mat> images(3, sky());
  for (auto& i : images) i = sky();
  draw_aircraft(images[0], {650, 470}, 60);
  cv::rectangle(images[1], {646, 477}, {654, 959}, cv::Scalar(164), cv::FILLED);
  draw_aircraft(images[1], {650, 470}, 60);
  cv::rectangle(images[2], {500, 479}, {640, 481}, cv::Scalar(200), cv::FILLED);
  for (std::size_t k = 0; k < images.size(); ++k) {
    const Detection a = Detector(off).detect(images[k], cam, kCue), b = Detector(thesis).detect(images[k], cam, kCue);
    EXPECT_EQ(a.status, b.status) << k;
    EXPECT_EQ(a.blob_pixels, b.blob_pixels) << k;
    if (a.status == DetectionStatus::Detected) EXPECT_EQ(a.centroid_px, b.centroid_px) << k;
    EXPECT_FALSE(a.contrail_tip);
    EXPECT_EQ(a.candidates_rejected, 0);
  }
  // The mast case: the thesis order keeps the blob (it is the strongest segment).
  EXPECT_EQ(Detector(off).detect(images[1], cam, kCue).status, DetectionStatus::Detected);
}

TEST(Screening, ExcludedRectangleDropsTheCandidate) {
  const CameraModel cam = CameraModel::panchromatic_default();
  cv::Mat img = sky();
  draw_aircraft(img, {650, 470}, 60);
  DetectorParams p = screened();
  p.exclude_px = {Window{600, 440, 30, 20}};  // elsewhere
  EXPECT_EQ(Detector(p).detect(img, cam, kCue).status, DetectionStatus::Detected);
  p.exclude_px.push_back(Window{640, 460, 20, 20});  // over the aircraft (an overlay)
  const Detection d = Detector(p).detect(img, cam, kCue);
  EXPECT_EQ(d.status, DetectionStatus::BorderClutter) << d.reason;
  EXPECT_NE(d.reason.find("excluded"), std::string::npos) << d.reason;
}

namespace {

// A 320 x 240 14-bit thermal frame: 6000 counts, Gaussian noise of noise_counts, a 3 x 3 spot of
// `spot` counts over the background at (200, 100).
cv::Mat thermal(double noise_counts, double spot, uint64_t seed) {
  cv::Mat1f f(240, 320, 6000.f);
  cv::Mat1f n(240, 320);
  cv::RNG(seed).fill(n, cv::RNG::NORMAL, 0, noise_counts);
  f += n;
  f(cv::Rect(199, 99, 3, 3)) += static_cast<float>(spot);
  cv::Mat out;
  f.convertTo(out, CV_16U);
  return out;
}

}  // namespace

TEST(HotSpot, SpotInHeavyNoiseIsFoundByIntensity) {
  // Noise of 600 counts = 9.3 DN at the 255 / 16383 scale: the Sobel magnitude's Rayleigh scale is
  // about 30 DN, near the threshold 39, so the edges are the noise's. The spot (+4000 counts) is
  // found by the hot-spot stage.
  const CameraModel ir = CameraModel::from_fov(320, 240, core::deg_to_rad(24), core::deg_to_rad(18));
  DetectorParams p;
  p.technique = Technique::EdgeLabeling;
  p.span_filter = false;
  p.competitor_check = false;
  p.hot_spot.min_noise_ratio = 0.4;
  const Cue cue{{190, 110}, core::kNaN, 500.0};
  const Detection d = Detector(p).detect(thermal(600, 4000, 1), ir, cue);
  ASSERT_EQ(d.status, DetectionStatus::Detected) << d.reason;
  EXPECT_TRUE(d.hot_spot);
  EXPECT_TRUE(d.small_target);
  EXPECT_NEAR(d.centroid_px.x(), 200, 1.0);
  EXPECT_NEAR(d.centroid_px.y(), 100, 1.0);
  EXPECT_GT(d.peak_z, 0);
  // Off (min_noise_ratio 0): the edge path, whatever it finds, without the stage.
  DetectorParams off = p;
  off.hot_spot.min_noise_ratio = 0;
  EXPECT_FALSE(Detector(off).detect(thermal(600, 4000, 1), ir, cue).hot_spot);
  // A clean frame: the gradient shows the spot, the stage is not used.
  const Detection clean = Detector(p).detect(thermal(0, 4000, 1), ir, cue);
  EXPECT_FALSE(clean.hot_spot);
  // Polarity: a cold spot is no hot spot; with `dark` or `both` it is found.
  const cv::Mat cold = thermal(600, -4000, 1);
  const Detection c = Detector(p).detect(cold, ir, cue);
  EXPECT_TRUE(c.hot_spot);
  EXPECT_NE(c.status, DetectionStatus::Detected) << c.centroid_px.transpose();
  for (int pol : {-1, 0}) {
    DetectorParams q = p;
    q.hot_spot.polarity = pol;
    const Detection dc = Detector(q).detect(cold, ir, cue);
    ASSERT_EQ(dc.status, DetectionStatus::Detected) << pol << ": " << dc.reason;
    EXPECT_NEAR(dc.centroid_px.x(), 200, 1.0);
    EXPECT_LT(dc.peak_z, 0);
  }
  // An excluded rectangle over the spot (an overlay): not found.
  DetectorParams ex = p;
  ex.exclude_px = {Window{195, 95, 10, 10}};
  EXPECT_NE(Detector(ex).detect(thermal(600, 4000, 1), ir, cue).status, DetectionStatus::Detected);
}

TEST(Screening, ConfigKeys) {
  const auto c = config::Config::from_string(
      "screening: {enabled: true, seed_ratio: 2.5, seed_without_range_only: true, connect_ratio: 0.4,\n"
      "            connect_peak_ratio: 0.2, connect_noise_k: 1.5, contrail: true,\n"
      "            line: {min_elongation: 5, max_width_px: 8, end_px: 2, min_ridge: 4}}\n"
      "hot_spot: {min_noise_ratio: 2, polarity: dark, filter_sigma_px: 1.2, background_sigma_px: 4, guard_half_px: 2,\n"
      "           noise_half_px: 12, detect_z: 6, extend_z: 2.5, min_noise: 0.3}\n"
      "exclude_px:\n  - {x: 30, y: 19, width: 60, height: 14}\n  - {x: 0, y: 0, width: 5, height: 5}\n",
      "eo.yaml");
  const DetectorParams p = detector_params_from_config(c);
  EXPECT_TRUE(p.screening.enabled);
  EXPECT_DOUBLE_EQ(p.screening.seed_ratio, 2.5);
  EXPECT_TRUE(p.screening.seed_without_range_only);
  EXPECT_DOUBLE_EQ(p.screening.connect_ratio, 0.4);
  EXPECT_DOUBLE_EQ(p.screening.connect_peak_ratio, 0.2);
  EXPECT_DOUBLE_EQ(p.screening.connect_noise_k, 1.5);
  EXPECT_TRUE(p.screening.contrail);
  EXPECT_DOUBLE_EQ(p.screening.line.min_elongation, 5);
  EXPECT_DOUBLE_EQ(p.screening.line.max_width_px, 8);
  EXPECT_DOUBLE_EQ(p.screening.line.end_px, 2);
  EXPECT_DOUBLE_EQ(p.screening.line.min_ridge, 4);
  EXPECT_DOUBLE_EQ(p.hot_spot.min_noise_ratio, 2);
  EXPECT_EQ(p.hot_spot.polarity, -1);
  EXPECT_DOUBLE_EQ(p.hot_spot.stage.filter_sigma_px, 1.2);
  EXPECT_DOUBLE_EQ(p.hot_spot.stage.background_sigma_px, 4);
  EXPECT_EQ(p.hot_spot.stage.guard_half_px, 2);
  EXPECT_EQ(p.hot_spot.stage.noise_half_px, 12);
  EXPECT_DOUBLE_EQ(p.hot_spot.stage.detect_z, 6);
  EXPECT_DOUBLE_EQ(p.hot_spot.stage.extend_z, 2.5);
  EXPECT_DOUBLE_EQ(p.hot_spot.stage.min_noise, 0.3);
  ASSERT_EQ(p.exclude_px.size(), 2u);
  EXPECT_EQ(p.exclude_px[0].x, 30);
  EXPECT_EQ(p.exclude_px[0].height, 14);
  // A block over a base keeps the base's other keys; exclude_px replaces the base's list.
  const DetectorParams q = detector_params_from_config(
      config::Config::from_string("screening: {seed_ratio: 1}\nexclude_px: []\n", "eo.yaml"), p);
  EXPECT_DOUBLE_EQ(q.screening.seed_ratio, 1);
  EXPECT_DOUBLE_EQ(q.screening.connect_ratio, 0.4);
  EXPECT_TRUE(q.exclude_px.empty());
  auto expect_error = [](const std::string& yaml, const std::string& key) {
    try {
      detector_params_from_config(config::Config::from_string(yaml, "eo.yaml"));
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_error("screening: {seed_ratio: -1}\n", "screening.seed_ratio");
  expect_error("screening: {connect_ratio: 1.5}\n", "screening.connect_ratio");
  expect_error("screening: {sed_ratio: 3}\n", "sed_ratio");
  expect_error("screening: {contrail: true}\n", "screening.contrail");  // needs connect_ratio > 0
  expect_error("screening: {connect_ratio: 0.3, line: {max_width_px: 0}}\n", "max_width_px");
  expect_error("hot_spot: {polarity: sideways}\n", "hot_spot.polarity");
  expect_error("hot_spot: {filter_sigma_px: 2, background_sigma_px: 1.5}\n", "background_sigma_px");
  expect_error("hot_spot: {extend_z: 7, detect_z: 5}\n", "extend_z");
  expect_error("exclude_px:\n  - {x: 3, y: 4, width: 0, height: 5}\n", "width");
  expect_error("exclude_px:\n  - {x: 3, y: 4, w: 2, height: 5}\n", "w");
}

TEST(Screening, DeployedConfigScreensBothModalities) {
  const auto c = config::Config::load_file(std::string(DSAA_DEPLOY_DIR) + "/config/eo_detection.yaml");
  const DetectorParams vis = detector_params_from_config(c.child("detector"));
  const DetectorParams ir = detector_params_from_config(c.child("detector_thermal"), vis);
  EXPECT_TRUE(vis.screening.enabled);
  EXPECT_TRUE(vis.screening.contrail);
  EXPECT_TRUE(vis.screening.seed_without_range_only);
  EXPECT_TRUE(ir.screening.enabled);  // inherited
  EXPECT_FALSE(ir.screening.contrail);
  EXPECT_GT(ir.hot_spot.min_noise_ratio, 0);
  EXPECT_DOUBLE_EQ(vis.hot_spot.min_noise_ratio, 0);  // visible: no hot-spot stage
  EXPECT_EQ(ir.hot_spot.polarity, 1);
}
