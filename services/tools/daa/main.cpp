// dsaa-daa --conf FILE(.conf|.yaml) --out FILE.csv [--alerter NAME]
//          [--projection daidalus|wgs84] ENCOUNTER.daa
// Runs the DO-365 alerting (common/avoid) at every time step of a DAIDALUS encounter file and
// writes one CSV row per time step and intruder; a per-intruder summary goes to stderr.
// Geodetic files are projected as DAIDALUS does (spherical earth, ENUProjection) unless
// --projection wgs84 asks for the WGS-84 tangent plane. DAIDALUS keys of the .conf that DSAA
// does not use are listed once on stderr. `--builtin NAME` (quasi_frontal, chasing, head_on,
// crossing, quasi_frontal_test) replaces the file with a built-in encounter of common/sim,
// sampled at 10 Hz as a Euclidean .daa (east, north, up about the scenario origin).
//
// dsaa-daa --conf FILE --out TRACE.csv --closed-loop [--avoid-config avoidance.yaml] ENC.daa
// Flies the encounter in the library closed loop (common/avoid/closed_loop.hpp) with and
// without avoidance, writes the trace with avoidance (own-ship and intruder NED positions,
// alert level, command active, and the own-ship without avoidance) and prints both miss distances to stderr.
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>

#include "dsaa/avoid/closed_loop.hpp"
#include "dsaa/avoid/daa_alerting.hpp"
#include "dsaa/config/config.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/sim/encounter.hpp"

