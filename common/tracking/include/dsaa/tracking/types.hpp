// Shared types of the tracking library: the 9-state relative kinematic state, measurement
// vectors (at most 3 components, fixed capacity so the hot path never allocates) and a status.
//
// State convention (docs/fusion.md): x = [p_rel(3), v_rel(3), a_int(3)] in NED with origin at
// the own-ship centre of mass. p_rel and v_rel are intruder minus own-ship; a_int is the
// intruder's own (inertial) acceleration. The relative dynamics p' = v, v' = a_int - a_own use
// the own-ship acceleration from navigation as a known input (see NavHistory).
#pragma once

#include <Eigen/Dense>

#include <cstdint>
#include <string>
#include <utility>

namespace dsaa::tracking {

/// A track's life: tentative until confirmed (M of N), firm, coasting while it misses scans,
/// deleted in its last report (fusion's tracker; avoidance acts on firm and coasting ones).
enum class TrackStatus { Tentative, Firm, Coasting, Deleted };
const char* to_string(TrackStatus s);

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;

constexpr int kMaxMeasDim = 3;
using MeasVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxMeasDim, 1>;
using MeasMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxMeasDim, kMaxMeasDim>;
using MeasJac9 = Eigen::Matrix<double, Eigen::Dynamic, 9, 0, kMaxMeasDim, 9>;
using MeasJac3 = Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxMeasDim, 3>;

/// Gaussian estimate of the 9-state at a time.
struct GaussianState {
  Vec9 x = Vec9::Zero();
  Mat9 P = Mat9::Identity();
  int64_t t_ns = 0;  // [ns] time the estimate refers to

  Vec3 position() const { return x.segment<3>(0); }
  Vec3 velocity() const { return x.segment<3>(3); }
  Vec3 acceleration() const { return x.segment<3>(6); }
};

/// Sensors, as bits (match dsaa::msg::SENSOR_*).
enum class Sensor : uint8_t { Radar = 1, Eo = 2 };

/// Outcome of an operation on input data: ok, or the reason it was refused.
struct Status {
  bool ok = true;
  std::string reason;
  static Status good() { return {}; }
  static Status bad(std::string why) { return {false, std::move(why)}; }
  explicit operator bool() const { return ok; }
};

/// Own-ship attitude with its 1-sigma uncertainty (heading, pitch, roll).
struct Attitude {
  double heading_rad = 0;
  double pitch_rad = 0;
  double roll_rad = 0;
  Vec3 sigma_rad = Vec3::Zero();  // heading, pitch, roll 1-sigma
};

}  // namespace dsaa::tracking
