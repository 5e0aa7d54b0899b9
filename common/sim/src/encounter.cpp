#include "dsaa/sim/encounter.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "dsaa/config/config.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/daa/daa_file.hpp"

namespace dsaa::sim {

using config::Config;
using core::deg_to_rad;

double RcsTable::of(AircraftType t) const {
  switch (t) {
    case AircraftType::Vla: return vla_m2;
    case AircraftType::Airliner: return airliner_m2;
    case AircraftType::Helicopter: return helicopter_m2;
    default: return generic_m2;
  }
}

RcsTable load_rcs_table(const config::Config& r) {
  r.check_keys({"vla", "airliner", "helicopter", "generic"});
  RcsTable t;
  t.vla_m2 = r.get_positive("vla", t.vla_m2);
  t.airliner_m2 = r.get_positive("airliner", t.airliner_m2);
  t.helicopter_m2 = r.get_positive("helicopter", t.helicopter_m2);
  t.generic_m2 = r.get_positive("generic", t.generic_m2);
  return t;
}

AircraftSpec AircraftSpec::of(AircraftType t) {
  switch (t) {
    case AircraftType::Vla: return {t, 9.3, 6.3, 2.5};
    case AircraftType::Airliner: return {t, 34.3, 39.5, 12.5};
    case AircraftType::Helicopter: return {t, 14.6, 17.4, 4.4};
    case AircraftType::Generic: return {t, 12.0, 9.0, 3.0};
  }
  return {};
}

AircraftType parse_aircraft_type(const std::string& s) {
  if (s == "vla") return AircraftType::Vla;
  if (s == "airliner") return AircraftType::Airliner;
  if (s == "helicopter") return AircraftType::Helicopter;
  if (s == "generic") return AircraftType::Generic;
  throw std::invalid_argument("unknown aircraft type '" + s + "' (vla, airliner, helicopter, generic)");
}

const char* to_string(AircraftType t) {
  switch (t) {
    case AircraftType::Vla: return "vla";
    case AircraftType::Airliner: return "airliner";
    case AircraftType::Helicopter: return "helicopter";
    case AircraftType::Generic: return "generic";
  }
  return "?";
}

namespace {

AircraftDef aircraft_from_yaml(const Config& c, uint32_t id, const core::Geodetic& origin, double duration) {
  c.check_keys({"name", "type", "initial", "segments"});
  AircraftDef a;
  a.id = id;
  a.name = c.get<std::string>("name", id == 0 ? "ownship" : "intruder" + std::to_string(id));
  const auto type = c.get_enum("type", {"vla", "airliner", "helicopter", "generic"}, "vla");
  a.spec = AircraftSpec::of(parse_aircraft_type(type));
  const Config init = c.child("initial");
  init.check_keys({"north_m", "east_m", "alt_m", "speed_mps", "heading_deg", "climb_rate_mps"});
  const Vec3 p(init.get_range("north_m", -1e5, 1e5, 0), init.get_range("east_m", -1e5, 1e5, 0),
               -(init.get_range("alt_m", -500, 20000) - origin.alt_m));
  const double speed = init.get_range("speed_mps", 0, 400);
  const double heading = init.get_angle("heading_deg");
  const double climb = init.get_range("climb_rate_mps", -50, 50, 0);
  std::vector<Segment> segs;
  if (c.has("segments")) {
    for (const auto& s : c.list("segments")) {
      s.check_keys({"duration_s", "turn_rate_deg_s", "climb_rate_mps", "accel_mps2"});
      Segment g;
      g.duration_s = s.get_positive("duration_s");
      g.turn_rate_rad_s = deg_to_rad(s.get_range("turn_rate_deg_s", -30, 30, 0));
      g.climb_rate_mps = s.get_range("climb_rate_mps", -50, 50, 0);
      g.accel_mps2 = s.get_range("accel_mps2", -10, 10, 0);
      segs.push_back(g);
    }
  }
  a.trajectory = std::make_shared<ScriptedTrajectory>(p, speed, heading, climb, segs, duration + 1.0);
  return a;
}

autopilot::AutopilotLimits limits_from(const Config& c) {
  if (auto l = c.optional_child("ownship_limits")) return autopilot::load_limits(*l);
  return {};
}

}  // namespace

Encounter encounter_from_yaml(const Config& root) {
  const Config c = root.child("encounter");
  c.check_keys({"name", "duration_s", "origin", "ground_alt_m", "sun", "ownship", "intruders", "ownship_limits"});
  Encounter e;
  e.name = c.get<std::string>("name");
  e.duration_s = c.get_range("duration_s", 1, 36000);
  const Config o = c.child("origin");
  o.check_keys({"lat_deg", "lon_deg", "alt_m"});
  e.origin = {deg_to_rad(o.get_range("lat_deg", -89, 89)), deg_to_rad(o.get_range("lon_deg", -180, 180)),
              o.get_range("alt_m", -500, 9000, 0)};
  e.ground_alt_m = c.get_range("ground_alt_m", -500, 9000, e.origin.alt_m);
  if (auto s = c.optional_child("sun")) {
    s->check_keys({"azimuth_deg", "elevation_deg"});
    e.sun_azimuth_rad = s->get_angle("azimuth_deg");
    e.sun_elevation_rad = s->get_angle("elevation_deg");
  }
  e.ownship = aircraft_from_yaml(c.child("ownship"), 0, e.origin, e.duration_s);
  uint32_t id = 1;
  for (const auto& i : c.list("intruders")) e.intruders.push_back(aircraft_from_yaml(i, id++, e.origin, e.duration_s));
  if (e.intruders.empty()) c.fail("intruders", "needs at least one intruder");
  e.ownship_limits = limits_from(c);
  return e;
}

Encounter encounter_from_daa(const std::string& path) {
  const daa::DaaFile f = daa::read_daa(path);
  if (f.aircraft.size() < 2) throw daa::DaaError(path + ": needs an own-ship and at least one intruder");
  Encounter e;
  e.name = std::filesystem::path(path).stem().string();
  const auto& own0 = f.aircraft[0].samples.front();
  e.origin = f.geodetic ? core::Geodetic{own0.lla.lat_rad, own0.lla.lon_rad, 0.0} : core::Geodetic{};
  e.ground_alt_m = 0;
  const core::LocalNed frame(e.origin);
  double t0 = 1e300, t1 = -1e300;
  for (const auto& a : f.aircraft) {
    t0 = std::min(t0, a.samples.front().time_s);
    t1 = std::max(t1, a.samples.back().time_s);
  }
  // The encounter lasts while the own-ship and at least one intruder are recorded.
  const double own_end = f.aircraft[0].samples.back().time_s;
  e.duration_s = std::min(t1, own_end) - t0;
  uint32_t id = 0;
  for (const auto& a : f.aircraft) {
    std::vector<Sample> s;
    s.reserve(a.samples.size());
    for (const auto& d : a.samples)
      s.push_back({d.time_s - t0, daa::position_ned(d, f.geodetic, frame), daa::velocity_ned(d)});
    if (s.size() < 2) throw daa::DaaError(path + ": aircraft '" + a.name + "' has fewer than two samples");
    AircraftDef def;
    def.id = id;
    def.name = a.name;
    def.spec = AircraftSpec::of(id == 0 ? AircraftType::Helicopter : AircraftType::Vla);  // NRC: Bell 205 vs GA
    def.trajectory = std::make_shared<SampledTrajectory>(std::move(s));
    if (id == 0) e.ownship = def;
    else e.intruders.push_back(def);
    ++id;
  }
  // Helicopter limits for the NRC surrogate (Bell 205): slower, tighter turns.
  e.ownship_limits.min_speed_mps = 5.0;  // the autopilot needs a positive floor
  e.ownship_limits.max_speed_mps = 60.0;
  return e;
}

Encounter load_encounter(const std::string& path) {
  const auto ext = std::filesystem::path(path).extension().string();
  if (ext == ".daa") return encounter_from_daa(path);
  if (ext == ".yaml" || ext == ".yml") return encounter_from_yaml(Config::load_file(path));
  throw std::invalid_argument(path + ": unknown encounter format (expected .yaml, .yml or .daa)");
}

namespace {
// Thesis 5.3: flights from Castelvolturno (Caserta); FLARE (a TECNAM P92) at 900 m, 40 m/s,
// and one VLA intruder. `sun` and `intruder` are YAML flow maps.
std::string flare_vs_vla(const std::string& name, int duration_s, const std::string& sun, int own_heading_deg,
                         const std::string& intruder_name, const std::string& intruder) {
  return "encounter:\n  name: " + name + "\n  duration_s: " + std::to_string(duration_s) +
         "\n  origin: {lat_deg: 41.03, lon_deg: 13.94, alt_m: 0}\n  sun: " + sun +
         "\n  ownship:\n    name: FLARE\n    type: vla\n"
         "    initial: {north_m: 0, east_m: 0, alt_m: 900, speed_mps: 40, heading_deg: " +
         std::to_string(own_heading_deg) + "}\n  intruders:\n    - name: " + intruder_name +
         "\n      type: vla\n      initial: " + intruder + "\n";
}

const std::map<std::string, std::string>& builtins() {
  const std::string sun = "{azimuth_deg: 200, elevation_deg: 40}";
  static const std::map<std::string, std::string> m = {
      {"quasi_frontal", flare_vs_vla("quasi_frontal", 80, sun, 0, "VLA-intruder",
                                     "{north_m: 5600, east_m: 180, alt_m: 930, speed_mps: 42, heading_deg: 183}")},
      // The thesis's quasi-frontal flight test: parallel routes, the intruder at another flight
      // level, flown without the autonomous logic engaged (the main job runs avoidance advisory).
      // Inside DO-365 well clear (so it alerts) but outside an NMAC (152 m / 30 m).
      {"quasi_frontal_test", flare_vs_vla("quasi_frontal_test", 80, sun, 0, "VLA-intruder",
                                          "{north_m: 5600, east_m: 150, alt_m: 960, speed_mps: 42, heading_deg: 180}")},
      {"chasing", flare_vs_vla("chasing", 120, "{azimuth_deg: 160, elevation_deg: 45}", 90, "VLA-chased",
                               "{north_m: 15, east_m: 350, alt_m: 915, speed_mps: 43, heading_deg: 90}")},
      {"head_on", flare_vs_vla("head_on", 70, sun, 0, "VLA-head-on",
                               "{north_m: 4800, east_m: 0, alt_m: 905, speed_mps: 40, heading_deg: 180}")},
      {"crossing", flare_vs_vla("crossing", 80, sun, 0, "VLA-crossing",
                                "{north_m: 2400, east_m: 2400, alt_m: 900, speed_mps: 40, heading_deg: 270}")},
  };
  return m;
}
}  // namespace

Encounter builtin_encounter(const std::string& name) {
  const auto& m = builtins();
  auto it = m.find(name);
  if (it == m.end()) {
    std::string known;
    for (const auto& n : builtin_encounter_names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown built-in encounter '" + name + "' (" + known + ")");
  }
  return encounter_from_yaml(Config::from_string(it->second, "builtin:" + name));
}

std::vector<std::string> builtin_encounter_names() {
  std::vector<std::string> v;
  for (const auto& [k, _] : builtins()) v.push_back(k);
  return v;
}

}  // namespace dsaa::sim
