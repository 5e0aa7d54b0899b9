// Closest point of approach and the DAIDALUS horizontal/vertical metrics.
//
// Relative state convention: s = intruder - own-ship position, v = intruder - own-ship
// velocity, both NED [m], [m/s]. (DAIDALUS uses own-ship minus intruder; every metric below
// is invariant under (s, v) -> (-s, -v), so the values are the same.)
#pragma once

#include <Eigen/Dense>
#include <limits>
#include <optional>

#include "dsaa/core/frames.hpp"

namespace dsaa::avoid {

using core::Vec3;
using Vec2 = Eigen::Vector2d;
using Mat6 = Eigen::Matrix<double, 6, 6>;

/// One aircraft's (or a relative state's) sensor uncertainty as DAIDALUS SUMData.java keeps
/// it, not yet multiplied by z-scores: the horizontal position and velocity error radii
/// sqrt(largest eigenvalue of the 2x2 horizontal covariance) and the vertical 1-sigmas.
struct SumData {
  double s_err_m = 0, sz_std_m = 0, v_err_mps = 0, vz_std_mps = 0;
};
/// From the .daa std columns (east/west, north/south, east-north std; DAIDALUS uses
/// sign(en)*en^2 as the covariance).
SumData sum_data_from_std(double s_ew, double s_ns, double s_en, double sz, double v_ew,
                          double v_ns, double v_en, double vz);
/// From a (position, velocity) NED covariance [m^2, m^2/s, m^2/s^2].
SumData sum_data_from_covariance(const Eigen::Matrix<double, 6, 6>& cov);

struct RelativeState {
  Vec3 position_ned_m = Vec3::Zero();    // [m] intruder minus own-ship
  Vec3 velocity_ned_mps = Vec3::Zero();  // [m/s] intruder minus own-ship
  /// Covariance of (position, velocity) of the relative state [m^2, m^2/s, m^2/s^2]; the sum
  /// of the track covariance and the own-ship navigation covariance. Zero when unknown.
  Mat6 covariance = Mat6::Zero();
  /// Own-ship altitude [m] (TCAS3D sensitivity level); NaN when unknown.
  double own_altitude_m = std::numeric_limits<double>::quiet_NaN();
  /// Per-aircraft uncertainty as a .daa file gives it (DAIDALUS adds the two aircraft's
  /// errors); when `has_sum_data` is false SUM uses `covariance` as one relative error.
  SumData own_sum, intruder_sum;
  bool has_sum_data = false;
};

/// Builds the relative state from own-ship and intruder absolute states (and covariances).
RelativeState relative_state(const Vec3& own_pos, const Vec3& own_vel, const Vec3& intr_pos,
                             const Vec3& intr_vel, const Mat6& own_cov = Mat6::Zero(),
                             const Mat6& intr_cov = Mat6::Zero());

inline Vec2 horiz(const Vec3& v) { return v.head<2>(); }

// --- DAIDALUS Horizontal / Vertical functions (internal units) ---
/// Horizontal time of CPA, -s.v/|v|^2, unclamped (0 when v = 0).
double horizontal_tcpa(const Vec2& s, const Vec2& v);
/// Horizontal distance at CPA along the (infinite) relative line: |s + tcpa v|.
double horizontal_dcpa(const Vec2& s, const Vec2& v);
/// Horizontal miss distance within [0, T]: distance at clamp(tcpa, 0, T).
double horizontal_hmd(const Vec2& s, const Vec2& v, double lookahead_s);
/// Vertical miss distance within [0, T]: min over t in [0, T] of |sz + t vz|.
double vertical_vmd(double sz, double vz, double lookahead_s);
/// Modified tau (DMOD^2 - |s|^2) / (s.v), only when converging (s.v < 0); empty otherwise.
std::optional<double> taumod(const Vec2& s, const Vec2& v, double dmod_m);
/// Time to co-altitude -sz/vz when converging vertically (sz vz < 0); empty otherwise.
std::optional<double> time_to_coaltitude(double sz, double vz);
/// Delta = D^2 |v|^2 - (s x v)^2; >= 0 iff the relative line passes within D.
double horizontal_delta(const Vec2& s, const Vec2& v, double d_m);
/// Theta_D: time the relative motion crosses the circle of radius D (eps = -1 entry, +1 exit).
/// Requires delta >= 0 and v != 0.
double theta_d(const Vec2& s, const Vec2& v, int eps, double d_m);
/// Theta_H: time the vertical motion crosses +/-H (eps = -1 entry, +1 exit). Requires vz != 0.
double theta_h(double sz, double vz, int eps, double h_m);

/// Closest point of approach of a relative state, with the 1-sigma of the miss distances
/// propagated from the relative covariance (first order).
struct Cpa {
  double tcpa_s = 0;          // [s] horizontal time of CPA, >= 0 (0 when diverging or v = 0)
  double dcpa_m = 0;          // [m] horizontal distance at tcpa_s
  double vcpa_m = 0;          // [m] vertical separation at tcpa_s (intruder above positive)
  double tcpa3d_s = 0;        // [s] 3-D time of CPA, >= 0
  double dcpa3d_m = 0;        // [m] 3-D distance at tcpa3d_s
  double hsep_m = 0;          // [m] current horizontal separation
  double vsep_m = 0;          // [m] current vertical separation, intruder above positive
  double dcpa_sigma_m = 0;    // [m] 1-sigma of dcpa_m
  double vcpa_sigma_m = 0;    // [m] 1-sigma of vcpa_m
  double dcpa3d_sigma_m = 0;  // [m] 1-sigma of dcpa3d_m
  bool converging = false;    // horizontal range decreasing (s.v < 0)
};

/// Throws std::invalid_argument when the state has a non-finite value.
Cpa compute_cpa(const RelativeState& r);

/// Thesis 1.1: a collision threat when the relative velocity vector crosses the safety bubble,
/// a sphere of radius S (500 ft) centred on the intruder: the intruder is inside the bubble, or
/// the relative motion is closing and its 3-D miss distance is below S within `horizon_s`.
/// With `sigma_k` > 0 the miss distance is reduced by k sigma (a conservative test).
bool bubble_threat(const Cpa& c, double radius_m, double horizon_s, double sigma_k = 0.0);

}  // namespace dsaa::avoid
