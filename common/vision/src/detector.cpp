#include "dsaa/vision/detector.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "dsaa/core/units.hpp"

namespace dsaa::vision {

const char* to_string(DetectionStatus s) {
  switch (s) {
    case DetectionStatus::Detected: return "detected";
    case DetectionStatus::NoDetection: return "no_detection";
    case DetectionStatus::SunGlare: return "sun_glare";
    case DetectionStatus::ExtentTooSmall: return "extent_too_small";
    case DetectionStatus::ExtentTooLarge: return "extent_too_large";
    case DetectionStatus::ComparableSegment: return "comparable_segment";
    case DetectionStatus::HorizonFragment: return "horizon_fragment";
    case DetectionStatus::BorderClutter: return "border_clutter";
    case DetectionStatus::OutOfImage: return "out_of_image";
    case DetectionStatus::BadInput: return "bad_input";
  }
  return "?";
}

namespace {
// The difference-of-Gaussians stage's keys, shared by `small_target` and `hot_spot`
// (small_target.hpp): the filters, the noise annulus and the thresholds.
void read_filter_stage(const config::Config& c, SmallTargetParams& t) {
  t.filter_sigma_px = c.get_range("filter_sigma_px", 0, 10, t.filter_sigma_px);
  t.background_sigma_px = c.get_range("background_sigma_px", 0.1, 30, t.background_sigma_px);
  if (!(t.background_sigma_px > t.filter_sigma_px)) c.fail("background_sigma_px", "must be > filter_sigma_px");
  t.guard_half_px = static_cast<int>(c.get_range("guard_half_px", 0, 32, t.guard_half_px));
  t.noise_half_px = static_cast<int>(c.get_range("noise_half_px", 1, 128, t.noise_half_px));
  if (t.noise_half_px <= t.guard_half_px) c.fail("noise_half_px", "must be > guard_half_px");
  t.detect_z = c.get_positive("detect_z", t.detect_z);
  t.extend_z = c.get_positive("extend_z", t.extend_z);
  if (t.extend_z > t.detect_z) c.fail("extend_z", "must be <= detect_z");
  t.min_noise = c.get_positive("min_noise", t.min_noise);
  if (c.has("noise_estimate"))
    t.noise_estimate = c.get_enum("noise_estimate", {"ring", "side_median"}) == "ring" ? NoiseEstimate::Ring : NoiseEstimate::SideMedian;
}
}  // namespace

DetectorParams detector_params_from_config(const config::Config& c, const DetectorParams& base) {
  c.check_keys({"technique", "window_width_px", "window_height_px", "window_near_range_m",
                "sobel_magnitude", "sobel_threshold_table", "rayleigh_false_alarm_probability",
                "rayleigh_min_threshold", "binarization_k_sigma", "binarization_min_sigma",
                "canny_low", "canny_high", "morphology_kernel_px", "morphology_k_sigma",
                "morphology_min_threshold", "sun_detector", "sun_saturated_fraction",
                "saturation_level_8bit", "saturation_level_16bit", "intensity_scale_16bit",
                "span_filter", "competitor_check", "min_blob_pixels", "merge_gap_px",
                "comparable_ratio", "centroid_sigma_px", "presmooth_sigma_px", "selection", "ignore_border_segments",
                "clutter_ring_px", "max_clutter_fraction", "span", "gate_probability", "small_target", "search_region",
                "screening", "hot_spot", "exclude_px"});
  DetectorParams p = base;
  std::vector<std::string> names;
  for (Technique t : all_techniques()) names.push_back(to_string(t));
  p.technique = *technique_from_string(c.get_enum("technique", names, to_string(p.technique)));
  p.selection = c.get_enum("selection", {"largest", "strongest"},
                           p.selection == Selection::Largest ? "largest" : "strongest") == "largest"
                    ? Selection::Largest
                    : Selection::Strongest;
  p.window.width_px = static_cast<int>(c.get_range("window_width_px", 3, 4096, p.window.width_px));
  p.window.height_px = static_cast<int>(c.get_range("window_height_px", 3, 4096, p.window.height_px));
  p.window.near_range_m = c.get_positive("window_near_range_m", p.window.near_range_m);
  auto& s = p.segmentation;
  s.magnitude = c.get_enum("sobel_magnitude", {"l1", "l2"}, s.magnitude == SobelMagnitude::L1 ? "l1" : "l2") == "l1"
                    ? SobelMagnitude::L1
                    : SobelMagnitude::L2;
  if (c.has("sobel_threshold_table")) {
    std::vector<std::pair<double, double>> pts;
    for (const auto& e : c.list("sobel_threshold_table")) {
      e.check_keys({"range_m", "threshold"});
      pts.emplace_back(e.get_positive("range_m"), e.get_positive("threshold"));
    }
    try {
      s.sobel_table = RangeThresholdTable(pts);
    } catch (const std::invalid_argument& e) {
      c.fail("sobel_threshold_table", e.what());
    }
  }
  s.rayleigh_false_alarm_probability =
      c.get_range("rayleigh_false_alarm_probability", 1e-300, 0.5, s.rayleigh_false_alarm_probability);
  s.rayleigh_min_threshold = c.get_range("rayleigh_min_threshold", 0, 4080, s.rayleigh_min_threshold);
  s.binarization_k_sigma = c.get_positive("binarization_k_sigma", s.binarization_k_sigma);
  s.binarization_min_sigma = c.get_range("binarization_min_sigma", 0, 255, s.binarization_min_sigma);
  s.canny_low = c.get_positive("canny_low", s.canny_low);
  s.canny_high = c.get_positive("canny_high", s.canny_high);
  if (s.canny_high < s.canny_low) c.fail("canny_high", "must be >= canny_low");
  s.morphology_kernel_px = static_cast<int>(c.get_range("morphology_kernel_px", 3, 31, s.morphology_kernel_px));
  if (s.morphology_kernel_px % 2 == 0) c.fail("morphology_kernel_px", "must be odd");
  s.morphology_k_sigma = c.get_positive("morphology_k_sigma", s.morphology_k_sigma);
  s.morphology_min_threshold = c.get_range("morphology_min_threshold", 0, 255, s.morphology_min_threshold);
  p.sun_detector = c.get<bool>("sun_detector", p.sun_detector);
  p.sun_saturated_fraction = c.get_range("sun_saturated_fraction", 0, 1, p.sun_saturated_fraction);
  p.saturation_level_8bit = c.get_range("saturation_level_8bit", 1, 255, p.saturation_level_8bit);
  p.saturation_level_16bit = c.get_range("saturation_level_16bit", 1, 65535, p.saturation_level_16bit);
  p.intensity_scale_16bit = c.get_positive("intensity_scale_16bit", p.intensity_scale_16bit);
  p.span_filter = c.get<bool>("span_filter", p.span_filter);
  p.competitor_check = c.get<bool>("competitor_check", p.competitor_check);
  p.min_blob_pixels = static_cast<int>(c.get_range("min_blob_pixels", 1, 1e6, p.min_blob_pixels));
  p.merge_gap_px = static_cast<int>(c.get_range("merge_gap_px", 0, 100, p.merge_gap_px));
  p.comparable_ratio = c.get_range("comparable_ratio", 0, 1, p.comparable_ratio);
  p.centroid_sigma_px = c.get_positive("centroid_sigma_px", p.centroid_sigma_px);
  p.presmooth_sigma_px = c.get_range("presmooth_sigma_px", 0, 10, p.presmooth_sigma_px);
  p.ignore_border_segments = c.get<bool>("ignore_border_segments", p.ignore_border_segments);
  p.clutter_ring_px = static_cast<int>(c.get_range("clutter_ring_px", 0, 100, p.clutter_ring_px));
  p.max_clutter_fraction = c.get_range("max_clutter_fraction", 0, 1, p.max_clutter_fraction);
  if (auto r = c.optional_child("search_region")) {
    r->check_keys({"mode", "k_sigma", "min_half_width_px", "min_half_height_px", "target_span_m"});
    auto& g = p.region;
    g.mode = r->get_enum("mode", {"thesis_window", "covariance"}, g.mode == RegionMode::ThesisWindow ? "thesis_window" : "covariance") ==
                     "thesis_window"
                 ? RegionMode::ThesisWindow
                 : RegionMode::Covariance;
    g.k_sigma = r->get_range("k_sigma", 0.5, 10, g.k_sigma);
    g.min_half_width_px = r->get_range("min_half_width_px", 1, 4096, g.min_half_width_px);
    g.min_half_height_px = r->get_range("min_half_height_px", 1, 4096, g.min_half_height_px);
    g.target_span_m = r->get_range("target_span_m", 0, 200, g.target_span_m);
  }
  p.gate_probability = c.get_range("gate_probability", 0.5, 0.999999, p.gate_probability);
  if (auto st = c.optional_child("small_target")) {
    st->check_keys({"max_span_px", "filter_sigma_px", "background_sigma_px", "guard_half_px", "noise_half_px",
                    "detect_z", "extend_z", "max_frames", "integration_window_s", "min_noise", "fallback_extra_z", "noise_estimate",
                    "reference_area_px", "min_detect_z", "rate_bank", "fallback_max_range_m", "cue_prior"});
    auto& t = p.small_target;
    t.max_span_px = st->get_range("max_span_px", 0, 1000, t.max_span_px);
    read_filter_stage(*st, t);
    t.max_frames = static_cast<int>(st->get_range("max_frames", 1, 64, t.max_frames));
    t.integration_window_s = st->get_range("integration_window_s", 0, 10, t.integration_window_s);
    t.fallback_extra_z = st->get_range("fallback_extra_z", 0, 10, t.fallback_extra_z);
    t.fallback_max_range_m = st->get_range("fallback_max_range_m", 0, 1e5, t.fallback_max_range_m);
    t.reference_area_px = st->get_range("reference_area_px", 0, 1e8, t.reference_area_px);
    t.min_detect_z = st->get_range("min_detect_z", 0, 100, t.min_detect_z);
    if (t.min_detect_z > t.detect_z) st->fail("min_detect_z", "must be <= detect_z");
    t.cue_prior = st->get<bool>("cue_prior", t.cue_prior);
    if (t.cue_prior && !(t.reference_area_px > 0)) st->fail("cue_prior", "needs reference_area_px (the area detect_z is set for)");
    if (auto rb = st->optional_child("rate_bank")) {
      rb->check_keys({"max_px_s", "step_px_s", "groups", "k_sigma", "detect_z"});
      auto& b = t.rate_bank;
      b.max_px_s = rb->get_range("max_px_s", 0, 100, b.max_px_s);
      b.step_px_s = rb->get_range("step_px_s", 0.1, 100, b.step_px_s);
      b.groups = static_cast<int>(rb->get_range("groups", 2, 64, b.groups));
      b.k_sigma = rb->get_range("k_sigma", 0, 10, b.k_sigma);
      b.detect_z = rb->get_range("detect_z", 0, 100, b.detect_z);
      if (b.detect_z > 0 && b.detect_z < t.extend_z) rb->fail("detect_z", "must be >= small_target.extend_z (or 0)");
      if (rate_hypotheses(b).size() > 254) rb->fail("max_px_s", "more than 254 motions (max_px_s / step_px_s too large)");
      if (rate_bank_margin_px(t) > t.noise_half_px)
        rb->fail("max_px_s", "x integration_window_s (+1 px) must stay within noise_half_px (the pixels the stage reads)");
    }
  }
  if (auto sc = c.optional_child("screening")) {
    sc->check_keys({"enabled", "seed_ratio", "seed_without_range_only", "connect_ratio", "connect_peak_ratio", "connect_noise_k", "contrail", "line"});
    auto& q = p.screening;
    q.seed_ratio = sc->get_range("seed_ratio", 0, 100, q.seed_ratio);
    q.seed_without_range_only = sc->get<bool>("seed_without_range_only", q.seed_without_range_only);
    q.enabled = sc->get<bool>("enabled", q.enabled);
    q.connect_ratio = sc->get_range("connect_ratio", 0, 1, q.connect_ratio);
    q.connect_peak_ratio = sc->get_range("connect_peak_ratio", 0, 1, q.connect_peak_ratio);
    q.connect_noise_k = sc->get_range("connect_noise_k", 0, 100, q.connect_noise_k);
    q.contrail = sc->get<bool>("contrail", q.contrail);
    if (auto l = sc->optional_child("line")) {
      l->check_keys({"min_elongation", "max_width_px", "end_px", "min_ridge"});
      q.line.min_elongation = l->get_range("min_elongation", 1, 1000, q.line.min_elongation);
      q.line.max_width_px = l->get_positive("max_width_px", q.line.max_width_px);
      q.line.end_px = l->get_positive("end_px", q.line.end_px);
      q.line.min_ridge = l->get_range("min_ridge", -255, 255, q.line.min_ridge);
    }
    if (q.contrail && !(q.connect_ratio > 0)) sc->fail("contrail", "needs connect_ratio > 0 (the line is a low-threshold structure)");
  }
  if (c.has("exclude_px")) {
    p.exclude_px.clear();
    for (const auto& e : c.list("exclude_px")) {
      e.check_keys({"x", "y", "width", "height"});
      p.exclude_px.push_back(Window{static_cast<int>(e.get_range("x", 0, 1e5)), static_cast<int>(e.get_range("y", 0, 1e5)),
                                    static_cast<int>(e.get_range("width", 1, 1e5)), static_cast<int>(e.get_range("height", 1, 1e5))});
    }
  }
  if (auto hs = c.optional_child("hot_spot")) {
    hs->check_keys({"min_noise_ratio", "polarity", "filter_sigma_px", "background_sigma_px", "guard_half_px",
                    "noise_half_px", "detect_z", "extend_z", "min_noise", "noise_estimate"});
    auto& h = p.hot_spot;
    h.min_noise_ratio = hs->get_range("min_noise_ratio", 0, 100, h.min_noise_ratio);
    const std::string pol = hs->get_enum("polarity", {"bright", "dark", "both"},
                                         h.polarity > 0 ? "bright" : h.polarity < 0 ? "dark" : "both");
    h.polarity = pol == "bright" ? 1 : pol == "dark" ? -1 : 0;
    read_filter_stage(*hs, h.stage);
  }
  if (auto sp = c.optional_child("span")) {
    sp->check_keys({"min_wingspan_m", "max_wingspan_m", "sigma_v0_per_m", "scale_height_m",
                    "tolerance", "edge_margin_px", "min_extent_px", "max_window_fraction"});
    auto& a = p.span;
    a.min_wingspan_m = sp->get_positive("min_wingspan_m", a.min_wingspan_m);
    a.max_wingspan_m = sp->get_positive("max_wingspan_m", a.max_wingspan_m);
    if (a.max_wingspan_m < a.min_wingspan_m) sp->fail("max_wingspan_m", "must be >= min_wingspan_m");
    a.sigma_v0_per_m = sp->get_range("sigma_v0_per_m", 0, 0.1, a.sigma_v0_per_m);
    a.scale_height_m = sp->get_positive("scale_height_m", a.scale_height_m);
    a.tolerance = sp->get_range("tolerance", 0, 0.99, a.tolerance);
    a.edge_margin_px = sp->get_range("edge_margin_px", 0, 100, a.edge_margin_px);
    a.min_extent_px = sp->get_range("min_extent_px", 0, 1000, a.min_extent_px);
    a.max_window_fraction = sp->get_range("max_window_fraction", 0.01, 1, a.max_window_fraction);
  }
  return p;
}

Detector::Detector(DetectorParams p) : p_(std::move(p)), seg_(make_segmenter(p_.technique, p_.segmentation)) {}

namespace {

// The float window (8-bit scale) of an ROI into out, reusing its buffer when the size repeats.
void float_window(const cv::Mat& roi, double scale_16bit, double presmooth_sigma_px, cv::Mat1f& out) {
  roi.convertTo(out, CV_32F, roi.depth() == CV_16U ? scale_16bit : 1.0);
  if (presmooth_sigma_px > 0)
    cv::GaussianBlur(out, out, cv::Size(0, 0), presmooth_sigma_px, presmooth_sigma_px, cv::BORDER_REPLICATE);
}

// Strength-weighted second moments of the pixels of `box` (window coordinates) whose strength
// passes `keep`: elongation, major-axis direction and length (Detection fields).
template <typename Strength>
void shape_of(const cv::Rect& box, Strength strength, Detection& d) {
  double w = 0, wx = 0, wy = 0, wxx = 0, wyy = 0, wxy = 0;
  for (int r = box.y; r < box.y + box.height; ++r)
    for (int c = box.x; c < box.x + box.width; ++c) {
      const double v = strength(r, c);
      if (v <= 0) continue;
      w += v;
      wx += v * c;
      wy += v * r;
      wxx += v * c * c;
      wyy += v * r * r;
      wxy += v * c * r;
    }
  if (w <= 0) return;
  const double mx = wx / w, my = wy / w;
  Eigen::Matrix2d cov;
  cov << wxx / w - mx * mx, wxy / w - mx * my, wxy / w - mx * my, wyy / w - my * my;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  const double l1 = std::max(es.eigenvalues()(1), 0.0), l2 = std::max(es.eigenvalues()(0), 0.0);
  d.elongation = std::sqrt((l1 + 1.0 / 12.0) / (l2 + 1.0 / 12.0));
  d.axis_rad = std::atan2(es.eigenvectors()(1, 1), es.eigenvectors()(0, 1));
  d.length_px = std::max(std::sqrt(12.0 * l1), 1.0);
}

// The answer for a chosen centroid: the undistorted ray's BRF angles, covariance J sigma^2 J^T.
Detection detected(Detection d, const CameraModel& cam, double centroid_sigma_px) {
  const core::Rae rae = core::cartesian_to_rae(cam.pixel_to_brf_ray(d.centroid_px));
  d.azimuth_rad = rae.azimuth_rad;
  d.elevation_rad = rae.elevation_rad;
  const Eigen::Matrix2d j = cam.angle_jacobian(d.centroid_px);
  d.covariance_rad2 = j * (centroid_sigma_px * centroid_sigma_px) * j.transpose();
  d.status = DetectionStatus::Detected;
  return d;
}

}  // namespace

cv::Mat1f Detector::window_image(const cv::Mat& image, const Window& w) const {
  cv::Mat1f out;
  float_window(image(cv::Rect(w.x, w.y, w.width, w.height)), p_.intensity_scale_16bit, p_.presmooth_sigma_px, out);
  return out;
}

bool Detector::excluded(const Eigen::Vector2d& uv) const {
  for (const Window& w : p_.exclude_px)
    if (w.contains(uv)) return true;
  return false;
}

bool Detector::uses_small_target(double range_m, const CameraModel& cam) const {
  if (!(p_.small_target.max_span_px > 0) || !std::isfinite(range_m) || range_m <= 0) return false;
  return cam.intrinsics().fx * p_.span.min_wingspan_m / range_m < p_.small_target.max_span_px;
}

Detection Detector::detect(const cv::Mat& image, const CameraModel& cam, const Cue& cue,
                           std::optional<double> sat) const {
  Detection d;
  d.technique = p_.technique;
  auto reject = [&](const std::string& why) {
    d.status = DetectionStatus::BadInput;
    d.reason = why;
    return d;
  };
  if (image.empty()) return reject("empty image");
  if (image.type() != CV_8UC1 && image.type() != CV_16UC1) return reject("image must be 8-bit or 16-bit single channel");
  if (image.cols != cam.width() || image.rows != cam.height()) {
    std::ostringstream os;
    os << "image " << image.cols << "x" << image.rows << " does not match camera " << cam.width() << "x" << cam.height();
    return reject(os.str());
  }
  const double fraction =
      sat ? *sat : saturated_fraction(image, image.depth() == CV_16U ? p_.saturation_level_16bit : p_.saturation_level_8bit);
  return detect_frames(std::vector<FrameView>{FrameView{image, {0, 0}, {0, 0}}}, cam, cue, fraction);
}

Detection Detector::detect_frames(const std::vector<FrameView>& frames, const CameraModel& cam, const Cue& cue,
                           double sat) const {
  Detection d;
  d.technique = p_.technique;
  auto reject = [&](DetectionStatus s, const std::string& why) {
    d.status = s;
    d.reason = why;
    return d;
  };
  if (frames.empty() || frames.front().image.empty()) return reject(DetectionStatus::BadInput, "no frame");
  const FrameView& ref = frames.front();
  if (ref.image.type() != CV_8UC1 && ref.image.type() != CV_16UC1)
    return reject(DetectionStatus::BadInput, "image must be 8-bit or 16-bit single channel");
  if (!cue.uv.allFinite()) return reject(DetectionStatus::BadInput, "cue pixel is not finite");
  const bool range_unknown = std::isnan(cue.range_m);
  if (!range_unknown && !(std::isfinite(cue.range_m) && cue.range_m > 0))
    return reject(DetectionStatus::BadInput, "cue range must be > 0 or NaN (unknown)");
  if (!std::isfinite(cue.target_altitude_m)) return reject(DetectionStatus::BadInput, "target altitude is not finite");

  const bool sixteen = ref.image.depth() == CV_16U;
  d.saturated_fraction = sat;
  if (p_.sun_detector && d.saturated_fraction > p_.sun_saturated_fraction) {
    std::ostringstream os;
    os << "sun presence: " << std::lround(100 * d.saturated_fraction) << " % of the image saturated";
    return reject(DetectionStatus::SunGlare, os.str());
  }
  if (cue.region.empty()) {
    d.window = search_window(p_.window, cue.uv, cue.range_m, cam.width(), cam.height());
  } else {
    const cv::Rect r = cv::Rect(cue.region.x, cue.region.y, cue.region.width, cue.region.height) &
                       cv::Rect(0, 0, cam.width(), cam.height());
    d.window = Window{r.x, r.y, r.width, r.height};
  }
  if (d.window.empty()) return reject(DetectionStatus::OutOfImage, "search window outside the image");
  const cv::Rect wrect(d.window.x, d.window.y, d.window.width, d.window.height);
  const cv::Rect have(ref.origin.x, ref.origin.y, ref.image.cols, ref.image.rows);
  if ((wrect & have) != wrect) return reject(DetectionStatus::BadInput, "the frame does not cover the search region");
  const cv::Mat roi = ref.image(wrect - ref.origin);
  const bool mahalanobis = cue.cov_px.allFinite();
  d.small_target = uses_small_target(cue.range_m, cam);

  std::vector<Blob> blobs;
  std::vector<SmallBlob> small;  // the small-target stage's blobs, in the order of `blobs`
  cv::Mat1b mask;      // the segmentation's mask (generic path), or
  cv::Mat1f response;  // the fused path's magnitude, edge where > threshold
  cv::Mat1i labels;    // screening: the blobs' label map
  bool screen = p_.screening.enabled && !d.small_target;
  if (!d.small_target && (p_.technique == Technique::EdgeLabeling || p_.technique == Technique::EdgeLabelingRayleigh)) {
    // Fused Sobel, threshold and labeling; an 8-bit window without pre-filter is read in place.
    EdgeLabels e;
    if (!sixteen && p_.presmooth_sigma_px <= 0) {
      e = sobel_segment_and_label(roi, p_.technique, p_.segmentation, cue.range_m, p_.min_blob_pixels, screen);
    } else {
      thread_local cv::Mat1f win;
      float_window(roi, p_.intensity_scale_16bit, p_.presmooth_sigma_px, win);
      e = sobel_segment_and_label(win, p_.technique, p_.segmentation, cue.range_m, p_.min_blob_pixels, screen);
    }
    labels = e.labels;
    d.threshold = e.threshold;
    blobs = std::move(e.blobs);
    response = e.response;
  } else if (!d.small_target) {
    cv::Mat1f win;
    float_window(roi, p_.intensity_scale_16bit, p_.presmooth_sigma_px, win);
    const Segmentation s = seg_->segment(win, cue.range_m);
    d.threshold = s.threshold;
    blobs = label_blobs(s.mask, s.response, p_.min_blob_pixels, screen ? &labels : nullptr);
    mask = s.mask;
    response = s.response;
  }
  if (!d.small_target && p_.hot_spot.min_noise_ratio > 0 && !response.empty() &&
      rayleigh_sigma_from_median(response, 2) > p_.hot_spot.min_noise_ratio * d.threshold) {
    // The threshold lies inside the pixel noise: the gradient cannot show the target, its
    // intensity can (the hot-spot stage).
    d.small_target = d.hot_spot = true;
    screen = false;
    blobs.clear();
    mask.release();
    response.release();
  }
  if (d.small_target) {
    const SmallTargetParams& stp = d.hot_spot ? p_.hot_spot.stage : p_.small_target;
    // The integration over the frames first; the reference frame alone when the integration
    // finds nothing: the shifts assume the line of sight's rate the caller knows (zero for a
    // radar-only cue), and a target crossing the view faster smears over the integration.
    SmallTargetParams look = stp;  // the seed threshold for this region's size
    look.detect_z = region_detect_z(stp, static_cast<double>(d.window.width) * d.window.height);
    if (stp.rate_bank.detect_z > 0) {  // the bank's own threshold, lowered for a small region alike
      SmallTargetParams b = stp;
      b.detect_z = stp.rate_bank.detect_z;
      look.rate_bank.detect_z = region_detect_z(b, static_cast<double>(d.window.width) * d.window.height);
    }
    // The rate bank over the cue's rate_bank.k_sigma box (the whole region without a covariance).
    std::optional<Window> bank_window;
    if (stp.rate_bank.k_sigma > 0 && mahalanobis) {
      RegionParams rp = p_.region;
      rp.k_sigma = stp.rate_bank.k_sigma;
      bank_window = search_region(rp, p_.window, cue.uv, cue.cov_px, cue.range_m, cam.intrinsics().fx, cam.width(), cam.height());
    }
    // The cue as a prior on the target's position (small_target.cue_prior): the seed threshold
    // sqrt(centre_z^2 + d^2), lower near the cue than the region's, higher far from it.
    std::optional<CuePrior> prior;
    if (stp.cue_prior && mahalanobis) {
      const double bank_z = stp.rate_bank.detect_z > 0 ? stp.rate_bank.detect_z
                                                        : bank_detect_z(stp.detect_z, rate_hypotheses(stp.rate_bank).size());
      const double bank_region_z = look.rate_bank.detect_z > 0 ? look.rate_bank.detect_z
                                                               : bank_detect_z(look.detect_z, rate_hypotheses(stp.rate_bank).size());
      const Eigen::Matrix2d cov_c = cue.cov_px + Eigen::Matrix2d::Identity() * (p_.centroid_sigma_px * p_.centroid_sigma_px);
      prior = make_cue_prior(stp, cue.uv - Eigen::Vector2d(d.window.x, d.window.y), cov_c, look.detect_z, bank_z, bank_region_z);
    }
    SmallTargetResult st =
        detect_small_targets(frames, d.window, look, p_.intensity_scale_16bit, bank_window, prior ? &*prior : nullptr);
    d.threshold = look.detect_z;
    d.frames_integrated = st.frames_used;
    d.integration_max_z = st.max_abs_z;
    d.rate_hypotheses = st.hypotheses;
    d.rate_bank_max_z = st.bank_max_z;
    small = std::move(st.blobs);
    // Then the reference frame alone, at a higher threshold (a second look, more false alarms).
    // A quarter of the frames as an intermediate look found nothing more on the NRC and built-in
    // sets and cost a third more per acquisition cue (CHANGELOG.md).
    // Only within fallback_max_range_m (one frame shows nothing of a VLA beyond), and after the
    // rate bank over its window only: the bank's motions stand in for it where the crossing is
    // slow, the single frame catches the fast close ones (docs/eo_detection.md, "Rate bank").
    const bool near = !(stp.fallback_max_range_m > 0) || cue.range_m <= stp.fallback_max_range_m;
    if (small.empty() && st.frames_used > 1 && near) {
      SmallTargetParams again = look;
      again.detect_z += stp.fallback_extra_z;
      Window look_at = d.window;
      if (st.hypotheses > 0 && bank_window) {
        const cv::Rect b = cv::Rect(bank_window->x, bank_window->y, bank_window->width, bank_window->height) &
                           cv::Rect(d.window.x, d.window.y, d.window.width, d.window.height);
        look_at = Window{b.x, b.y, b.width, b.height};
      }
      if (!look_at.empty()) {
        small = detect_small_targets({frames.front()}, look_at, again, p_.intensity_scale_16bit).blobs;
        for (SmallBlob& b : small) {  // into the search region's coordinates
          const Eigen::Vector2d o(look_at.x - d.window.x, look_at.y - d.window.y);
          b.blob.centroid += o;
          b.peak_at += o;
          b.blob.bbox += cv::Point(look_at.x - d.window.x, look_at.y - d.window.y);
        }
      }
    }
    const Eigen::Vector2d at(d.window.x, d.window.y);
    small.erase(std::remove_if(small.begin(), small.end(),
                               [&](const SmallBlob& b) {
                                 // hot (or cold) spots only; none in an excluded rectangle
                                 return (d.hot_spot && b.peak_z * p_.hot_spot.polarity < 0) || excluded(b.blob.centroid + at);
                               }),
                small.end());
    for (const auto& b : small) blobs.push_back(b.blob);
  }
  const Eigen::Vector2d origin(d.window.x, d.window.y);
  // The shape of a candidate (its strength-weighted moments), for the horizon test.
  const float edge_t = static_cast<float>(d.threshold);
  auto edge_shape = [&](const cv::Rect& box, Detection& out) {
    if (mask.empty()) shape_of(box, [&](int r, int c) { return response(r, c) > edge_t ? double(response(r, c)) : 0.0; }, out);
    else shape_of(box, [&](int r, int c) { return mask(r, c) ? 1.0 : 0.0; }, out);
  };
  // The largest intruder expected at the cue range (NaN without a range): a compact candidate
  // within it is not taken for the horizon on a modest elongation (HorizonParams::span_elongation).
  const double max_span_px = std::isnan(cue.range_m) ? std::nan("")
                                                     : expected_span_px(p_.span, cam.intrinsics().fx, cue.range_m,
                                                                        cue.target_altitude_m, d.window).max_px;
  auto fragment_reason = [&](const Eigen::Vector2d& centroid, double elongation, double axis, double length_px) {
    return cue.horizon ? horizon_fragment(cam, *cue.horizon, centroid + origin, elongation, axis, length_px, max_span_px)
                       : std::string();
  };
  std::string fragment_why;
  if (cue.horizon) {
    // Drop the fragments of the horizon before choosing: the intruder is among the others.
    std::vector<Blob> kept;
    std::vector<SmallBlob> kept_small;
    std::vector<int> relabel(blobs.size() + 1, 0);  // the label map's old index -> new (0: dropped)
    for (std::size_t i = 0; i < blobs.size(); ++i) {
      std::string why;
      // Only candidates in the band are shaped (an edge blob's moments cost a pass over its box).
      if (on_horizon(cam, cue.horizon->geometry, blobs[i].centroid + origin, cue.horizon->params.band_px)) {
        if (d.small_target) {
          why = fragment_reason(blobs[i].centroid, small[i].elongation, small[i].axis_rad, small[i].length_px);
        } else {
          Detection shape;
          edge_shape(blobs[i].bbox, shape);
          why = fragment_reason(blobs[i].centroid, shape.elongation, shape.axis_rad, shape.length_px);
        }
      }
      if (!why.empty()) {
        ++d.horizon_fragments;
        if (fragment_why.empty()) {
          fragment_why = why;
          d.centroid_px = blobs[i].centroid + origin;  // where the (first) fragment lies
        }
        continue;
      }
      kept.push_back(blobs[i]);
      relabel[i + 1] = static_cast<int>(kept.size());
      if (d.small_target) kept_small.push_back(small[i]);
    }
    if (kept.empty() && !blobs.empty()) return reject(DetectionStatus::HorizonFragment, fragment_why);
    if (!labels.empty() && kept.size() != blobs.size())
      for (int r = 0; r < labels.rows; ++r)
        for (int c = 0; c < labels.cols; ++c) labels(r, c) = relabel[labels(r, c)];
    blobs = std::move(kept);
    small = std::move(kept_small);
  }
  // The cue's spread plus the centroid's own noise: the Mahalanobis distance of a candidate.
  const Eigen::Matrix2d cov_c =
      cue.cov_px + Eigen::Matrix2d::Identity() * (p_.centroid_sigma_px * p_.centroid_sigma_px);
  auto d2_of = [&](const Blob& b) { return mahalanobis2(b.centroid + origin, cue.uv, cov_c); };
  if (screen) return choose_screened(std::move(d), blobs, labels, mask, response, roi, cam, cue);
  auto strength = [&](const Blob& b, std::size_t i) {
    return d.small_target ? std::abs(small[i].peak_z) : b.weight;
  };
  if (mahalanobis && !blobs.empty()) {
    // The candidate with the highest ln(strength) - d^2 / 2 first.
    std::vector<std::size_t> order(blobs.size());
    std::vector<double> score(blobs.size());
    for (std::size_t i = 0; i < blobs.size(); ++i) {
      order[i] = i;
      const double d2 = d2_of(blobs[i]);
      score[i] = std::log(std::max(strength(blobs[i], i), 1e-12)) - 0.5 * (std::isfinite(d2) ? d2 : 0.0);
    }
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return score[a] > score[b]; });
    std::vector<Blob> bs;
    std::vector<SmallBlob> ss;
    for (std::size_t i : order) {
      bs.push_back(blobs[i]);
      if (d.small_target) ss.push_back(small[i]);
    }
    blobs = std::move(bs);
    small = std::move(ss);
  } else if (p_.selection == Selection::Strongest && !d.small_target) {
    std::stable_sort(blobs.begin(), blobs.end(), [](const Blob& a, const Blob& b) { return a.weight > b.weight; });
  }
  d.blob_count = static_cast<int>(blobs.size());
  if (blobs.empty()) return reject(DetectionStatus::NoDetection, "nothing above the threshold");
  if (p_.ignore_border_segments && !d.small_target) {
    const cv::Rect inner(1, 1, d.window.width - 2, d.window.height - 2);
    const auto touches = [&](const Blob& b) { return (b.bbox & inner) != b.bbox; };
    blobs.erase(std::remove_if(blobs.begin(), blobs.end(), touches), blobs.end());
    if (blobs.empty()) return reject(DetectionStatus::BorderClutter, "every segment touches the window border");
  }

  std::vector<Blob> others;
  Blob target;
  if (d.small_target) {
    target = blobs.front();
    others.assign(blobs.begin() + 1, blobs.end());
    const SmallBlob& sb = small.front();
    d.frames_used = sb.frames;
    d.peak_z = sb.peak_z;
    d.elongation = sb.elongation;
    d.axis_rad = sb.axis_rad;
    d.length_px = sb.length_px;
    d.rate_px_s = sb.rate_px_s;
  } else {
    target = gather_largest(blobs, p_.merge_gap_px, others);
  }
  d.blob_pixels = target.pixels;
  d.blob_extent_px = target.extent_px();
  d.centroid_px = target.centroid + origin;
  if (mahalanobis) d.mahalanobis2 = mahalanobis2(d.centroid_px, cue.uv, cov_c);
  d.span = expected_span_px(p_.span, cam.intrinsics().fx, cue.range_m, cue.target_altitude_m, d.window);
  if (p_.span_filter) {
    std::ostringstream os;
    os.precision(3);
    // A point target has no lower bound: its span is below the blur at these ranges.
    if (!d.small_target && d.blob_extent_px < d.span.min_px) {
      os << "largest edge " << d.blob_extent_px << " px < expected " << d.span.min_px << " px";
      return reject(DetectionStatus::ExtentTooSmall, os.str());
    }
    if (d.blob_extent_px > d.span.max_px) {
      os << "largest edge " << d.blob_extent_px << " px > expected " << d.span.max_px << " px";
      return reject(DetectionStatus::ExtentTooLarge, os.str());
    }
  }
  auto size_of = [&](const Blob& b) {
    return p_.selection == Selection::Largest && !d.small_target ? double(b.pixels) : b.weight;
  };
  const double gate_d2 = -2.0 * std::log(1.0 - p_.gate_probability);  // chi-square quantile, 2 dof
  double rival = 0;
  for (const Blob& o : others) {
    if (mahalanobis && !(d2_of(o) <= gate_d2)) continue;  // outside the gate: not a competitor
    rival = std::max(rival, size_of(o));
  }
  if (p_.competitor_check && rival > 0 && rival >= p_.comparable_ratio * size_of(target)) {
    std::ostringstream os;
    os << "a rival segment (" << rival << ") competes with the largest (" << size_of(target) << ")";
    return reject(DetectionStatus::ComparableSegment, os.str());
  }
  if (p_.clutter_ring_px > 0 && !d.small_target) {
    const cv::Rect box = target.bbox;
    const cv::Rect ring = cv::Rect(box.x - p_.clutter_ring_px, box.y - p_.clutter_ring_px,
                                   box.width + 2 * p_.clutter_ring_px, box.height + 2 * p_.clutter_ring_px) &
                          cv::Rect(0, 0, d.window.width, d.window.height);
    const float tf = static_cast<float>(d.threshold);
    int edges = 0;
    for (int r = ring.y; r < ring.y + ring.height; ++r)
      for (int c = ring.x; c < ring.x + ring.width; ++c)
        if (!box.contains({c, r})) edges += mask.empty() ? response(r, c) > tf : mask(r, c) != 0;
    const int area = ring.area() - box.area();
    d.clutter_fraction = area > 0 ? double(edges) / area : 0.0;
    if (d.clutter_fraction > p_.max_clutter_fraction) {
      std::ostringstream os;
      os.precision(3);
      os << "cluttered surroundings: " << 100 * d.clutter_fraction << " % edge pixels around the segment";
      return reject(DetectionStatus::BorderClutter, os.str());
    }
  }
  if (!d.small_target) edge_shape(target.bbox, d);
  // The merged segment may lie along the horizon although its parts did not.
  if (const std::string why = fragment_reason(target.centroid, d.elongation, d.axis_rad, d.length_px);
      !why.empty()) {
    ++d.horizon_fragments;
    return reject(DetectionStatus::HorizonFragment, why);
  }
  // The centroid's pixel covariance: the configured sigma, and for an integrated small target
  // that the reference frame alone cannot place, its smear along the major axis.
  Eigen::Matrix2d cov_px = Eigen::Matrix2d::Identity() * (p_.centroid_sigma_px * p_.centroid_sigma_px);
  if (d.small_target && d.frames_used > 1) {
    // Found in the integration; placed in the reference frame: the integrated blob may be the
    // target's track over the frames (a line-of-sight rate the shifts did not know), its centroid
    // then the target at the middle of the integration, not at the frame's time.
    const cv::Rect box = target.bbox;
    const Window sub{d.window.x + box.x - 4, d.window.y + box.y - 4, box.width + 8, box.height + 8};
    SmallTargetParams one = d.hot_spot ? p_.hot_spot.stage : p_.small_target;
    one.detect_z = one.extend_z;
    const SmallTargetResult r = detect_small_targets({frames.front()}, sub, one, p_.intensity_scale_16bit);
    const SmallBlob* best = nullptr;
    for (const SmallBlob& b : r.blobs)
      if ((b.peak_z > 0) == (d.peak_z > 0) && (!best || std::abs(b.peak_z) > std::abs(best->peak_z))) best = &b;
    if (best) {
      d.centroid_px = best->blob.centroid + Eigen::Vector2d(sub.x, sub.y);
      d.refined_in_reference = true;
    } else {
      const Eigen::Vector2d axis(std::cos(d.axis_rad), std::sin(d.axis_rad));
      const double half = 0.5 * d.length_px;
      cov_px += half * half * axis * axis.transpose();
    }
  }
  const core::Rae rae = core::cartesian_to_rae(cam.pixel_to_brf_ray(d.centroid_px));
  d.azimuth_rad = rae.azimuth_rad;
  d.elevation_rad = rae.elevation_rad;
  const Eigen::Matrix2d j = cam.angle_jacobian(d.centroid_px);
  d.covariance_rad2 = j * cov_px * j.transpose();
  d.status = DetectionStatus::Detected;
  return d;
}

