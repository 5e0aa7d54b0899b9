// False-alarm controls of thesis 6.2: the sun presence detector (share of saturated pixels of the
// whole image) and the horizon/clutter filter that compares the largest edge's extent with the
// span expected at the cued range of an intruder between a TECNAM P92 (9.3 m wingspan) and a
// B737 (34.3 m), attenuated by haze: C_R = exp(-sigma_v(h) R) (eq. 6.1), sigma_v falling with
// altitude. sigma_v(h) = sigma_v0 exp(-h / H) models the haze curve the thesis takes from its
// ref. 55 (aerosol extinction decaying with a scale height H).
#pragma once

#include <opencv2/core.hpp>

#include "dsaa/vision/search_window.hpp"

namespace dsaa::vision {

/// Share of pixels of the whole image at or above `level` (8-bit or 16-bit single channel).
/// Returns NaN for an empty image or another pixel type.
double saturated_fraction(const cv::Mat& image, double level);

struct SpanParams {
  double min_wingspan_m = 9.3;      // [m] TECNAM P92
  double max_wingspan_m = 34.3;     // [m] Boeing 737
  double sigma_v0_per_m = 3.9e-4;   // [1/m] haze extinction at sea level (visibility 10 km: 3.912/V)
  double scale_height_m = 1200.0;   // [m]
  double tolerance = 0.5;           // [-] relative widening of the span band (range error, blur)
  double edge_margin_px = 3.0;      // [px] added to the upper bound (edge width, blur)
  double min_extent_px = 2.0;       // [px] lower bound whatever the range
  double max_window_fraction = 0.8; // [-] an edge this wide/tall in the window is horizon/clutter
};

/// sigma_v(h) = sigma_v0 exp(-h / H)  [1/m]
double haze_attenuation_coefficient(const SpanParams& p, double altitude_m);
/// C_R = exp(-sigma_v(h) R)  [-]
double attenuated_length_factor(const SpanParams& p, double range_m, double altitude_m);

struct SpanBand {
  double min_px = 0, max_px = 0;  // [px] accepted extent of the largest edge
};

/// Accepted extent at a range for a camera of focal length focal_px. An unknown (NaN) range gives
/// [min_extent_px, max_window_fraction * larger window side].
SpanBand expected_span_px(const SpanParams& p, double focal_px, double range_m, double altitude_m,
                          const Window& window);

}  // namespace dsaa::vision
