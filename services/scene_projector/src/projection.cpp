#include "projection.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "dsaa/core/units.hpp"

namespace dsaa::projector {

render::Scene default_scene(const render::Environment& base, double height_agl_m) {
  render::Scene s;
  s.environment = base;
  s.pose.height_agl_m = height_agl_m;
  return s;
}

bool copy_image(const cv::Mat& image, uint8_t* data, std::size_t size) {
  const std::size_t row = static_cast<std::size_t>(image.cols) * image.elemSize();
  if (row * static_cast<std::size_t>(image.rows) != size) return false;
  for (int y = 0; y < image.rows; ++y) std::memcpy(data + y * row, image.ptr(y), row);
  return true;
}

RenderPacer::RenderPacer(double period_s) : period_ns_(static_cast<int64_t>(std::llround(period_s * 1e9))) {
  if (!(period_s > 0) || !std::isfinite(period_s))
    throw std::invalid_argument("RenderPacer: period " + std::to_string(period_s) + " s must be finite and > 0");
}

void RenderPacer::rendered(int64_t wall_ns) {
  recent_.push_back(std::max<int64_t>(0, wall_ns));
  if (recent_.size() > 20) recent_.pop_front();
}

int64_t RenderPacer::lead_ns() const {
  if (recent_.empty()) return period_ns_;
  std::vector<int64_t> v(recent_.begin(), recent_.end());
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  const int64_t typical = v[v.size() / 2];
  return std::min(period_ns_, typical + typical / 4 + 2'000'000);
}

msg::CameraFrameTruth frame_truth(const std::string& camera_id, uint64_t frame_id,
                                  int64_t device_timestamp_ns, double sim_time_s,
                                  uint64_t render_index, const render::RenderResult& r) {
  msg::CameraFrameTruth m;
  m.header().sample_time_ns(device_timestamp_ns);
  m.camera_id(camera_id);
  m.frame_id(static_cast<uint32_t>(frame_id));
  m.device_timestamp_ns(device_timestamp_ns);
  m.sim_time_s(sim_time_s);
  m.render_index(render_index);
  m.horizon_dip_rad(r.horizon_dip_rad);
  for (const auto& t : r.truth) {
    if (m.intruders().size() >= 32) break;
    msg::IntruderImageTruth i;
    i.id(static_cast<uint32_t>(t.id));
    i.in_fov(t.in_fov);
    i.visible(t.visible);
    i.range_m(t.range_m);
    i.azimuth_brf_rad(t.azimuth_brf_rad);
    i.elevation_brf_rad(t.elevation_brf_rad);
    i.projected_u_px(t.projected_px.x());
    i.projected_v_px(t.projected_px.y());
    i.centroid_u_px(t.centroid_px.x());
    i.centroid_v_px(t.centroid_px.y());
    i.bbox_x_px(t.bbox.x);
    i.bbox_y_px(t.bbox.y);
    i.bbox_width_px(t.bbox.width);
    i.bbox_height_px(t.bbox.height);
    i.area_px(t.area_px);
    i.contrast_transmittance(t.contrast_transmittance);
    m.intruders().push_back(i);
  }
  return m;
}

}  // namespace dsaa::projector
