#include "dsaa/vision/segmentation.hpp"

#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <vector>
#include <opencv2/imgproc.hpp>

#include "run_labeler.hpp"

namespace dsaa::vision {

const char* to_string(Technique t) {
  switch (t) {
    case Technique::EdgeLabeling: return "edge_labeling";
    case Technique::EdgeLabelingRayleigh: return "edge_labeling_rayleigh";
    case Technique::Binarization: return "binarization";
    case Technique::Canny: return "canny";
    case Technique::Morphological: return "morphological";
  }
  return "?";
}

const std::vector<Technique>& all_techniques() {
  static const std::vector<Technique> all{Technique::EdgeLabeling, Technique::EdgeLabelingRayleigh,
                                          Technique::Binarization, Technique::Canny,
                                          Technique::Morphological};
  return all;
}

std::optional<Technique> technique_from_string(const std::string& name) {
  for (Technique t : all_techniques())
    if (name == to_string(t)) return t;
  return std::nullopt;
}

namespace {

// One output pixel of the 3x3 Sobel magnitude from rows a, b, c (r - 1, r, r + 1) at columns
// l, x, h (x - 1, x, x + 1, replicated at the window's edges). On 8-bit input the arithmetic is
// in integers, which the float formula reproduces exactly (every intermediate is an integer
// below 2^24), so both inputs give the same value to the bit.
template <SobelMagnitude K, class T>
inline float sobel_at(const T* __restrict a, const T* __restrict b, const T* __restrict c, int l, int x, int h) {
  using A = std::conditional_t<std::is_floating_point_v<T>, float, int>;
  const A gx = (A(a[h]) + 2 * A(b[h]) + A(c[h])) - (A(a[l]) + 2 * A(b[l]) + A(c[l]));
  const A gy = (A(c[l]) + 2 * A(c[x]) + A(c[h])) - (A(a[l]) + 2 * A(a[x]) + A(a[h]));
  if constexpr (K == SobelMagnitude::L1) {
    return static_cast<float>(std::abs(gx) + std::abs(gy));
  } else {
    return std::sqrt(static_cast<float>(gx * gx + gy * gy));
  }
}

template <SobelMagnitude K, class T>
void sobel_row(const T* a, const T* b, const T* c, int w, float* __restrict o) {
  if (w == 1) {
    o[0] = sobel_at<K>(a, b, c, 0, 0, 0);
    return;
  }
  o[0] = sobel_at<K>(a, b, c, 0, 0, 1);
  for (int x = 1; x < w - 1; ++x) o[x] = sobel_at<K>(a, b, c, x - 1, x, x + 1);
  o[w - 1] = sobel_at<K>(a, b, c, w - 2, w - 1, w - 1);
}

/// Row r of the Sobel magnitude of `image` (CV_8UC1 or CV_32FC1), border replicated.
void sobel_row_of(const cv::Mat& image, int r, SobelMagnitude kind, float* o) {
  const int ra = std::max(r - 1, 0), rc = std::min(r + 1, image.rows - 1);
  if (image.depth() == CV_8U) {
    const uchar *a = image.ptr<uchar>(ra), *b = image.ptr<uchar>(r), *c = image.ptr<uchar>(rc);
    if (kind == SobelMagnitude::L1) sobel_row<SobelMagnitude::L1>(a, b, c, image.cols, o);
    else sobel_row<SobelMagnitude::L2>(a, b, c, image.cols, o);
  } else {
    const float *a = image.ptr<float>(ra), *b = image.ptr<float>(r), *c = image.ptr<float>(rc);
    if (kind == SobelMagnitude::L1) sobel_row<SobelMagnitude::L1>(a, b, c, image.cols, o);
    else sobel_row<SobelMagnitude::L2>(a, b, c, image.cols, o);
  }
}

/// m[c] = on where s[c] > t, else 0.
void threshold_row(const float* __restrict s, int n, float t, uchar* __restrict m, uchar on = 1) {
  for (int c = 0; c < n; ++c) m[c] = s[c] > t ? on : 0;
}

}  // namespace

void sobel_magnitude(const cv::Mat1f& image, SobelMagnitude kind, cv::Mat1f& out) {
  out.create(image.rows, image.cols);
  for (int r = 0; r < image.rows; ++r) sobel_row_of(image, r, kind, out[r]);
}

EdgeLabels sobel_segment_and_label(const cv::Mat& window, Technique t, const SegmentationParams& p,
                                   double range_m, int min_pixels, bool want_labels) {
  if (window.empty() || window.channels() != 1 || (window.depth() != CV_8U && window.depth() != CV_32F))
    throw std::invalid_argument("sobel_segment_and_label: window must be CV_8UC1 or CV_32FC1");
  if (t != Technique::EdgeLabeling && t != Technique::EdgeLabelingRayleigh)
    throw std::invalid_argument("sobel_segment_and_label: not an edge technique");
  const int rows = window.rows, cols = window.cols;
  thread_local std::vector<float> response_buf;
  thread_local std::vector<uchar> mask_row;
  response_buf.resize(size_t(rows) * cols);
  mask_row.resize(cols);
  cv::Mat1f response(rows, cols, response_buf.data());
  detail::RunLabeler& lab = detail::RunLabeler::local();
  lab.begin();
  EdgeLabels out;
  if (t == Technique::EdgeLabeling) {
    out.threshold = p.sobel_table.at(range_m);
    const float tf = static_cast<float>(out.threshold);
    for (int r = 0; r < rows; ++r) {  // row by row: the response row is labelled while in cache
      sobel_row_of(window, r, p.magnitude, response[r]);
      threshold_row(response[r], cols, tf, mask_row.data());
      lab.add_row(r, mask_row.data(), cols);
    }
  } else {
    for (int r = 0; r < rows; ++r) sobel_row_of(window, r, p.magnitude, response[r]);
    double sigma;
    if (window.depth() == CV_8U && p.magnitude == SobelMagnitude::L1) {
      // Integer magnitudes 0..2040: the median element from a histogram, the value nth_element
      // gives in rayleigh_sigma_from_median.
      int hist[2041] = {0};
      for (float v : response_buf) ++hist[static_cast<int>(v)];
      const size_t k = response_buf.size() / 2;  // 0-based rank of the median element
      size_t seen = 0;
      int v = 0;
      while (seen + hist[v] <= k) seen += hist[v++];
      sigma = v / std::sqrt(2.0 * std::log(2.0));
    } else {
      sigma = rayleigh_sigma_from_median(response);
    }
    out.threshold = std::max(p.rayleigh_min_threshold, rayleigh_threshold(sigma, p.rayleigh_false_alarm_probability));
    const float tf = static_cast<float>(out.threshold);
    for (int r = 0; r < rows; ++r) {
      threshold_row(response[r], cols, tf, mask_row.data());
      lab.add_row(r, mask_row.data(), cols);
    }
  }
  if (want_labels) {
    thread_local cv::Mat1i labels;
    out.blobs = lab.blobs(response, min_pixels, &labels, rows, cols);
    out.labels = labels;
  } else {
    out.blobs = lab.blobs(response, min_pixels);
  }
  out.response = response;
  return out;
}

namespace {

void threshold_mask(const cv::Mat1f& response, double t, cv::Mat1b& mask) {
  mask.create(response.rows, response.cols);
  const float tf = static_cast<float>(t);
  for (int r = 0; r < response.rows; ++r) {
    threshold_row(response[r], response.cols, tf, mask[r], 255);
  }
}

class SobelTableSegmenter : public Segmenter {
 public:
  explicit SobelTableSegmenter(const SegmentationParams& p) : p_(p) {}
  Technique technique() const override { return Technique::EdgeLabeling; }
  Segmentation segment(const cv::Mat1f& w, double range_m) const override {
    Segmentation s;
    sobel_magnitude(w, p_.magnitude, s.response);
    s.threshold = p_.sobel_table.at(range_m);
    threshold_mask(s.response, s.threshold, s.mask);
    return s;
  }

