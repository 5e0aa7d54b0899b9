#include "dsaa/avoid/alerting.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "dsaa/config/config.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/daa/unit_strings.hpp"

namespace dsaa::avoid {

const char* region_name(Region r) {
  switch (r) {
    case Region::kFar: return "FAR";
    case Region::kMid: return "MID";
    case Region::kNear: return "NEAR";
    default: return "NONE";
  }
}

namespace {

bool parse_region(std::string s, Region& r) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (s == "FAR" || s == "PREVENTIVE") r = Region::kFar;
  else if (s == "MID" || s == "CORRECTIVE") r = Region::kMid;
  else if (s == "NEAR" || s == "WARNING") r = Region::kNear;
  else if (s == "NONE") r = Region::kNone;
  else return false;
  return true;
}

// `gov.nasa.larcfm.ACCoRD.WCV_TAUMOD` or a bare class name.
bool parse_kind(std::string s, DetectorKind& k) {
  const std::string pkg = "gov.nasa.larcfm.ACCoRD.";
  if (s.compare(0, pkg.size(), pkg) == 0) s = s.substr(pkg.size());
  if (s == "WCV_TAUMOD") k = DetectorKind::kWcvTaumod;
  else if (s == "WCV_TCPA") k = DetectorKind::kWcvTcpa;
  else if (s == "WCV_TAUMOD_SUM") k = DetectorKind::kWcvTaumodSum;
  else if (s == "CDCylinder") k = DetectorKind::kCdCylinder;
  else if (s == "TCAS3D") k = DetectorKind::kTcas3d;
  else return false;
  return true;
}

// The keys of DAIDALUS v2's DaidalusParameters that are not per alerter.
const std::set<std::string>& daidalus_global_keys() {
  static const std::set<std::string> k = {
      "above_relative_alt", "above_relative_hs", "above_relative_vs", "alerters", "alerting_m",
      "alerting_n", "bands_add_time_to_maneuver", "bands_persistence", "bank_angle",
      "below_relative_alt", "below_relative_hs", "below_relative_vs", "ca_bands", "ca_factor",
      "conflict_crit", "contour_thr", "corrective_region", "dta_alerter", "dta_height",
      "dta_latitude", "dta_logic", "dta_longitude", "dta_radius", "h_pos_z_score",
      "h_vel_z_distance", "h_vel_z_score_max", "h_vel_z_score_min", "hdir_bands_below_min_as",
      "horizontal_accel", "horizontal_nmac", "hysteresis_time", "left_hdir", "lookahead_time",
      "max_alt", "max_hs", "max_vs", "min_airspeed", "min_alt", "min_horizontal_recovery",
      "min_hs", "min_vertical_recovery", "min_vs", "ownship_centric_alerting",
      "persistence_preferred_alt", "persistence_preferred_hdir", "persistence_preferred_hs",
      "persistence_preferred_vs", "persistence_time", "recovery_alt", "recovery_crit",
      "recovery_hdir", "recovery_hs", "recovery_stability_time", "recovery_vs", "right_hdir",
      "step_alt", "step_hdir", "step_hs", "step_vs", "turn_rate", "v_pos_z_score",
      "v_vel_z_score", "vertical_accel", "vertical_nmac", "vertical_rate",
      // DSAA extras (not DAIDALUS keys, prefixed so they cannot clash)
      "dsaa_default_alerter", "dsaa_safety_bubble_radius"};
  return k;
}

// A per-alerter DAIDALUS key: <alerter>_alert_<n>_<field>, <alerter>_load_core_detection_<det>
// or a detector parameter <alerter>_<det>_<WCV_x | D | H | TCAS_x>.
bool is_daidalus_alerter_key(const std::string& key) {
  static const std::regex re(
      "[A-Za-z0-9_]+_(alert_[0-9]+_(region|alerting_time|early_alerting_time|spread_hdir|"
      "spread_hs|spread_vs|spread_alt|detector)|load_core_detection_[A-Za-z0-9_]+|"
      "[A-Za-z0-9]+(_[0-9]+)?_(WCV_(DTHR|ZTHR|TTHR|TCOA)|D|H|TCAS_HMDFilter|"
      "TCAS_(level|TAU|TCOA|DMOD|ZTHR|HMD)_[0-9]+))");
  return std::regex_match(key, re);
}

std::string trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s + ",") {
    if (c == ',') {
      const std::string t = trim(cur);
      if (!t.empty()) out.push_back(t);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  return out;
}

// One `key = value [unit]` entry of a .conf file.
struct ConfEntry {
  std::string value;
  std::string unit;  // without brackets, empty when none
  int line = 0;
  bool used = false;
};

class ConfReader {
 public:
  ConfReader(std::istream& in, const std::string& name) : name_(name) {
    std::string raw;
    int line_no = 0;
    while (std::getline(in, raw)) {
      ++line_no;
      std::string line = raw;
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.erase(hash);
      line = trim(line);
      if (line.empty()) continue;
      const auto eq = line.find('=');
      if (eq == std::string::npos) fail(line_no, "expected 'key = value [unit]', got '" + line + "'");
      const std::string key = trim(line.substr(0, eq));
      std::string value = trim(line.substr(eq + 1));
      if (key.empty()) fail(line_no, "missing key before '='");
      ConfEntry e;
      e.line = line_no;
      if (!value.empty() && value.back() == ']') {
        const auto open = value.rfind('[');
        if (open == std::string::npos) fail(line_no, "unit of '" + key + "' has no '['");
        e.unit = trim(value.substr(open + 1, value.size() - open - 2));
        value = trim(value.substr(0, open));
      }
      if (value.empty()) fail(line_no, "key '" + key + "' has no value");
      e.value = value;
      if (entries_.count(key)) fail(line_no, "key '" + key + "' repeated (first on line " +
                                                 std::to_string(entries_[key].line) + ")");
      entries_[key] = e;
      last_line_ = line_no;
    }
  }

  [[noreturn]] void fail(int line, const std::string& reason) const {
    throw AlertingConfigError(name_ + ":" + std::to_string(line) + ": " + reason);
  }

  bool has(const std::string& key) const { return entries_.count(key) > 0; }

  const ConfEntry& entry(const std::string& key) {
    auto it = entries_.find(key);
    if (it == entries_.end())
      throw AlertingConfigError(name_ + ":" + std::to_string(last_line_) + ": key '" + key +
                                "' is required but missing");
    it->second.used = true;
    return it->second;
  }

  std::string text(const std::string& key) { return entry(key).value; }

  double quantity(const std::string& key, daa::Dimension dim) {
    const ConfEntry& e = entry(key);
    char* end = nullptr;
    const double v = std::strtod(e.value.c_str(), &end);
    if (end != e.value.c_str() + e.value.size() || !std::isfinite(v))
      fail(e.line, "key '" + key + "': not a finite number: '" + e.value + "'");
    if (e.unit.empty() || e.unit == "internal") return v;  // DAIDALUS internal units are SI
    const auto u = daa::parse_unit(e.unit);
    if (!u) fail(e.line, "key '" + key + "': unknown unit '[" + e.unit + "]'");
    if (u->dimension != dim && u->dimension != daa::Dimension::kNone)
      fail(e.line, "key '" + key + "': unit '[" + e.unit + "]' is not a " +
                       daa::dimension_name(dim));
    return daa::to_si(v, *u);
  }

  double quantity(const std::string& key, daa::Dimension dim, double fallback) {
    return has(key) ? quantity(key, dim) : fallback;
  }

  int integer(const std::string& key, int fallback) {
    if (!has(key)) return fallback;
    const ConfEntry& e = entry(key);
    char* end = nullptr;
    const long v = std::strtol(e.value.c_str(), &end, 10);
    if (end != e.value.c_str() + e.value.size() || v < 0 || v > 1000)
      fail(e.line, "key '" + key + "': expected an integer in [0, 1000], got '" + e.value + "'");
    return static_cast<int>(v);
  }

  bool boolean(const std::string& key, bool fallback) {
    if (!has(key)) return fallback;
    const ConfEntry& e = entry(key);
    if (e.value == "true") return true;
    if (e.value == "false") return false;
    fail(e.line, "key '" + key + "': expected true or false, got '" + e.value + "'");
  }

  /// Marks every key that is not used: DAIDALUS keys go to the result, others are an error.
  std::map<std::string, std::string> unused_daidalus_keys() const {
    std::map<std::string, std::string> out;
    std::vector<std::pair<int, std::string>> unknown;
    for (const auto& [k, e] : entries_) {
      if (e.used) continue;
      if (daidalus_global_keys().count(k) || is_daidalus_alerter_key(k))
        out[k] = e.value + (e.unit.empty() ? "" : " [" + e.unit + "]");
      else
        unknown.emplace_back(e.line, k);
    }
    if (!unknown.empty()) {
      std::sort(unknown.begin(), unknown.end());
      fail(unknown.front().first, "unknown key '" + unknown.front().second +
                                      "' (neither a DAIDALUS v2 key nor a dsaa_ extra)");
    }
    return out;
  }

  int line_of(const std::string& key) const {
    auto it = entries_.find(key);
    return it == entries_.end() ? last_line_ : it->second.line;
  }

  std::map<std::string, std::string> unused() const {
    std::map<std::string, std::string> out;
    for (const auto& [k, e] : entries_)
      if (!e.used) out[k] = e.value + (e.unit.empty() ? "" : " [" + e.unit + "]");
    return out;
  }

  const std::string& name() const { return name_; }

 private:
  std::string name_;
  std::map<std::string, ConfEntry> entries_;
  int last_line_ = 0;
};

}  // namespace

