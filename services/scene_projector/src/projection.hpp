// Scene projector conversions: rendered image -> GigE frame payload, renderer truth ->
// CameraFrameTruth (truth -> scene is render::scene_from_truth, shared with the batch chain).
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>

#include "dsaa/render/renderer.hpp"
#include "dsaa_msgs/Camera.h"
#include "dsaa_msgs/Sim.h"

namespace dsaa::projector {

/// The scene used before any truth arrives: level flight at `height_agl_m`, heading north, no
/// intruders.
render::Scene default_scene(const render::Environment& base, double height_agl_m);

/// Copies a rendered window (CV_8UC1 or CV_16UC1, host byte order = little endian, as GigE
/// Vision Mono16 is) row by row into a packed payload. Returns false if sizes disagree.
bool copy_image(const cv::Mat& image, uint8_t* data, std::size_t size);

/// When to start rendering a camera's next frame so that it is ready when the device takes it:
/// `lead` before the frame is due (one period after the device took the last one); lead = 1.25 x
/// the median of the last 20 render times (wall clock: the renderer shares a loaded machine) +
/// 2 ms, at most one period (then rendering starts as soon as a frame is taken). A frame shows
/// the scene of max(lead, render time) before it is served: the median, not the longest, keeps
/// that short; the device waits for the slower renders.
class RenderPacer {
 public:
  explicit RenderPacer(double period_s);
  void rendered(int64_t wall_ns);  // one render took this long
  int64_t lead_ns() const;
  /// Monotonic time to start the next render, given when the device took the last frame.
  int64_t start_ns(int64_t last_take_ns) const { return last_take_ns + period_ns_ - lead_ns(); }

 private:
  int64_t period_ns_;
  std::deque<int64_t> recent_;
};

msg::CameraFrameTruth frame_truth(const std::string& camera_id, uint64_t frame_id,
                                  int64_t device_timestamp_ns, double sim_time_s,
                                  uint64_t render_index, const render::RenderResult& result);

}  // namespace dsaa::projector
