#include "dsaa/render/truth_scene.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dsaa::render {

AircraftType aircraft_type(sim::AircraftType t) {
  switch (t) {
    case sim::AircraftType::Airliner: return AircraftType::kB737_800;
    case sim::AircraftType::Helicopter: return AircraftType::kBell205;
    case sim::AircraftType::Vla:
    case sim::AircraftType::Generic:
    default: return AircraftType::kTecnamP92;
  }
}

Scene scene_from_truth(const sim::TruthSample& t, const Environment& base) {
  if (const auto bad = sim::check_ownship(t)) throw std::invalid_argument("truth: " + *bad);
  const sim::KinematicState& o = t.ownship.state;
  Scene s;
  s.environment = base;
  s.pose.position_ned_m = o.position_ned_m;
  s.pose.heading_rad = o.heading_rad;
  s.pose.pitch_rad = o.pitch_rad;
  s.pose.roll_rad = o.roll_rad;
  s.pose.height_agl_m = t.height_agl_m();
  if (s.pose.height_agl_m < 0)
    throw std::invalid_argument("truth: ownship height above the ground " + std::to_string(s.pose.height_agl_m) +
                                " m is negative (below the ground height " + std::to_string(t.ground_alt_m) + " m)");
  for (const auto& a : t.intruders) {
    if (!sim::usable(a)) throw std::invalid_argument("truth: intruder " + std::to_string(a.id) + " state is not finite");
    Intruder i;
    i.id = static_cast<int>(a.id);
    i.type = aircraft_type(a.type);
    i.position_ned_m = a.state.position_ned_m;
    i.velocity_ned_mps = a.state.velocity_ned_mps;
    i.heading_rad = a.state.heading_rad;
    s.intruders.push_back(i);
  }
  if (std::isfinite(t.sun_azimuth_rad) && std::isfinite(t.sun_elevation_rad)) {
    s.environment.sun.azimuth_ned_rad = t.sun_azimuth_rad;
    s.environment.sun.elevation_rad = t.sun_elevation_rad;
  }
  return s;
}

}  // namespace dsaa::render