const Alerter& DaidalusConfig::alerter(const std::string& name) const {
  for (const auto& a : alerters)
    if (a.name == name) return a;
  throw AlertingConfigError("unknown alerter '" + name + "'");
}

const Detector& DaidalusConfig::detector(const std::string& id) const {
  auto it = detectors.find(id);
  if (it == detectors.end()) throw AlertingConfigError("unknown detector '" + id + "'");
  return it->second;
}

void DaidalusConfig::validate(const std::string& source) const {
  auto fail = [&](const std::string& r) { throw AlertingConfigError(source + ": " + r); };
  if (alerters.empty()) fail("no alerters defined");
  for (const auto& a : alerters) {
    if (a.levels.empty()) fail("alerter '" + a.name + "' has no alert levels");
    for (size_t i = 0; i < a.levels.size(); ++i) {
      const auto& l = a.levels[i];
      const std::string where = "alerter '" + a.name + "' level " + std::to_string(i + 1);
      if (!detectors.count(l.detector)) fail(where + ": unknown detector '" + l.detector + "'");
      if (!(l.alerting_time_s >= 0)) fail(where + ": alerting time must be >= 0");
      if (l.early_alerting_time_s < l.alerting_time_s)
        fail(where + ": early alerting time must be >= alerting time");
    }
  }
  bool found = false;
  for (const auto& a : alerters) found |= a.name == default_alerter;
  if (!found) fail("default alerter '" + default_alerter + "' is not among the alerters");
  if (!(params.lookahead_time_s > 0)) fail("lookahead time must be > 0");
  if (params.hysteresis_time_s < 0 || params.persistence_time_s < 0)
    fail("hysteresis and persistence times must be >= 0");
  if (params.alerting_m > params.alerting_n) fail("alerting_m must be <= alerting_n");
}

