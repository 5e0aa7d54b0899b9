// The extended Kalman filter steps (Stone Soup "predictor" and "updater" roles) and the
// chi-square gate.
#pragma once

#include "dsaa/tracking/measurement_model.hpp"
#include "dsaa/tracking/motion_model.hpp"
#include "dsaa/tracking/nav_history.hpp"

namespace dsaa::tracking {

/// Predicts the relative state to t: x <- F x + [dp; dv; 0] (own-ship known input from the
/// navigation history), P <- F P F^T + Q. t earlier than the state time is refused (use the
/// out-of-sequence path in Track).
class Predictor {
 public:
  explicit Predictor(const MotionModel& model) : model_(&model) {}
  GaussianState predict(const GaussianState& s, int64_t t_ns, const NavHistory& nav) const;
  /// Only the position and its 3x3 covariance of predict() (what gating needs), cheaper.
  void predict_position(const GaussianState& s, int64_t t_ns, const NavHistory& nav, Vec3& p, Mat3& P_pos) const;
  const MotionModel& model() const { return *model_; }
  /// The navigation heading's slow drift (a Gauss-Markov error of PSD 2 sigma^2 / tau [rad^2/s],
  /// TrackerConfig::heading_drift_*) turns the scene the sensors see about the down axis: the
  /// position seen through that heading walks horizontally across the line of sight, adding
  /// psd dt g g^T, g = (-p_E, p_N, 0), to the predicted position covariance (p at the start).
  void set_angle_walk_psd(double psd_rad2ps) { angle_walk_psd_ = psd_rad2ps; }

 private:
  Mat3 angle_walk(const Vec3& p, double dt) const;  // the walk's position covariance over dt
  const MotionModel* model_;
  double angle_walk_psd_ = 0;
};

/// Innovation of one detection against a predicted state.
struct Innovation {
  MeasVec nu;      // z - h(x)
  MeasMat S;       // H P H^T + R_eff
  MeasJac9 H;      // d h / d x
  double d2 = 0;   // nu^T S^-1 nu
  bool valid = false;
  std::string reason;  // when !valid
};

class Updater {
 public:
  /// Innovation of d against the predicted state `pred` (same time as d), attitude att.
  static Innovation innovate(const GaussianState& pred, const Detection& d, const Attitude& att);
  /// Same with the attitude's DCM precomputed (one per sample time, shared by all tracks).
  static Innovation innovate(const GaussianState& pred, const Detection& d, const AttitudeFrame& f);
  /// Same from the predicted position and its covariance only.
  static Innovation innovate(const Vec3& p, const Mat3& P_pos, const Detection& d, const AttitudeFrame& f);
  /// Kalman update in Joseph form.
  static GaussianState update(const GaussianState& pred, const Innovation& inn);
  /// The scalar range-rate update h(x) = p . v / |p| (positive opening; H = [(v - h u) / |p|,
  /// u, 0] with u = p / |p|), Joseph form, after the position update of the same plot (the
  /// components are independent, so sequential = joint). Skipped (s unchanged, false) when
  /// |p| is ~0 or the innovation fails the chi-square gate of `gate_d2` (1 dof); `loglik` gets
  /// the Gaussian log-likelihood of the innovation when applied (0 when skipped).
  static bool update_range_rate(GaussianState& s, double range_rate_mps, double var, double gate_d2,
                                double* loglik = nullptr);
};

/// The attitude floor (docs/fusion.md, "Attitude error is not white"): the navigation's attitude
/// error is mostly bias and slow drift, common to every measurement a track receives, so no
/// number of updates can place the intruder across the line of sight better than it does. Raises
/// the position covariance, along each eigenvector of A = sum_k g_k g_k^T (g_k = the position
/// displacement that attitude axis k's sigma, f.att.sigma_rad(k), makes at s's position), to at
/// least A's eigenvalue there. Adds only positive semi-definite terms to the position block.
void apply_attitude_floor(GaussianState& s, const AttitudeFrame& f);

/// The correlated attitude error added to an estimate made through the navigation attitude
/// (TrackerConfig::heading_white_sigma_deg, docs/fusion.md "Heading split"): the
/// filter's state is the intruder as the sensors see it through the navigation attitude, so
/// against the truth it is off by the rotation that attitude error makes: for each axis k,
/// g_k = sigma_k C^T dC_k [p; v] (position and velocity turned together). Adds sum_k g_k g_k^T
/// to the position-velocity block of s.P.
void add_attitude_error(GaussianState& s, const AttitudeFrame& f, const Vec3& sigma_rad);

/// Chi-square gate: accepted when d2 <= chi2_quantile(probability, dim).
class ChiSquareGate {
 public:
  explicit ChiSquareGate(double probability = 0.997);
  double threshold(int dim) const { return thr_[dim]; }
  bool accepts(const Innovation& inn) const { return inn.valid && inn.d2 <= thr_[inn.nu.size()]; }
  double probability() const { return p_; }

 private:
  double p_;
  double thr_[kMaxMeasDim + 1];
};

}  // namespace dsaa::tracking
