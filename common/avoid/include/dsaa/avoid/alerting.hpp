// DAIDALUS alerters, alerting parameters and the alerting hysteresis (M of N, hysteresis time,
// persistence time). Configuration is read from DAIDALUS .conf files (`key = value [unit]`)
// or from YAML (see docs/avoidance.md for both layouts).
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

struct AlertingParameters {
  double lookahead_time_s = 180;       // [s] for HMD, VMD, time to violation
  double hysteresis_time_s = 0;        // [s] state older than this is reset
  double persistence_time_s = 0;       // [s] an alert level is kept at least this long
  int alerting_m = 0;                  // [-] M of N (0 = off)
  int alerting_n = 0;                  // [-]
  double horizontal_nmac_m = 500 * 0.3048;  // [m]
  double vertical_nmac_m = 100 * 0.3048;    // [m]
  double bubble_radius_m = 500 * 0.3048;    // [m] thesis 1.1 safety distance S
};

struct DaidalusConfig {
  AlertingParameters params;
  std::map<std::string, Detector> detectors;
  std::vector<Alerter> alerters;
  std::string default_alerter;                    // used when an intruder names none
  std::map<std::string, std::string> other_keys;  // .conf keys read but not used (bands etc.)

  /// Throws AlertingConfigError when the name is unknown.
  const Alerter& alerter(const std::string& name) const;
  const Detector& detector(const std::string& id) const;
  /// Checks cross references (alerter levels name known detectors, times ordered).
  void validate(const std::string& source) const;
};

/// The built-in configuration: deploy/config/daidalus/DO_365B_no_SUM.conf's content, with the
/// non-cooperative alerter DWC_Non_Coop (DMOD = HMD = 2200 ft, ZTHR 450 ft, TAUMOD 0) default.
DaidalusConfig default_daidalus_config();

/// DAIDALUS .conf: `key = value [unit]`, '#' comments. Errors "file:line: reason".
DaidalusConfig parse_daidalus_conf(std::istream& in, const std::string& name);
DaidalusConfig read_daidalus_conf(const std::string& path);
/// YAML layout (keys with units in their names), errors "file: key 'a.b': reason".
DaidalusConfig load_daidalus_yaml(const config::Config& c);
/// Picks the reader by extension: .conf -> DAIDALUS format, .yaml/.yml -> YAML (the alerting
/// section is the document root, or its `alerting` child when present).
DaidalusConfig load_alerting_config(const std::string& path);

/// Raw alert level of a relative state for an alerter: the most severe level whose detector
/// predicts a violation within its alerting time (or within its early alerting time when the
/// intruder is already at that level or above). 0 when none.
int raw_alert_level(const DaidalusConfig& cfg, const Alerter& alerter, const Vec3& s,
                    const Vec3& v, int current_level);

/// DAIDALUS AlertingHysteresis: M of N on the raw levels, persistence of a raised level, and a
/// reset when updates are more than hysteresis_time apart (or time goes backwards).
class AlertingHysteresis {
 public:
  explicit AlertingHysteresis(const AlertingParameters& p = {});
  int update(double time_s, int raw_level);
  int level() const { return level_; }
  void reset();

 private:
  int m_of_n(int raw_level);

  int m_ = 0, n_ = 0;
  double hysteresis_time_s_ = 0, persistence_time_s_ = 0;
  std::deque<int> window_;
  int level_ = 0;
  double last_time_s_ = 0, init_time_s_ = 0;
  bool have_last_ = false;
};

}  // namespace dsaa::avoid
