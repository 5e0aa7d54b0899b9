// Segmentation techniques on synthetic windows with hand-computed responses.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "dsaa/vision/segmentation.hpp"

using namespace dsaa::vision;

TEST(Sobel, StepEdgeByHand) {
  // Columns < 5 are 0, >= 5 are 100: at columns 4 and 5, Mx = (1+2+1) * 100 = 400, My = 0.
  cv::Mat1f img(8, 10, 0.f);
  img.colRange(5, 10).setTo(100.f);
  cv::Mat1f m;
  sobel_magnitude(img, SobelMagnitude::L1, m);
  for (int c = 0; c < 10; ++c) EXPECT_FLOAT_EQ(m(3, c), (c == 4 || c == 5) ? 400.f : 0.f) << c;
  // Border rows are replicated, so the edge keeps its value on the first and last row.
  EXPECT_FLOAT_EQ(m(0, 4), 400.f);
  EXPECT_FLOAT_EQ(m(7, 5), 400.f);
}

TEST(Sobel, DiagonalNeighbourL1VersusL2) {
  // A single pixel of 10 at (5,5) seen from (4,4): it is the bottom-right tap of both kernels,
  // Mx = My = 10, so |Mx| + |My| = 20 and sqrt(Mx^2 + My^2) = 14.1421.
  cv::Mat1f img(11, 11, 0.f);
  img(5, 5) = 10.f;
  cv::Mat1f l1, l2;
  sobel_magnitude(img, SobelMagnitude::L1, l1);
  sobel_magnitude(img, SobelMagnitude::L2, l2);
  EXPECT_FLOAT_EQ(l1(4, 4), 20.f);
  EXPECT_NEAR(l2(4, 4), 14.1421356, 1e-5);
  EXPECT_FLOAT_EQ(l1(5, 5), 0.f);  // the centre tap has weight 0
  // Side neighbour (5,4): Mx = 2 * 10 = 20, My = 0.
  EXPECT_FLOAT_EQ(l2(5, 4), 20.f);
}

TEST(Segmentation, BinarizationMuThreeSigma) {
  // 20x20 of 100 with a 3x3 patch of 200: p = 9/400, mu = 102.25, sigma = 100 sqrt(p(1-p)) = 14.83,
  // 3 sigma = 44.5 < 97.75 (patch) and > 2.25 (background): exactly the 9 patch pixels.
  cv::Mat1f w(20, 20, 100.f);
  w(cv::Rect(8, 8, 3, 3)).setTo(200.f);
  const auto s = make_segmenter(Technique::Binarization, {})->segment(w, 1000);
  EXPECT_EQ(cv::countNonZero(s.mask), 9);
  EXPECT_NEAR(s.threshold, 3 * 100 * std::sqrt(0.0225 * 0.9775), 1e-3);
  EXPECT_EQ(s.mask(9, 9), 255);
}

TEST(Segmentation, MorphologicalCloseMinusOpen) {
  // A 2x2 dark spot (50 below a 100 background): closing with 9x9 fills it, opening keeps it,
  // so CMO = 50 on the spot and 0 elsewhere; mu + 4 sigma = 0.5 + 4 * 4.975 = 20.4.
  cv::Mat1f w(20, 20, 100.f);
  w(cv::Rect(9, 9, 2, 2)).setTo(50.f);
  const auto s = make_segmenter(Technique::Morphological, {})->segment(w, 1000);
  EXPECT_FLOAT_EQ(s.response(9, 9), 50.f);
  EXPECT_FLOAT_EQ(s.response(0, 0), 0.f);
  EXPECT_EQ(cv::countNonZero(s.mask), 4);
  EXPECT_NEAR(s.threshold, 0.5 + 4 * 50 * std::sqrt(0.01 * 0.99), 1e-3);
}

TEST(Segmentation, CannyOutlinesASquare) {
  cv::Mat1f w(40, 40, 0.f);
  w(cv::Rect(10, 10, 10, 10)).setTo(200.f);
  const auto s = make_segmenter(Technique::Canny, {})->segment(w, 1000);
  const cv::Rect box = cv::boundingRect(s.mask);
  EXPECT_NEAR(box.x, 10, 1);
  EXPECT_NEAR(box.y, 10, 1);
  EXPECT_NEAR(box.width, 10, 2);
  EXPECT_EQ(s.mask(15, 15), 0);  // inside the square: no edge
}