Detection Detector::choose_screened(Detection d, const std::vector<Blob>& blobs, cv::Mat1i& labels,
                                    const cv::Mat1b& mask, const cv::Mat1f& response, const cv::Mat& roi,
                                    const CameraModel& cam, const Cue& cue) const {
  const ScreeningParams& sp = p_.screening;
  const int w = d.window.width, h = d.window.height;
  const Eigen::Vector2d origin(d.window.x, d.window.y);
  const float t = static_cast<float>(d.threshold);
  auto is_edge = [&](int r, int c) { return mask.empty() ? response(r, c) > t : mask(r, c) != 0; };
  std::vector<Blob> objects = group_blobs(blobs, labels, p_.merge_gap_px);
  d.blob_count = static_cast<int>(objects.size());
  if (objects.empty()) {
    d.status = DetectionStatus::NoDetection;
    d.reason = "nothing above the threshold";
    return d;
  }
  const bool connect = sp.connect_ratio > 0 && !response.empty();
  const double noise_low = connect && sp.connect_noise_k > 0 ? sp.connect_noise_k * rayleigh_sigma_from_median(response) : 0.0;
  const int max_structure_px = 8 * (w + h);
  const bool seeded = sp.seed_ratio > 0 && !(sp.seed_without_range_only && std::isfinite(cue.range_m));
  d.span = expected_span_px(p_.span, cam.intrinsics().fx, cue.range_m, cue.target_altitude_m, d.window);

  // Each object's verdict: Detected (a candidate) or the test that explains it as background.
  struct Verdict {
    DetectionStatus status = DetectionStatus::Detected;
    std::string reason;
    double clutter = 0;
    bool tip = false;
  };
  std::vector<Verdict> verdicts(objects.size());
  std::vector<Eigen::Vector2d> centroids;  // before a contrail's tip replaces one
  for (const Blob& o : objects) centroids.push_back(o.centroid);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    Blob& o = objects[i];
    Verdict& v = verdicts[i];
    std::ostringstream os;
    os.precision(3);
    // The structure the object belongs to: grown over the pixels above the low threshold (or
    // the object itself).
    if (excluded(o.centroid + origin)) {
      v.status = DetectionStatus::BorderClutter;
      v.reason = "in an excluded image region";
      continue;
    }
    const int id = static_cast<int>(i) + 1;
    const double peak = response.empty() ? 0.0 : peak_response(response, labels, id, o.bbox);
    if (seeded && peak < sp.seed_ratio * d.threshold) {
      os << "weak edge: peak " << peak << " < " << sp.seed_ratio << " x threshold";
      v.status = DetectionStatus::NoDetection;
      v.reason = os.str();
      continue;
    }
    Structure st;
    if (connect) {
      const double lt = std::min(d.threshold, std::max({sp.connect_ratio * d.threshold, sp.connect_peak_ratio * peak, noise_low}));
      st = grow_structure(response, labels, id, o.bbox, lt, max_structure_px);
    }
    const cv::Rect structure = st.pixels.empty() ? o.bbox : (st.bbox | o.bbox);
    const bool leaves = touches_border(structure, w, h) || st.truncated;
    // A contrail: a thin straight bright structure with this object at its free end (the other
    // end on the border, or the whole trail inside the region); the aircraft is the tip.
    std::optional<LineTip> tip;
    if (sp.contrail && connect && !st.truncated) {
      tip = line_free_end(st.pixels, response, w, h, sp.line);
      const double scale = roi.depth() == CV_16U ? p_.intensity_scale_16bit : 1.0;
      if (tip && !(ridge_contrast(roi, scale, *tip) >= sp.line.min_ridge)) tip.reset();  // not a bright trail
      const double reach = sp.line.end_px + p_.merge_gap_px;
      if (tip && !(tip->tip.x() >= o.bbox.x - reach && tip->tip.x() <= o.bbox.x + o.bbox.width - 1 + reach &&
                   tip->tip.y() >= o.bbox.y - reach && tip->tip.y() <= o.bbox.y + o.bbox.height - 1 + reach))
        tip.reset();  // the tip belongs to another part of the trail
      if (tip) {  // another segment ahead on the axis: the trail goes on, this is not its end
        std::vector<Eigen::Vector2d> others;
        for (std::size_t j = 0; j < objects.size(); ++j)
          if (j != i) others.push_back(centroids[j]);
        if (line_continues(*tip, others, p_.merge_gap_px)) tip.reset();
      }
    }
    if (tip) {
      o.centroid = tip->tip;
      v.tip = true;
    } else if (leaves && (p_.ignore_border_segments || connect)) {
      v.status = DetectionStatus::BorderClutter;
      v.reason = touches_border(o.bbox, w, h) ? "every segment touches the window border"
                                              : "joined above the low threshold to a structure leaving the region";
      continue;
    }
    if (p_.span_filter && !v.tip) {
      const double joined = std::max(structure.width, structure.height);
      if (o.extent_px() < d.span.min_px) {
        os << "largest edge " << o.extent_px() << " px < expected " << d.span.min_px << " px";
        v.status = DetectionStatus::ExtentTooSmall;
        v.reason = os.str();
        continue;
      }
      if (joined > d.span.max_px) {
        os << (joined > o.extent_px() ? "joined edge " : "largest edge ") << joined << " px > expected " << d.span.max_px << " px";
        v.status = DetectionStatus::ExtentTooLarge;
        v.reason = os.str();
        continue;
      }
    }
    if (p_.clutter_ring_px > 0) {
      v.clutter = ring_fraction(o.bbox, p_.clutter_ring_px, w, h, is_edge);
      if (v.clutter > p_.max_clutter_fraction) {
        os << "cluttered surroundings: " << 100 * v.clutter << " % edge pixels around the segment";
        v.status = DetectionStatus::BorderClutter;
        v.reason = os.str();
        continue;
      }
    }
  }
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < objects.size(); ++i)
    if (verdicts[i].status == DetectionStatus::Detected) kept.push_back(i);
  d.candidates_rejected = static_cast<int>(objects.size() - kept.size());
  if (kept.empty()) {
    // The strongest object's verdict explains the region.
    std::size_t best = 0;
    for (std::size_t i = 1; i < objects.size(); ++i)
      if (objects[i].weight > objects[best].weight) best = i;
    d.status = verdicts[best].status;
    d.reason = verdicts[best].reason;
    d.blob_pixels = objects[best].pixels;
    d.blob_extent_px = objects[best].extent_px();
    d.clutter_fraction = verdicts[best].clutter;
    return d;
  }
  // The choice: the highest ln(strength) - d^2 / 2 with the cue's covariance, else the strongest
  // (or largest) candidate.
  const bool mahalanobis = cue.cov_px.allFinite();
  const Eigen::Matrix2d cov_c =
      cue.cov_px + Eigen::Matrix2d::Identity() * (p_.centroid_sigma_px * p_.centroid_sigma_px);
  auto d2_of = [&](std::size_t i) { return mahalanobis2(objects[i].centroid + origin, cue.uv, cov_c); };
  auto size_of = [&](std::size_t i) {
    return p_.selection == Selection::Largest ? double(objects[i].pixels) : objects[i].weight;
  };
  auto score = [&](std::size_t i) {
    if (!mahalanobis) return size_of(i);
    const double d2 = d2_of(i);
    return std::log(std::max(objects[i].weight, 1e-12)) - 0.5 * (std::isfinite(d2) ? d2 : 0.0);
  };
  std::stable_sort(kept.begin(), kept.end(), [&](std::size_t a, std::size_t b) { return score(a) > score(b); });
  const std::size_t ti = kept.front();
  const Blob& target = objects[ti];
  d.blob_pixels = target.pixels;
  d.blob_extent_px = target.extent_px();
  d.centroid_px = target.centroid + origin;
  d.clutter_fraction = verdicts[ti].clutter;
  d.contrail_tip = verdicts[ti].tip;
  if (mahalanobis) d.mahalanobis2 = d2_of(ti);
  const double gate_d2 = -2.0 * std::log(1.0 - p_.gate_probability);  // chi-square quantile, 2 dof
  double rival = 0;
  for (std::size_t k = 1; k < kept.size(); ++k) {
    if (mahalanobis && !(d2_of(kept[k]) <= gate_d2)) continue;  // outside the gate: not a competitor
    rival = std::max(rival, size_of(kept[k]));
  }
  if (p_.competitor_check && rival > 0 && rival >= p_.comparable_ratio * size_of(ti)) {
    std::ostringstream os;
    os << "a rival segment (" << rival << ") competes with the largest (" << size_of(ti) << ")";
    d.status = DetectionStatus::ComparableSegment;
    d.reason = os.str();
    return d;
  }
  if (mask.empty()) shape_of(target.bbox, [&](int r, int c) { return response(r, c) > t ? double(response(r, c)) : 0.0; }, d);
  else shape_of(target.bbox, [&](int r, int c) { return mask(r, c) ? 1.0 : 0.0; }, d);
  if (cue.horizon && !d.contrail_tip) {
    const double span_px = std::isnan(cue.range_m) ? std::nan("") : d.span.max_px;
    if (const std::string why = horizon_fragment(cam, *cue.horizon, d.centroid_px, d.elongation, d.axis_rad, d.length_px, span_px);
        !why.empty()) {
      ++d.horizon_fragments;
      d.status = DetectionStatus::HorizonFragment;
      d.reason = why;
      return d;
    }
  }
  return detected(std::move(d), cam, p_.centroid_sigma_px);
}

}  // namespace dsaa::vision
