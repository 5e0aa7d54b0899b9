#include "dsaa/vision/labeling.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace dsaa::vision {

std::vector<Blob> label_blobs(const cv::Mat1b& mask, const cv::Mat1f& response, int min_pixels) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<double> sw(n, 0.0), su(n, 0.0), sv(n, 0.0);
  const bool weighted = !response.empty();
  if (weighted) {
    for (int r = 0; r < labels.rows; ++r) {
      const int* l = labels.ptr<int>(r);
      const float* q = response[r];
      for (int c = 0; c < labels.cols; ++c) {
        if (l[c] == 0) continue;
        sw[l[c]] += q[c];
        su[l[c]] += q[c] * c;
        sv[l[c]] += q[c] * r;
      }
    }
  }
  std::vector<Blob> out;
  for (int i = 1; i < n; ++i) {
    Blob b;
    b.pixels = stats.at<int>(i, cv::CC_STAT_AREA);
    if (b.pixels < min_pixels) continue;
    b.bbox = {stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
              stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT)};
    if (weighted && sw[i] > 0) {
      b.weight = sw[i];
      b.centroid = {su[i] / sw[i], sv[i] / sw[i]};
    } else {
      b.weight = b.pixels;
      b.centroid = {centroids.at<double>(i, 0), centroids.at<double>(i, 1)};
    }
    out.push_back(b);
  }
  std::sort(out.begin(), out.end(), [](const Blob& a, const Blob& b) {
    return a.pixels != b.pixels ? a.pixels > b.pixels : a.weight > b.weight;
  });
  return out;
}

int box_gap(const cv::Rect& a, const cv::Rect& b) {
  const int gx = std::max({0, b.x - (a.x + a.width), a.x - (b.x + b.width)});
  const int gy = std::max({0, b.y - (a.y + a.height), a.y - (b.y + b.height)});
  return std::max(gx, gy);
}

void merge_into(Blob& a, const Blob& b) {
  const double w = a.weight + b.weight;
  if (w > 0) a.centroid = (a.centroid * a.weight + b.centroid * b.weight) / w;
  a.weight = w;
  a.pixels += b.pixels;
  a.bbox |= b.bbox;
}

Blob gather_largest(const std::vector<Blob>& blobs, int gap_px, std::vector<Blob>& others) {
  Blob c = blobs.front();
  others.assign(blobs.begin() + 1, blobs.end());
  bool changed = true;
  while (changed) {  // each pass removes at least one blob, so at most blobs.size() passes
    changed = false;
    for (auto it = others.begin(); it != others.end();) {
      if (box_gap(c.bbox, it->bbox) <= gap_px) {
        merge_into(c, *it);
        it = others.erase(it);
        changed = true;
      } else {
        ++it;
      }
    }
  }
  return c;
}

}  // namespace dsaa::vision