TEST(Segmentation, TableThresholdFollowsRange) {
  cv::Mat1f w(10, 10, 0.f);
  SegmentationParams p;
  const auto seg = make_segmenter(Technique::EdgeLabeling, p);
  EXPECT_DOUBLE_EQ(seg->segment(w, 350).threshold, 42);
  EXPECT_DOUBLE_EQ(seg->segment(w, std::nan("")).threshold, 39);
}

TEST(Segmentation, RayleighOnGaussianNoise) {
  // Gaussian noise of sigma_n = 2: each Sobel derivative has variance 12 sigma_n^2 = 48, so the
  // true magnitude is Rayleigh with s = sqrt(48) = 6.93 and T(1e-8) = 6.07 s = 42.1.
  cv::Mat1f w(100, 150);
  cv::RNG rng(12345);
  rng.fill(w, cv::RNG::NORMAL, 100.0, 2.0);
  cv::Mat1f m;
  sobel_magnitude(w, SobelMagnitude::L2, m);
  // Neighbouring magnitudes are correlated but the marginal is still Rayleigh.
  EXPECT_NEAR(rayleigh_sigma_from_median(m), 6.93, 0.35);
  w(cv::Rect(70, 45, 8, 4)).setTo(30.f);  // a dark target
  SegmentationParams p;
  p.magnitude = SobelMagnitude::L2;
  const auto s = make_segmenter(Technique::EdgeLabelingRayleigh, p)->segment(w, std::nan(""));
  EXPECT_NEAR(s.threshold, 6.07 * 6.93, 3.0);
  cv::Mat1b outside = s.mask.clone();
  outside(cv::Rect(68, 43, 12, 8)).setTo(0);
  EXPECT_LE(cv::countNonZero(outside), 2);       // background false alarms
  EXPECT_GE(cv::countNonZero(s.mask), 20);       // the target's edges
}

TEST(Segmentation, Names) {
  for (Technique t : all_techniques()) EXPECT_EQ(technique_from_string(to_string(t)), t);
  EXPECT_FALSE(technique_from_string("optical_flow").has_value());
}

namespace {

// An 8-bit window: noise around a sky level, a few dark and bright blocks (some running out of
// the window), so every technique sees blobs of several sizes and border segments.
cv::Mat1b random_window(cv::RNG& rng, int rows, int cols) {
  cv::Mat1b w(rows, cols);
  rng.fill(w, cv::RNG::NORMAL, 150, rng.uniform(2, 25));
  for (int k = 0; k < 6; ++k) {
    const cv::Point a(rng.uniform(-3, cols + 3), rng.uniform(-3, rows + 3));
    const cv::Point b = a + cv::Point(rng.uniform(0, 12), rng.uniform(0, 8));
    cv::rectangle(w, a, b, cv::Scalar(rng.uniform(0, 256)), cv::FILLED);
  }
  return w;
}

void expect_same_blobs(const std::vector<Blob>& a, const std::vector<Blob>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].pixels, b[i].pixels) << what << " blob " << i;
    EXPECT_EQ(a[i].bbox, b[i].bbox) << what << " blob " << i;
    EXPECT_EQ(a[i].weight, b[i].weight) << what << " blob " << i;  // to the bit
    EXPECT_EQ(a[i].centroid.x(), b[i].centroid.x()) << what << " blob " << i;
    EXPECT_EQ(a[i].centroid.y(), b[i].centroid.y()) << what << " blob " << i;
  }
}

}  // namespace

