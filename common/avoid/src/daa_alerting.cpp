#include "dsaa/avoid/daa_alerting.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <ostream>

namespace dsaa::avoid {

const char* const kAlertCsvHeader =
    "time_s,ownship,intruder,alerter,alert_level,time_to_violation_s,hsep_m,vsep_m,"
    "hclosure_mps,vclosure_mps,hmd_m,vmd_m,tcpa_s,dcpa_m,taumod_s";

bool parse_projection(const std::string& s, Projection& p) {
  if (s == "daidalus") p = Projection::kDaidalusSpherical;
  else if (s == "wgs84") p = Projection::kWgs84Tangent;
  else return false;
  return true;
}

namespace {
SumData sum_of(const daa::DaaSample& x) {
  const auto& d = x.std;
  return sum_data_from_std(d[0], d[1], d[2], d[3], d[4], d[5], d[6], d[7]);
}
}  // namespace

std::optional<RelativeState> relative_state_at(const daa::DaaFile& f, size_t intruder, double t,
                                               Projection projection) {
  if (f.aircraft.empty() || intruder >= f.aircraft.size()) return std::nullopt;
  daa::DaaSample own, in;
  if (!daa::state_at(f.aircraft[0], t, own) || !daa::state_at(f.aircraft[intruder], t, in))
    return std::nullopt;
  RelativeState r;
  if (f.geodetic && projection == Projection::kDaidalusSpherical) {
    // Daidalus.java: every state projected about the own-ship (ENUProjection).
    r = relative_state(Vec3::Zero(),
                       daa::project_velocity_spherical_ned(own.lla, own.lla, own.velocity_enu_mps),
                       daa::project_spherical_ned(own.lla, in.lla),
                       daa::project_velocity_spherical_ned(own.lla, in.lla, in.velocity_enu_mps));
  } else {
    core::LocalNed frame;
    if (f.geodetic) frame = core::LocalNed(own.lla);
    const Vec3 own_p = daa::position_ned(own, f.geodetic, frame);
    const Vec3 in_p = daa::position_ned(in, f.geodetic, frame);
    r = relative_state(own_p, daa::velocity_ned(own), in_p, daa::velocity_ned(in));
  }
  r.own_altitude_m = f.geodetic ? own.lla.alt_m : own.position_enu_m.z();
  if (f.has_std) {
    r.has_sum_data = true;
    r.own_sum = sum_of(own);
    r.intruder_sum = sum_of(in);
  }
  return r;
}

std::vector<AlertRow> run_alerting(const daa::DaaFile& f, const DaidalusConfig& cfg,
                                   const std::string& alerter, Projection projection) {
  std::vector<AlertRow> rows;
  if (f.aircraft.size() < 2) return rows;
  ThreatAssessor assessor(cfg);
  for (const daa::DaaSample& os : f.aircraft[0].samples) {
    for (size_t i = 1; i < f.aircraft.size(); ++i) {
      const auto r = relative_state_at(f, i, os.time_s, projection);
      if (!r) continue;
      AlertRow row;
      row.time_s = os.time_s;
      row.ownship = f.aircraft[0].name;
      row.intruder = f.aircraft[i].name;
      row.a = assessor.assess(os.time_s, i, *r, alerter);
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

void write_alert_csv(std::ostream& out, const std::vector<AlertRow>& rows) {
  out << kAlertCsvHeader << "\n";
  char buf[512];
  for (const AlertRow& r : rows) {
    const ThreatAssessment& a = r.a;
    char ttv[32] = "", tau[32] = "";
    if (a.time_to_violation_s) std::snprintf(ttv, sizeof ttv, "%.3f", *a.time_to_violation_s);
    if (a.taumod_s) std::snprintf(tau, sizeof tau, "%.3f", *a.taumod_s);
    std::snprintf(buf, sizeof buf, "%.3f,%s,%s,%s,%d,%s,%.3f,%.3f,%.4f,%.4f,%.3f,%.3f,%.3f,%.3f,%s\n",
                  r.time_s, r.ownship.c_str(), r.intruder.c_str(), a.alerter.c_str(),
                  a.alert_level, ttv, a.hsep_m, a.vsep_m, a.hclosure_mps, a.vclosure_mps, a.hmd_m,
                  a.vmd_m, a.tcpa_s, a.dcpa_m, tau);
    out << buf;
  }
}

std::vector<EncounterSummary> summarise(const std::vector<AlertRow>& rows,
                                        const AlertingParameters& p) {
  std::map<std::string, EncounterSummary> by;
  std::vector<std::string> order;
  for (const AlertRow& r : rows) {
    auto it = by.find(r.intruder);
    if (it == by.end()) {
      EncounterSummary s;
      s.intruder = r.intruder;
      s.min_range_m = INFINITY;
      s.min_hsep_m = INFINITY;
      it = by.emplace(r.intruder, s).first;
      order.push_back(r.intruder);
    }
    EncounterSummary& s = it->second;
    const ThreatAssessment& a = r.a;
    s.max_alert_level = std::max(s.max_alert_level, a.alert_level);
    for (int l = 1; l <= 3; ++l)
      if (a.alert_level >= l && s.first_alert_time_s[l] < 0) s.first_alert_time_s[l] = r.time_s;
    s.min_range_m = std::min(s.min_range_m, std::hypot(a.hsep_m, a.vsep_m));
    if (a.hsep_m < s.min_hsep_m) {
      s.min_hsep_m = a.hsep_m;
      s.vsep_at_min_hsep_m = a.vsep_m;
      s.time_of_min_hsep_s = r.time_s;
    }
    if (a.hsep_m < p.horizontal_nmac_m && a.vsep_m < p.vertical_nmac_m) s.nmac = true;
  }
  std::vector<EncounterSummary> out;
  for (const auto& n : order) out.push_back(by[n]);
  return out;
}

}  // namespace dsaa::avoid
