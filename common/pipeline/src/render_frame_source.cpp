#include "dsaa/pipeline/render_frame_source.hpp"

#include <algorithm>
#include <cmath>

#include "dsaa/core/units.hpp"
#include "dsaa/vision/false_alarm.hpp"

namespace dsaa::pipeline {

RenderFrameSource::RenderFrameSource(std::vector<Camera> cameras, double frame_rate_hz, double keep_s)
    : cameras_(std::move(cameras)), rate_hz_(frame_rate_hz), keep_ns_(core::s_to_ns(keep_s)) {}

void RenderFrameSource::add_scene(int64_t t_ns, const render::Scene& scene) {
  const int64_t g = grid_ns();
  if (t_ns % g != 0) return;  // not a frame time
  scenes_[t_ns] = scene;
  const int64_t oldest = t_ns - keep_ns_;
  while (!scenes_.empty() && scenes_.begin()->first < oldest) scenes_.erase(scenes_.begin());
  for (auto it = rendered_.begin(); it != rendered_.end();)
    it = it->first.second < oldest ? rendered_.erase(it) : std::next(it);
}

std::vector<int64_t> RenderFrameSource::frame_times(std::size_t i, int64_t t_ns, int64_t max_age_ns) {
  std::vector<int64_t> out;
  if (i >= cameras_.size()) return out;
  for (auto it = scenes_.lower_bound(t_ns - max_age_ns); it != scenes_.end() && it->first <= t_ns + max_age_ns; ++it)
    out.push_back(it->first);
  return out;
}

std::optional<vision::Frame> RenderFrameSource::frame(std::size_t i, int64_t t, const cv::Rect& roi) {
  const auto s = scenes_.find(t);
  if (i >= cameras_.size() || s == scenes_.end() || roi.empty()) return std::nullopt;
  Rendered& r = rendered_[{i, t}];
  if ((r.roi & roi) != roi) {
    // Render the region with a margin (consecutive cues ask for nearly the same region, moved
    // a little); the pixels of render_window are those of the full frame, so a larger render is
    // the same image.
    const render::Renderer& ren = *cameras_[i].renderer;
    const int mx = roi.width / 4 + 8, my = roi.height / 4 + 8;
    const cv::Rect want = cv::Rect(roi.x - mx, roi.y - my, roi.width + 2 * mx, roi.height + 2 * my) &
                          cv::Rect(0, 0, ren.camera().width(), ren.camera().height());
    const auto frame_index = static_cast<uint64_t>(std::llround(core::ns_to_s(t) * rate_hz_));
    const int64_t t0 = wall_.now_ns();
    render::RenderResult res = ren.render_window(s->second, frame_index, want);
    render_ns_ += wall_.now_ns() - t0;
    ++renders_;
    rendered_px_ += static_cast<uint64_t>(want.area());
    r.roi = res.roi;
    r.image = res.image;
    r.truth = std::move(res.truth);
  }
  vision::Frame f;
  f.sample_time_ns = t;
  f.image = r.image;
  f.origin = r.roi.tl();
  // The batch sees only what it rendered: the saturated share of that region stands for the
  // whole image's (docs/batch.md).
  f.saturated_fraction = vision::saturated_fraction(f.image, cameras_[i].saturation_level);
  return f;
}

const std::vector<render::IntruderTruth>* RenderFrameSource::truth(std::size_t i, int64_t t_ns) const {
  const auto it = rendered_.find({i, t_ns});
  return it == rendered_.end() || it->second.image.empty() ? nullptr : &it->second.truth;
}

}  // namespace dsaa::pipeline
