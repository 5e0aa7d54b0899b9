// Threat assessment of one intruder against the own-ship: the DAIDALUS alerting quantities
// (the columns of `dsaa-daa`), the alert level after hysteresis, the CPA with its sigma and
// the thesis bubble criterion.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "dsaa/avoid/alerting.hpp"
#include "dsaa/avoid/cpa.hpp"

namespace dsaa::avoid {

struct ThreatAssessment {
  std::string alerter;
  int alert_level = 0;                        // after M of N / persistence
  int raw_alert_level = 0;                    // before hysteresis
  std::optional<double> time_to_violation_s;  // most severe level's volume within lookahead
  double hsep_m = 0;        // current horizontal separation
  double vsep_m = 0;        // current vertical separation |sz|
  double hclosure_mps = 0;  // horizontal relative speed |v_h| (DAIDALUS horizontalClosureRate)
  double vclosure_mps = 0;  // vertical relative speed |vz| (DAIDALUS verticalClosureRate)
  double hmd_m = 0;         // horizontal miss distance within the lookahead
  double vmd_m = 0;         // vertical miss distance within the lookahead
  double tcpa_s = 0;        // horizontal time to CPA, >= 0
  double dcpa_m = 0;        // horizontal distance at tcpa_s (past the CPA: current range)
  std::optional<double> taumod_s;  // modified tau, most severe level's DMOD; empty inside DMOD
  SumErrors sum;            // relative uncertainty used by SUM detectors (z-scores applied)
  Cpa cpa;                  // incl. dcpa sigma and 3-D CPA
  bool bubble_threat = false;
};

/// Computes every quantity except the hysteresis (alert_level = raw level).
ThreatAssessment assess_state(const DaidalusConfig& cfg, const Alerter& alerter,
                              const RelativeState& r, int current_level);

/// Keeps one hysteresis state per intruder id.
class ThreatAssessor {
 public:
  explicit ThreatAssessor(DaidalusConfig cfg);
  const DaidalusConfig& config() const { return cfg_; }

  /// Assesses intruder `id` at time t with the named alerter ("" = default alerter).
  /// Throws std::invalid_argument on non-finite input, AlertingConfigError on unknown alerter.
  ThreatAssessment assess(double time_s, uint64_t id, const RelativeState& r,
                          const std::string& alerter = "");
  /// Drops the state of intruders not assessed since `older_than_s`.
  void prune(double older_than_s);
  size_t tracked() const { return state_.size(); }

 private:
  struct PerIntruder {
    AlertingHysteresis hysteresis;
    double last_time_s = 0;
  };
  DaidalusConfig cfg_;
  std::map<uint64_t, PerIntruder> state_;
};

/// Issue 15 "steady alerts": a relative state threatens well clear when the corrective level's
/// detector (the alerter's first level of region MID, else its most severe) is violated now or
/// predicts a violation within that level's alerting time: the geometry for which a sensor
/// without error would raise the corrective alert. Used on the truth (drop-out count) and on
/// remembered intruders (not forgotten while their predicted state still threatens).
bool threatens_well_clear(const DaidalusConfig& cfg, const RelativeState& r,
                          const std::string& alerter = "");

/// Counts alert drop-outs: steps where the alert level falls from > 0 to 0 while the true
/// geometry still threatens well clear (threatens_well_clear).
class AlertDropoutCounter {
 public:
  void update(int alert_level, bool truth_threat) {
    if (last_level_ > 0 && alert_level == 0 && truth_threat) ++count_;
    last_level_ = alert_level;
  }
  int count() const { return count_; }

 private:
  int last_level_ = 0;
  int count_ = 0;
};

}  // namespace dsaa::avoid