namespace {

// Reads detector `det` of alerter `an` (keys <an>_load_core_detection_<det>, <an>_<det>_...).
Detector read_detector(ConfReader& r, const std::string& an, const std::string& det,
                       const std::string& id, int ref_line) {
  using daa::Dimension;
  const std::string type_key = an + "_load_core_detection_" + det;
  if (!r.has(type_key))
    r.fail(ref_line, "detector '" + det + "' of alerter '" + an + "' has no '" + type_key + "'");
  const std::string type = r.text(type_key);
  DetectorKind kind = DetectorKind::kWcvTaumod;
  if (!parse_kind(type, kind))
    r.fail(r.line_of(type_key), "key '" + type_key + "': detector class '" + type +
                                    "' not supported (WCV_TAUMOD, WCV_TCPA, WCV_TAUMOD_SUM, "
                                    "CDCylinder, TCAS3D)");
  const std::string p = an + "_" + det + "_";
  try {
    if (kind == DetectorKind::kCdCylinder) {
      WcvTable t;
      t.dthr_m = t.hmd_m = r.quantity(p + "D", Dimension::kLength);
      t.zthr_m = r.quantity(p + "H", Dimension::kLength);
      t.tthr_s = t.tcoa_s = 0;
      return Detector(id, kind, t);
    }
    if (kind == DetectorKind::kTcas3d) {
      const bool filter = r.boolean(p + "TCAS_HMDFilter", true);
      std::vector<TcasLevel> levels;
      for (int i = 1; i <= 8; ++i) {
        const std::string n = "_" + std::to_string(i);
        TcasLevel l;
        l.ceiling_alt_m = i <= 7 ? r.quantity(p + "TCAS_level" + n, Dimension::kLength)
                                 : std::numeric_limits<double>::infinity();
        l.table.tthr_s = r.quantity(p + "TCAS_TAU" + n, Dimension::kTime);
        l.table.tcoa_s = r.quantity(p + "TCAS_TCOA" + n, Dimension::kTime);
        l.table.dthr_m = r.quantity(p + "TCAS_DMOD" + n, Dimension::kLength);
        l.table.zthr_m = r.quantity(p + "TCAS_ZTHR" + n, Dimension::kLength);
        l.table.hmd_m = r.quantity(p + "TCAS_HMD" + n, Dimension::kLength);
        levels.push_back(l);
      }
      // TCASTable: sensitivity level i applies below TCAS_level_i, level 8 above level 7's.
      return Detector(id, levels, filter);
    }
    WcvTable t;
    t.dthr_m = r.quantity(p + "WCV_DTHR", Dimension::kLength);
    t.hmd_m = t.dthr_m;  // DAIDALUS WCV_tvar: the dcpa filter is DTHR (DO-365 HMD* = DMOD)
    t.zthr_m = r.quantity(p + "WCV_ZTHR", Dimension::kLength);
    t.tthr_s = r.quantity(p + "WCV_TTHR", Dimension::kTime);
    t.tcoa_s = r.quantity(p + "WCV_TCOA", Dimension::kTime, 0.0);
    return Detector(id, kind, t);
  } catch (const std::invalid_argument& e) {
    r.fail(r.line_of(type_key), e.what());
  }
}

}  // namespace

