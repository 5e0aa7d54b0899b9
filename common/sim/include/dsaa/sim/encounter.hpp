// Encounters: own-ship and intruders with their trajectories, from YAML, from DAIDALUS .daa
// flight data, or built in (thesis 5.3: chasing and quasi-frontal; plus head-on and crossing).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "dsaa/autopilot/ownship_autopilot.hpp"
#include "dsaa/core/frames.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/sim/trajectory.hpp"

namespace dsaa::config {
class Config;
}

namespace dsaa::sim {

enum class AircraftType { Vla, Airliner, Helicopter, Generic };

/// True dimensions: TECNAM P92 (9.3 m span, 6.3 m length, 2.5 m height), B737-800
/// (34.3, 39.5, 12.5), Bell 205 (14.6 m rotor, 17.4, 4.4).
struct AircraftSpec {
  AircraftType type = AircraftType::Vla;
  double wingspan_m = 9.3;
  double length_m = 6.3;
  double height_m = 2.5;
  static AircraftSpec of(AircraftType t);
};
AircraftType parse_aircraft_type(const std::string& s);  // vla|airliner|helicopter|generic
const char* to_string(AircraftType t);

/// Radar cross-section by aircraft type [m^2] (radar_sim.rcs_m2; the radar simulator and the
/// batch chain both read it here).
struct RcsTable {
  double vla_m2 = 1, airliner_m2 = 100, helicopter_m2 = 10, generic_m2 = 2;
  double of(AircraftType t) const;
};
/// The `rcs_m2` block: keys vla, airliner, helicopter, generic (positive; defaults above).
RcsTable load_rcs_table(const config::Config& block);

struct AircraftDef {
  uint32_t id = 0;  // 0 = own-ship
  std::string name;
  AircraftSpec spec;
  std::shared_ptr<const Trajectory> trajectory;
};

struct Encounter {
  std::string name;
  core::Geodetic origin;      // NED origin of the scenario
  double duration_s = 0;
  double ground_alt_m = 0;    // [m] terrain height (WGS84) for the renderer and radar clutter
  double sun_azimuth_rad = core::kPi;      // NED bearing of the sun
  double sun_elevation_rad = 0.6;
  AircraftDef ownship;
  std::vector<AircraftDef> intruders;
  autopilot::AutopilotLimits ownship_limits;  // used when the own-ship flies avoidance commands
};

/// YAML encounter (docs/scenarios.md gives the format); throws config::ConfigError.
Encounter encounter_from_yaml(const config::Config& c);
/// DAIDALUS .daa flight data: first aircraft is the own-ship; origin = own-ship's first
/// position (at height 0); time 0 = first time in the file. Throws daa::DaaError.
Encounter encounter_from_daa(const std::string& path);
/// .yaml/.yml or .daa by extension.
Encounter load_encounter(const std::string& path);
/// "quasi_frontal", "chasing", "head_on", "crossing"; throws std::invalid_argument otherwise.
Encounter builtin_encounter(const std::string& name);
std::vector<std::string> builtin_encounter_names();

}  // namespace dsaa::sim
