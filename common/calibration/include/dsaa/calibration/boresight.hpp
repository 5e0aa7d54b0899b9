// Boresight (extrinsic) calibration, thesis 3.2.2-3.2.3: each surveyed target gives one line of
// sight in the BRF (ECEF target and camera positions from carrier-phase GPS -> NED at the camera
// -> BRF through the AHRS attitude M321(heading + magnetic declination, pitch, roll), eq. 3.1)
// and one in the CRF (the target's pixel through the camera's intrinsics). Wahba's problem
// (eq. 3.2) is solved with Davenport's q-method for the BRF -> CRF alignment matrix, and its
// attitude-error covariance is Shuster's (sum_i (I - b_i b_i^T) / sigma_i^2)^-1.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <iosfwd>
#include <string>
#include <vector>

#include "dsaa/core/frames.hpp"
#include "dsaa/vision/camera_model.hpp"

namespace dsaa::calibration {

/// One pair of unit vectors: the same direction measured in the CRF (body) and in the BRF
/// (reference), with its 1-sigma angular error per axis [rad].
struct VectorPair {
  core::Vec3 crf = core::Vec3::UnitX();
  core::Vec3 brf = core::Vec3::UnitX();
  double sigma_rad = 1e-3;
};

/// Wahba's problem solved.
struct Alignment {
  core::Mat3 brf_to_crf = core::Mat3::Identity();  // A, with crf ~= A * brf
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // of A (Eigen's convention)
  double yaw_rad = 0, pitch_rad = 0, roll_rad = 0;  // A = core::camera_alignment(yaw, pitch, roll)
  /// Attitude error (small rotation about the CRF axes) covariance predicted from the sigmas [rad^2].
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d euler_covariance = Eigen::Matrix3d::Zero();  // of (yaw, pitch, roll) [rad^2]
  double pointing_sigma_rad = 0;  // the boresight direction's error, 1 sigma (both axes)
  std::vector<double> residual_rad;  // angle between crf_i and A brf_i
  double residual_rms_rad = 0;
  double chi2 = 0;  // sum |crf_i - A brf_i|^2 / sigma_i^2, expected about 2n - 3
  int dof = 0;      // 2n - 3
};

/// Davenport's q-method. Throws std::invalid_argument with the reason for a non-finite or zero
/// vector, a sigma <= 0 or not finite, or fewer than 2 non-parallel vectors in either frame.
Alignment davenport_q_method(const std::vector<VectorPair>& pairs);

/// Shuster's covariance for crf directions with their sigmas, mapped to (yaw, pitch, roll) at
/// alignment `a` (fills covariance, euler_covariance and pointing_sigma_rad of `out`).
void alignment_covariance(const std::vector<VectorPair>& pairs, Alignment& out);
/// euler_covariance and pointing_sigma_rad from covariance, at brf_to_crf.
void map_covariance(Alignment& a);
/// Adds the principal point's standard errors (from dsaa-calibrate intrinsics): a shifted
/// principal point turns every line of sight alike, an alignment error no number of targets
/// averages out (the thesis assumes a perfectly calibrated camera).
void add_principal_point_uncertainty(Alignment& a, const vision::CameraModel& camera, double sigma_cx_px,
                                     double sigma_cy_px);

/// One surveyed observation, a row of the CSV (observation_columns()).
struct Observation {
  std::string camera;             // camera id
  core::Vec3 target_ecef{0, 0, 0};  // [m] carrier-phase GPS
  core::Vec3 camera_ecef{0, 0, 0};  // [m] the camera's projection centre
  double heading_mag_rad = 0;     // AHRS heading from magnetic north
  double pitch_rad = 0, roll_rad = 0;
  double declination_rad = 0;     // magnetic declination at the site, positive east
  double u_px = NAN, v_px = NAN;  // the target centre in the image (NaN: not measured yet)
  std::string image;              // the image it is measured in (optional column `image`)
  int line = 0;                   // CSV line (1-based), for messages
};

/// camera, target_x_m, target_y_m, target_z_m, camera_x_m, camera_y_m, camera_z_m,
/// heading_deg, pitch_deg, roll_deg, declination_deg, u_px, v_px.
const std::vector<std::string>& observation_columns();
/// Reads the CSV: a header naming every column (any order, extra columns refused), then one
/// row per observation; '#' lines and blank lines are skipped. An optional column `image` names
/// each row's target image; with it u_px and v_px may be left out (measured by
/// dsaa-calibrate measure-targets). Throws std::invalid_argument
/// naming the file, line and column of anything wrong (a missing column, a non-number, NaN).
std::vector<Observation> read_observations(std::istream& in, const std::string& name);
void write_observations(std::ostream& out, const std::vector<Observation>& obs);

/// The error budget of one observation (thesis table 3.6).
struct ErrorModel {
  double gps_sigma_m = 0.003;  // carrier-phase GPS, per coordinate, plus ...
  double gps_ppm = 1.0;        // ... this many parts per million of the target distance
  double pixel_sigma_px = 1.0; // target centre in the image (one IFOV, thesis 3.2.3)
  double ahrs_sigma_rad = 0;   // AHRS attitude noise per observation (0: BRF = AHRS frame)
  /// Per-axis angular sigma of a line of sight at distance d with a camera of IFOV ifov_rad:
  /// sqrt((pixel ifov)^2 + 2 (gps(d) / d)^2 + ahrs^2); the 2: target and camera are both measured.
  double sigma_rad(double distance_m, double ifov_rad) const;
};

/// The line of sight of an observation in the BRF and in the CRF of `camera` (its intrinsics;
/// its alignment is ignored). Throws std::invalid_argument naming the CSV line when the target
/// is closer than 0.1 m to the camera or the pixel lies outside the image.
VectorPair line_of_sight(const Observation& o, const vision::CameraModel& camera, const ErrorModel& e);

/// Angle subtended by one pixel at the principal point [rad].
double ifov_rad(const vision::CameraModel& camera);

/// Predicted accuracy for `targets` targets on a plane at `distance_m` ahead, spread uniformly
/// over the field of view (a grid whose shape follows the FOV's aspect), thesis 3.2.3 and
/// tables 3.6-3.7.
struct AccuracyPrediction {
  double distance_m = 0;
  double fov_width_m = 0, fov_height_m = 0;  // the field of view's extent at that distance
  double ifov_length_m = 0;                  // one IFOV at that distance
  double gps_sigma_m = 0;                    // GPS error at that distance
  int targets = 0, grid_cols = 0, grid_rows = 0;
  double los_sigma_rad = 0;                  // one line of sight on the boresight
  double yaw_sigma_rad = 0, pitch_sigma_rad = 0, roll_sigma_rad = 0, pointing_sigma_rad = 0;
};
/// Throws std::invalid_argument for a FOV outside (0, pi), ifov or distance <= 0, or fewer than 2 targets.
AccuracyPrediction predict_accuracy(double fov_h_rad, double fov_v_rad, double ifov_rad,
                                    double distance_m, int targets, const ErrorModel& e);
/// The grid predict_accuracy uses: CRF unit directions, row-major.
std::vector<core::Vec3> target_grid(double fov_h_rad, double fov_v_rad, int targets, int* cols = nullptr,
                                    int* rows = nullptr);

/// YAML of a camera `model:` block (the intrinsics of `camera`, the alignment `a`) and the
/// alignment's 1-sigma errors and residuals as comments and an `alignment_sigma_deg:` block.
std::string alignment_yaml(const vision::CameraModel& camera, const Alignment& a, int observations,
                           const std::string& camera_id);

}  // namespace dsaa::calibration