DaidalusConfig parse_daidalus_conf(std::istream& in, const std::string& name) {
  using daa::Dimension;
  ConfReader r(in, name);
  DaidalusConfig c;
  AlertingParameters& p = c.params;
  p.lookahead_time_s = r.quantity("lookahead_time", Dimension::kTime, p.lookahead_time_s);
  p.hysteresis_time_s = r.quantity("hysteresis_time", Dimension::kTime, p.hysteresis_time_s);
  p.persistence_time_s = r.quantity("persistence_time", Dimension::kTime, p.persistence_time_s);
  p.alerting_m = r.integer("alerting_m", 0);
  p.alerting_n = r.integer("alerting_n", 0);
  p.horizontal_nmac_m = r.quantity("horizontal_nmac", Dimension::kLength, p.horizontal_nmac_m);
  p.vertical_nmac_m = r.quantity("vertical_nmac", Dimension::kLength, p.vertical_nmac_m);
  p.bubble_radius_m =
      r.quantity("dsaa_safety_bubble_radius", Dimension::kLength, p.bubble_radius_m);
  SumParameters& z = p.sum;
  z.h_pos_z_score = r.quantity("h_pos_z_score", Dimension::kNone, 0.0);
  z.h_vel_z_score_min = r.quantity("h_vel_z_score_min", Dimension::kNone, 0.0);
  z.h_vel_z_score_max = r.quantity("h_vel_z_score_max", Dimension::kNone, 0.0);
  z.h_vel_z_distance_m = r.quantity("h_vel_z_distance", Dimension::kLength, 0.0);
  z.v_pos_z_score = r.quantity("v_pos_z_score", Dimension::kNone, 0.0);
  z.v_vel_z_score = r.quantity("v_vel_z_score", Dimension::kNone, 0.0);
  const std::vector<std::string> alerter_names = split_list(r.text("alerters"));
  if (alerter_names.empty()) r.fail(r.line_of("alerters"), "key 'alerters': lists no alerter");
  for (const std::string& an : alerter_names) {
    Alerter a;
    a.name = an;
    for (int n = 1; n <= 10; ++n) {
      const std::string pre = an + "_alert_" + std::to_string(n) + "_";
      if (!r.has(pre + "detector")) break;
      AlertLevel l;
      const std::string det = r.text(pre + "detector");
      l.detector = an + "_" + det;
      l.alerting_time_s = r.quantity(pre + "alerting_time", Dimension::kTime);
      l.early_alerting_time_s =
          r.quantity(pre + "early_alerting_time", Dimension::kTime, l.alerting_time_s);
      if (r.has(pre + "region") && !parse_region(r.text(pre + "region"), l.region))
        r.fail(r.line_of(pre + "region"),
               "key '" + pre + "region': expected NONE, FAR, MID or NEAR");
      const std::pair<const char*, Dimension> spreads[] = {{"spread_hdir", Dimension::kAngle},
                                                           {"spread_hs", Dimension::kSpeed},
                                                           {"spread_vs", Dimension::kSpeed},
                                                           {"spread_alt", Dimension::kLength}};
      for (const auto& [field, dim] : spreads) {
        const std::string k = pre + field;
        if (r.quantity(k, dim, 0.0) != 0)
          r.fail(r.line_of(k), "key '" + k + "': kinematic alerting (spread > 0) is not "
                               "supported by DSAA; set it to 0");
      }
      if (!c.detectors.count(l.detector))
        c.detectors.emplace(l.detector,
                            read_detector(r, an, det, l.detector, r.line_of(pre + "detector")));
      a.levels.push_back(l);
    }
    if (a.levels.empty())
      r.fail(r.line_of("alerters"), "alerter '" + an + "' has no '" + an + "_alert_1_detector'");
    c.alerters.push_back(a);
  }
  c.default_alerter = r.has("dsaa_default_alerter") ? r.text("dsaa_default_alerter")
                                                    : c.alerters.front().name;
  c.other_keys = r.unused_daidalus_keys();
  c.validate(name);
  return c;
}

