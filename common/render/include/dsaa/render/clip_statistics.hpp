// Background and target luminance statistics of real clips (thesis 5.1.4: the synthetic images
// replicate the mean and standard deviation of the sky and ground luminance of real images).
// Used to derive the renderer's defaults from ../shared/data/real_aircraft; see docs/renderer.md
// for the method and the numbers.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace dsaa::render {

struct LuminanceStats {
  double mean = 0;       // [DN]
  double stdev = 0;      // [DN]
  double pixels = 0;     // [-] number of pixels measured
};

struct FrameLuminance {
  LuminanceStats sky;
  LuminanceStats ground;   // pixels == 0 when the frame shows no ground
  LuminanceStats target;   // pixels of the labelled box that stand out of the local sky
  double local_sky_mean = 0;  // [DN] ring around the box
};

/// Splits one 8-bit grey frame into sky and ground and measures both plus the target.
/// Method: the labelled box grown by half its size on each side is excluded. The sky is the
/// smooth region hanging from the top of the frame: on the Gaussian-smoothed (5x5, sigma 1.2)
/// frame's Sobel gradient magnitude, each column's sky ends at the first 6-row band whose mean
/// gradient exceeds max(6 DN, 4 x the median gradient of the top tenth of the rows), at that
/// band's first row above the threshold; the
/// per-column boundary is median-filtered over 41 columns (removes masts and poles). Pixels
/// more than 4 rows above the boundary are sky, at least 4 rows below are ground (reported
/// only if they are at least 3 % of the frame). Target pixels: inside the box,
/// |I - local sky mean| > 3 local sky std (std floor 2 DN), the local sky being the ring between
/// the box and the exclusion rectangle. Throws std::invalid_argument for an empty or
/// non-CV_8UC1 frame or a box outside it.
FrameLuminance measure_frame(const cv::Mat& grey, const cv::Rect2d& box);

struct ClipLuminance {
  std::string clip;
  int frames_measured = 0;
  int frames_with_ground = 0;
  LuminanceStats sky;      // averages of the per-frame values
  LuminanceStats ground;
  LuminanceStats target;
  double target_contrast = 0;  // [DN] mean target minus local sky
};

/// Reads `<dir>/<clip>.mp4` and `<dir>/<clip>.csv` (boxes x,y,w,h per frame) and measures every
/// `stride`-th frame. Throws std::runtime_error naming the file on read errors.
ClipLuminance measure_clip(const std::string& dir, const std::string& clip, int stride);

/// Boxes of a clip CSV (frame,x,y,w,h,present); throws std::runtime_error naming file and line.
std::vector<cv::Rect2d> read_boxes(const std::string& csv_path);

}  // namespace dsaa::render
