// Simulation truth -> the radar model's scene (radar_sim and the batch chain): own-ship pose and
// height above the encounter's ground, every usable intruder with its RCS by aircraft type.
#pragma once

#include <cstdint>
#include <optional>

#include "dsaa/radar/radar_model.hpp"
#include "dsaa/sim/truth.hpp"

namespace dsaa::sim {

/// nullopt when the own-ship part is unusable (check_ownship); intruders with a non-finite state
/// are left out and counted in `bad_intruders`.
std::optional<radar::Scene> radar_scene(const TruthSample& t, const RcsTable& rcs, uint64_t& bad_intruders);

}  // namespace dsaa::sim
