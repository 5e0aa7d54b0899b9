// DAIDALUS detectors: the well-clear volumes of DO-365 (WCV_TAUMOD, WCV_TCPA, and
// WCV_TAUMOD_SUM, the same volume with sensor uncertainty mitigation), the CD3D cylinder
// (CDCylinder) and the TCAS II resolution-advisory volume (TCAS3D).
//
// A pair is in well-clear violation when both hold:
//  horizontal:  |s| <= DTHR, or dcpa <= HMD and 0 <= tvar <= TTHR
//               (tvar = modified tau (DTHR^2-|s|^2)/(s.v) for TAUMOD, tcpa for TCPA)
//  vertical:    |sz| <= ZTHR, or 0 <= tcoa <= TCOA
// conflict_interval() returns the interval of violation within [B, T] for straight-line
// motion, as DAIDALUS's WCV_tvar.java (vertical interval first, then the horizontal interval
// from the state at its entry). CDCylinder: |s_h| < D and |sz| < H (CD3D.java). TCAS3D: the
// WCV_TAUMOD volume with the thresholds of the sensitivity level of the own-ship altitude
// (TCASTable.java); see docs/avoidance.md for what is kept of TCAS3D.
// With uncertainty (SumErrors, SUMData.java) WCV_TAUMOD_SUM evaluates the uncertain relative
// state contours of WCV_TAUMOD_SUM.java; the other detectors ignore the errors, as DAIDALUS's
// Detection3DSUM defaults do.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "dsaa/avoid/cpa.hpp"

namespace dsaa::avoid {

enum class DetectorKind { kWcvTaumod, kWcvTcpa, kWcvTaumodSum, kCdCylinder, kTcas3d };
/// "WCV_TAUMOD", "WCV_TCPA", "WCV_TAUMOD_SUM", "CDCylinder", "TCAS3D" (DAIDALUS class names).
const char* detector_kind_name(DetectorKind k);

struct WcvTable {
  double dthr_m = 2200 * 0.3048;  // [m] DMOD / DTHR (CDCylinder: D)
  double hmd_m = 2200 * 0.3048;   // [m] HMD* filter on dcpa, <= DTHR (DO-365: HMD = DMOD)
  double zthr_m = 450 * 0.3048;   // [m] ZTHR (CDCylinder: H)
  double tthr_s = 0;              // [s] TAUMOD (or TCPA) threshold
  double tcoa_s = 0;              // [s] time to co-altitude threshold
};

/// One TCAS II sensitivity level: the own-ship altitude below which it applies, its thresholds.
struct TcasLevel {
  double ceiling_alt_m = 0;  // [m] TCAS_level_i: the level applies below it (level 8: +inf)
  WcvTable table;          // DMOD, HMD, ZTHR, TAU, TCOA of the level
};

/// Sensor uncertainty of a relative state, already multiplied by the z-scores (DAIDALUS
/// TrafficState.relative*Error): horizontal position/speed radius, vertical position/speed.
struct SumErrors {
  double s_err_m = 0, sz_err_m = 0, v_err_mps = 0, vz_err_mps = 0;
  bool any() const { return s_err_m != 0 || sz_err_m != 0 || v_err_mps != 0 || vz_err_mps != 0; }
};

/// Interval of violation [time_in, time_out] relative to now; empty when time_in > time_out
/// (DAIDALUS LossData.EMPTY: +inf, -inf).
struct ConflictInterval {
  double time_in_s = std::numeric_limits<double>::infinity();
  double time_out_s = -std::numeric_limits<double>::infinity();
  bool conflict() const { return time_in_s <= time_out_s; }
  static ConflictInterval empty() { return {}; }
};

class Detector {
 public:
  Detector() = default;
  /// A WCV detector (kWcvTaumod, kWcvTcpa, kWcvTaumodSum) or a CDCylinder (D = dthr_m,
  /// H = zthr_m). Throws std::invalid_argument when a threshold is negative/non-finite or
  /// HMD > DTHR.
  Detector(std::string name, DetectorKind kind, const WcvTable& table);
  /// A TCAS3D detector; levels ascending by ceiling altitude, at least one.
  Detector(std::string name, std::vector<TcasLevel> levels, bool hmd_filter);