TEST(Sobel, MatchesOpenCvSobel) {
  // Against cv::Sobel (3x3, replicated border): equal to the bit on integer intensities (every
  // sum is an exact integer), to float rounding on non-integer ones.
  cv::RNG rng(5);
  for (const cv::Size size : {cv::Size(1, 1), cv::Size(2, 1), cv::Size(1, 3), cv::Size(9, 4), cv::Size(150, 100)}) {
    cv::Mat1f img(size);
    rng.fill(img, cv::RNG::UNIFORM, 0, 256);
    cv::Mat1f integer;
    cv::Mat(cv::Mat1b(img)).convertTo(integer, CV_32F);
    for (const bool exact : {true, false}) {
      const cv::Mat1f& in = exact ? integer : img;
      cv::Mat1f gx, gy, l1, l2;
      cv::Sobel(in, gx, CV_32F, 1, 0, 3, 1, 0, cv::BORDER_REPLICATE);
      cv::Sobel(in, gy, CV_32F, 0, 1, 3, 1, 0, cv::BORDER_REPLICATE);
      sobel_magnitude(in, SobelMagnitude::L1, l1);
      sobel_magnitude(in, SobelMagnitude::L2, l2);
      for (int r = 0; r < in.rows; ++r)
        for (int c = 0; c < in.cols; ++c) {
          const float e1 = std::abs(gx(r, c)) + std::abs(gy(r, c));
          const float e2 = std::sqrt(gx(r, c) * gx(r, c) + gy(r, c) * gy(r, c));
          if (exact) {
            ASSERT_EQ(l1(r, c), e1) << size << " at " << r << "," << c;
            ASSERT_EQ(l2(r, c), e2) << size << " at " << r << "," << c;
          } else {
            ASSERT_NEAR(l1(r, c), e1, 1e-3f) << size << " at " << r << "," << c;
            ASSERT_NEAR(l2(r, c), e2, 1e-3f) << size << " at " << r << "," << c;
          }
        }
    }
  }
}

TEST(Segmentation, FusedEdgePathMatchesSegmenterAndLabeling) {
  // The detector's fused path (Sobel, threshold and labeling in one pass, 8-bit window read in
  // place) against the segmenter's mask and response labelled by label_blobs: same threshold
  // and blobs to the bit, for both edge techniques, both magnitudes, 8-bit and float windows
  // (the float one with non-integer values, as the 16-bit thermal scale and the pre-filter give),
  // small and clipped windows, a ROI of a larger image, and a full frame.
  cv::RNG rng(17);
  const std::vector<cv::Size> sizes{{1, 1}, {7, 1}, {1, 7}, {2, 2}, {3, 3}, {13, 5}, {150, 100}, {61, 37}, {1280, 960}};
  for (const cv::Size size : sizes) {
    for (int trial = 0; trial < (size.area() > 100000 ? 1 : 4); ++trial) {
      const cv::Mat1b big = random_window(rng, size.height + 6, size.width + 10);
      const cv::Mat1b w8 = big(cv::Rect(4, 3, size.width, size.height));  // not continuous
      cv::Mat1f wf, wscaled;
      w8.convertTo(wf, CV_32F);
      w8.convertTo(wscaled, CV_32F, 0.917);
      for (Technique t : {Technique::EdgeLabeling, Technique::EdgeLabelingRayleigh}) {
        for (SobelMagnitude m : {SobelMagnitude::L1, SobelMagnitude::L2}) {
          SegmentationParams p;
          p.magnitude = m;
          p.rayleigh_min_threshold = 5;
          const auto seg = make_segmenter(t, p);
          const int min_pixels = 1 + trial;
          const double range = trial % 2 ? 1000.0 : std::nan("");
          const std::string what = std::string(to_string(t)) + (m == SobelMagnitude::L1 ? " l1 " : " l2 ") +
                                   std::to_string(size.width) + "x" + std::to_string(size.height);
          for (const bool eight_bit_values : {true, false}) {
            const cv::Mat1f& ref_in = eight_bit_values ? wf : wscaled;
            const Segmentation s = seg->segment(ref_in, range);
            const std::vector<Blob> ref = label_blobs(s.mask, s.response, min_pixels);
            const EdgeLabels f = sobel_segment_and_label(ref_in, t, p, range, min_pixels);
            EXPECT_EQ(f.threshold, s.threshold) << what;
            expect_same_blobs(f.blobs, ref, what + " float");
            if (eight_bit_values) {  // the 8-bit window itself gives the same as its float copy
              const EdgeLabels f8 = sobel_segment_and_label(w8, t, p, range, min_pixels);
              EXPECT_EQ(f8.threshold, s.threshold) << what;
              expect_same_blobs(f8.blobs, ref, what + " 8-bit");
            }
          }
        }
      }
    }
  }
  const SegmentationParams defaults;
  EXPECT_THROW(sobel_segment_and_label(cv::Mat(4, 4, CV_16UC1), Technique::EdgeLabeling, defaults, 1000, 1),
               std::invalid_argument);
  EXPECT_THROW(sobel_segment_and_label(cv::Mat1b(4, 4), Technique::Canny, defaults, 1000, 1), std::invalid_argument);
}
