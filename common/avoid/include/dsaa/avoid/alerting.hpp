// DAIDALUS alerters, alerting parameters and the alerting hysteresis (M of N, hysteresis time,
// persistence time). Configuration is read from DAIDALUS v2 .conf files as DAIDALUS writes
// them (`key = value [unit]`, per-alerter detectors `<alerter>_alert_<n>_detector = det_1`,
// `<alerter>_load_core_detection_det_1 = gov.nasa.larcfm.ACCoRD.WCV_TAUMOD`) or from YAML
// (see docs/avoidance.md for both layouts).
#pragma once

#include <deque>
#include <iosfwd>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "dsaa/avoid/detector.hpp"

namespace dsaa::config {
class Config;
}

namespace dsaa::avoid {

class AlertingConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bands region of an alert level: FAR = preventive, MID = corrective, NEAR = warning.
enum class Region { kNone, kFar, kMid, kNear };
const char* region_name(Region r);

struct AlertLevel {
  std::string detector;               // detector id in DaidalusConfig::detectors
  double alerting_time_s = 55;        // [s] a violation predicted within it raises the level
  double early_alerting_time_s = 75;  // [s] >= alerting time; holds an already raised level
  Region region = Region::kMid;
};

struct Alerter {
  std::string name;
  std::vector<AlertLevel> levels;  // levels[0] is alert level 1
  int most_severe() const { return static_cast<int>(levels.size()); }
};

/// DO-365B sensor uncertainty mitigation z-scores (DaidalusParameters.java; 0 = off).
struct SumParameters {
  double h_pos_z_score = 0;       // [-] horizontal position
  double h_vel_z_score_min = 0;   // [-] horizontal velocity at h_vel_z_distance and beyond
  double h_vel_z_score_max = 0;   // [-] horizontal velocity at range 0
  double h_vel_z_distance_m = 0;  // [m] range where the velocity z-score reaches its minimum
  double v_pos_z_score = 0;       // [-] vertical position
  double v_vel_z_score = 0;       // [-] vertical speed
};

struct AlertingParameters {
  double lookahead_time_s = 180;       // [s] for HMD, VMD, time to violation
  double hysteresis_time_s = 0;        // [s] state older than this is reset
  double persistence_time_s = 0;       // [s] an alert level is kept at least this long
  int alerting_m = 0;                  // [-] M of N (0 = off)
  int alerting_n = 0;                  // [-]
  double horizontal_nmac_m = 500 * 0.3048;  // [m]
  double vertical_nmac_m = 100 * 0.3048;    // [m]
  double bubble_radius_m = 500 * 0.3048;    // [m] thesis 1.1 safety distance S
  SumParameters sum;
};

struct DaidalusConfig {
  AlertingParameters params;
  std::map<std::string, Detector> detectors;
  std::vector<Alerter> alerters;
  std::string default_alerter;                    // used when an intruder names none
  /// DAIDALUS keys read but not used by DSAA (bands, kinematics, DTA ...): key -> "value [unit]".
  std::map<std::string, std::string> other_keys;

  /// Throws AlertingConfigError when the name is unknown.
  const Alerter& alerter(const std::string& name) const;
  const Detector& detector(const std::string& id) const;
  /// Checks cross references (alerter levels name known detectors, times ordered).
  void validate(const std::string& source) const;
};

/// The built-in configuration: deploy/config/daidalus/DO_365B_no_SUM.conf's content, with the
/// non-cooperative alerter DWC_Non_Coop (DMOD = HMD = 2200 ft, ZTHR 450 ft, TAUMOD 0) default.
/// Detector ids are "<alerter>_<det>" (e.g. "DWC_Non_Coop_det_2").
DaidalusConfig default_daidalus_config();

/// DAIDALUS .conf: `key = value [unit]`, '#' comments. Every key must be a DAIDALUS v2 key or a
/// DSAA extra (`dsaa_default_alerter`, `dsaa_safety_bubble_radius`); anything else, a
/// repeated key, a bad number or unit is an error "file:line: reason". DAIDALUS keys DSAA does
/// not use end in DaidalusConfig::other_keys.
DaidalusConfig parse_daidalus_conf(std::istream& in, const std::string& name);
/// One line naming the DAIDALUS keys of `c` that DSAA accepts but does not use ("" if none),
/// for the start-up log.
std::string unused_keys_note(const DaidalusConfig& c, const std::string& source);
DaidalusConfig read_daidalus_conf(const std::string& path);
/// YAML layout (keys with units in their names), errors "file: key 'a.b': reason".
DaidalusConfig load_daidalus_yaml(const config::Config& c);
/// Picks the reader by extension: .conf -> DAIDALUS format, .yaml/.yml -> YAML (the alerting
/// section is the document root, or its `alerting` child when present).
DaidalusConfig load_alerting_config(const std::string& path);

/// The relative uncertainty DAIDALUS feeds a SUM detector (TrafficState.java relative*Error):
/// z-score times the sum of the two aircraft's errors; the horizontal velocity z-score goes
/// from h_vel_z_score_max at range 0 to h_vel_z_score_min at h_vel_z_distance (range less the
/// position error).
SumErrors sum_errors(const SumParameters& p, const SumData& own, const SumData& intruder,
                     const Vec3& s);
/// The errors of a relative state: its per-aircraft data when it has them, else its covariance.
SumErrors sum_errors(const SumParameters& p, const RelativeState& r);

/// Raw alert level of a relative state for an alerter (Daidalus.java alertLevel): the most
/// severe level whose detector is violated now or predicts a violation within
/// min(lookahead, alerting time) -- the early alerting time for the level the intruder is at
/// now (current_level), only. With SUM errors the detectors that mitigate uncertainty
/// (WCV_TAUMOD_SUM) use the uncertain relative state. 0 when none.
int raw_alert_level(const DaidalusConfig& cfg, const Alerter& alerter, const Vec3& s,
                    const Vec3& v, int current_level, const SumErrors& e = {},
                    double own_alt_m = Detector::kNoAltitude);

/// DAIDALUS AlertingHysteresis.java / MofN.java: M of N on the raw levels (after a reset the
/// window holds M copies of the first value), persistence of a level for persistence_time
/// from the time it last rose, and a reset when updates are more than hysteresis_time apart
/// or time does not advance (so hysteresis_time = 0 resets at every step: no hysteresis).
class AlertingHysteresis {
 public:
  explicit AlertingHysteresis(const AlertingParameters& p = {});
  int update(double time_s, int raw_level);
  int level() const { return level_; }
  void reset();

 private:
  int m_of_n(int raw_level);
  void reset_window(int value);

  int m_ = 0, n_ = 0;
  double hysteresis_time_s_ = 0, persistence_time_s_ = 0;
  std::deque<int> window_;
  int level_ = 0;
  double last_time_s_ = 0, init_time_s_ = 0;
  bool have_last_ = false, have_init_ = false;
};

}  // namespace dsaa::avoid
