// The radar-cued EO detector of thesis 6.1: search window on the cue, segmentation (one of the
// techniques in segmentation.hpp), 8-connected labeling, the largest edge as the intruder, its
// sub-pixel centroid -> undistorted ray -> BRF azimuth/elevation with covariance, and the
// false-alarm controls (sun presence, horizon/clutter span band, no comparable segment).
// Every rejection has its own status. Time is not read here: callers time detect() themselves.
#pragma once

#include <Eigen/Dense>
#include <limits>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "dsaa/config/config.hpp"
#include "dsaa/vision/camera_model.hpp"
#include "dsaa/vision/candidates.hpp"
#include "dsaa/vision/false_alarm.hpp"
#include "dsaa/vision/horizon.hpp"
#include "dsaa/vision/labeling.hpp"
#include "dsaa/vision/search_window.hpp"
#include "dsaa/vision/segmentation.hpp"
#include "dsaa/vision/small_target.hpp"

namespace dsaa::vision {

enum class DetectionStatus {
  Detected,
  NoDetection,        // nothing passed the threshold (or every blob below min_blob_pixels)
  SunGlare,           // sun presence detector fired on the whole image
  ExtentTooSmall,     // largest edge smaller than the smallest expected intruder span
  ExtentTooLarge,     // largest edge larger than a B737 at that range (horizon, cloud edge)
  ComparableSegment,  // another segment competes with the largest edge
  HorizonFragment,    // every candidate lies on the true horizon and along it (Cue::horizon)
  BorderClutter,      // every segment touches the window border (ground, trees, horizon running out of
                      // it), or the intruder's surroundings are cluttered (clutter_ring_px)
  OutOfImage,         // the cue's window lies outside the image
  BadInput            // wrong image type or size, NaN cue, a frame not covering the region
};
const char* to_string(DetectionStatus s);

/// Candidate screening (candidates.hpp): the clutter tests judge every candidate object (the
/// segments grouped by merge_gap_px) before the choice, and a rejected candidate competes with
/// nobody. Off: the thesis order (the largest or strongest segment is chosen, then tested).
struct ScreeningParams {
  bool enabled = false;
  // Hysteresis seed: a candidate's strongest pixel must reach seed_ratio x the threshold (the
  // threshold grows it; an aircraft against the sky has a strong edge, texture and cloud wisps
  // barely pass). 0 = none.
  double seed_ratio = 0;           // [-]
  // The seed only for a cue without range (Cue::range_m NaN). With a range the threshold table
  // and the span band are those of that range, and a faint aircraft stays a candidate: seen from
  // behind at 360-700 m (dsaa-batch --builtin chasing) its edges peak at 1.2-2 x the threshold.
  bool seed_without_range_only = false;
  // Connectivity: a candidate's structure is grown from its pixels over those above the low
  // threshold max(connect_ratio x threshold, connect_peak_ratio x the candidate's peak,
  // connect_noise_k x the region's Rayleigh gradient scale), at most the threshold; a structure
  // reaching the region border is background (BorderClutter), one larger than the span band is
  // ExtentTooLarge. connect_ratio 0 = no connectivity test.
  double connect_ratio = 0;        // [-]
  double connect_peak_ratio = 0;   // [-]
  double connect_noise_k = 0;      // [-]
  // The line model: a structure that is a thin straight line with one end on the region border
  // and the candidate at its free end is a contrail; the aircraft is the tip (the centroid).
  bool contrail = false;
  LineParams line;
};

/// The hot-spot stage for noisy thermal regions: where the region's gradient noise (the Rayleigh
/// scale of its Sobel magnitudes) exceeds min_noise_ratio x the threshold, the edge threshold lies
/// inside the pixel noise and the region is searched by intensity instead (small_target.hpp on the
/// given frames with `stage`'s filters; only spots of `polarity`).
struct HotSpotParams {
  double min_noise_ratio = 0;      // [-] 0 = never
  int polarity = 1;                // +1 brighter than the background (white-hot), -1 darker, 0 both
  SmallTargetParams stage = [] {
    SmallTargetParams t;           // one frame's intensity: a spot of a few pixels in coarse noise
    t.filter_sigma_px = 1.5;
    t.background_sigma_px = 3.0;
    t.detect_z = 5.5;
    t.max_frames = 1;
    return t;
  }();
};

/// Which blob is the intruder: the largest (most pixels, thesis 6.1) or the strongest (largest
/// sum of the technique's response, e.g. of the gradient magnitude).
enum class Selection { Largest, Strongest };

struct DetectorParams {
  Technique technique = Technique::EdgeLabeling;
  Selection selection = Selection::Largest;
  WindowParams window;                         // the thesis window law (RegionMode::ThesisWindow)
  RegionParams region;                         // how the searched region is sized (search_region)
  SegmentationParams segmentation;
  SpanParams span;
  bool sun_detector = true;
  double sun_saturated_fraction = 0.15;        // [-] thesis: > 15 % saturated -> sun
  double saturation_level_8bit = 255;          // [-]
  double saturation_level_16bit = 16383;       // [-] 14-bit thermal counts
  double intensity_scale_16bit = 255.0 / 16383.0;  // [-] 16-bit counts -> 8-bit scale
  bool span_filter = true;
  bool competitor_check = true;
  int min_blob_pixels = 2;                     // [px]
  int merge_gap_px = 3;                        // [px] blobs this close belong to the same object
  double comparable_ratio = 0.6;               // [-] a rival with >= ratio x the pixels competes
  double centroid_sigma_px = 1.0;              // [px] 1-sigma centroid error
  double presmooth_sigma_px = 0.0;             // [px] Gaussian pre-filter of the window, 0 = none
  bool ignore_border_segments = false;         // segments touching the window border are background
  // Local clutter test: the share of edge pixels (above the threshold, not the intruder's) in
  // the ring of this width around the intruder's box; above max_clutter_fraction the intruder
  // is texture of ground, trees or structures, not an aircraft against the sky. 0 = off.
  int clutter_ring_px = 0;                     // [px]
  double max_clutter_fraction = 0.05;          // [-]
  // Candidate choice when the cue carries a pixel covariance (Cue::cov_px): the candidate with
  // the highest ln(strength) - d^2 / 2 (d: Mahalanobis distance to the cue); only rivals inside
  // the gate_probability ellipse count for the competitor check.
  double gate_probability = 0.99;              // [-] chi-square, 2 dof
  // The small-target stage (small_target.hpp): used instead of `technique` when the smallest
  // intruder's span at the cue range is below small_target.max_span_px.
  SmallTargetParams small_target;
  ScreeningParams screening;
  HotSpotParams hot_spot;
  // Image rectangles never searched (a camera's burned-in overlay, the airframe in view): a
  // candidate whose centroid lies in one is dropped (screening and the small-target stage).
  std::vector<Window> exclude_px;
};

/// Reads a `detector` block (see deploy/config/eo_detection.yaml); every key is optional and
/// keeps its value from `base` (the defaults above unless given); throws config::ConfigError
/// naming the key.
DetectorParams detector_params_from_config(const config::Config& c, const DetectorParams& base = {});

struct Cue {
  Eigen::Vector2d uv = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());  // [px]
  double range_m = std::numeric_limits<double>::quiet_NaN();  // [m] NaN: unknown (far window)
  double target_altitude_m = 0;                               // [m] for the haze attenuation
  Window region;     // [px] the region to search; empty: the thesis window around uv (6.1.1)
  Eigen::Matrix2d cov_px = Eigen::Matrix2d::Constant(std::numeric_limits<double>::quiet_NaN());  // [px^2]
                     // cue pixel covariance; NaN: the thesis's choice (largest/strongest edge)
  std::optional<HorizonTest> horizon;  // candidates that are horizon fragments are dropped (horizon.hpp)
};