  const std::string& name() const { return name_; }
  DetectorKind kind() const { return kind_; }
  /// The WCV / cylinder table; for TCAS3D the table of sensitivity level 3.
  const WcvTable& table() const { return table_; }
  const std::vector<TcasLevel>& tcas_levels() const { return tcas_; }
  bool tcas_hmd_filter() const { return tcas_hmd_filter_; }
  /// TCAS3D: 1-based sensitivity level of an own-ship altitude (3 when unknown/NaN).
  int tcas_sensitivity_level(double own_alt_m) const;

  /// Instantaneous violation for relative state (s, v) (any sign convention, see cpa.hpp).
  bool violation(const Vec3& s, const Vec3& v, double own_alt_m = kNoAltitude) const;
  bool horizontal_wcv(const Vec2& s, const Vec2& v) const { return horizontal_wcv(table_, s, v); }
  bool vertical_wcv(double sz, double vz) const { return vertical_wcv(table_, sz, vz); }
  /// The horizontal time variable: taumod or tcpa; -1 when not converging (DAIDALUS).
  double horizontal_tvar(const Vec2& s, const Vec2& v) const;

  /// Interval of violation within [B, T] seconds from now, straight-line motion.
  ConflictInterval conflict_interval(const Vec3& s, const Vec3& v, double b_s, double t_s,
                                     double own_alt_m = kNoAltitude) const;
  bool conflict(const Vec3& s, const Vec3& v, double b_s, double t_s,
                double own_alt_m = kNoAltitude) const {
    return conflict_interval(s, v, b_s, t_s, own_alt_m).conflict();
  }

  /// With sensor uncertainty (WCV_TAUMOD_SUM only; the others ignore `e`): violation now
  /// (violationSUMAt at t = 0) and the interval of the uncertain volume within [B, T].
  bool violation_sum(const Vec3& s, const Vec3& v, const SumErrors& e,
                     double own_alt_m = kNoAltitude) const;
  ConflictInterval conflict_interval_sum(const Vec3& s, const Vec3& v, double b_s, double t_s,
                                         const SumErrors& e, double own_alt_m = kNoAltitude) const;

  static constexpr double kNoAltitude = std::numeric_limits<double>::quiet_NaN();

 private:
  const WcvTable& table_at(double own_alt_m) const;
  bool horizontal_wcv(const WcvTable& t, const Vec2& s, const Vec2& v) const;
  bool vertical_wcv(const WcvTable& t, double sz, double vz) const;
  ConflictInterval horizontal_interval(const WcvTable& t, double t_s, const Vec2& s,
                                       const Vec2& v) const;
  ConflictInterval vertical_interval(const WcvTable& t, double b_s, double t_s, double sz,
                                     double vz) const;
  ConflictInterval cylinder_interval(double b_s, double t_s, const Vec3& s, const Vec3& v) const;
  // WCV_TAUMOD_SUM
  bool horizontal_uncertain(const Vec2& s, const Vec2& v, double s_err, double v_err) const;
  bool vertical_uncertain(double sz, double vz, double sz_err, double vz_err) const;
  ConflictInterval horizontal_uncertain_interval(const Vec2& s, const Vec2& v, double s_err,
                                                 double v_err, double t_s) const;
  ConflictInterval vertical_uncertain_interval(double b_s, double t_s, double sz, double vz,
                                               double sz_err, double vz_err) const;
  ConflictInterval vertical_split(double t_s, double minsz, double maxsz, double minvz,
                                  double maxvz) const;
  ConflictInterval vertical_szpos(double t_s, double minsz, double maxsz, double minvz,
                                  double maxvz) const;

  std::string name_ = "WCV_TAUMOD";
  DetectorKind kind_ = DetectorKind::kWcvTaumod;
  WcvTable table_{};
  std::vector<TcasLevel> tcas_;
  bool tcas_hmd_filter_ = true;
};

}  // namespace dsaa::avoid
