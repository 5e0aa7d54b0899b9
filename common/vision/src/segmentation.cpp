#include "dsaa/vision/segmentation.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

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

void sobel_magnitude(const cv::Mat1f& image, SobelMagnitude kind, cv::Mat1f& out) {
  cv::Mat1f p;
  cv::copyMakeBorder(image, p, 1, 1, 1, 1, cv::BORDER_REPLICATE);
  out.create(image.rows, image.cols);
  const int w = image.cols;
  for (int r = 0; r < image.rows; ++r) {
    const float* __restrict a = p[r];
    const float* __restrict b = p[r + 1];
    const float* __restrict c = p[r + 2];
    float* __restrict o = out[r];
    if (kind == SobelMagnitude::L1) {
      for (int x = 0; x < w; ++x) {
        const float gx = (a[x + 2] + 2 * b[x + 2] + c[x + 2]) - (a[x] + 2 * b[x] + c[x]);
        const float gy = (c[x] + 2 * c[x + 1] + c[x + 2]) - (a[x] + 2 * a[x + 1] + a[x + 2]);
        o[x] = std::abs(gx) + std::abs(gy);
      }
    } else {
      for (int x = 0; x < w; ++x) {
        const float gx = (a[x + 2] + 2 * b[x + 2] + c[x + 2]) - (a[x] + 2 * b[x] + c[x]);
        const float gy = (c[x] + 2 * c[x + 1] + c[x + 2]) - (a[x] + 2 * a[x + 1] + a[x + 2]);
        o[x] = std::sqrt(gx * gx + gy * gy);
      }
    }
  }
}

namespace {

void threshold_mask(const cv::Mat1f& response, double t, cv::Mat1b& mask) {
  mask.create(response.rows, response.cols);
  const float tf = static_cast<float>(t);
  for (int r = 0; r < response.rows; ++r) {
    const float* __restrict s = response[r];
    uchar* __restrict m = mask[r];
    for (int c = 0; c < response.cols; ++c) m[c] = s[c] > tf ? 255 : 0;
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
