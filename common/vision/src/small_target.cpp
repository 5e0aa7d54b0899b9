#include "dsaa/vision/small_target.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace dsaa::vision {

namespace {

// rect of `frame` (full-frame coordinates) as float on the 8-bit scale, the frame's border
// replicated where rect leaves its pixels.
void read_replicated(const ShiftedFrame& f, const cv::Rect& rect, double scale_16bit, cv::Mat1f& out) {
  const cv::Rect img(f.origin.x, f.origin.y, f.image.cols, f.image.rows);
  const cv::Rect in = rect & img;
  const double scale = f.image.depth() == CV_16U ? scale_16bit : 1.0;
  if (in.empty()) {
    // Wholly outside: the nearest pixel of the frame everywhere (a constant; no signal).
    const int x = std::clamp(rect.x + rect.width / 2 - img.x, 0, img.width - 1);
    const int y = std::clamp(rect.y + rect.height / 2 - img.y, 0, img.height - 1);
    const double v = f.image.depth() == CV_16U ? f.image.at<uint16_t>(y, x) : f.image.at<uint8_t>(y, x);
    out.create(rect.height, rect.width);
    out.setTo(static_cast<float>(v * scale));
    return;
  }
  cv::Mat part;
  f.image(in - img.tl()).convertTo(part, CV_32F, scale);
  if (in == rect) {
    out = part;
    return;
  }
  cv::copyMakeBorder(part, out, in.y - rect.y, rect.br().y - in.br().y, in.x - rect.x, rect.br().x - in.br().x,
                     cv::BORDER_REPLICATE);
}

// Sum of an inclusive box [x0, x1] x [y0, y1] from a CV_64F integral image.
inline double box_sum(const cv::Mat1d& I, int x0, int y0, int x1, int y1) {
  return I(y1 + 1, x1 + 1) - I(y0, x1 + 1) - I(y1 + 1, x0) + I(y0, x0);
}

}  // namespace

