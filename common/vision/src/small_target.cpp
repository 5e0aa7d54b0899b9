#include "dsaa/vision/small_target.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace dsaa::vision {

namespace {

// rect of `frame` (full-frame coordinates) as float on the 8-bit scale, the frame's border
// replicated where rect leaves its pixels.
void read_replicated(const ShiftedFrame& f, const cv::Rect& rect, double scale, cv::Mat1f& out) {
  const cv::Rect img(f.origin.x, f.origin.y, f.image.cols, f.image.rows);
  const cv::Rect in = rect & img;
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

}  // namespace

SmallTargetResult detect_small_targets(const std::vector<ShiftedFrame>& frames, const Window& region,
                                       const SmallTargetParams& p, double scale_16bit) {
  if (region.empty()) throw std::invalid_argument("small target: empty region");
  if (frames.empty()) throw std::invalid_argument("small target: no frame");
  for (const auto& f : frames)
    if (f.image.empty() || (f.image.type() != CV_8UC1 && f.image.type() != CV_16UC1))
      throw std::invalid_argument("small target: frames must be 8-bit or 16-bit single channel");
    else if (f.image.depth() != frames[0].image.depth())
      throw std::invalid_argument("small target: frames of one camera must share their pixel depth");
  const int g = std::max(0, p.guard_half_px);
  const int n = std::max(g + 1, p.noise_half_px);
  const int blur = static_cast<int>(std::ceil(3 * std::max(p.filter_sigma_px, p.background_sigma_px))) + 1;
  const int pad = n + blur;
  const cv::Rect padded(region.x - pad, region.y - pad, region.width + 2 * pad, region.height + 2 * pad);

  // 1. Average of the shifted frames (accumulated in the frames' own counts, scaled once).
  SmallTargetResult res;
  const int use = std::min<int>(static_cast<int>(frames.size()), std::max(1, p.max_frames));
  // Buffers kept per thread: a fresh 1280 x 960 float buffer is a fresh mmap (page faults were a
  // third of the whole-frame time).
  struct Work {
    cv::Mat1f acc, one, s1, s2, e, e2, outer, inner_sum, var, rms;
    cv::Mat1i labels, stats;
    cv::Mat centroids;
    cv::Mat1b mask, seeds;
  };
  thread_local Work w;
  cv::Mat1f& acc = w.acc;
  cv::Mat1f& one = w.one;
  acc.create(padded.size());
  acc.setTo(0.0f);
  for (int k = 0; k < use; ++k) {
    const ShiftedFrame& f = frames[k];
    const cv::Rect want = padded + f.shift;
    const cv::Rect have(f.origin.x, f.origin.y, f.image.cols, f.image.rows);
    if ((want & have) == want) {
      cv::accumulate(f.image(want - f.origin), acc);  // 8 or 16 bit into float, vectorised
    } else {
      read_replicated(f, want, 1.0, one);
      acc += one;
    }
  }
  const double depth_scale = frames[0].image.depth() == CV_16U ? scale_16bit : 1.0;
  acc *= static_cast<float>(depth_scale / use);
  res.frames_used = use;

  // 2-3. Band-pass: the matched Gaussian minus the wider background Gaussian (a difference of
  // Gaussians: a point target keeps most of its peak, the sky's texture and gradients and the
  // horizon's step far less), over the region grown by the noise half-size.
  cv::Mat1f& s1 = w.s1;
  cv::Mat1f& s2 = w.s2;
  cv::GaussianBlur(acc, s1, cv::Size(0, 0), p.filter_sigma_px, p.filter_sigma_px, cv::BORDER_REPLICATE);
  cv::GaussianBlur(acc, s2, cv::Size(0, 0), p.background_sigma_px, p.background_sigma_px, cv::BORDER_REPLICATE);
  const int e0 = pad - n;  // e(0, 0) is acc(e0, e0)
  const cv::Rect inner(e0, e0, region.width + 2 * n, region.height + 2 * n);
  cv::Mat1f& e = w.e;
  cv::subtract(s1(inner), s2(inner), e);

  // 4. z = residual / local RMS of the residual on the annulus between the guard and n (full
  // resolution: a 4 x 4 block estimate let the target's own residual into its neighbours' noise,
  // 16 -> 12 z at 1.5 km, and lost 9 % of the NRC detections).
  cv::Mat1f &e2 = w.e2, &outer = w.outer, &inner_sum = w.inner_sum, &var = w.var, &rms = w.rms;
  cv::multiply(e, e, e2);
  cv::boxFilter(e2, outer, CV_32F, cv::Size(2 * n + 1, 2 * n + 1), cv::Point(-1, -1), false, cv::BORDER_REPLICATE);
  cv::boxFilter(e2, inner_sum, CV_32F, cv::Size(2 * g + 1, 2 * g + 1), cv::Point(-1, -1), false, cv::BORDER_REPLICATE);
  const cv::Rect core(n, n, region.width, region.height);
  const float ring_count = static_cast<float>((2 * n + 1) * (2 * n + 1) - (2 * g + 1) * (2 * g + 1));
  cv::subtract(outer(core), inner_sum(core), var);
  var *= 1.0f / ring_count;
  cv::max(var, static_cast<float>(p.min_noise * p.min_noise), var);
  cv::sqrt(var, rms);
  cv::divide(e(core), rms, res.z);
  std::vector<float> rms_sample;
  for (int r = 0; r < rms.rows; r += 4)
    for (int c = 0; c < rms.cols; c += 4) rms_sample.push_back(rms(r, c));
  if (!rms_sample.empty()) {
    auto mid = rms_sample.begin() + rms_sample.size() / 2;
    std::nth_element(rms_sample.begin(), mid, rms_sample.end());
    res.noise_dn = *mid;
  }

  // Blobs of each sign: |z| >= extend_z, kept when their peak reaches detect_z (most regions
  // have no such pixel: nothing is labelled).
  double zmin = 0, zmax = 0;
  cv::minMaxLoc(res.z, &zmin, &zmax);
  for (int sign : {+1, -1}) {
    if ((sign > 0 ? zmax : -zmin) < p.detect_z) continue;
    cv::Mat1b &mask = w.mask, &seeds = w.seeds;
    cv::compare(res.z, sign * p.extend_z, mask, sign > 0 ? cv::CMP_GE : cv::CMP_LE);
    cv::compare(res.z, sign * p.detect_z, seeds, sign > 0 ? cv::CMP_GE : cv::CMP_LE);
    cv::Mat1i &labels = w.labels, &stats = w.stats;
    const int count = cv::connectedComponentsWithStats(mask, labels, stats, w.centroids, 8, CV_32S);
    std::vector<char> wanted(static_cast<size_t>(std::max(0, count)), 0);
    std::vector<cv::Point> seed_px;
    cv::findNonZero(seeds, seed_px);
    for (const auto& q : seed_px) wanted[static_cast<size_t>(labels(q))] = 1;
    for (int l = 1; l < count; ++l) {
      if (!wanted[static_cast<size_t>(l)]) continue;
      const cv::Rect box(stats(l, cv::CC_STAT_LEFT), stats(l, cv::CC_STAT_TOP), stats(l, cv::CC_STAT_WIDTH),
                         stats(l, cv::CC_STAT_HEIGHT));
      double w = 0, wx = 0, wy = 0, wxx = 0, wyy = 0, wxy = 0, peak = 0;
      for (int r = box.y; r < box.y + box.height; ++r) {
        const int* lrow = labels.ptr<int>(r);
        const float* zrow = res.z.ptr<float>(r);
        for (int c = box.x; c < box.x + box.width; ++c) {
          if (lrow[c] != l) continue;
          const double v = std::abs(zrow[c]);
          w += v;
          wx += v * c;
          wy += v * r;
          wxx += v * c * c;
          wyy += v * r * r;
          wxy += v * c * r;
          peak = std::max(peak, v);
        }
      }
      if (w <= 0) continue;
      SmallBlob sb;
      sb.blob.pixels = stats(l, cv::CC_STAT_AREA);
      sb.blob.bbox = box;
      sb.blob.weight = w;
      const double mx = wx / w, my = wy / w;
      sb.blob.centroid = Eigen::Vector2d(mx, my);
      Eigen::Matrix2d cov;
      cov << wxx / w - mx * mx, wxy / w - mx * my, wxy / w - mx * my, wyy / w - my * my;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
      const double l1 = std::max(es.eigenvalues()(1), 0.0), l2 = std::max(es.eigenvalues()(0), 0.0);
      sb.elongation = std::sqrt((l1 + 1.0 / 12.0) / (l2 + 1.0 / 12.0));  // a pixel is 1/12 px^2 wide
      const Eigen::Vector2d major = es.eigenvectors().col(1);
      sb.axis_rad = std::atan2(major.y(), major.x());
      sb.length_px = std::max<double>(std::sqrt(12.0 * l1), 1.0);
      sb.peak_z = sign * peak;
      sb.frames = use;
      res.blobs.push_back(sb);
    }
  }
  std::sort(res.blobs.begin(), res.blobs.end(),
            [](const SmallBlob& x, const SmallBlob& y) { return std::abs(x.peak_z) > std::abs(y.peak_z); });
  return res;
}

}  // namespace dsaa::vision
