// Candidate objects of a search region and the clutter tests that judge each one before the
// detector chooses the intruder (issue 13: a region sized by the cue's uncertainty holds more
// background than the thesis window; every piece of it must be explained away on its own, not
// only the strongest):
//  - grouping: the segments whose boxes lie within merge_gap_px of each other are one object
//    (noise breaks an edge into fragments);
//  - connectivity: the pixels above a lower threshold join a candidate to the structure it
//    belongs to. A mast top, a tree crown, a roof, a cloud wisp or a horizon fragment that noise
//    cut off at the detection threshold is joined again to the mast, the tree line or the cloud,
//    which runs out of the region; an aircraft against the sky stays an island;
//  - local clutter: the share of edge pixels in a ring around the candidate's box;
//  - the line model of a contrail (thin straight trail running out of the region): its free end
//    inside the region is the aircraft.
#pragma once

#include <Eigen/Dense>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "dsaa/vision/labeling.hpp"

namespace dsaa::vision {

/// Candidate objects: the blobs (label_blobs' order; `labels` their 1-based label map) grouped
/// transitively when a pixel of one lies within gap_px (Chebyshev distance) of a pixel of the
/// other, each group merged (merge_into) in the order of its first blob. `labels` is rewritten to
/// the objects' 1-based indices. (A box gap would join an aircraft to the ground segment whose
/// box spans the region under it.)
std::vector<Blob> group_blobs(const std::vector<Blob>& blobs, cv::Mat1i& labels, int gap_px);

/// The structure an object belongs to: the 8-connected pixels above `low_threshold` grown from the
/// object's own pixels (label `id` of `labels`, inside its box), at most max_pixels of them.
struct Structure {
  std::vector<cv::Point> pixels;  // [px] region coordinates, the object's first
  cv::Rect bbox;                  // [px] their box
  float peak = 0;                 // the object's largest response
  bool truncated = false;         // the growth stopped at max_pixels
};
Structure grow_structure(const cv::Mat1f& response, const cv::Mat1i& labels, int id, const cv::Rect& box,
                         double low_threshold, int max_pixels);

/// The object's largest response (its pixels: label `id` inside `box`); 0 when it has none.
float peak_response(const cv::Mat1f& response, const cv::Mat1i& labels, int id, const cv::Rect& box);

/// Whether a box (region coordinates) touches the border of a width x height region.
bool touches_border(const cv::Rect& box, int width, int height);

/// Share of pixels in the ring of `ring_px` around `box` (clipped to the region, the box itself
/// left out) whose `edge(r, c)` is true. 0 when the ring is empty.
template <typename Edge>
double ring_fraction(const cv::Rect& box, int ring_px, int width, int height, Edge edge) {
  const cv::Rect ring =
      cv::Rect(box.x - ring_px, box.y - ring_px, box.width + 2 * ring_px, box.height + 2 * ring_px) &
      cv::Rect(0, 0, width, height);
  int edges = 0;
  for (int r = ring.y; r < ring.y + ring.height; ++r)
    for (int c = ring.x; c < ring.x + ring.width; ++c)
      if (!box.contains({c, r})) edges += edge(r, c) ? 1 : 0;
  const int area = ring.area() - (box & ring).area();
  return area > 0 ? double(edges) / area : 0.0;
}

/// The line model of a contrail: a structure that is a thin straight line (its pixels' second
/// moments: elongation >= min_elongation, 2 sigma across the axis <= max_width_px) with at most
/// one end on the border of a width x height region. The aircraft is at the free end: the mean of
/// the pixels within end_px of that extreme along the axis. A line with both ends free (the whole
/// trail inside the region) leads with the end of the stronger mean `response` there (a trail
/// fades and spreads with age; its youngest end is the sharpest). nullopt when the structure is
/// not such a line, or runs through the region (both ends on the border).
struct LineParams {
  double min_elongation = 6;   // [-] sqrt of the ratio of the principal moments
  double max_width_px = 10;    // [px] 2 sigma across the axis
  double end_px = 3;           // [px] the tip: the pixels this close to the free extreme
  int border_px = 1;           // [px] an end this close to the region border leaves it
  double min_ridge = 3;        // [8-bit DN] the line is brighter than the sky on both sides by this
                               //            (ridge_contrast): a contrail is white; masts, trunks,
                               //            wires and the horizon's step are not
};
struct LineTip {
  Eigen::Vector2d tip = Eigen::Vector2d::Zero();     // [px] region coordinates
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();   // unit, from the border end to the tip
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // [px] mean of the pixels
  double from = 0, to = 0;     // [px] the extremes along axis, from centre (to: the tip's)
  double elongation = 0, width_px = 0, length_px = 0;
  bool island = false;         // no end on the border (the end chosen by response)
};
std::optional<LineTip> line_free_end(const std::vector<cv::Point>& pixels, const cv::Mat1f& response, int width,
                                     int height, const LineParams& p);

/// Whether one of `points` lies ahead of the line's tip along its axis, within half its width plus
/// margin_px of the axis: the trail goes on beyond a gap, so the tip is not its leading end.
bool line_continues(const LineTip& line, const std::vector<Eigen::Vector2d>& points, double margin_px);

/// How much brighter the line's band (within half its width plus 1 px of the axis, between its
/// extremes) is than the sky beside it (2 to 5 px beyond the band, each side): the smaller of the
/// two differences of mean intensity, times `scale` (to 8-bit DN). NaN when a side has no pixel
/// in the image. `image`: CV_8UC1, CV_16UC1 or CV_32FC1, region coordinates.
double ridge_contrast(const cv::Mat& image, double scale, const LineTip& line);

}  // namespace dsaa::vision
