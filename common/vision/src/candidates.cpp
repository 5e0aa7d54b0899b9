#include "dsaa/vision/candidates.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <opencv2/imgproc.hpp>

namespace dsaa::vision {

std::vector<Blob> group_blobs(const std::vector<Blob>& blobs, cv::Mat1i& labels, int gap_px) {
  const std::size_t n = blobs.size();
  std::vector<int> parent(n + 1);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  auto unite = [&](int a, int b) {
    a = root(a), b = root(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the root is the group's first blob
  };
  // Every pixel against the later half of its (2 gap + 1)^2 neighbourhood.
  const int rows = labels.rows, cols = labels.cols;
  if (gap_px > 0 && n > 1) {
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        const int a = labels(r, c);
        if (a <= 0) continue;
        for (int dr = 0; dr <= gap_px && r + dr < rows; ++dr)
          for (int dc = dr == 0 ? 1 : -gap_px; dc <= gap_px; ++dc) {
            const int cc = c + dc;
            if (cc < 0 || cc >= cols) continue;
            const int b = labels(r + dr, cc);
            if (b > 0 && b != a) unite(a, b);
          }
      }
  }
  std::vector<Blob> out;
  std::vector<int> object_of(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int g = root(static_cast<int>(i) + 1);
    if (object_of[g] == 0) {
      out.push_back(blobs[i]);
      object_of[g] = static_cast<int>(out.size());
    } else {
      merge_into(out[object_of[g] - 1], blobs[i]);
    }
  }
  for (std::size_t l = 1; l <= n; ++l) object_of[l] = object_of[root(static_cast<int>(l))];
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      if (labels(r, c) > 0) labels(r, c) = object_of[labels(r, c)];
  return out;
}

float peak_response(const cv::Mat1f& response, const cv::Mat1i& labels, int id, const cv::Rect& box) {
  const cv::Rect b = box & cv::Rect(0, 0, response.cols, response.rows);
  float peak = 0;
  for (int r = b.y; r < b.y + b.height; ++r)
    for (int c = b.x; c < b.x + b.width; ++c)
      if (labels(r, c) == id) peak = std::max(peak, response(r, c));
  return peak;
}

Structure grow_structure(const cv::Mat1f& response, const cv::Mat1i& labels, int id, const cv::Rect& box,
                         double low_threshold, int max_pixels) {
  // A visit stamp per pixel, kept per thread: no clearing between growths.
  thread_local cv::Mat1i stamp;
  thread_local int current = 0;
  if (stamp.rows < response.rows || stamp.cols < response.cols || current == INT32_MAX) {
    stamp = cv::Mat1i::zeros(std::max(stamp.rows, response.rows), std::max(stamp.cols, response.cols));
    current = 0;
  }
  ++current;
  Structure s;
  const float lo = static_cast<float>(low_threshold);
  const cv::Rect b = box & cv::Rect(0, 0, response.cols, response.rows);
  for (int r = b.y; r < b.y + b.height; ++r)
    for (int c = b.x; c < b.x + b.width; ++c)
      if (labels(r, c) == id) {
        stamp(r, c) = current;
        s.pixels.emplace_back(c, r);
        s.peak = std::max(s.peak, response(r, c));
      }
  if (s.pixels.empty()) return s;
  int x0 = b.x + b.width, y0 = b.y + b.height, x1 = b.x, y1 = b.y;
  for (std::size_t i = 0; i < s.pixels.size(); ++i) {  // breadth first over the grown pixels
    const cv::Point p = s.pixels[i];
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    if (static_cast<int>(s.pixels.size()) >= max_pixels) {
      s.truncated = true;
      continue;  // finish the box of the pixels found, grow no further
    }
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc) {
        const int r = p.y + dr, c = p.x + dc;
        if (r < 0 || c < 0 || r >= response.rows || c >= response.cols || stamp(r, c) == current) continue;
        if (!(response(r, c) > lo)) continue;
        stamp(r, c) = current;
        s.pixels.emplace_back(c, r);
      }
  }
  s.bbox = cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
  return s;
}

bool touches_border(const cv::Rect& box, int width, int height) {
  return box.x <= 0 || box.y <= 0 || box.x + box.width >= width || box.y + box.height >= height;
}