SmallTargetResult detect_small_targets(const std::vector<ShiftedFrame>& frames, const Window& region,
                                       const SmallTargetParams& p, double scale_16bit) {
  if (region.empty()) throw std::invalid_argument("small target: empty region");
  if (frames.empty()) throw std::invalid_argument("small target: no frame");
  for (const auto& f : frames)
    if (f.image.empty() || (f.image.type() != CV_8UC1 && f.image.type() != CV_16UC1))
      throw std::invalid_argument("small target: frames must be 8-bit or 16-bit single channel");
  const int g = std::max(0, p.guard_half_px);
  const int n = std::max(g + 1, p.noise_half_px);
  const int blur = static_cast<int>(std::ceil(3 * std::max(p.filter_sigma_px, p.background_sigma_px))) + 1;
  const int pad = n + blur;
  const cv::Rect padded(region.x - pad, region.y - pad, region.width + 2 * pad, region.height + 2 * pad);

  // 1. Average of the shifted frames.
  SmallTargetResult res;
  const int use = std::min<int>(static_cast<int>(frames.size()), std::max(1, p.max_frames));
  cv::Mat1f acc(padded.size(), 0.0f), one;
  for (int k = 0; k < use; ++k) {
    read_replicated(frames[k], padded + frames[k].shift, scale_16bit, one);
    acc += one;
  }
  acc *= 1.0f / static_cast<float>(use);
  res.frames_used = use;

  // 2-3. Band-pass: the matched Gaussian minus the wider background Gaussian (a difference of
  // Gaussians: a point target keeps most of its peak, the sky's texture and gradients and the
  // horizon's step far less), over the region grown by the noise half-size.
  cv::Mat1f s1, s2;
  cv::GaussianBlur(acc, s1, cv::Size(0, 0), p.filter_sigma_px, p.filter_sigma_px, cv::BORDER_REPLICATE);
  cv::GaussianBlur(acc, s2, cv::Size(0, 0), p.background_sigma_px, p.background_sigma_px, cv::BORDER_REPLICATE);
  const int e0 = pad - n;  // e(0, 0) is acc(e0, e0)
  const cv::Rect inner(e0, e0, region.width + 2 * n, region.height + 2 * n);
  cv::Mat1f e = s1(inner) - s2(inner);

  // 4. z = residual / local RMS of the residual on the annulus between the guard and n.
  cv::Mat1f e2 = e.mul(e);
  cv::Mat1d J;
  cv::integral(e2, J, CV_64F);
  const double ring_count = double(2 * n + 1) * (2 * n + 1) - double(2 * g + 1) * (2 * g + 1);
  res.z.create(region.height, region.width);
  std::vector<float> rms_sample;
  rms_sample.reserve(static_cast<size_t>(region.width) * region.height / 16 + 1);
  const double floor2 = p.min_noise * p.min_noise;
  for (int r = 0; r < region.height; ++r) {
    const int y = r + n;
    float* zrow = res.z.ptr<float>(r);
    const float* erow = e.ptr<float>(y);
    for (int c = 0; c < region.width; ++c) {
      const int x = c + n;
      const double ring = box_sum(J, x - n, y - n, x + n, y + n) - box_sum(J, x - g, y - g, x + g, y + g);
      const double var = std::max(floor2, ring / ring_count);
      const double rms = std::sqrt(var);
      zrow[c] = static_cast<float>(erow[x] / rms);
      if ((r & 3) == 0 && (c & 3) == 0) rms_sample.push_back(static_cast<float>(rms));
    }
  }
  if (!rms_sample.empty()) {
    auto mid = rms_sample.begin() + rms_sample.size() / 2;
    std::nth_element(rms_sample.begin(), mid, rms_sample.end());
    res.noise_dn = *mid;
  }

  // Blobs of each sign: |z| >= extend_z, kept when their peak reaches detect_z.
  for (int sign : {+1, -1}) {
    cv::Mat1b mask = sign > 0 ? (res.z >= static_cast<float>(p.extend_z)) : (res.z <= static_cast<float>(-p.extend_z));
    cv::Mat1i labels;
    const int count = cv::connectedComponents(mask, labels, 8, CV_32S);
    struct Acc {
      int pixels = 0, x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
      double w = 0, wx = 0, wy = 0, wxx = 0, wyy = 0, wxy = 0, peak = 0;
    };
    std::vector<Acc> a(static_cast<size_t>(std::max(0, count)));
    for (int r = 0; r < labels.rows; ++r) {
      const int* lrow = labels.ptr<int>(r);
      const float* zrow = res.z.ptr<float>(r);
      for (int c = 0; c < labels.cols; ++c) {
        const int l = lrow[c];
        if (l <= 0) continue;
        Acc& q = a[static_cast<size_t>(l)];
        const double w = std::abs(zrow[c]);
        ++q.pixels;
        q.x0 = std::min(q.x0, c);
        q.y0 = std::min(q.y0, r);
        q.x1 = std::max(q.x1, c);
        q.y1 = std::max(q.y1, r);
        q.w += w;
        q.wx += w * c;
        q.wy += w * r;
        q.wxx += w * c * c;
        q.wyy += w * r * r;
        q.wxy += w * c * r;
        q.peak = std::max(q.peak, w);
      }
    }
    for (int l = 1; l < count; ++l) {
      const Acc& q = a[static_cast<size_t>(l)];
      if (q.peak < p.detect_z || q.w <= 0) continue;
      SmallBlob sb;
      sb.blob.pixels = q.pixels;
      sb.blob.bbox = cv::Rect(q.x0, q.y0, q.x1 - q.x0 + 1, q.y1 - q.y0 + 1);
      sb.blob.weight = q.w;
      const double mx = q.wx / q.w, my = q.wy / q.w;
      sb.blob.centroid = Eigen::Vector2d(mx, my);
      Eigen::Matrix2d cov;
      cov << q.wxx / q.w - mx * mx, q.wxy / q.w - mx * my, q.wxy / q.w - mx * my, q.wyy / q.w - my * my;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
      const double l1 = std::max(es.eigenvalues()(1), 0.0), l2 = std::max(es.eigenvalues()(0), 0.0);
      sb.elongation = std::sqrt((l1 + 1.0 / 12.0) / (l2 + 1.0 / 12.0));  // a pixel is 1/12 px^2 wide
      const Eigen::Vector2d major = es.eigenvectors().col(1);
      sb.axis_rad = std::atan2(major.y(), major.x());
      sb.length_px = std::max<double>(std::sqrt(12.0 * l1), 1.0);
      sb.peak_z = sign * q.peak;
      res.blobs.push_back(sb);
    }
  }
  std::sort(res.blobs.begin(), res.blobs.end(),
            [](const SmallBlob& x, const SmallBlob& y) { return std::abs(x.peak_z) > std::abs(y.peak_z); });
  return res;
}

}  // namespace dsaa::vision
