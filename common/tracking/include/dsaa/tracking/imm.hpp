// Interacting Multiple Model estimator (Blom & Bar-Shalom 1988; Bar-Shalom, Li & Kirubarajan
// 2001, 11.6.6; Stone Soup's IMMPredictor / IMMUpdater): the predictor and updater roles for a
// set of M motion models on the same 9-state (docs/fusion.md, "Dynamics: IMM").
//
// The mode switches as a continuous-time Markov chain: mode i is left at rate 1 / sojourn_i,
// towards each other mode equally, so over dt the switching probabilities are
// Pi(dt) = exp(Lambda dt) (computed by uniformisation: every term is non-negative, no
// cancellation). One IMM cycle from a posterior to a detection at t:
//   mixing     c_j = sum_i Pi_ij mu_i,  mu_i|j = Pi_ij mu_i / c_j,
//              x0_j = sum_i mu_i|j x_i,  P0_j = sum_i mu_i|j (P_i + (x_i - x0_j)(x_i - x0_j)^T)
//   predict    each mode with its own model from (x0_j, P0_j) (Predictor: own-ship input too)
//   update     each mode's EKF update with its own innovation; likelihood
//              L_j = N(nu_j; 0, S_j), mu_j ∝ c_j L_j
//   output     the moment-matched Gaussian of the modes (what gates, reports and cues use).
// With one model there is no mixing: predict and update are that model's EKF steps exactly.
// A prediction to t (a report, a gate) mixes from the posterior the same way and changes
// nothing, so re-running the detections in time order (TrackFilter's late-measurement path)
// gives the in-order result.
#pragma once

#include "dsaa/tracking/ekf.hpp"

#include <vector>

namespace dsaa::tracking {

constexpr int kMaxModes = 8;
/// Mode-by-mode matrices (switching probabilities), fixed capacity: no allocation per step.
using ModeMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxModes, kMaxModes>;

/// An estimate under the model set: per-mode Gaussians (empty with a single model), the mode
/// probabilities, and their moment-matched combination.
struct ImmState {
  GaussianState combined;
  std::vector<GaussianState> modes;
  std::vector<double> mu;  // mode probabilities, sum 1 ({1} with a single model)

  int64_t t_ns() const { return combined.t_ns; }
  const GaussianState& mode(std::size_t i) const { return modes.empty() ? combined : modes[i]; }
};

class Imm {
 public:
  /// A single model: the plain EKF.
  explicit Imm(const MotionModel& model);
  /// models[i] (not owned, must outlive this; at most kMaxModes) with its mean sojourn time [s]
  /// and the initial probability of a new track (normalised). Throws std::invalid_argument on
  /// bad values.
  Imm(std::vector<const MotionModel*> models, std::vector<double> mean_sojourn_s, std::vector<double> initial_mu);

  std::size_t size() const { return models_.size(); }
  const MotionModel& model(std::size_t i) const { return *models_[i]; }

  /// The same Gaussian in every mode, with the initial mode probabilities.
  ImmState initial(const GaussianState& s) const;
  /// Mixing and every mode's prediction to t >= s.t_ns (t == s.t_ns: s unchanged).
  ImmState predict(const ImmState& s, int64_t t_ns, const NavHistory& nav) const;
  /// The combined predicted position and its covariance only (gating).
  void predict_position(const ImmState& s, int64_t t_ns, const NavHistory& nav, Vec3& p, Mat3& P_pos) const;
  /// Updates the prediction `prior` (at d's time) with d: each mode with its own innovation
  /// (a single model reuses `gated`, the innovation against prior.combined, when given).
  /// Fails with the reason when no mode has a valid innovation.
  Status update(const ImmState& prior, const Detection& d, const AttitudeFrame& f, ImmState& out,
                const Innovation* gated = nullptr) const;
  /// Switching probabilities over dt: element (i, j) is P(mode j at t + dt | mode i at t).
  ModeMatrix switching(double dt_s) const;
  /// With the floor on, every updated mode gets apply_attitude_floor with the detection's
  /// attitude (TrackerConfig::attitude_floor).
  void set_attitude_floor(bool on) { attitude_floor_ = on; }
  /// A detection's range rate (Detection::has_range_rate) is fused after its position in every
  /// mode (Updater::update_range_rate with this 1-dof gate) and enters the mode likelihood.
  void set_range_rate_gate(double d2) { range_rate_gate_d2_ = d2; }
  bool attitude_floor() const { return attitude_floor_; }
  /// Every mode's Predictor::set_angle_walk_psd.
  void set_angle_walk_psd(double psd_rad2ps) {
    for (Predictor& p : predictors_) p.set_angle_walk_psd(psd_rad2ps);
  }

 private:
  /// What follows a detection's position update in every mode: its range rate, then the
  /// attitude floor. Returns the range rate's log-likelihood (0 when none was fused).
  double after_position_update(GaussianState& s, const Detection& d, const AttitudeFrame& f) const;
  /// Moment-matched Gaussian of the modes with weights w.
  static GaussianState combine(const std::vector<GaussianState>& modes, const std::vector<double>& w);

  std::vector<const MotionModel*> models_;
  std::vector<Predictor> predictors_;
  ModeMatrix generator_;  // Lambda: rows sum to 0
  std::vector<double> mu0_;
  bool attitude_floor_ = false;
  double range_rate_gate_d2_ = 10.83;  // chi2(0.999, 1)
};

}  // namespace dsaa::tracking
