// Simulation truth -> the renderer's scene (scene_projector and the batch chain), and the
// aircraft type -> rendered airframe: one definition for both runners.
#pragma once

#include "dsaa/render/renderer.hpp"
#include "dsaa/sim/truth.hpp"

namespace dsaa::render {

/// Vla, Generic -> Tecnam P92; Airliner -> B737-800; Helicopter -> Bell 205.
AircraftType aircraft_type(sim::AircraftType t);

/// The scene of a truth sample: own-ship pose (height above the truth's ground), intruders (type,
/// position, velocity, heading) and the sun from the truth; everything else from `base`. Throws
/// std::invalid_argument naming a non-finite or out-of-range field ("truth: ...").
Scene scene_from_truth(const sim::TruthSample& t, const Environment& base);

}  // namespace dsaa::render