std::string unused_keys_note(const DaidalusConfig& c, const std::string& source) {
  if (c.other_keys.empty()) return "";
  std::string s = source + ": " + std::to_string(c.other_keys.size()) +
                  " DAIDALUS keys accepted but not used by DSAA:";
  for (const auto& [k, v] : c.other_keys) s += " " + k;
  return s;
}

DaidalusConfig read_daidalus_conf(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw AlertingConfigError(path + ": cannot open");
  return parse_daidalus_conf(in, path);
}

namespace {

// A length given as <base>_m, <base>_ft or <base>_nmi (exactly one).
double yaml_length(const config::Config& c, const std::string& base, double fallback, bool required) {
  int n = 0;
  double v = fallback;
  if (c.has(base + "_m")) { v = c.get_range(base + "_m", 0, 1e7); ++n; }
  if (c.has(base + "_ft")) { v = core::ft_to_m(c.get_range(base + "_ft", 0, 1e8)); ++n; }
  if (c.has(base + "_nmi")) { v = core::nmi_to_m(c.get_range(base + "_nmi", 0, 1e4)); ++n; }
  if (n > 1) c.fail(base + "_m", "give only one of " + base + "_m, _ft, _nmi");
  if (n == 0 && required) c.fail(base + "_m", "is required but missing (or _ft, _nmi)");
  return v;
}

}  // namespace

