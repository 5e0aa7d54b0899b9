#include "dsaa/sim/truth.hpp"

#include <cmath>

#include "dsaa/config/config.hpp"

namespace dsaa::sim {

TruthSample truth_sample(const Encounter& e, const Snapshot& s, const core::LocalNed& frame) {
  TruthSample t;
  t.t_ns = core::s_to_ns(s.time_s);
  t.sim_time_s = s.time_s;
  const auto aircraft = [&](const AircraftDef& def, const KinematicState& k) {
    return TruthAircraft{def.id, def.spec.type, k, frame.to_geodetic(k.position_ned_m).alt_m};
  };
  t.ownship = aircraft(e.ownship, s.ownship);
  for (std::size_t i = 0; i < s.intruders.size() && i < e.intruders.size(); ++i)
    t.intruders.push_back(aircraft(e.intruders[i], s.intruders[i]));
  t.sun_azimuth_rad = e.sun_azimuth_rad;
  t.sun_elevation_rad = e.sun_elevation_rad;
  t.origin_alt_m = e.origin.alt_m;
  t.ground_alt_m = e.ground_alt_m;
  return t;
}

namespace {
bool finite(const KinematicState& k) {
  return k.position_ned_m.allFinite() && k.velocity_ned_mps.allFinite() && std::isfinite(k.heading_rad) &&
         std::isfinite(k.pitch_rad) && std::isfinite(k.roll_rad);
}
}  // namespace

std::optional<std::string> check_ownship(const TruthSample& t) {
  if (!std::isfinite(t.ground_alt_m) || t.ground_alt_m < -500 || t.ground_alt_m > 9000)
    return "ground height " + std::to_string(t.ground_alt_m) + " m (want a finite WGS84 height in [-500, 9000])";
  if (!std::isfinite(t.origin_alt_m)) return std::string("origin height is not finite");
  if (!finite(t.ownship.state) || !std::isfinite(t.ownship.alt_m)) return std::string("ownship pose is not finite");
  if (t.t_ns < 0) return "sample time " + std::to_string(t.t_ns) + " ns is negative";
  return std::nullopt;
}

bool usable(const TruthAircraft& a) { return finite(a.state) && std::isfinite(a.alt_m); }

void refuse_ground_key(const config::Config& block, const std::string& key) {
  if (block.has(key))
    block.fail(key, "was removed: the ground height is the encounter's ground_alt_m (scenario), carried in "
                    "dsaa/sim/truth (SimTruth.ground_alt_m) to every service (docs/scenarios.md)");
}

}  // namespace dsaa::sim
