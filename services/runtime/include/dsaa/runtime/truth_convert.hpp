// dsaa/sim/truth <-> sim::TruthSample, and the aircraft type both ways: the conversion step of
// the scenario (publisher) and of the simulated sensors radar_sim and scene_projector.
#pragma once

#include "dsaa/sim/truth.hpp"
#include "dsaa_msgs/Sim.h"

namespace dsaa::runtime {

msg::AircraftType to_msg(sim::AircraftType t);
sim::AircraftType from_msg(msg::AircraftType t);

/// Every field the sensors read (no validation here: sim::check_ownship / sim::usable).
sim::TruthSample truth_from_msg(const msg::SimTruth& m);
/// The inverse of truth_from_msg: every field it reads (a parity test's truth; the scenario
/// adds names, geodetic positions and sizes of its own).
msg::SimTruth truth_to_msg(const sim::TruthSample& t);

}  // namespace dsaa::runtime
