// Small-target detection for intruders a few pixels across (issue 13: a VLA head-on at 3 km is
// about 1 px of area in the panchromatic camera, 15 DN of signal in 1.9 DN of pixel noise): the
// edge detector of thesis 6.1 needs an extended, high-contrast silhouette; a point target needs a
// detector matched to the optics and integration over the frames the camera gives between cues.
//
//  1. Multi-frame integration: the region is read from up to N frames, each shifted by where the
//     cued line of sight lies in that frame (the own-ship's rotation between the frames and the
//     line of sight's own rate, computed by the caller), and averaged. Sensor noise falls by
//     sqrt(N); the target and the sky, both fixed to their directions, stay put.
//  2. Band-pass: a Gaussian matched to the optics' blur and the target's size, minus a wider
//     Gaussian (the local background): a difference of Gaussians, close to a scale-normalised
//     Laplacian of Gaussian. A point target keeps most of its peak; the sky's texture, its
//     gradients and the horizon's step (all broader than the target) keep far less.
//  3. Detection statistic: that residual over its local RMS (a square annulus around the pixel,
//     so the target does not raise its own noise estimate): where the texture is strong the
//     threshold rises with it. A pixel with |z| >= detect_z seeds a blob, grown over
//     |z| >= extend_z pixels of the same sign (brighter or darker than the sky).
// Measured on rendered skies (docs/eo_detection.md, "Small targets"): the sector-mean background
// first tried here left the texture's 14-28 px cells as compact blobs with |z| 8-9 in every
// 200 x 200 region; the difference of Gaussians keeps the largest |z| of target-free regions
// near 5.
#pragma once

#include <Eigen/Dense>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "dsaa/vision/labeling.hpp"
#include "dsaa/vision/search_window.hpp"

