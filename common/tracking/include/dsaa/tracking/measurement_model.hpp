// Measurement models (Stone Soup "measurement model" role). Both sensors measure the line of
// sight in BRF: the radar range, azimuth and elevation; the EO system azimuth and elevation
// only, so a track can be updated from angles alone (thesis 2.2.1).
//
//   h(x) = rae(M321(heading, pitch, roll) * p_rel_ned)    rows selected per model
//
// The measurement is thus related to the NED state through the navigation attitude; the
// attitude's own error enters as extra measurement noise (thesis 2.2.1):
//   R_eff = R + J_att Sigma_att J_att^T,  J_att = d h / d (heading, pitch, roll).
#pragma once

#include <limits>

#include <cmath>

#include "dsaa/tracking/types.hpp"

namespace dsaa::tracking {

/// An attitude with its DCM (NED -> BRF, M321) and the DCM's partial derivatives, computed once
/// per sample time and shared by every track a detection is compared with, so the
/// trigonometry is not repeated per plot-track pair.
struct AttitudeFrame {
  Attitude att;
  Mat3 c = Mat3::Identity();  // M321(heading, pitch, roll)
  Mat3 dc[3];                 // d c / d heading, d c / d pitch, d c / d roll
  AttitudeFrame() = default;
  explicit AttitudeFrame(const Attitude& a);
};

class MeasurementModel {
 public:
  virtual ~MeasurementModel() = default;
  virtual int dim() const = 0;
  virtual Sensor sensor() const = 0;
  virtual const char* name() const = 0;
  /// Which components of (range, azimuth, elevation) this model measures.
  virtual bool measures_range() const = 0;

  /// Predicted measurement for relative NED position p at attitude att.
  MeasVec predict(const Vec3& p_ned, const Attitude& att) const;
  /// d h / d p_ned (dim x 3).
  MeasJac3 jacobian_position(const Vec3& p_ned, const Attitude& att) const;
  /// d h / d (heading, pitch, roll) (dim x 3), analytic.
  MeasJac3 jacobian_attitude(const Vec3& p_ned, const Attitude& att) const;
  /// R + J_att diag(sigma_att^2) J_att^T.
  MeasMat inflated_noise(const MeasMat& R, const Vec3& p_ned, const Attitude& att) const;
  /// predict(), jacobian_position() and inflated_noise() in one pass with a precomputed frame.
  void linearise(const Vec3& p_ned, const AttitudeFrame& f, const MeasMat& R, MeasVec& zhat, MeasJac3& hp,
                 MeasMat& r_eff) const;
  /// z - zhat with the azimuth wrapped to [-pi, pi).
  MeasVec residual(const MeasVec& z, const MeasVec& zhat) const;
  /// Index of azimuth in the measurement vector.
  int azimuth_index() const { return measures_range() ? 1 : 0; }

 private:
  MeasVec select(const Vec3& rae) const;
};

/// Radar: z = (range [m], azimuth [rad], elevation [rad]) in BRF.
class RadarModel final : public MeasurementModel {
 public:
  int dim() const override { return 3; }
  Sensor sensor() const override { return Sensor::Radar; }
  const char* name() const override { return "radar"; }
  bool measures_range() const override { return true; }
};

/// EO camera answer: z = (azimuth [rad], elevation [rad]) in BRF.
class EoModel final : public MeasurementModel {
 public:
  int dim() const override { return 2; }
  Sensor sensor() const override { return Sensor::Eo; }
  const char* name() const override { return "eo"; }
  bool measures_range() const override { return false; }
};

const RadarModel& radar_model();
const EoModel& eo_model();

/// A measurement carries its own model and covariance, so radar and EO fuse the same way.
struct Detection {
  const MeasurementModel* model = nullptr;
  int64_t t_ns = 0;        // [ns] sample time
  MeasVec z;               // as the model defines it
  MeasMat R;               // sensor noise covariance (before attitude inflation)
  uint64_t source_id = 0;  // radar plot id / EO request id
  uint32_t cue_track_id = 0;  // EO: the track that cued it (0 for radar)
  // Radar: the Doppler range rate fused after the position (Updater::update_range_rate);
  // NaN when the plot has none or TrackerConfig::fuse_range_rate is off.
  double range_rate_mps = std::numeric_limits<double>::quiet_NaN();
  double range_rate_var = std::numeric_limits<double>::quiet_NaN();  // [m^2/s^2]
  bool has_range_rate() const { return std::isfinite(range_rate_mps) && range_rate_var > 0; }
};

Detection make_radar_detection(int64_t t_ns, double range_m, double az_rad, double el_rad, double range_sigma_m,
                               double az_sigma_rad, double el_sigma_rad, uint64_t plot_id = 0);
Detection make_eo_detection(int64_t t_ns, double az_rad, double el_rad, const Eigen::Matrix2d& cov_rad2,
                            uint32_t cue_track_id, uint64_t request_id = 0);

/// Position in NED and its covariance from one radar detection (track initiation):
/// p = M321^T rae_to_cartesian(z), P = J R_eff J^T with J = d p / d z.
void radar_to_ned(const Detection& d, const Attitude& att, Vec3& p_ned, Mat3& P_ned);

}  // namespace dsaa::tracking
