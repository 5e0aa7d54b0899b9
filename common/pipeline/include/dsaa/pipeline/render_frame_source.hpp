// The batch's camera frames (docs/batch.md): the EO processor asks for a frame time and the
// region it reads; this source renders only that region of the scene at that time
// (render::Renderer::render_window gives exactly the full frame's pixels there), on each camera's
// frame grid (frame index round(t * rate) for the noise), and keeps what it rendered for the
// following requests (the frames of a multi-frame integration are shared by consecutive cues).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "dsaa/core/clock.hpp"
#include "dsaa/eo/processor.hpp"
#include "dsaa/render/renderer.hpp"

namespace dsaa::pipeline {

class RenderFrameSource : public eo::FrameSource {
 public:
  struct Camera {
    const render::Renderer* renderer;
    double saturation_level;  // [-] the detector's saturated pixel value (8 or 16 bit)
  };
  /// One camera per camera of the EO config, in its order; frames are rendered at
  /// frame_rate_hz; scenes and renders older than keep_s before the newest scene are dropped.
  RenderFrameSource(std::vector<Camera> cameras, double frame_rate_hz, double keep_s);

  /// The scene at t (the truth of that instant). Only times on the frame grid are kept.
  void add_scene(int64_t t_ns, const render::Scene& scene);

  std::vector<int64_t> frame_times(std::size_t i, int64_t t_ns, int64_t max_age_ns) override;
  std::optional<vision::Frame> frame(std::size_t i, int64_t sample_time_ns, const cv::Rect& roi) override;

  /// The truth of camera i's frame at t (the last render of it), nullptr when not rendered.
  const std::vector<render::IntruderTruth>* truth(std::size_t i, int64_t t_ns) const;

  /// Wall time spent rendering, for the batch's latency column (which excludes it).
  int64_t render_ns() const { return render_ns_; }
  uint64_t renders() const { return renders_; }            // render_window calls
  uint64_t rendered_px() const { return rendered_px_; }    // pixels they rendered

 private:
  struct Rendered {
    cv::Rect roi;
    cv::Mat image;
    std::vector<render::IntruderTruth> truth;
  };
  int64_t grid_ns() const { return static_cast<int64_t>(std::llround(1e9 / rate_hz_)); }
  std::vector<Camera> cameras_;
  double rate_hz_;
  int64_t keep_ns_;
  std::map<int64_t, render::Scene> scenes_;                         // by frame time
  std::map<std::pair<std::size_t, int64_t>, Rendered> rendered_;    // by camera and frame time
  core::MonotonicClock wall_;
  int64_t render_ns_ = 0;
  uint64_t renders_ = 0, rendered_px_ = 0;
};

}  // namespace dsaa::pipeline
