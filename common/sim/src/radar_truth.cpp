#include "dsaa/sim/radar_truth.hpp"

namespace dsaa::sim {

std::optional<radar::Scene> radar_scene(const TruthSample& t, const RcsTable& rcs, uint64_t& bad_intruders) {
  if (check_ownship(t)) return std::nullopt;
  const KinematicState& o = t.ownship.state;
  radar::Scene s;
  s.time_ns = t.t_ns;
  s.ownship = {o.position_ned_m, o.velocity_ned_mps, o.heading_rad, o.pitch_rad, o.roll_rad, t.height_agl_m()};
  for (const auto& a : t.intruders) {
    if (!usable(a)) {
      ++bad_intruders;
      continue;
    }
    s.targets.push_back({a.id, a.state.position_ned_m, a.state.velocity_ned_mps, rcs.of(a.type)});
  }
  return s;
}

}  // namespace dsaa::sim