 private:
  SegmentationParams p_;
};

class SobelRayleighSegmenter : public Segmenter {
 public:
  explicit SobelRayleighSegmenter(const SegmentationParams& p) : p_(p) {}
  Technique technique() const override { return Technique::EdgeLabelingRayleigh; }
  Segmentation segment(const cv::Mat1f& w, double) const override {
    Segmentation s;
    sobel_magnitude(w, p_.magnitude, s.response);
    const double sigma = rayleigh_sigma_from_median(s.response);
    s.threshold = std::max(p_.rayleigh_min_threshold,
                           rayleigh_threshold(sigma, p_.rayleigh_false_alarm_probability));
    threshold_mask(s.response, s.threshold, s.mask);
    return s;
  }

 private:
  SegmentationParams p_;
};

class BinarizationSegmenter : public Segmenter {
 public:
  explicit BinarizationSegmenter(const SegmentationParams& p) : p_(p) {}
  Technique technique() const override { return Technique::Binarization; }
  Segmentation segment(const cv::Mat1f& w, double) const override {
    cv::Scalar mu, sd;
    cv::meanStdDev(w, mu, sd);
    Segmentation s;
    s.response = cv::abs(w - mu[0]);
    s.threshold = p_.binarization_k_sigma * std::max(sd[0], p_.binarization_min_sigma);
    threshold_mask(s.response, s.threshold, s.mask);
    return s;
  }

