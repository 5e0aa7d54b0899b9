#include "dsaa/calibration/targets.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "dsaa/core/units.hpp"

namespace dsaa::calibration {

namespace {

using core::kPi;

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

std::string at(double u, double v) {
  std::ostringstream s;
  s.precision(1);
  s << std::fixed << "(" << u << ", " << v << ")";
  return s.str();
}

}  // namespace

TargetMeasurement measure_target(const cv::Mat& grey, const TargetMeasureOptions& opt) {
  if (grey.empty() || grey.channels() != 1 || (grey.depth() != CV_8U && grey.depth() != CV_16U))
    throw std::invalid_argument("not an 8- or 16-bit grey image");
  cv::Mat img;
  grey.convertTo(img, CV_64F);
  const int w = img.cols, h = img.rows;
  if (w < 8 || h < 8) throw std::invalid_argument("image smaller than 8 x 8 pixels");
  // Noise: from the differences of horizontal neighbours (the scene's edges are few, clipped),
  // difference of two -> one (sqrt 2). Every other row and pair keeps it fast.
  std::vector<double> diffs, levels;
  for (int j = 0; j < h; j += 2)
    for (int i = 0; i + 1 < w; i += 2) {
      diffs.push_back(std::abs(img.at<double>(j, i + 1) - img.at<double>(j, i)));
      levels.push_back(img.at<double>(j, i));
    }
  TargetMeasurement m;
  // The MAD of integer levels is coarse: it only sets a 4-sigma clip for the RMS of the differences.
  const double clip = 4 * std::max(1.4826 * median(diffs), 1.0);
  double ss = 0;
  std::size_t nd = 0;
  for (double d : diffs)
    if (d <= clip) {
      ss += d * d;
      ++nd;
    }
  m.noise_sigma = std::max(std::sqrt(ss / std::max<std::size_t>(nd, 1) / 2), 0.3);  // 0.3: quantisation's floor
  const double med = median(levels);
  double peak;
  cv::minMaxLoc(img, nullptr, &peak);
  if (peak - med < opt.min_contrast * m.noise_sigma)
    throw std::invalid_argument("no target: the brightest pixel is only " +
                                std::to_string((peak - med) / m.noise_sigma) + " noise sigmas above the median (" +
                                std::to_string(opt.min_contrast) + " needed)");
  cv::Mat bright = img > med + 0.5 * (peak - med);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(bright, labels, stats, centroids, 8, CV_32S);
  std::vector<int> blobs;
  for (int k = 1; k < n; ++k)
    if (stats.at<int>(k, cv::CC_STAT_AREA) >= opt.min_area_px) blobs.push_back(k);
  if (blobs.empty())
    throw std::invalid_argument("no target: no bright blob of at least " + std::to_string(int(opt.min_area_px)) +
                                " pixels");
  if (blobs.size() > 1) {
    std::string where;
    for (int k : blobs) where += " " + at(centroids.at<double>(k, 0), centroids.at<double>(k, 1));
    throw std::invalid_argument(std::to_string(blobs.size()) + " targets in one image, at" + where +
                                " (one target per image)");
  }
  const int k = blobs[0];
  m.area_px = stats.at<int>(k, cv::CC_STAT_AREA);
  const double r_blob = std::sqrt(m.area_px / kPi);
  const double win = r_blob + 2, ring0 = win + 1, ring1 = ring0 + std::max(1, opt.background_ring_px);
  double cu = centroids.at<double>(k, 0), cv = centroids.at<double>(k, 1);
  if (cu - ring1 < 0 || cv - ring1 < 0 || cu + ring1 > w - 1 || cv + ring1 > h - 1)
    throw std::invalid_argument("the target at " + at(cu, cv) + " touches the image border (" +
                                std::to_string(int(std::ceil(ring1))) + " px of ring around it needed)");
  // Local background: the ring just outside the disc (the plate), around the blob's centroid.
  std::vector<double> ring, inner;
  for (int j = int(std::floor(cv - ring1)); j <= int(std::ceil(cv + ring1)); ++j)
    for (int i = int(std::floor(cu - ring1)); i <= int(std::ceil(cu + ring1)); ++i) {
      const double d = std::hypot(i - cu, j - cv);
      if (d >= ring0 && d <= ring1) ring.push_back(img.at<double>(j, i));
      if (d <= r_blob - 2) inner.push_back(img.at<double>(j, i));
    }
  m.background = median(ring);
  const double disc = inner.empty() ? peak : median(inner);
  if (disc - m.background < opt.min_contrast * m.noise_sigma)
    throw std::invalid_argument("no target: the blob at " + at(cu, cv) + " is only " +
                                std::to_string((disc - m.background) / m.noise_sigma) +
                                " noise sigmas above its surroundings");
  m.snr = (disc - m.background) / m.noise_sigma;
  // Intensity-weighted centroid over the disc grown by 2 px, the window re-centred until it
  // stays (background-subtracted, so the window's background pixels add noise but no bias).
  double sw = 0;
  Eigen::Matrix2d mom = Eigen::Matrix2d::Zero();
  double var_u = 0, var_v = 0;
  for (int iter = 0; iter < 5; ++iter) {
    double su = 0, sv = 0;
    sw = 0;
    for (int j = int(std::floor(cv - win)); j <= int(std::ceil(cv + win)); ++j)
      for (int i = int(std::floor(cu - win)); i <= int(std::ceil(cu + win)); ++i) {
        if (std::hypot(i - cu, j - cv) > win) continue;
        const double wt = img.at<double>(j, i) - m.background;
        sw += wt;
        su += wt * i;
        sv += wt * j;
      }
    const double nu = su / sw, nv = sv / sw;
    const bool settled = std::hypot(nu - cu, nv - cv) < 1e-4;
    cu = nu;
    cv = nv;
    if (settled) break;
  }
  for (int j = int(std::floor(cv - win)); j <= int(std::ceil(cv + win)); ++j)
    for (int i = int(std::floor(cu - win)); i <= int(std::ceil(cu + win)); ++i) {
      if (std::hypot(i - cu, j - cv) > win) continue;
      const double wt = img.at<double>(j, i) - m.background, du = i - cu, dv = j - cv;
      mom += wt * Eigen::Vector2d(du, dv) * Eigen::Vector2d(du, dv).transpose();
      var_u += du * du;
      var_v += dv * dv;
    }
  m.u_px = cu;
  m.v_px = cv;
  // Each pixel's noise moves the centroid by sigma (x_i - c) / sum w.
  m.sigma_px = m.noise_sigma * std::sqrt(std::max(var_u, var_v)) / sw;
  m.diameter_px = 2 * std::sqrt(sw / (disc - m.background) / kPi);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(mom / sw);
  const Eigen::Vector2d ev = es.eigenvalues().cwiseMax(0);
  m.roundness = ev(1) > 0 ? std::sqrt(ev(0) / ev(1)) : 0;
  return m;
}

TargetMeasurement measure_target_file(const std::string& path, const TargetMeasureOptions& opt) {
  const cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE | cv::IMREAD_ANYDEPTH);
  const std::string name = std::filesystem::path(path).filename().string();
  if (img.empty()) throw std::invalid_argument(path + ": cannot read the image");
  try {
    return measure_target(img, opt);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

}  // namespace dsaa::calibration
