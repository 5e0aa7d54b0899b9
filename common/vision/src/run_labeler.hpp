// Run-based 8-connected labeling fed one mask row at a time (private to dsaa_vision): the fused
// edge path (segmentation.cpp) thresholds a row and hands it over while it is still in cache;
// label_blobs() feeds a whole mask. Buffers are kept between calls (one labeler per thread).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "dsaa/vision/labeling.hpp"

namespace dsaa::vision::detail {

class RunLabeler {
 public:
  /// Starts a new image (keeps the buffers' capacity).
  void begin();
  /// Appends the runs of row r (m[c] != 0 = object, cols bytes) and unions them with the
  /// previous row's runs; rows must come in increasing order, one call per row.
  void add_row(int r, const uchar* m, int cols);
  /// The blobs of everything added, as label_blobs() returns them (response may be empty);
  /// labels, when given, becomes the label map of a rows x cols image (see label_blobs).
  std::vector<Blob> blobs(const cv::Mat1f& response, int min_pixels, cv::Mat1i* labels = nullptr, int rows = 0,
                          int cols = 0);

  /// The calling thread's labeler.
  static RunLabeler& local();

 private:
  struct Run {
    int row, c0, c1;  // inclusive columns
  };
  struct Acc {
    int pixels = 0, x0 = 0, y0 = 0, x1 = -1, y1 = -1;
    double sw = 0, su = 0, sv = 0, pu = 0, pv = 0;
  };
  int find_root(int i);
  std::vector<Run> runs_;
  std::vector<int> parent_, slot_;
  std::vector<Acc> acc_;
  size_t prev_begin_ = 0, prev_end_ = 0;
};

}  // namespace dsaa::vision::detail