 private:
  SegmentationParams p_;
};

class CannySegmenter : public Segmenter {
 public:
  explicit CannySegmenter(const SegmentationParams& p) : p_(p) {}
  Technique technique() const override { return Technique::Canny; }
  Segmentation segment(const cv::Mat1f& w, double) const override {
    cv::Mat1b w8;
    w.convertTo(w8, CV_8U);
    Segmentation s;
    cv::Canny(w8, s.mask, p_.canny_low, p_.canny_high, 3, p_.magnitude == SobelMagnitude::L2);
    sobel_magnitude(w, p_.magnitude, s.response);
    s.threshold = p_.canny_high;
    return s;
  }

 private:
  SegmentationParams p_;
};

class MorphologicalSegmenter : public Segmenter {
 public:
  explicit MorphologicalSegmenter(const SegmentationParams& p)
      : p_(p),
        kernel_(cv::getStructuringElement(cv::MORPH_RECT,
                                          {p.morphology_kernel_px, p.morphology_kernel_px})) {}
  Technique technique() const override { return Technique::Morphological; }
  Segmentation segment(const cv::Mat1f& w, double) const override {
    cv::Mat1f closed, opened;
    cv::morphologyEx(w, closed, cv::MORPH_CLOSE, kernel_, {-1, -1}, 1, cv::BORDER_REPLICATE);
    cv::morphologyEx(w, opened, cv::MORPH_OPEN, kernel_, {-1, -1}, 1, cv::BORDER_REPLICATE);
    Segmentation s;
    s.response = closed - opened;  // >= 0: small bright and dark features
    cv::Scalar mu, sd;
    cv::meanStdDev(s.response, mu, sd);
    s.threshold = std::max(p_.morphology_min_threshold, mu[0] + p_.morphology_k_sigma * sd[0]);
    threshold_mask(s.response, s.threshold, s.mask);
    return s;
  }

 private:
  SegmentationParams p_;
  cv::Mat kernel_;
};

}  // namespace

std::unique_ptr<Segmenter> make_segmenter(Technique t, const SegmentationParams& p) {
  switch (t) {
    case Technique::EdgeLabeling: return std::make_unique<SobelTableSegmenter>(p);
    case Technique::EdgeLabelingRayleigh: return std::make_unique<SobelRayleighSegmenter>(p);
    case Technique::Binarization: return std::make_unique<BinarizationSegmenter>(p);
    case Technique::Canny: return std::make_unique<CannySegmenter>(p);
    case Technique::Morphological: return std::make_unique<MorphologicalSegmenter>(p);
  }
  return nullptr;
}

}  // namespace dsaa::vision
