// One instant of simulation truth in library types (the content of dsaa/sim/truth, DDS-free):
// what the scenario publishes and what every simulated sensor (radar_sim, scene_projector) and
// the batch chain turn into their own scenes, from one definition.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dsaa/core/frames.hpp"
#include "dsaa/sim/encounter.hpp"
#include "dsaa/sim/engine.hpp"

namespace dsaa::sim {

struct TruthAircraft {
  uint32_t id = 0;
  AircraftType type = AircraftType::Generic;
  KinematicState state;  // NED at the scenario origin
  double alt_m = 0;      // [m] WGS84 ellipsoid height (geodetic, as published)
};

struct TruthSample {
  int64_t t_ns = 0;       // scenario time (the header's sample time)
  double sim_time_s = 0;
  TruthAircraft ownship;
  std::vector<TruthAircraft> intruders;
  double sun_azimuth_rad = core::kPi, sun_elevation_rad = 0.6;
  /// [m] WGS84 height of the scenario's NED origin.
  double origin_alt_m = 0;
  /// [m] WGS84 height of the flat ground: the encounter's `ground_alt_m`, the one ground of every
  /// service (radar clutter, the rendered horizon and ground).
  double ground_alt_m = 0;
  /// Own-ship height above that ground in the scenario's flat NED frame: origin height - down -
  /// ground. The sensors' world is that frame (the renderer places the intruders' heights and the
  /// radar its clutter over the flat ground below the origin), so the geodetic alt_m, d^2/2R
  /// higher at a distance d from the origin (7.8 m at 10 km), is not used for it.
  double height_agl_m() const { return origin_alt_m - ownship.state.position_ned_m.z() - ground_alt_m; }
};

/// The truth of an encounter at a snapshot: what the scenario service publishes (positions in
/// `frame`, the encounter's NED frame; altitudes geodetic).
TruthSample truth_sample(const Encounter& e, const Snapshot& s, const core::LocalNed& frame);

/// The first non-finite or out-of-range field ("ownship pose", "intruder 3 state", "ground
/// height"), for the error message naming it; nullopt when the sample is usable. Intruders are
/// checked one by one (bad_intruders lists the indices of the unusable ones).
std::optional<std::string> check_ownship(const TruthSample& t);
bool usable(const TruthAircraft& a);

/// Fails (config::ConfigError naming `key`) when a service's config still sets its own ground
/// height: the ground is the encounter's ground_alt_m, carried in dsaa/sim/truth.
void refuse_ground_key(const config::Config& block, const std::string& key);

}  // namespace dsaa::sim