/// A frame for detect(): its pixels may be a part of the full frame (origin: the full-frame
/// pixel of image(0, 0)); shift: where the reference frame's pixel (x, y) lies in this one.
using FrameView = ShiftedFrame;

struct Detection {
  DetectionStatus status = DetectionStatus::BadInput;
  std::string reason;
  Technique technique = Technique::EdgeLabeling;
  Window window;
  double threshold = 0;
  double saturated_fraction = 0;
  Eigen::Vector2d centroid_px = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  double azimuth_rad = std::numeric_limits<double>::quiet_NaN();    // BRF
  double elevation_rad = std::numeric_limits<double>::quiet_NaN();  // BRF
  Eigen::Matrix2d covariance_rad2 = Eigen::Matrix2d::Constant(std::numeric_limits<double>::quiet_NaN());
  int blob_pixels = 0;
  double blob_extent_px = 0;
  int blob_count = 0;
  double clutter_fraction = 0;  // [-] edge share of the ring around the intruder (clutter_ring_px > 0)
  SpanBand span;
  // Shape of the chosen segment (its strength-weighted second moments): the horizon test tells a
  // fragment of the horizon (long, along it) from an aircraft (compact).
  double elongation = 1;        // [-] sqrt of the ratio of the principal moments
  double axis_rad = 0;          // [rad] major axis direction in the image (u right, v down)
  double length_px = 0;         // [px] length along the major axis
  double peak_z = 0;            // [-] small-target stage: signed peak statistic (0 for edges)
  double mahalanobis2 = std::numeric_limits<double>::quiet_NaN();  // [-] of the centroid from the cue
  int frames_used = 1;          // [-] frames integrated
  int frames_integrated = 0;    // [-] small-target stage: frames its first look averaged (also when it found nothing)
  double integration_max_z = 0; // [-] ... and the largest |z| of that look over the region
  int rate_hypotheses = 0;      // [-] ... the rate bank's motions tried (0: it did not run)
  double rate_bank_max_z = 0;   // [-] ... and their largest |z| over the region
  Eigen::Vector2d rate_px_s{0, 0};  // [px/s] the rate bank's motion that found the target (0: none)
  int horizon_fragments = 0;    // [-] candidates dropped as horizon fragments
  bool small_target = false;    // the small-target stage was used
  bool hot_spot = false;        // ... as the hot-spot stage of a noisy region (HotSpotParams)
  int candidates_rejected = 0;  // [-] screening: candidate objects explained as background
  bool contrail_tip = false;    // screening: the centroid is the free end of a contrail
  bool refined_in_reference = false;  // an integrated small target placed in the reference frame alone
};