namespace dsaa::vision {

/// How step 3 estimates a pixel's local noise from the annulus around it.
enum class NoiseEstimate {
  Ring,        // the mean square of the whole annulus
  SideMedian,  // the median of its four sides' mean squares (above, below, left, right of the guard):
               // a straight structure near the pixel (the horizon's step) fills one or two sides and
               // leaves the median to the others
};

/// Step 5, the rate bank (track-before-detect over a few motions): when the integration at the
/// caller's shifts (its line-of-sight rate, zero for a radar-only cue) finds nothing, the frames are
/// integrated again along each image-plane motion of a grid, and a pixel's statistic is the
/// largest |z| over the motions, seeded at bank_detect_z.
struct RateBankParams {
  double max_px_s = 0;    // [px/s] largest motion of the grid (in the image, relative to the caller's
                          //        shifts); 0 = off
  double step_px_s = 2.5; // [px/s] grid step along u and v
  int groups = 4;         // [-] consecutive groups of frames, each placed at its mean time
  double k_sigma = 0;     // [-] the detector runs the bank over the cue's k-sigma box only (plus half the
                          //     largest intruder); 0 = the whole search region
  double detect_z = 0;    // [-] the bank's seed threshold (the detector lowers it for a small region as it
                          //     does detect_z); 0 = bank_detect_z(detect_z, motions)
};

/// The grid's motions: step_px_s * (i, j) for integer i, j, 0 < |(i, j)| * step <= max_px_s.
std::vector<Eigen::Vector2d> rate_hypotheses(const RateBankParams& b);

/// The bank's seed threshold for a region whose single-hypothesis threshold is region_z:
/// sqrt(region_z^2 + 2 ln(1 + hypotheses)), the hypotheses counted as independent trials (they are
/// correlated, so the false-alarm chance per region stays at or below the region's).
double bank_detect_z(double region_z, std::size_t hypotheses);

struct SmallTargetParams {
  double max_span_px = 0;          // [px] the detector uses this stage when the smallest expected
                                   //      intruder span at the cue range is below it; 0 = never
  double filter_sigma_px = 1.0;    // [px] matched Gaussian (PSF 0.7 px plus the target's size)
  double background_sigma_px = 2.0;  // [px] the wider Gaussian subtracted as background
  int guard_half_px = 3;           // [px] half-size of the square left out of the noise estimate
  int noise_half_px = 16;          // [px] half-size of the local noise square
  NoiseEstimate noise_estimate = NoiseEstimate::Ring;  // the annulus as a whole, or the median of its sides
  double detect_z = 6.0;           // [-] a blob needs a pixel this many local RMS from background
  double extend_z = 3.0;           // [-] pixels of a blob (hysteresis)
  int max_frames = 8;              // [-] frames integrated, the reference included
  double integration_window_s = 0.8;  // [s] frames this much older than the reference at most
  double min_noise = 0.02;         // [8-bit DN] floor of the local RMS (a noiseless synthetic sky); the
                                   //     residual of 2 DN white noise over 16 frames is 0.1 DN
  double fallback_extra_z = 0.5;   // [-] the detector's fallback look (the reference frame alone,
                                   //     when the integration finds nothing) needs detect_z plus this
  double fallback_max_range_m = 0; // [m] ... and runs only for cues this close (0: any range); after the
                                   //     rate bank, over the bank's window only
  double reference_area_px = 0;    // [px^2] region area detect_z is set for: a smaller region seeds at
                                   //     region_detect_z (the same false-alarm chance per region); 0 = off
  double min_detect_z = 0;         // [-] ... but never below this
  RateBankParams rate_bank;        // step 5 (off by default)
  bool cue_prior = false;          // the seed threshold follows the cue's prior (CuePrior): lower near the
                                   //     cue, higher far from it, the same false-alarm chance per region
};

/// [px] how far the rate bank reads beyond the region (its largest motion over the integration
/// window), 0 when it is off: the caller's frames must cover the region grown by this plus the
/// filters' pad (as far as the noise square already reads, nothing more).
int rate_bank_margin_px(const SmallTargetParams& p);

/// The seed threshold for a region of `area_px` pixels: detect_z at reference_area_px and above;
/// below it sqrt(detect_z^2 + 2 ln(area_px / reference_area_px)), the threshold whose Gaussian
/// tail gives a region of that many independent pixels the false-alarm chance detect_z gives the
/// reference area, bounded below by min_detect_z (and by extend_z).
double region_detect_z(const SmallTargetParams& p, double area_px);

/// The cue as a prior on where the target lies (`small_target.cue_prior`): a blob is kept only when
/// its peak |z| reaches sqrt(centre_z^2 + d^2), d the Mahalanobis distance of its peak pixel to the
/// cue. That is the likelihood-ratio test of a target at z with a Gaussian prior on its position
/// (z^2/2 - d^2/2 >= a constant), the same rule that chooses among the candidates. Its false-alarm
/// chance per region, sum over the pixels of Q(sqrt(centre_z^2 + d^2)) <= Q(centre_z) 2 pi sqrt(det
/// cov), is that of a region of prior_area_px pixels: centre_z = region_detect_z of that area, the
/// false-alarm chance detect_z gives reference_area_px.
struct SmallBlob;

struct CuePrior {
  Eigen::Vector2d uv{0, 0};                       // [px] the cue, region coordinates
  Eigen::Matrix2d info = Eigen::Matrix2d::Zero(); // [1/px^2] inverse of the cue's pixel covariance
  double centre_z = 0;                            // [-] the integration's seed threshold at the cue
  double bank_centre_z = 0;                       // [-] the rate bank's
};

/// [px^2] the prior's effective area, 2 pi sqrt(det cov_px) (the sum of exp(-d^2/2) over the plane).
double prior_area_px(const Eigen::Matrix2d& cov_px);

/// The prior for a cue at `uv` (region coordinates) with pixel covariance `cov_px`: centre_z =
/// region_detect_z(p, prior_area_px) (and the bank's alike from `bank_z` at the reference area),
/// never above the region's own threshold (`region_z`, `bank_region_z`): a prior wider than the region
/// is the region's own law.
CuePrior make_cue_prior(const SmallTargetParams& p, const Eigen::Vector2d& uv, const Eigen::Matrix2d& cov_px,
                        double region_z, double bank_z, double bank_region_z);

/// Whether `b` passes the prior's seed threshold (the bank's when `bank`).
bool prior_admits(const CuePrior& prior, const SmallBlob& b, bool bank);

/// One frame's pixels and where the reference frame's region lies in it.
struct ShiftedFrame {
  cv::Mat image;                    // CV_8UC1 or CV_16UC1 (16-bit scaled by scale_16bit)
  cv::Point origin{0, 0};           // [px] full-frame pixel of image(0, 0)
  cv::Point shift{0, 0};            // [px] reference pixel (x, y) is (x + shift.x, y + shift.y) here
  double dt_s = 0;                  // [s] the frame's time minus the reference's (<= 0; the rate bank)
};

struct SmallBlob {
  Blob blob;                         // region coordinates; weight = sum of |z|
  double peak_z = 0;                 // [-] signed: > 0 brighter than the background
  double elongation = 1;             // [-] sqrt of the ratio of the |z|-weighted second moments
  double axis_rad = 0;               // [rad] direction of the major axis in the image (u right, v down)
  double length_px = 0;              // [px] extent along the major axis
  int frames = 1;                    // frames integrated where it was found
  Eigen::Vector2d rate_px_s{0, 0};   // [px/s] the rate bank's motion that found it (0: the given shifts)
  Eigen::Vector2d peak_at{0, 0};     // [px] region pixel of its largest |z|
};

struct SmallTargetResult {
  cv::Mat1f z;                       // signed statistic over the region (region coordinates)
  std::vector<SmallBlob> blobs;      // strongest first (|peak_z|)
  int frames_used = 0;
  double noise_dn = 0;               // [8-bit DN] median local RMS over the region
  double max_abs_z = 0;              // [-] the largest |z| over the region
  int hypotheses = 0;                // the rate bank's motions tried (0: it did not run)
  double bank_max_z = 0;             // [-] the largest |z| over them and the region
};

/// Runs steps 1-5 over `region` (reference-frame pixel coordinates); the rate bank (step 5) over
/// `bank_window` only (reference-frame coordinates, clipped to the region; none: the whole region);
/// with `prior`, blobs seed at its centre thresholds and are kept by prior_admits (so the bank runs
/// when the integration finds nothing the prior admits). Frames whose shifted region
/// leaves their image are read with the border replicated; frames[0] is the reference. Throws
/// std::invalid_argument for an empty region, no frame or a pixel type other than 8/16-bit.
SmallTargetResult detect_small_targets(const std::vector<ShiftedFrame>& frames, const Window& region,
                                       const SmallTargetParams& p, double scale_16bit,
                                       const std::optional<Window>& bank_window = std::nullopt,
                                       const CuePrior* prior = nullptr);

}  // namespace dsaa::vision