DaidalusConfig load_daidalus_yaml(const config::Config& c) {
  c.check_keys({"lookahead_time_s", "hysteresis_time_s", "persistence_time_s", "alerting_m",
                "alerting_n", "horizontal_nmac_m", "horizontal_nmac_ft", "vertical_nmac_m",
                "vertical_nmac_ft", "safety_bubble_radius_m", "safety_bubble_radius_ft",
                "default_alerter", "detectors", "alerters"});
  DaidalusConfig d;
  AlertingParameters& p = d.params;
  p.lookahead_time_s = c.get_positive("lookahead_time_s", p.lookahead_time_s);
  p.hysteresis_time_s = c.get_range("hysteresis_time_s", 0, 1e4, 0);
  p.persistence_time_s = c.get_range("persistence_time_s", 0, 1e4, 0);
  p.alerting_m = static_cast<int>(c.get_range("alerting_m", 0, 1000, 0));
  p.alerting_n = static_cast<int>(c.get_range("alerting_n", 0, 1000, 0));
  p.horizontal_nmac_m = yaml_length(c, "horizontal_nmac", p.horizontal_nmac_m, false);
  p.vertical_nmac_m = yaml_length(c, "vertical_nmac", p.vertical_nmac_m, false);
  p.bubble_radius_m = yaml_length(c, "safety_bubble_radius", p.bubble_radius_m, false);
  for (const config::Config& dc : c.list("detectors")) {
    dc.check_keys({"id", "type", "dthr_m", "dthr_ft", "dthr_nmi", "hmd_m", "hmd_ft", "hmd_nmi",
                   "zthr_m", "zthr_ft", "tthr_s", "tcoa_s"});
    const std::string id = dc.get<std::string>("id");
    DetectorKind kind = DetectorKind::kWcvTaumod;
    parse_kind(dc.get_enum("type", {"WCV_TAUMOD", "WCV_TCPA"}), kind);
    WcvTable t;
    t.dthr_m = yaml_length(dc, "dthr", 0, true);
    t.hmd_m = yaml_length(dc, "hmd", t.dthr_m, false);
    t.zthr_m = yaml_length(dc, "zthr", 0, true);
    t.tthr_s = dc.get_range("tthr_s", 0, 1e4);
    t.tcoa_s = dc.get_range("tcoa_s", 0, 1e4, 0);
    if (d.detectors.count(id)) dc.fail("id", "detector '" + id + "' defined twice");
    try {
      d.detectors.emplace(id, Detector(id, kind, t));
    } catch (const std::invalid_argument& e) {
      dc.fail("hmd_m", e.what());
    }
  }
  for (const config::Config& ac : c.list("alerters")) {
    ac.check_keys({"name", "levels"});
    Alerter a;
    a.name = ac.get<std::string>("name");
    for (const config::Config& lc : ac.list("levels")) {
      lc.check_keys({"detector", "alerting_time_s", "early_alerting_time_s", "region"});
      AlertLevel l;
      l.detector = lc.get<std::string>("detector");
      if (!d.detectors.count(l.detector)) lc.fail("detector", "unknown detector '" + l.detector + "'");
      l.alerting_time_s = lc.get_positive("alerting_time_s");
      l.early_alerting_time_s = lc.get_positive("early_alerting_time_s", l.alerting_time_s);
      parse_region(lc.get_enum("region", {"FAR", "MID", "NEAR"}, "MID"), l.region);
      a.levels.push_back(l);
    }
    d.alerters.push_back(a);
  }
  if (d.alerters.empty()) c.fail("alerters", "needs at least one alerter");
  d.default_alerter = c.get<std::string>("default_alerter", d.alerters.front().name);
  d.validate(c.file());
  return d;
}

DaidalusConfig load_alerting_config(const std::string& path) {
  auto ends_with = [&](const std::string& s) {
    return path.size() >= s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0;
  };
  if (ends_with(".conf")) return read_daidalus_conf(path);
  if (ends_with(".yaml") || ends_with(".yml")) {
    const config::Config c = config::Config::load_file(path);
    if (auto a = c.optional_child("alerting")) return load_daidalus_yaml(*a);
    return load_daidalus_yaml(c);
  }
  throw AlertingConfigError(path + ": unknown configuration type (expected .conf or .yaml)");
}

DaidalusConfig default_daidalus_config() {
  DaidalusConfig c;
  const double ft = core::kFootToMetre;
  auto add = [&](const std::string& id, DetectorKind k, double dthr, double zthr, double tthr) {
    WcvTable t{dthr, dthr, zthr, tthr, 0.0};
    c.detectors.emplace(id, Detector(id, k, t));
  };
  add("DWC_Phase_I_det_1", DetectorKind::kWcvTaumod, 0.66 * 1852.0, 700 * ft, 35);
  add("DWC_Phase_I_det_2", DetectorKind::kWcvTaumod, 0.66 * 1852.0, 450 * ft, 35);
  add("DWC_Non_Coop_det_1", DetectorKind::kWcvTaumod, 2200 * ft, 700 * ft, 0);
  add("DWC_Non_Coop_det_2", DetectorKind::kWcvTaumod, 2200 * ft, 450 * ft, 0);
  c.alerters.push_back({"DWC_Phase_I",
                        {{"DWC_Phase_I_det_1", 55, 75, Region::kFar},
                         {"DWC_Phase_I_det_2", 55, 75, Region::kMid},
                         {"DWC_Phase_I_det_2", 25, 55, Region::kNear}}});
  c.alerters.push_back({"DWC_Non_Coop",
                        {{"DWC_Non_Coop_det_1", 55, 110, Region::kFar},
                         {"DWC_Non_Coop_det_2", 55, 110, Region::kMid},
                         {"DWC_Non_Coop_det_2", 25, 55, Region::kNear}}});
  c.default_alerter = "DWC_Non_Coop";
  c.params.hysteresis_time_s = 5.0;
  c.params.persistence_time_s = 4.0;
  c.params.alerting_m = 2;
  c.params.alerting_n = 2;
  c.validate("built-in");
  return c;
}

