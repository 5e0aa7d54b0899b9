#include "dsaa/vision/small_target.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace dsaa::vision {

namespace {

// rect of `frame` (full-frame coordinates, the frame's depth), the frame's border replicated
// where rect leaves its pixels (into `buf`).
const cv::Mat& replicated(const ShiftedFrame& f, const cv::Rect& rect, cv::Mat& buf) {
  const cv::Rect img(f.origin.x, f.origin.y, f.image.cols, f.image.rows);
  const cv::Rect in = rect & img;
  if (in.empty()) {
    const int x = std::clamp(rect.x + rect.width / 2 - img.x, 0, img.width - 1);
    const int y = std::clamp(rect.y + rect.height / 2 - img.y, 0, img.height - 1);
    // Wholly outside: the nearest pixel of the frame everywhere (a constant; no signal).
    buf.create(rect.height, rect.width, f.image.type());
    buf.setTo(f.image.depth() == CV_16U ? double(f.image.at<uint16_t>(y, x)) : double(f.image.at<uint8_t>(y, x)));
    return buf;
  }
  cv::copyMakeBorder(f.image(in - img.tl()), buf, in.y - rect.y, rect.br().y - in.br().y, in.x - rect.x,
                     rect.br().x - in.br().x, cv::BORDER_REPLICATE);
  return buf;
}

}  // namespace

double region_detect_z(const SmallTargetParams& p, double area_px) {
  if (!(p.reference_area_px > 0) || !(area_px > 0) || area_px >= p.reference_area_px) return p.detect_z;
  const double z2 = p.detect_z * p.detect_z + 2.0 * std::log(area_px / p.reference_area_px);
  return std::max({z2 > 0 ? std::sqrt(z2) : 0.0, p.min_detect_z, p.extend_z});
}

