// 8-connected component labeling of a segmentation mask and the blob statistics the detector
// needs: pixel count, bounding box, response-weighted sub-pixel centroid (window coordinates).
#pragma once

#include <Eigen/Dense>
#include <opencv2/core.hpp>
#include <vector>

namespace dsaa::vision {

struct Blob {
  int pixels = 0;                                   // [px]
  cv::Rect bbox;                                    // [px] window coordinates
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  // [px] response-weighted, window coords
  double weight = 0;                                // [-] sum of the response over the blob
  double extent_px() const { return std::max(bbox.width, bbox.height); }
};

/// 8-connected components of mask (non-zero = object), with at least min_pixels pixels, sorted
/// by pixel count, largest first (ties: larger weight first). The centroid weights each pixel
/// by response (when response is empty or a blob's weight is 0: plain mean). `labels`, when
/// given, becomes the label map: each pixel of a returned blob holds its 1-based index in the
/// result, every other pixel 0.
std::vector<Blob> label_blobs(const cv::Mat1b& mask, const cv::Mat1f& response, int min_pixels,
                              cv::Mat1i* labels = nullptr);

/// Gap between two boxes: 0 when they touch or overlap, else the Chebyshev distance [px].
int box_gap(const cv::Rect& a, const cv::Rect& b);

/// Merges b into a (pixels, box union, weighted centroid).
void merge_into(Blob& a, const Blob& b);

/// The intruder candidate: the largest blob with every other blob whose box lies within gap_px
/// of it absorbed (transitively). Returns the candidate and leaves the remaining blobs in
/// `others`, largest first. Requires a non-empty input.
Blob gather_largest(const std::vector<Blob>& blobs, int gap_px, std::vector<Blob>& others);

}  // namespace dsaa::vision
