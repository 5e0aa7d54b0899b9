// Search window around a radar cue, thesis 6.1.1: a constant size in pixels (150 x 100) beyond
// 350 m, constant linear size below (pixels proportional to 1/range), clipped to the image.
// And the search region that follows the cue's uncertainty instead (issue 13): the k-sigma
// ellipse of the cue's pixel covariance, widened by the target's own size, clipped to the image.
#pragma once

#include <Eigen/Dense>
#include <limits>
#include <string>

namespace dsaa::vision {

struct Window {
  int x = 0, y = 0, width = 0, height = 0;  // [px] left column, top row, size
  bool empty() const { return width <= 0 || height <= 0; }
  bool contains(const Eigen::Vector2d& uv) const {
    return uv.x() >= x - 0.5 && uv.x() <= x + width - 0.5 && uv.y() >= y - 0.5 &&
           uv.y() <= y + height - 0.5;
  }
};

struct WindowParams {
  int width_px = 150;             // [px] beyond near_range_m
  int height_px = 100;            // [px]
  double near_range_m = 350.0;    // [m] below it the window keeps its linear size
};

/// How the region searched around a cue is sized.
enum class RegionMode {
  ThesisWindow,  // the fixed window law above (thesis 6.1.1), whatever the cue's uncertainty
  Covariance,    // the k-sigma box of the cue's pixel covariance (plus the target's half size)
};

struct RegionParams {
  RegionMode mode = RegionMode::ThesisWindow;
  double k_sigma = 3.0;          // [-] half-size = k sigma of the cue's pixel covariance per axis
  double min_half_width_px = 16;   // [px] floor of the half-size (an EO-locked cue is tiny)
  double min_half_height_px = 16;  // [px]
  double target_span_m = 34.3;   // [m] the largest intruder expected: half of it at the cue range
                                 //     is added so a target centred on the k-sigma edge fits whole
};

/// The region searched for a cue at pixel `cue_uv` with pixel covariance `cov_px` (2x2, u/v),
/// range `range_m` (NaN: unknown) and focal length `focal_px`; ThesisWindow ignores the
/// covariance. Clipped to the image; empty when outside it or when the inputs are not finite.
Window search_region(const RegionParams& rp, const WindowParams& wp, const Eigen::Vector2d& cue_uv,
                     const Eigen::Matrix2d& cov_px, double range_m, double focal_px, int image_width,
                     int image_height);

/// Mahalanobis distance squared of pixel `uv` from the cue (`cue_uv`, covariance `cov_px`);
/// NaN when the covariance is not positive definite.
double mahalanobis2(const Eigen::Vector2d& uv, const Eigen::Vector2d& cue_uv, const Eigen::Matrix2d& cov_px);

/// Unclipped size for a range (NaN or <= 0 range: the far size), never larger than max_w x max_h.
Eigen::Vector2i window_size(const WindowParams& p, double range_m, int max_w, int max_h);

/// Window centred on the cue pixel, clipped to a width x height image. Empty when the cue's
/// window lies wholly outside the image or the cue is not finite.
Window search_window(const WindowParams& p, const Eigen::Vector2d& cue_uv, double range_m,
                     int image_width, int image_height);

}  // namespace dsaa::vision
