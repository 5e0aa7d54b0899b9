// Scene projector conversions: simulation truth -> renderer scene, rendered image -> GigE frame
// payload, renderer truth -> CameraFrameTruth. The only place that knows both the IDL types and
// the renderer's types.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "dsaa/render/renderer.hpp"
#include "dsaa_msgs/Camera.h"
#include "dsaa_msgs/Sim.h"

namespace dsaa::projector {

render::AircraftType aircraft_type(msg::AircraftType t);

/// The scene of a truth sample: own-ship pose (height above ground = alt_m - ground elevation),
/// intruders (type, position, velocity, heading), and the sun from the truth; everything else
/// from `base`. Throws std::invalid_argument naming a non-finite or out-of-range field.
render::Scene scene_from_truth(const msg::SimTruth& truth, const render::Environment& base,
                               double ground_elevation_m);

/// The scene used before any truth arrives: level flight at `height_agl_m`, heading north, no
/// intruders.
render::Scene default_scene(const render::Environment& base, double height_agl_m);

/// Copies a rendered window (CV_8UC1 or CV_16UC1, host byte order = little endian, as GigE
/// Vision Mono16 is) row by row into a packed payload. Returns false if sizes disagree.
bool copy_image(const cv::Mat& image, uint8_t* data, std::size_t size);

msg::CameraFrameTruth frame_truth(const std::string& camera_id, uint64_t frame_id,
                                  int64_t device_timestamp_ns, double sim_time_s,
                                  uint64_t render_index, const render::RenderResult& result);

}  // namespace dsaa::projector
