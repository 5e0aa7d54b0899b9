// Scoring of the detector on labelled video, thesis table 6.1 outcomes: for a cue on a target,
// correct detection (inside the labelled box grown by a margin), false alarm (a detection
// elsewhere) or missed detection (none); for a cue on empty sky, false alarm or correct rejection.
#pragma once

#include <Eigen/Dense>
#include <random>
#include <string>
#include <optional>
#include <vector>

#include "dsaa/vision/detector.hpp"

namespace dsaa::vision {

struct Box {
  double x = 0, y = 0, w = 0, h = 0;  // [px] top-left corner and size, 0-based
  Eigen::Vector2d centre() const { return {x + 0.5 * w, y + 0.5 * h}; }
  bool contains(const Eigen::Vector2d& p, double grow_px) const {
    return p.x() >= x - grow_px && p.x() <= x + w + grow_px && p.y() >= y - grow_px &&
           p.y() <= y + h + grow_px;
  }
};

enum class Outcome { Correct, Missed, FalseAlarm, CorrectRejection };

/// Target cue: Correct if detected inside box grown by grow_px, FalseAlarm if detected elsewhere,
/// Missed otherwise. Empty cue (box == nullopt): FalseAlarm if detected, else CorrectRejection.
Outcome score(const Detection& d, const std::optional<Box>& box, double grow_px = 3.0);

/// A cue pixel whose far-range search window (window_w x window_h) stays clear of the box grown
/// by clearance_px and inside the image; nullopt when none is found in max_tries draws.
std::optional<Eigen::Vector2d> empty_sky_cue(const Box& box, int image_w, int image_h, int window_w,
                                             int window_h, double clearance_px, std::mt19937_64& rng,
                                             int max_tries = 200);

/// The cue the system gives the detector for cue pixel `uv` whose error is isotropic with
/// `sigma_px` (dsaa-eo-eval's protocol, docs/eo_detection.md): the range is unknown (the clips
/// carry none); the region is search_region() with the detector's RegionParams and the pixel
/// covariance sigma_px^2 I, as eo::Processor sizes it; in RegionMode::Covariance the cue carries
/// that covariance (Mahalanobis candidate choice and gate), in ThesisWindow it carries none (the
/// thesis's largest / strongest edge in the 150 x 100 window).
Cue evaluation_cue(const DetectorParams& p, const CameraModel& camera, const Eigen::Vector2d& uv, double sigma_px);

/// An empty cue for the same detector and sigma: its pixel is drawn uniformly over the pixels
/// where its nominal (unclipped) region lies inside the image (along an axis where the region is
/// larger than the image: over the whole axis), and accepted when the region's pixels stay clear
/// of the box grown by clearance_px; after max_tries such draws, up to max_tries more anywhere in
/// the image, the region clipped to it (a large region in a small image). nullopt when none is
/// clear. For the thesis window the first law is empty_sky_cue's.
std::optional<Cue> empty_evaluation_cue(const DetectorParams& p, const CameraModel& camera, const Box& box,
                                        double sigma_px, double clearance_px, std::mt19937_64& rng,
                                        int max_tries = 200);

/// Per-clip accumulator for one technique.
struct Tally {
  int target_cues = 0, correct = 0, missed = 0, false_alarms = 0;
  int empty_cues = 0, empty_false_alarms = 0;
  double err_sum = 0, err_sq_sum = 0;  // [px] of correct detections from the box centre
  double time_sum_us = 0;
  int timed = 0;
  double region_area_sum_px = 0, empty_region_area_sum_px = 0;  // [px^2] of the searched regions
  void add(const Tally& o);
  double mean_err() const;
  double std_err() const;
  double mean_time_us() const { return timed ? time_sum_us / timed : 0.0; }
  double mean_region_area_px() const { return target_cues ? region_area_sum_px / target_cues : 0.0; }
  double mean_empty_region_area_px() const { return empty_cues ? empty_region_area_sum_px / empty_cues : 0.0; }
};

/// Reads a clip's label CSV (frame,x,y,w,h,present); throws std::runtime_error naming the file and
/// line on malformed rows. Rows with present == 0 come back as nullopt.
std::vector<std::optional<Box>> read_box_csv(const std::string& path);

}  // namespace dsaa::vision
