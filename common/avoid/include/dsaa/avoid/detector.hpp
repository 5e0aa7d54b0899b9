// DAIDALUS well-clear detectors (DO-365): WCV_TAUMOD and WCV_TCPA.
//
// A pair is in well-clear violation when both hold:
//  horizontal:  |s| <= DTHR, or dcpa <= HMD and 0 <= tvar <= TTHR
//               (tvar = modified tau (DTHR^2-|s|^2)/(s.v) for TAUMOD, tcpa for TCPA)
//  vertical:    |sz| <= ZTHR, or 0 <= tcoa <= TCOA
// conflict_interval() returns the interval of violation within [B, T] for straight-line
// motion, exactly as DAIDALUS's WCV_tvar::WCV3D (vertical interval first, then the
// horizontal interval from the state at its entry).
#pragma once

#include <string>

#include "dsaa/avoid/cpa.hpp"

namespace dsaa::avoid {

enum class DetectorKind { kWcvTaumod, kWcvTcpa };
const char* detector_kind_name(DetectorKind k);  // "WCV_TAUMOD", "WCV_TCPA"

struct WcvTable {
  double dthr_m = 2200 * 0.3048;  // [m] DMOD / DTHR
  double hmd_m = 2200 * 0.3048;   // [m] HMD* filter on dcpa, <= DTHR (DO-365: HMD = DMOD)
  double zthr_m = 450 * 0.3048;   // [m] ZTHR
  double tthr_s = 0;              // [s] TAUMOD (or TCPA) threshold
  double tcoa_s = 0;              // [s] time to co-altitude threshold
};

/// Interval of violation [time_in, time_out] relative to now; empty when time_in > time_out.
struct ConflictInterval {
  double time_in_s = 1.0;
  double time_out_s = 0.0;
  bool conflict() const { return time_in_s <= time_out_s; }
  static ConflictInterval empty() { return {}; }
};

class Detector {
 public:
  Detector() = default;
  /// Throws std::invalid_argument when a threshold is negative/non-finite or HMD > DTHR.
  Detector(std::string name, DetectorKind kind, const WcvTable& table);

  const std::string& name() const { return name_; }
  DetectorKind kind() const { return kind_; }
  const WcvTable& table() const { return table_; }

  /// Instantaneous violation for relative state (s, v) (any sign convention, see cpa.hpp).
  bool violation(const Vec3& s, const Vec3& v) const;
  bool horizontal_wcv(const Vec2& s, const Vec2& v) const;
  bool vertical_wcv(double sz, double vz) const;
  /// The horizontal time variable: taumod or tcpa; -1 when not converging (DAIDALUS).
  double horizontal_tvar(const Vec2& s, const Vec2& v) const;

  /// Interval of violation within [B, T] seconds from now, straight-line motion.
  ConflictInterval conflict_interval(const Vec3& s, const Vec3& v, double b_s, double t_s) const;
  bool conflict(const Vec3& s, const Vec3& v, double b_s, double t_s) const {
    return conflict_interval(s, v, b_s, t_s).conflict();
  }

 private:
  ConflictInterval horizontal_interval(double t_s, const Vec2& s, const Vec2& v) const;
  ConflictInterval vertical_interval(double b_s, double t_s, double sz, double vz) const;

  std::string name_ = "WCV_TAUMOD";
  DetectorKind kind_ = DetectorKind::kWcvTaumod;
  WcvTable table_{};
};

}  // namespace dsaa::avoid
