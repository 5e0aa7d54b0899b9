// Window segmentation techniques behind one interface, so they can be ranked (thesis 4 and 6.1):
//  - edge_labeling:          Sobel magnitude (|Mx|+|My| or true), range threshold table (6.1.2)
//  - edge_labeling_rayleigh: Sobel magnitude, adaptive Rayleigh threshold for a false-alarm
//                            probability (Voorhees-Poggio)
//  - binarization:           |I - mu| > k sigma on the window's intensities (4.1, k = 3)
//  - canny:                  Canny hysteresis edges (4.2)
//  - morphological:          close-minus-open (CMO) filter, then mu + k sigma on its output (4.6)
// Input is the window as float intensities on the 8-bit scale (16-bit thermal counts are scaled
// by the detector before this step).
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "dsaa/vision/labeling.hpp"
#include "dsaa/vision/thresholds.hpp"

namespace dsaa::vision {

enum class Technique { EdgeLabeling, EdgeLabelingRayleigh, Binarization, Canny, Morphological };
enum class SobelMagnitude { L1, L2 };  // |Mx| + |My|, or sqrt(Mx^2 + My^2)

const char* to_string(Technique t);
std::optional<Technique> technique_from_string(const std::string& name);
/// All techniques in a fixed order (for evaluation and benchmarks).
const std::vector<Technique>& all_techniques();

struct SegmentationParams {
  SobelMagnitude magnitude = SobelMagnitude::L1;
  RangeThresholdTable sobel_table;                // edge_labeling
  double rayleigh_false_alarm_probability = 1e-8; // edge_labeling_rayleigh, per pixel
  double rayleigh_min_threshold = 10.0;           // [-] floor for nearly uniform sky
  double binarization_k_sigma = 3.0;              // binarization
  double binarization_min_sigma = 2.0;            // [-] floor on sigma for a uniform window
  double canny_low = 40.0, canny_high = 100.0;    // canny hysteresis thresholds
  int morphology_kernel_px = 9;                   // morphological, odd, > target size
  double morphology_k_sigma = 4.0;
  double morphology_min_threshold = 10.0;
};

/// The binary mask (255 = object pixel), a per-pixel response used to weight the centroid, and
/// the threshold that was applied.
struct Segmentation {
  cv::Mat1b mask;
  cv::Mat1f response;
  double threshold = 0;
};

class Segmenter {
 public:
  virtual ~Segmenter() = default;
  virtual Technique technique() const = 0;
  /// range_m may be NaN (unknown): range-dependent choices use their far-range value.
  virtual Segmentation segment(const cv::Mat1f& window, double range_m) const = 0;
};

std::unique_ptr<Segmenter> make_segmenter(Technique t, const SegmentationParams& p);

/// Sobel gradient magnitude (3x3 kernels, replicated border), one fused pass.
void sobel_magnitude(const cv::Mat1f& image, SobelMagnitude kind, cv::Mat1f& out);

/// The detector's path for the two edge techniques: Sobel magnitude, threshold and 8-connected
/// labeling fused in one pass over the rows, buffers kept between calls (per thread). `window`
/// is the 8-bit window itself (CV_8UC1, e.g. a ROI of the image: integer Sobel, no copy) or the
/// float window the segmenter sees (CV_32FC1). Gives the same threshold and blobs, to the bit,
/// as make_segmenter(t, p)->segment() on the float window followed by label_blobs().
struct EdgeLabels {
  double threshold = 0;
  std::vector<Blob> blobs;
  cv::Mat1f response;  // the magnitude; a per-thread buffer, valid until the next call on this thread
  cv::Mat1i labels;    // with want_labels: the label map of the blobs (label_blobs), else empty
};
EdgeLabels sobel_segment_and_label(const cv::Mat& window, Technique t, const SegmentationParams& p,
                                   double range_m, int min_pixels, bool want_labels = false);

}  // namespace dsaa::vision