std::optional<LineTip> line_free_end(const std::vector<cv::Point>& pixels, const cv::Mat1f& response, int width,
                                     int height, const LineParams& p) {
  // Second moments of the structure's pixels: its axis, length and width.
  const double n = static_cast<double>(pixels.size());
  if (n < 3) return std::nullopt;
  double su = 0, sv = 0, suu = 0, svv = 0, suv = 0;
  for (const cv::Point& q : pixels) {
    su += q.x;
    sv += q.y;
    suu += double(q.x) * q.x;
    svv += double(q.y) * q.y;
    suv += double(q.x) * q.y;
  }
  const Eigen::Vector2d mean(su / n, sv / n);
  Eigen::Matrix2d cov;
  cov << suu / n - mean.x() * mean.x(), suv / n - mean.x() * mean.y(), suv / n - mean.x() * mean.y(),
      svv / n - mean.y() * mean.y();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  const double l1 = std::max(es.eigenvalues()(1), 0.0), l2 = std::max(es.eigenvalues()(0), 0.0);
  LineTip t;
  t.elongation = std::sqrt((l1 + 1.0 / 12.0) / (l2 + 1.0 / 12.0));
  t.width_px = 2.0 * std::sqrt(l2 + 1.0 / 12.0);
  t.length_px = std::sqrt(12.0 * l1);
  if (t.elongation < p.min_elongation || t.width_px > p.max_width_px) return std::nullopt;
  const Eigen::Vector2d axis = es.eigenvectors().col(1).normalized();
  // The extremes along the axis, and whether the pixels near each reach the region border.
  double lo = 1e300, hi = -1e300;
  for (const cv::Point& q : pixels) {
    const double s = (Eigen::Vector2d(q.x, q.y) - mean).dot(axis);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  auto at_border = [&](const cv::Point& q) {
    return q.x < p.border_px || q.y < p.border_px || q.x >= width - p.border_px || q.y >= height - p.border_px;
  };
  bool lo_border = false, hi_border = false;
  Eigen::Vector2d lo_sum = Eigen::Vector2d::Zero(), hi_sum = Eigen::Vector2d::Zero();
  double lo_n = 0, hi_n = 0, lo_r = 0, hi_r = 0;
  for (const cv::Point& q : pixels) {
    const double s = (Eigen::Vector2d(q.x, q.y) - mean).dot(axis);
    if (s <= lo + p.end_px) {
      lo_border = lo_border || at_border(q);
      lo_sum += Eigen::Vector2d(q.x, q.y);
      lo_n += 1;
      lo_r += response(q.y, q.x);
    }
    if (s >= hi - p.end_px) {
      hi_border = hi_border || at_border(q);
      hi_sum += Eigen::Vector2d(q.x, q.y);
      hi_n += 1;
      hi_r += response(q.y, q.x);
    }
  }
  if (lo_border && hi_border) return std::nullopt;  // a line running through the region
  t.island = !lo_border && !hi_border;
  // The tip: the free end; of two free ends, the one with the stronger response.
  const bool hi_tip = lo_border || (t.island && hi_r / hi_n >= lo_r / lo_n);
  t.tip = hi_tip ? Eigen::Vector2d(hi_sum / hi_n) : Eigen::Vector2d(lo_sum / lo_n);
  t.axis = hi_tip ? axis : Eigen::Vector2d(-axis);
  t.centre = mean;
  t.from = hi_tip ? lo : -hi;
  t.to = hi_tip ? hi : -lo;
  return t;
}

bool line_continues(const LineTip& line, const std::vector<Eigen::Vector2d>& points, double margin_px) {
  const Eigen::Vector2d normal(-line.axis.y(), line.axis.x());
  for (const Eigen::Vector2d& q : points) {
    const Eigen::Vector2d d = q - line.centre;
    if (d.dot(line.axis) > line.to && std::abs(d.dot(normal)) <= 0.5 * line.width_px + margin_px) return true;
  }
  return false;
}

double ridge_contrast(const cv::Mat& image, double scale, const LineTip& line) {
  const Eigen::Vector2d normal(-line.axis.y(), line.axis.x());
  const double band = 0.5 * line.width_px + 1.0, gap = 2.0, side = 3.0;
  const double reach = band + gap + side;
  // The box holding the line and its sides.
  const Eigen::Vector2d a = line.centre + line.axis * line.from, b = line.centre + line.axis * line.to;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min(a.x(), b.x()) - reach)));
  const int x1 = std::min(image.cols - 1, static_cast<int>(std::ceil(std::max(a.x(), b.x()) + reach)));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min(a.y(), b.y()) - reach)));
  const int y1 = std::min(image.rows - 1, static_cast<int>(std::ceil(std::max(a.y(), b.y()) + reach)));
  auto at = [&](int r, int c) -> double {
    switch (image.depth()) {
      case CV_8U: return image.at<uchar>(r, c);
      case CV_16U: return image.at<uint16_t>(r, c);
      default: return image.at<float>(r, c);
    }
  };
  double sum[3] = {0, 0, 0}, n[3] = {0, 0, 0};  // band, side +, side -
  for (int r = y0; r <= y1; ++r)
    for (int c = x0; c <= x1; ++c) {
      const Eigen::Vector2d d = Eigen::Vector2d(c, r) - line.centre;
      const double s = d.dot(line.axis), q = d.dot(normal);
      if (s < line.from || s > line.to) continue;
      int k = -1;
      if (std::abs(q) <= band) k = 0;
      else if (q >= band + gap && q <= reach) k = 1;
      else if (q <= -(band + gap) && q >= -reach) k = 2;
      if (k < 0) continue;
      sum[k] += at(r, c);
      n[k] += 1;
    }
  if (n[0] == 0 || n[1] == 0 || n[2] == 0) return std::nan("");
  const double centre = sum[0] / n[0];
  return std::min(centre - sum[1] / n[1], centre - sum[2] / n[2]) * scale;
}

}  // namespace dsaa::vision