class Detector {
 public:
  explicit Detector(DetectorParams p);
  const DetectorParams& params() const { return p_; }
  Technique technique() const { return p_.technique; }

  /// image: CV_8UC1 (visible) or CV_16UC1 (thermal counts) of the camera's size.
  /// saturated_fraction: the whole image's share of saturated pixels when the caller computed it
  /// once per frame; otherwise it is computed here.
  Detection detect(const cv::Mat& image, const CameraModel& camera, const Cue& cue,
                   std::optional<double> saturated_fraction = std::nullopt) const;

  /// The same on frames that may be parts of the full frame: frames[0] is the reference (the
  /// answer's frame; it must cover the region, else BadInput); the small-target stage
  /// integrates the others (older first or not: each carries its own shift). The saturated
  /// fraction is the caller's (the whole frame's when it has it).
  Detection detect_frames(const std::vector<FrameView>& frames, const CameraModel& camera, const Cue& cue,
                          double saturated_fraction) const;

  /// Whether the small-target stage applies at this cue range (smallest span below its limit).
  bool uses_small_target(double range_m, const CameraModel& camera) const;

  /// The float window (8-bit scale) the segmenter sees.
  cv::Mat1f window_image(const cv::Mat& image, const Window& w) const;

 private:
  bool excluded(const Eigen::Vector2d& uv) const;  // inside one of exclude_px
  // The screened choice (ScreeningParams) over the segments of the region; d carries the window,
  // threshold and saturation already; `labels` is the blobs' label map. `mask` is the
  // segmentation's (empty on the fused edge path, where an edge pixel is response > threshold).
  Detection choose_screened(Detection d, const std::vector<Blob>& blobs, cv::Mat1i& labels, const cv::Mat1b& mask,
                            const cv::Mat1f& response, const cv::Mat& roi, const CameraModel& cam,
                            const Cue& cue) const;

  DetectorParams p_;
  std::unique_ptr<Segmenter> seg_;
};

}  // namespace dsaa::vision