SmallTargetResult detect_small_targets(const std::vector<ShiftedFrame>& frames, const Window& region,
                                       const SmallTargetParams& p, double scale_16bit,
                                       const cv::Mat1b& side_median) {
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
    cv::Mat1f acc, s1, s2, e, e2;
    cv::Mat_<uint16_t> sum16;
    cv::Mat part;
    cv::Mat1d integral;
    cv::Mat1b seen;
    std::vector<cv::Point> stack;
    std::vector<float> rms_sample, rms_row;
  };
  thread_local Work w;
  cv::Mat1f& acc = w.acc;
  // 8-bit frames: an exact integer sum (at most 64 x 255 fits 16 bits) converted once, the same
  // values as a float accumulation at half its cost; 16-bit frames: accumulated in float.
  const bool eight = frames[0].image.depth() == CV_8U;
  cv::Mat_<uint16_t>& sum = w.sum16;
  if (eight) {
    sum.create(padded.size());
    sum.setTo(0);
  } else {
    acc.create(padded.size());
    acc.setTo(0.0f);
  }
  for (int k = 0; k < use; ++k) {
    const ShiftedFrame& f = frames[k];
    const cv::Rect want = padded + f.shift;
    const cv::Rect have(f.origin.x, f.origin.y, f.image.cols, f.image.rows);
    const cv::Mat part = (want & have) == want ? f.image(want - f.origin) : replicated(f, want, w.part);
    if (!eight) {
      cv::accumulate(part, acc);
      continue;
    }
    for (int r = 0; r < sum.rows; ++r) {
      const uint8_t* src = part.ptr<uint8_t>(r);
      uint16_t* dst = sum.ptr<uint16_t>(r);
      for (int c = 0; c < sum.cols; ++c) dst[c] = static_cast<uint16_t>(dst[c] + src[c]);  // vectorised (-O3)
    }
  }
  if (eight) sum.convertTo(acc, CV_32F, 1.0 / use);
  else acc *= static_cast<float>(scale_16bit / use);
  res.frames_used = use;

  // 2-3. Band-pass: the matched Gaussian minus the wider background Gaussian (a difference of
  // Gaussians: a point target keeps most of its peak, the sky's texture and gradients and the
  // horizon's step far less), over the region grown by the noise half-size.
  cv::Mat1f& s1 = w.s1;
  cv::Mat1f& s2 = w.s2;
  // Only the part the noise square needs is filtered (a view: the filters read the real pixels
  // around it), with kernels cut at 3 sigma (the pad above).
  const int e0 = pad - n;  // e(0, 0) is acc(e0, e0)
  const cv::Rect inner(e0, e0, region.width + 2 * n, region.height + 2 * n);
  const auto ksize = [](double sigma) {
    const int k = 2 * static_cast<int>(std::ceil(3 * sigma)) + 1;
    return cv::Size(k, k);
  };
  cv::GaussianBlur(acc(inner), s1, ksize(p.filter_sigma_px), p.filter_sigma_px, p.filter_sigma_px, cv::BORDER_REPLICATE);
  cv::GaussianBlur(acc(inner), s2, ksize(p.background_sigma_px), p.background_sigma_px, p.background_sigma_px,
                   cv::BORDER_REPLICATE);
  cv::Mat1f& e = w.e;
  cv::subtract(s1, s2, e);

  // 4. z = residual / local RMS of the residual on the annulus between the guard and n (full
  // resolution: a 4 x 4 block estimate let the target's own residual into its neighbours' noise,
  // 16 -> 12 z at 1.5 km, and lost 9 % of the NRC detections).
  // The two box sums (outer square minus guard square) from one integral image: every box of a
  // core pixel lies inside e, so no border rule is involved.
  cv::Mat1f& e2 = w.e2;
  cv::multiply(e, e, e2);
  cv::Mat1d& in = w.integral;
  cv::integral(e2, in, CV_64F);
  const double ring_count = static_cast<double>((2 * n + 1) * (2 * n + 1) - (2 * g + 1) * (2 * g + 1));
  // The annulus's four sides: above and below the guard (full width), left and right of it (the
  // guard's rows).
  const bool sides = p.noise_estimate == NoiseEstimate::SideMedian;
  const bool masked = sides && !side_median.empty();
  if (masked && side_median.size() != cv::Size(region.width, region.height))
    throw std::invalid_argument("small target: the side-median mask must have the region's size");
  const double inv_long = 1.0 / static_cast<double>((n - g) * (2 * n + 1));
  const double inv_short = 1.0 / static_cast<double>((2 * g + 1) * (n - g));
  const double min_var = p.min_noise * p.min_noise;
  res.z.create(region.height, region.width);
  std::vector<float>& rms_sample = w.rms_sample;  // kept per thread, like the images
  std::vector<float>& rms_row = w.rms_row;
  rms_sample.clear();
  rms_row.resize(static_cast<size_t>(region.width));
  for (int r = 0; r < region.height; ++r) {
    // Core pixel (r, c) is e(r + n, c + n): outer rows r .. r + 2n, guard rows r + n - g .. r + n + g.
    const double* o0 = in.ptr<double>(r);
    const double* o1 = in.ptr<double>(r + 2 * n + 1);
    const double* i0 = in.ptr<double>(r + n - g);
    const double* i1 = in.ptr<double>(r + n + g + 1);
    const float* er = e.ptr<float>(r + n) + n;
    float* zr = res.z.ptr<float>(r);
    float* rr = rms_row.data();
    const bool row_sides = sides && (!masked || cv::countNonZero(side_median.row(r)) > 0);
    // The whole annulus's mean square at core column c.
    const auto ring_var = [&](int c) {
      const double outer = o1[c + 2 * n + 1] - o0[c + 2 * n + 1] - o1[c] + o0[c];
      const double guard = i1[c + n + g + 1] - i0[c + n + g + 1] - i1[c + n - g] + i0[c + n - g];
      return (outer - guard) / ring_count;
    };
    if (!row_sides) {
      for (int c = 0; c < region.width; ++c) {  // vectorised (-O3)
        const double var = ring_var(c);
        rr[c] = static_cast<float>(std::sqrt(var > min_var ? var : min_var));
        zr[c] = er[c] / rr[c];
      }
    } else {
      for (int c = 0; c < region.width; ++c) {  // branch-free: compares and blends only
        const int x1 = c + 2 * n + 1, xl = c + n - g, xr = c + n + g + 1;
        const double top = (i0[x1] - o0[x1] - i0[c] + o0[c]) * inv_long;
        const double bottom = (o1[x1] - i1[x1] - o1[c] + i1[c]) * inv_long;
        const double left = (i1[xl] - i0[xl] - i1[c] + i0[c]) * inv_short;
        const double right = (i1[x1] - i0[x1] - i1[xr] + i0[xr]) * inv_short;
        // The median of four: the mean of the middle two.
        const double lo1 = top < bottom ? top : bottom, hi1 = top < bottom ? bottom : top;
        const double lo2 = left < right ? left : right, hi2 = left < right ? right : left;
        const double var = 0.5 * ((lo1 > lo2 ? lo1 : lo2) + (hi1 < hi2 ? hi1 : hi2));
        rr[c] = static_cast<float>(std::sqrt(var > min_var ? var : min_var));
      }
      if (masked) {  // far from the horizon: the whole annulus
        const uint8_t* m = side_median.ptr<uint8_t>(r);
        for (int c = 0; c < region.width; ++c)
          if (!m[c]) {
            const double var = ring_var(c);
            rr[c] = static_cast<float>(std::sqrt(var > min_var ? var : min_var));
          }
      }
      for (int c = 0; c < region.width; ++c) zr[c] = er[c] / rr[c];
    }
    if ((r & 3) == 0)
      for (int c = 0; c < region.width; c += 4) rms_sample.push_back(rr[c]);
  }
  double zmin = 0, zmax = 0;
  cv::minMaxLoc(res.z, &zmin, &zmax);
  if (!rms_sample.empty()) {
    auto mid = rms_sample.begin() + rms_sample.size() / 2;
    std::nth_element(rms_sample.begin(), mid, rms_sample.end());
    res.noise_dn = *mid;
  }

  // Blobs of each sign: the 8-connected pixels with sign * z >= extend_z around a seed (a pixel
  // with sign * z >= detect_z), grown from the seeds only: most regions have no seed, and a
  // labelling of the whole region cost a fifth of the answer.
  cv::Mat1b& seen = w.seen;
  std::vector<cv::Point>& stack = w.stack;
  for (int sign : {+1, -1}) {
    if ((sign > 0 ? zmax : -zmin) < p.detect_z) continue;  // no seed of this sign
    const float seed_z = static_cast<float>(sign * p.detect_z), grow_z = static_cast<float>(sign * p.extend_z);
    const auto beyond = [sign](float v, float t) { return sign > 0 ? v >= t : v <= t; };
    bool cleared = false;
    for (int r0 = 0; r0 < res.z.rows; ++r0) {
      const float* zr0 = res.z.ptr<float>(r0);
      for (int c0 = 0; c0 < res.z.cols; ++c0) {
        if (!beyond(zr0[c0], seed_z)) continue;
        if (!cleared) {
          seen.create(res.z.size());
          seen.setTo(0);
          cleared = true;
        }
        if (seen(r0, c0)) continue;
        // One blob: depth-first over its pixels, the |z|-weighted moments on the way.
        double w = 0, wx = 0, wy = 0, wxx = 0, wyy = 0, wxy = 0, peak = 0;
        int pixels = 0, x0 = c0, x1 = c0, y0 = r0, y1 = r0;
        stack.clear();
        stack.emplace_back(c0, r0);
        seen(r0, c0) = 1;
        while (!stack.empty()) {
          const cv::Point q = stack.back();
          stack.pop_back();
          const double v = std::abs(res.z(q.y, q.x));
          const double c = q.x, r = q.y;
          w += v;
          wx += v * c;
          wy += v * r;
          wxx += v * c * c;
          wyy += v * r * r;
          wxy += v * c * r;
          peak = std::max(peak, v);
          ++pixels;
          x0 = std::min(x0, q.x), x1 = std::max(x1, q.x), y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const int y = q.y + dy, x = q.x + dx;
              if ((dx == 0 && dy == 0) || y < 0 || x < 0 || y >= res.z.rows || x >= res.z.cols) continue;
              if (seen(y, x) || !beyond(res.z(y, x), grow_z)) continue;
              seen(y, x) = 1;
              stack.emplace_back(x, y);
            }
        }
        if (w <= 0) continue;
        SmallBlob sb;
        sb.blob.pixels = pixels;
        sb.blob.bbox = cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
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
  }
  std::sort(res.blobs.begin(), res.blobs.end(),
            [](const SmallBlob& x, const SmallBlob& y) { return std::abs(x.peak_z) > std::abs(y.peak_z); });
  return res;
}

}  // namespace dsaa::vision