SumErrors sum_errors(const SumParameters& p, const SumData& own, const SumData& intruder,
                     const Vec3& s) {
  SumErrors e;
  e.s_err_m = p.h_pos_z_score * (own.s_err_m + intruder.s_err_m);
  e.sz_err_m = p.v_pos_z_score * (own.sz_std_m + intruder.sz_std_m);
  const double range = std::max(0.0, horiz(s).norm() - e.s_err_m);
  double z = p.h_vel_z_score_min;
  if (range < p.h_vel_z_distance_m) {
    const double f = range / p.h_vel_z_distance_m;
    z = (1 - f) * p.h_vel_z_score_max + f * p.h_vel_z_score_min;
  }
  e.v_err_mps = z * (own.v_err_mps + intruder.v_err_mps);
  e.vz_err_mps = p.v_vel_z_score * (own.vz_std_mps + intruder.vz_std_mps);
  return e;
}

SumErrors sum_errors(const SumParameters& p, const RelativeState& r) {
  if (r.has_sum_data) return sum_errors(p, r.own_sum, r.intruder_sum, r.position_ned_m);
  return sum_errors(p, SumData{}, sum_data_from_covariance(r.covariance), r.position_ned_m);
}

int raw_alert_level(const DaidalusConfig& cfg, const Alerter& alerter, const Vec3& s,
                    const Vec3& v, int current_level, const SumErrors& e, double own_alt_m) {
  for (int level = alerter.most_severe(); level >= 1; --level) {
    const AlertLevel& l = alerter.levels[static_cast<size_t>(level - 1)];
    // Daidalus.java: the early alerting time holds the level the intruder is at, only.
    const double t = std::min(cfg.params.lookahead_time_s, current_level == level
                                                               ? l.early_alerting_time_s
                                                               : l.alerting_time_s);
    const Detector& d = cfg.detector(l.detector);
    if (d.violation_sum(s, v, e, own_alt_m) ||
        d.conflict_interval_sum(s, v, 0.0, t, e, own_alt_m).conflict())
      return level;
  }
  return 0;
}

AlertingHysteresis::AlertingHysteresis(const AlertingParameters& p)
    : m_(p.alerting_m), n_(p.alerting_n), hysteresis_time_s_(p.hysteresis_time_s),
      persistence_time_s_(p.persistence_time_s) {}

void AlertingHysteresis::reset() {
  window_.clear();
  level_ = 0;
  have_last_ = false;
  have_init_ = false;
}

// MofN.java reset(val): the window holds M copies of `value`, then N - M invalid entries.
void AlertingHysteresis::reset_window(int value) {
  window_.clear();
  for (int i = 0; i < n_; ++i) window_.push_back(i < m_ ? value : -1);
}

int AlertingHysteresis::m_of_n(int raw) {
  if (m_ <= 0 || n_ <= 0 || m_ > n_) return raw;
  window_.pop_front();
  window_.push_back(raw);
  int best = -1;
  for (int level : window_) {
    if (level <= best) continue;
    const int count = static_cast<int>(
        std::count_if(window_.begin(), window_.end(), [&](int x) { return x >= level; }));
    if (count >= m_) best = level;
  }
  return best;
}

int AlertingHysteresis::update(double t, int raw) {
  const bool continuous = have_last_ && t > last_time_s_ && t - last_time_s_ <= hysteresis_time_s_;
  if (!continuous) {
    reset_window(raw);
    level_ = -1;  // AlertingHysteresis.java: no valid alert before this update
    have_init_ = false;
  }
  const int mofn = m_of_n(raw);
  const bool persist = have_init_ && level_ > 0 && mofn < level_ && t >= init_time_s_ &&
                       t - init_time_s_ < persistence_time_s_;
  if (!persist) {
    // The persistence timer restarts only when the level rises.
    if (mofn > 0 && mofn > level_) {
      init_time_s_ = t;
      have_init_ = true;
    }
    level_ = std::max(0, mofn);
  }
  last_time_s_ = t;
  have_last_ = true;
  return level_;
}

}  // namespace dsaa::avoid