namespace {

int usage(const char* why) {
  std::fprintf(stderr,
               "dsaa-daa: %s\nusage: dsaa-daa --conf FILE(.conf|.yaml) --out FILE.csv "
               "[--alerter NAME] [--projection daidalus|wgs84] (ENCOUNTER.daa | --builtin NAME)\n"
               "       dsaa-daa --conf FILE --out TRACE.csv --closed-loop "
               "[--avoid-config avoidance.yaml] ENCOUNTER.daa\n",
               why);
  return 2;
}

/// --closed-loop: avoidance config from the `avoidance` section of a service config.
int run_closed_loop_mode(const dsaa::avoid::DaidalusConfig& cfg, const dsaa::daa::DaaFile& f,
                         const std::string& encounter, const std::string& out,
                         const std::string& avoid_config) {
  using namespace dsaa;
  avoid::AvoidanceConfig decision;
  autopilot::AutopilotLimits limits;
  if (!avoid_config.empty()) {
    const auto c = config::Config::load_file(avoid_config).child("avoidance");
    if (auto d = c.optional_child("decision")) decision = avoid::load_avoidance_config(*d);
    if (auto a = c.optional_child("autopilot")) limits = autopilot::load_limits(*a);
  }
  avoid::ClosedLoopConfig off_cfg;
  off_cfg.avoidance = false;
  std::vector<avoid::ClosedLoopSample> off_trace;
  const auto off = avoid::run_closed_loop(f, cfg, limits, decision, off_cfg, &off_trace);
  std::vector<avoid::ClosedLoopSample> trace;
  const auto on = avoid::run_closed_loop(f, cfg, limits, decision, avoid::ClosedLoopConfig{}, &trace);
  std::ofstream os(out);
  if (!os) throw std::runtime_error(out + ": cannot open for writing");
  os << "time_s,own_n_m,own_e_m,own_d_m";
  for (size_t i = 1; i < f.aircraft.size(); ++i) os << ",intr" << i << "_n_m,intr" << i << "_e_m,intr" << i << "_d_m";
  os << ",max_alert_level,active,off_own_n_m,off_own_e_m,off_own_d_m\n";
  char buf[96];
  for (size_t k = 0; k < trace.size(); ++k) {
    const auto& s = trace[k];
    std::snprintf(buf, sizeof buf, "%.2f,%.2f,%.2f,%.2f", s.time_s, s.own_ned_m.x(), s.own_ned_m.y(), s.own_ned_m.z());
    os << buf;
    for (const auto& p : s.intruders_ned_m) {
      std::snprintf(buf, sizeof buf, ",%.2f,%.2f,%.2f", p.x(), p.y(), p.z());
      os << buf;
    }
    os << "," << s.max_alert_level << "," << (s.active ? 1 : 0);
    if (k < off_trace.size()) {
      const auto& o = off_trace[k].own_ned_m;
      std::snprintf(buf, sizeof buf, ",%.2f,%.2f,%.2f", o.x(), o.y(), o.z());
      os << buf;
    } else {
      os << ",,,";
    }
    os << "\n";
  }
  std::fprintf(stderr,
               "%s: without avoidance min hsep %.1f m (vsep %.1f m) %s; with avoidance min hsep %.1f m "
               "(vsep %.1f m), min distance %.1f m, %s%s, first command %.1f s before CPA: %s\n",
               encounter.c_str(), off.min_hsep_m, off.vsep_at_min_hsep_m, off.nmac ? "NMAC" : "no NMAC",
               on.min_hsep_m, on.vsep_at_min_hsep_m, on.min_distance_m, on.nmac ? "NMAC" : "no NMAC",
               on.well_clear_violated ? ", well clear violated" : ", well clear",
               on.first_command_time_s < 0 ? 0.0 : off.time_of_min_hsep_s - on.first_command_time_s,
               on.first_maneuver.c_str());
  return on.nmac ? 3 : 0;
}

/// A built-in encounter as a Euclidean .daa file: every aircraft sampled at 10 Hz over the
/// own-ship's trajectory (positions east, north, up about the scenario origin).
dsaa::daa::DaaFile builtin_as_daa(const std::string& name) {
  using namespace dsaa;
  const sim::Encounter e = sim::builtin_encounter(name);
  daa::DaaFile f;
  f.geodetic = false;
  auto sample = [&](const std::string& who, const sim::Trajectory& tr) {
    daa::DaaTrack t;
    t.name = who;
    for (int k = 0;; ++k) {
      const double ts = tr.start_s() + 0.1 * k;
      if (ts > tr.end_s() + 1e-9) break;
      const sim::KinematicState st = tr.at(ts);
      daa::DaaSample s;
      s.time_s = ts;
      s.position_enu_m = {st.position_ned_m.y(), st.position_ned_m.x(), e.origin.alt_m - st.position_ned_m.z()};
      s.velocity_enu_mps = {st.velocity_ned_mps.y(), st.velocity_ned_mps.x(), -st.velocity_ned_mps.z()};
      t.samples.push_back(s);
    }
    f.aircraft.push_back(std::move(t));
  };
  sample(e.ownship.name.empty() ? "ownship" : e.ownship.name, *e.ownship.trajectory);
  for (const auto& in : e.intruders) sample(in.name, *in.trajectory);
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  std::string conf, out, alerter, encounter, avoid_config, projection_name = "daidalus", builtin;
  bool closed_loop = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& dst) {
      if (i + 1 >= argc) return false;
      dst = argv[++i];
      return true;
    };
    if (a == "--conf") {
      if (!value(conf)) return usage("--conf needs a file");
    } else if (a == "--out") {
      if (!value(out)) return usage("--out needs a file");
    } else if (a == "--alerter") {
      if (!value(alerter)) return usage("--alerter needs a name");
    } else if (a == "--projection") {
      if (!value(projection_name)) return usage("--projection needs daidalus or wgs84");
    } else if (a == "--builtin") {
      if (!value(builtin)) return usage("--builtin needs a name");
    } else if (a == "--closed-loop") {
      closed_loop = true;
    } else if (a == "--avoid-config") {
      if (!value(avoid_config)) return usage("--avoid-config needs a file");
    } else if (a == "-h" || a == "--help") {
      usage("help");
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      return usage(("unknown option " + a).c_str());
    } else if (encounter.empty()) {
      encounter = a;
    } else {
      return usage("only one encounter file");
    }
  }
  if (conf.empty()) return usage("--conf is required");
  if (out.empty()) return usage("--out is required");
  if (encounter.empty() == builtin.empty())
    return usage("give one encounter: a .daa file or --builtin NAME");
  dsaa::avoid::Projection projection = dsaa::avoid::Projection::kDaidalusSpherical;
  if (!dsaa::avoid::parse_projection(projection_name, projection))
    return usage(("--projection: expected daidalus or wgs84, got '" + projection_name + "'").c_str());
  try {
    const dsaa::avoid::DaidalusConfig cfg = dsaa::avoid::load_alerting_config(conf);
    if (!alerter.empty()) cfg.alerter(alerter);  // fails early on an unknown name
    const std::string note = dsaa::avoid::unused_keys_note(cfg, conf);
    if (!note.empty()) std::fprintf(stderr, "dsaa-daa: %s\n", note.c_str());
    if (!builtin.empty()) encounter = "builtin:" + builtin;
    const dsaa::daa::DaaFile f =
        builtin.empty() ? dsaa::daa::read_daa(encounter) : builtin_as_daa(builtin);
    if (f.aircraft.size() < 2) throw std::runtime_error(encounter + ": no intruder in the file");
    if (closed_loop) return run_closed_loop_mode(cfg, f, encounter, out, avoid_config);
    const auto rows = dsaa::avoid::run_alerting(f, cfg, alerter, projection);
    std::ofstream os(out);
    if (!os) throw std::runtime_error(out + ": cannot open for writing");
    dsaa::avoid::write_alert_csv(os, rows);
    os.close();
    if (!os) throw std::runtime_error(out + ": write failed");
    for (const auto& s : dsaa::avoid::summarise(rows, cfg.params)) {
      std::fprintf(stderr,
                   "%s: ownship %s intruder %s: max alert %d, first alert L1 %.1f L2 %.1f "
                   "L3 %.1f s, min hsep %.1f m (vsep %.1f m) at %.1f s, %s\n",
                   encounter.c_str(), f.aircraft[0].name.c_str(), s.intruder.c_str(),
                   s.max_alert_level, s.first_alert_time_s[1], s.first_alert_time_s[2],
                   s.first_alert_time_s[3], s.min_hsep_m, s.vsep_at_min_hsep_m,
                   s.time_of_min_hsep_s, s.nmac ? "NMAC" : "no NMAC");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dsaa-daa: %s\n", e.what());
    return 1;
  }
  return 0;
}
