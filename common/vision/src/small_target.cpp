#include "dsaa/vision/small_target.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "dsaa/core/row_kernel.hpp"

namespace dsaa::vision {

namespace {

// The hot row loops, compiled for AVX2 and baseline (DSAA_ROW_KERNEL; the same IEEE operations
// element by element in both, so the answers do not depend on the machine).

// dst += src (8-bit frames summed exactly in 16 bits).
DSAA_ROW_KERNEL void add_row_u8(const uint8_t* src, uint16_t* dst, int n) {
  for (int c = 0; c < n; ++c) dst[c] = static_cast<uint16_t>(dst[c] + src[c]);
}

// The annulus's side-median variance and RMS along one row of core pixels: o0/o1 the integral
// image's rows at the outer square's top and bottom, i0/i1 at the guard's; the RMS into rr.
DSAA_ROW_KERNEL void side_median_rms_row(const double* o0, const double* o1, const double* i0, const double* i1, int n,
                                         int g, double inv_long, double inv_short, double min_var, float* rr,
                                         int width) {
  for (int c = 0; c < width; ++c) {  // branch-free: compares and blends only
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
}

DSAA_ROW_KERNEL void divide_row(const float* e, const float* rms, float* z, int width) {
  for (int c = 0; c < width; ++c) z[c] = e[c] / rms[c];
}

// One motion of the rate bank over one row, four groups: the sum's extremes so far in hi, lo.
DSAA_ROW_KERNEL void bank_row4(const float* z0, const float* z1, const float* z2, const float* z3, float* hi, float* lo,
                               int width) {
  for (int c = 0; c < width; ++c) {
    const float v = (z0[c] + z1[c]) + (z2[c] + z3[c]);
    hi[c] = std::max(hi[c], v);
    lo[c] = std::min(lo[c], v);
  }
}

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

// Buffers kept per thread: a fresh 1280 x 960 float buffer is a fresh mmap (page faults were a
// third of the whole-frame time). Each image below is a view into its own grow-only store (fit):
// the cues' regions change size from one request to the next, and an OpenCV image of a new size
// is a new allocation, with its page faults.
template <typename T>
struct Buf {
  cv::Mat_<T> m;      // the view the stage uses
  cv::Mat_<T> store;  // its memory, reallocated only when a larger view is asked for
  // m as a view of `size` at the store's top left; OpenCV's create() on it is then a no-op.
  cv::Mat_<T>& fit(cv::Size size) {
    if (store.rows < size.height || store.cols < size.width)
      store.create(std::max(store.rows, size.height), std::max(store.cols, size.width));
    m = store(cv::Rect(0, 0, size.width, size.height));
    return m;
  }
};

struct Work {
  Buf<float> acc, s1, s2, e, e2, rms;
  Buf<uint16_t> sum16;
  cv::Mat part;
  Buf<double> integral;
  Buf<uint8_t> seen;
  std::vector<cv::Point> stack;
  std::vector<float> rms_sample;
  // the rate bank (step 5)
  std::vector<Buf<float>> group_e;
  std::vector<Buf<float>> group_z;
  Buf<float> bank_var, bank_inv, bank_z, bank_zmin, bank_row;
  std::vector<Buf<uint16_t>> group_sum16;
};

// The mean of frames [k0, k1) (of `use` in all) over `rect` (reference-frame coordinates, each
// frame read at rect + its shift), 8-bit frames summed exactly in 16-bit integers and converted
// once (not when !convert: the sum stays in w.sum16), 16-bit ones accumulated in float; scaled by
// scale_16bit for 16-bit frames.
void accumulate_frames(const std::vector<ShiftedFrame>& frames, int k0, int k1, int use, const cv::Rect& rect,
                       double scale_16bit, Work& w, bool convert = true) {
  const bool eight = frames[0].image.depth() == CV_8U;
  cv::Mat_<uint16_t>& sum = w.sum16.fit(rect.size());
  cv::Mat1f& out = w.acc.fit(rect.size());  // the mean: w.acc
  if (eight) {
    sum.setTo(0);
  } else {
    out.setTo(0.0f);
  }
  for (int k = k0; k < k1; ++k) {
    const ShiftedFrame& f = frames[k];
    const cv::Rect want = rect + f.shift;
    const cv::Rect have(f.origin.x, f.origin.y, f.image.cols, f.image.rows);
    const cv::Mat part = (want & have) == want ? f.image(want - f.origin) : replicated(f, want, w.part);
    if (!eight) {
      cv::accumulate(part, out);
      continue;
    }
    for (int r = 0; r < sum.rows; ++r) add_row_u8(part.ptr<uint8_t>(r), sum.ptr<uint16_t>(r), sum.cols);
  }
  if (eight) {
    if (convert) sum.convertTo(out, CV_32F, 1.0 / use);
  } else {
    out *= static_cast<float>(scale_16bit / use);
  }
}

// The difference of Gaussians of src over `inner` (a view: the filters read the real pixels
// around it, which src holds: kernels cut at 3 sigma), into `out`.
void band_pass(const cv::Mat1f& src, const cv::Rect& inner, const SmallTargetParams& p, Work& w, Buf<float>& out) {
  const auto ksize = [](double sigma) {
    const int k = 2 * static_cast<int>(std::ceil(3 * sigma)) + 1;
    return cv::Size(k, k);
  };
  cv::GaussianBlur(src(inner), w.s1.fit(inner.size()), ksize(p.filter_sigma_px), p.filter_sigma_px, p.filter_sigma_px,
                   cv::BORDER_REPLICATE);
  cv::GaussianBlur(src(inner), w.s2.fit(inner.size()), ksize(p.background_sigma_px), p.background_sigma_px,
                   p.background_sigma_px, cv::BORDER_REPLICATE);
  cv::subtract(w.s1.m, w.s2.m, out.fit(inner.size()));
}

// Blobs of each sign in z (its extremes zmin, zmax): the 8-connected pixels with sign * z >= grow around a seed (a pixel
// with sign * z >= seed), grown from the seeds only (most regions have no seed, and a labelling
// of the whole region cost a fifth of the answer). only_sign +1 or -1: the blobs of that sign only.
void find_blobs(const cv::Mat1f& z, double zmin, double zmax, double seed, double grow, int frames, Work& w,
                std::vector<SmallBlob>& out, int only_sign = 0) {
  cv::Mat1b& seen = w.seen.m;
  std::vector<cv::Point>& stack = w.stack;
  for (int sign : {+1, -1}) {
    if (only_sign != 0 && sign != only_sign) continue;
    if ((sign > 0 ? zmax : -zmin) < seed) continue;  // no seed of this sign
    const float seed_z = static_cast<float>(sign * seed), grow_z = static_cast<float>(sign * grow);
    const auto beyond = [sign](float v, float t) { return sign > 0 ? v >= t : v <= t; };
    bool cleared = false;
    for (int r0 = 0; r0 < z.rows; ++r0) {
      const float* zr0 = z.ptr<float>(r0);
      for (int c0 = 0; c0 < z.cols; ++c0) {
        if (!beyond(zr0[c0], seed_z)) continue;
        if (!cleared) {
          w.seen.fit(z.size());
          seen.setTo(0);
          cleared = true;
        }
        if (seen(r0, c0)) continue;
        // One blob: depth-first over its pixels, the |z|-weighted moments on the way.
        double sw = 0, wx = 0, wy = 0, wxx = 0, wyy = 0, wxy = 0, peak = 0;
        int pixels = 0, x0 = c0, x1 = c0, y0 = r0, y1 = r0;
        cv::Point peak_at(c0, r0);
        stack.clear();
        stack.emplace_back(c0, r0);
        seen(r0, c0) = 1;
        while (!stack.empty()) {
          const cv::Point q = stack.back();
          stack.pop_back();
          const double v = std::abs(z(q.y, q.x));
          const double c = q.x, r = q.y;
          sw += v;
          wx += v * c;
          wy += v * r;
          wxx += v * c * c;
          wyy += v * r * r;
          wxy += v * c * r;
          if (v > peak) peak = v, peak_at = q;
          ++pixels;
          x0 = std::min(x0, q.x), x1 = std::max(x1, q.x), y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const int y = q.y + dy, x = q.x + dx;
              if ((dx == 0 && dy == 0) || y < 0 || x < 0 || y >= z.rows || x >= z.cols) continue;
              if (seen(y, x) || !beyond(z(y, x), grow_z)) continue;
              seen(y, x) = 1;
              stack.emplace_back(x, y);
            }
        }
        if (sw <= 0) continue;
        SmallBlob sb;
        sb.blob.pixels = pixels;
        sb.blob.bbox = cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
        sb.blob.weight = sw;
        const double mx = wx / sw, my = wy / sw;
        sb.blob.centroid = Eigen::Vector2d(mx, my);
        Eigen::Matrix2d cov;
        cov << wxx / sw - mx * mx, wxy / sw - mx * my, wxy / sw - mx * my, wyy / sw - my * my;
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
        const double l1 = std::max(es.eigenvalues()(1), 0.0), l2 = std::max(es.eigenvalues()(0), 0.0);
        sb.elongation = std::sqrt((l1 + 1.0 / 12.0) / (l2 + 1.0 / 12.0));  // a pixel is 1/12 px^2 wide
        const Eigen::Vector2d major = es.eigenvectors().col(1);
        sb.axis_rad = std::atan2(major.y(), major.x());
        sb.length_px = std::max<double>(std::sqrt(12.0 * l1), 1.0);
        sb.peak_z = sign * peak;
        sb.frames = frames;
        sb.peak_at = Eigen::Vector2d(peak_at.x, peak_at.y);
        out.push_back(sb);
      }
    }
  }
}

}  // namespace

std::vector<Eigen::Vector2d> rate_hypotheses(const RateBankParams& b) {
  std::vector<Eigen::Vector2d> v;
  if (!(b.max_px_s > 0) || !(b.step_px_s > 0)) return v;
  const int k = static_cast<int>(std::floor(b.max_px_s / b.step_px_s + 1e-9));
  for (int j = -k; j <= k; ++j)
    for (int i = -k; i <= k; ++i)
      if ((i != 0 || j != 0) && std::hypot(i, j) * b.step_px_s <= b.max_px_s + 1e-9) v.emplace_back(i * b.step_px_s, j * b.step_px_s);
  return v;
}

double bank_detect_z(double region_z, std::size_t hypotheses) {
  return std::sqrt(region_z * region_z + 2.0 * std::log(1.0 + static_cast<double>(hypotheses)));
}

int rate_bank_margin_px(const SmallTargetParams& p) {
  if (!(p.rate_bank.max_px_s > 0)) return 0;
  return static_cast<int>(std::ceil(p.rate_bank.max_px_s * p.integration_window_s)) + 1;
}

double region_detect_z(const SmallTargetParams& p, double area_px) {
  if (!(p.reference_area_px > 0) || !(area_px > 0) || area_px >= p.reference_area_px) return p.detect_z;
  const double z2 = p.detect_z * p.detect_z + 2.0 * std::log(area_px / p.reference_area_px);
  return std::max({z2 > 0 ? std::sqrt(z2) : 0.0, p.min_detect_z, p.extend_z});
}

double prior_area_px(const Eigen::Matrix2d& cov_px) {
  const double det = cov_px.determinant();
  return det > 0 ? 2.0 * M_PI * std::sqrt(det) : 0.0;
}

CuePrior make_cue_prior(const SmallTargetParams& p, const Eigen::Vector2d& uv, const Eigen::Matrix2d& cov_px,
                        double region_z, double bank_z, double bank_region_z) {
  if (!(cov_px.determinant() > 0) || !cov_px.allFinite())
    throw std::invalid_argument("small target: the cue prior needs a positive-definite pixel covariance");
  CuePrior c;
  c.uv = uv;
  c.info = cov_px.inverse();
  const double area = prior_area_px(cov_px);
  c.centre_z = std::min(region_detect_z(p, area), region_z);
  SmallTargetParams b = p;
  b.detect_z = bank_z;
  c.bank_centre_z = std::min(region_detect_z(b, area), bank_region_z);
  return c;
}

bool prior_admits(const CuePrior& prior, const SmallBlob& b, bool bank) {
  const Eigen::Vector2d d = b.peak_at - prior.uv;
  const double z0 = bank ? prior.bank_centre_z : prior.centre_z;
  return b.peak_z * b.peak_z >= z0 * z0 + d.dot(prior.info * d);
}

SmallTargetResult detect_small_targets(const std::vector<ShiftedFrame>& frames, const Window& region,
                                       const SmallTargetParams& p, double scale_16bit,
                                       const std::optional<Window>& bank_window, const CuePrior* prior) {
  // With a prior, blobs seed at its centre thresholds and those it does not admit are dropped
  // before the bank's "nothing found" test.
  const auto drop_unadmitted = [&](std::vector<SmallBlob>& blobs, std::size_t first, bool bank) {
    if (!prior) return;
    blobs.erase(std::remove_if(blobs.begin() + static_cast<std::ptrdiff_t>(first), blobs.end(),
                               [&](const SmallBlob& b) { return !prior_admits(*prior, b, bank); }),
                blobs.end());
  };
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
  thread_local Work w;
  cv::Mat1f& acc = w.acc.m;
  res.frames_used = use;
  // The rate bank (step 5): frames in consecutive groups, each placed at its mean time.
  const RateBankParams& bank = p.rate_bank;
  const int groups = std::min(bank.groups, use);
  bool banked = bank.max_px_s > 0 && groups >= 2;
  std::vector<double> tg(static_cast<std::size_t>(std::max(groups, 0)), 0.0);
  if (banked) {
    bool timed = false;
    for (int g = 0; g < groups; ++g) {
      const int k0 = g * use / groups, k1 = (g + 1) * use / groups;
      for (int k = k0; k < k1; ++k) tg[g] += frames[k].dt_s / (k1 - k0);
      timed = timed || tg[g] != 0;
    }
    banked = timed;  // frames without times: no motion can be placed
  }
  const int m = banked ? rate_bank_margin_px(p) : 0;
  if (m > n) throw std::invalid_argument("small target: the rate bank's largest motion over the window exceeds noise_half_px");

  // 2-3. Band-pass: the matched Gaussian minus the wider background Gaussian (a difference of
  // Gaussians: a point target keeps most of its peak, the sky's texture and gradients and the
  // horizon's step far less), over the region grown by the noise half-size: only the part the
  // noise square needs is filtered.
  const int e0 = pad - n;  // e(0, 0) is acc(e0, e0)
  const cv::Rect inner(e0, e0, region.width + 2 * n, region.height + 2 * n);
  cv::Mat1f& e = w.e.m;
  // With the bank, 8-bit frames are summed per group first (kept for step 5) and the groups added.
  const bool group_sums = banked && frames[0].image.depth() == CV_8U;
  if (!group_sums) {
    accumulate_frames(frames, 0, use, use, padded, scale_16bit, w);
  } else {
    w.group_sum16.resize(static_cast<std::size_t>(groups));
    for (int g = 0; g < groups; ++g) {
      accumulate_frames(frames, g * use / groups, (g + 1) * use / groups, use, padded, scale_16bit, w, false);
      w.sum16.m.copyTo(w.group_sum16[g].fit(padded.size()));  // the integer sum accumulate_frames left
    }
    cv::Mat_<uint16_t>& total = w.sum16.m;
    for (int g = 0; g + 1 < groups; ++g) total += w.group_sum16[g].m;  // the last group's sum is in it already
    total.convertTo(acc, CV_32F, 1.0 / use);  // acc: padded's size already (accumulate_frames)
  }
  band_pass(acc, inner, p, w, w.e);

  // 4. z = residual / local RMS of the residual on the annulus between the guard and n (full
  // resolution: a 4 x 4 block estimate let the target's own residual into its neighbours' noise,
  // 16 -> 12 z at 1.5 km, and lost 9 % of the NRC detections).
  // The two box sums (outer square minus guard square) from one integral image: every box of a
  // core pixel lies inside e, so no border rule is involved.
  cv::Mat1f& e2 = w.e2.fit(e.size());
  cv::multiply(e, e, e2);
  cv::Mat1d& in = w.integral.fit(cv::Size(e.cols + 1, e.rows + 1));
  cv::integral(e2, in, CV_64F);
  const double ring_count = static_cast<double>((2 * n + 1) * (2 * n + 1) - (2 * g + 1) * (2 * g + 1));
  // The annulus's four sides: above and below the guard (full width), left and right of it (the
  // guard's rows).
  const bool sides = p.noise_estimate == NoiseEstimate::SideMedian;
  const double inv_long = 1.0 / static_cast<double>((n - g) * (2 * n + 1));
  const double inv_short = 1.0 / static_cast<double>((2 * g + 1) * (n - g));
  const double min_var = p.min_noise * p.min_noise;
  res.z.create(region.height, region.width);
  std::vector<float>& rms_sample = w.rms_sample;  // kept per thread, like the images
  rms_sample.clear();
  w.rms.fit(cv::Size(region.width, region.height));
  for (int r = 0; r < region.height; ++r) {
    // Core pixel (r, c) is e(r + n, c + n): outer rows r .. r + 2n, guard rows r + n - g .. r + n + g.
    const double* o0 = in.ptr<double>(r);
    const double* o1 = in.ptr<double>(r + 2 * n + 1);
    const double* i0 = in.ptr<double>(r + n - g);
    const double* i1 = in.ptr<double>(r + n + g + 1);
    const float* er = e.ptr<float>(r + n) + n;
    float* zr = res.z.ptr<float>(r);
    float* rr = w.rms.m.ptr<float>(r);
    // The whole annulus's mean square at core column c.
    const auto ring_var = [&](int c) {
      const double outer = o1[c + 2 * n + 1] - o0[c + 2 * n + 1] - o1[c] + o0[c];
      const double guard = i1[c + n + g + 1] - i0[c + n + g + 1] - i1[c + n - g] + i0[c + n - g];
      return (outer - guard) / ring_count;
    };
    if (!sides) {
      for (int c = 0; c < region.width; ++c) {  // vectorised (-O3)
        const double var = ring_var(c);
        rr[c] = static_cast<float>(std::sqrt(var > min_var ? var : min_var));
        zr[c] = er[c] / rr[c];
      }
    } else {
      side_median_rms_row(o0, o1, i0, i1, n, g, inv_long, inv_short, min_var, rr, region.width);
      divide_row(er, rr, zr, region.width);
    }
    if ((r & 3) == 0)
      for (int c = 0; c < region.width; c += 4) rms_sample.push_back(rr[c]);
  }
  if (!rms_sample.empty()) {
    auto mid = rms_sample.begin() + rms_sample.size() / 2;
    std::nth_element(rms_sample.begin(), mid, rms_sample.end());
    res.noise_dn = *mid;
  }
  {
    double zmin = 0, zmax = 0;
    cv::minMaxLoc(res.z, &zmin, &zmax);
    res.max_abs_z = std::max(zmax, -zmin);
    find_blobs(res.z, zmin, zmax, prior ? prior->centre_z : p.detect_z, p.extend_z, use, w, res.blobs);
    drop_unadmitted(res.blobs, 0, false);
  }

  // 5. The rate bank, when the integration at the given shifts finds nothing: the frames in
  // `groups` consecutive groups, each group's band-pass (the filter is linear: the band-pass of
  // a sum is the sum of the band-passes, so the integration above is their sum), and per motion v
  // of the grid the groups summed at v times their mean time before the reference. The noise of
  // that sum is the mean of the groups' local variances along the same track (the integration's
  // variance at the shifted pixels: sensor noise is the same, the sky's texture only averages
  // further); a structure the integration saw beside a clean pixel (the horizon) is not moved onto
  // that pixel's noise. A pixel's statistic is its largest (and smallest) z over the motions,
  // seeded at bank_detect_z.
  // The part of the region the bank searches (region coordinates).
  const cv::Rect bw = !bank_window ? cv::Rect(0, 0, region.width, region.height)
                                   : cv::Rect(bank_window->x - region.x, bank_window->y - region.y, bank_window->width,
                                              bank_window->height) & cv::Rect(0, 0, region.width, region.height);
  if (res.blobs.empty() && banked && !bw.empty()) {
    // The groups' band-passes over that part grown by the largest motion; the last is the
    // integration's minus the others (linearity).
    w.group_e.resize(static_cast<std::size_t>(groups));
    const cv::Rect grown(n - m + bw.x, n - m + bw.y, bw.width + 2 * m, bw.height + 2 * m);  // in e
    const cv::Rect gread(region.x + bw.x - m - blur, region.y + bw.y - m - blur, grown.width + 2 * blur, grown.height + 2 * blur);
    for (int g = 0; g + 1 < groups; ++g) {
      if (group_sums) {
        w.group_sum16[g].m(gread - padded.tl()).convertTo(w.acc.fit(gread.size()), CV_32F, 1.0 / use);
      } else {
        accumulate_frames(frames, g * use / groups, (g + 1) * use / groups, use, gread, scale_16bit, w);
      }
      band_pass(acc, cv::Rect(blur, blur, grown.width, grown.height), p, w, w.group_e[g]);
    }
    cv::Mat1f& last = w.group_e[groups - 1].fit(grown.size());
    e(grown).copyTo(last);
    for (int g = 0; g + 1 < groups; ++g) last -= w.group_e[g].m;
    const std::vector<Eigen::Vector2d> rates = rate_hypotheses(bank);
    res.hypotheses = static_cast<int>(rates.size());
    // Each group's residual over the integration's local RMS at its own pixel, over the region
    // grown by the largest motion (the RMS beyond the region: its border's, replicated).
    // (BORDER_ISOLATED: w.rms is a view into a larger store, whose other pixels are not its border)
    cv::Mat1f& rms_pad = w.bank_var.fit(cv::Size(w.rms.m.cols + 2 * m, w.rms.m.rows + 2 * m));
    cv::copyMakeBorder(w.rms.m, rms_pad, m, m, m, m, cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
    rms_pad = rms_pad(cv::Rect(bw.x, bw.y, bw.width + 2 * m, bw.height + 2 * m));
    w.group_z.resize(static_cast<std::size_t>(groups));
    cv::divide(1.0, rms_pad, w.bank_inv.fit(rms_pad.size()));
    for (int g = 0; g < groups; ++g) cv::multiply(w.group_e[g].m, w.bank_inv.m, w.group_z[g].fit(rms_pad.size()));
    cv::Mat1f& zmax = w.bank_z.fit(cv::Size(bw.width, bw.height));
    cv::Mat1f& zmin = w.bank_zmin.fit(cv::Size(bw.width, bw.height));
    zmax.setTo(0.0f);
    zmin.setTo(0.0f);
    float* re = w.bank_row.fit(cv::Size(bw.width, 1)).ptr<float>(0);
    std::vector<std::vector<cv::Point>> shifts(rates.size(), std::vector<cv::Point>(static_cast<std::size_t>(groups)));
    for (std::size_t h = 0; h < rates.size(); ++h)
      for (int g = 0; g < groups; ++g)
        shifts[h][g] = cv::Point(static_cast<int>(std::lround(rates[h].x() * tg[g])), static_cast<int>(std::lround(rates[h].y() * tg[g])));
    auto group_row = [&](int g, int r, const cv::Point& d) { return w.group_z[g].m.ptr<float>(r + m + d.y) + m + d.x; };
    for (std::size_t h = 0; h < rates.size(); ++h) {
      const std::vector<cv::Point>& d = shifts[h];
      for (int r = 0; r < bw.height; ++r) {
        const float* z0 = group_row(0, r, d[0]);
        const float* z1 = group_row(1, r, d[1]);
        float* hi = zmax.ptr<float>(r);
        float* lo = zmin.ptr<float>(r);
        if (groups == 4) {  // the deployed count in one pass (vectorised, -O3)
          bank_row4(z0, z1, group_row(2, r, d[2]), group_row(3, r, d[3]), hi, lo, bw.width);
          continue;
        }
        for (int c = 0; c < bw.width; ++c) re[c] = z0[c] + z1[c];  // vectorised (-O3)
        for (int g = 2; g < groups; ++g) {
          const float* zg = group_row(g, r, d[g]);
          for (int c = 0; c < bw.width; ++c) re[c] += zg[c];
        }
        for (int c = 0; c < bw.width; ++c) {
          hi[c] = std::max(hi[c], re[c]);
          lo[c] = std::min(lo[c], re[c]);
        }
      }
    }
    double a = 0, b = 0, lo = 0, hi = 0;
    cv::minMaxLoc(zmax, &a, &hi);
    cv::minMaxLoc(zmin, &lo, &b);
    res.bank_max_z = std::max(hi, -lo);
    const double seed = prior ? prior->bank_centre_z : bank.detect_z > 0 ? bank.detect_z : bank_detect_z(p.detect_z, rates.size());
    const std::size_t first = res.blobs.size();
    find_blobs(zmax, 0, hi, seed, p.extend_z, use, w, res.blobs, +1);
    find_blobs(zmin, lo, 0, seed, p.extend_z, use, w, res.blobs, -1);
    const Eigen::Vector2d off(bw.x, bw.y);
    // Each blob's motion: the one with the largest |z| at its peak pixel.
    for (std::size_t i = first; i < res.blobs.size(); ++i) {
      SmallBlob& sb = res.blobs[i];
      const cv::Point q(static_cast<int>(std::lround(sb.peak_at.x())), static_cast<int>(std::lround(sb.peak_at.y())));
      sb.peak_at += off;  // into region coordinates
      sb.blob.centroid += off;
      sb.blob.bbox += cv::Point(bw.x, bw.y);
      double best = -std::numeric_limits<double>::infinity();
      std::size_t sb_h = 0;
      for (std::size_t h = 0; h < rates.size(); ++h) {
        double zh = 0;
        for (int g = 0; g < groups; ++g) zh += group_row(g, q.y, shifts[h][g])[q.x];
        if (sb.peak_z < 0) zh = -zh;
        if (zh > best) best = zh, sb.rate_px_s = rates[h], sb_h = h;
      }
      // Its centroid: the winning motion's |z|-weighted mean over the 3 x 3 pixels at the peak
      // (the blob of the largest-z map spreads along the track, where the slower motions score).
      double sw = 0, sx = 0, sy = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int y = q.y + dy, x = q.x + dx;
          if (y < 0 || x < 0 || y >= bw.height || x >= bw.width) continue;
          double zh = 0;
          for (int g = 0; g < groups; ++g) zh += group_row(g, y, shifts[sb_h][g])[x];
          zh = sb.peak_z < 0 ? -zh : zh;
          if (zh <= 0) continue;
          sw += zh, sx += zh * x, sy += zh * y;
        }
      if (sw > 0) sb.blob.centroid = Eigen::Vector2d(sx / sw, sy / sw) + off;
    }
    drop_unadmitted(res.blobs, first, true);
  }
  std::sort(res.blobs.begin(), res.blobs.end(),
            [](const SmallBlob& x, const SmallBlob& y) { return std::abs(x.peak_z) > std::abs(y.peak_z); });
  return res;
}

}  // namespace dsaa::vision
