// The renderer as it was before the speed work of issue 18 (commit 5ec03d4, src/renderer.cpp),
// kept verbatim in reference_renderer.cpp for test_render_reference only: the fast renderer is
// compared pixel-wise against it. Do not "improve" this copy; it is the reference. If the
// physics of the renderer changes on purpose, the comparison test says by how much, and this
// copy goes (or is replaced by the new reference) with that change.
#pragma once

#include "dsaa/render/renderer.hpp"

namespace dsaa::render::reference {

class Renderer {
 public:
  Renderer(vision::CameraModel camera, SensorModel sensor);
  RenderResult render(const Scene& scene, uint64_t frame_index) const;
  RenderResult render_window(const Scene& scene, uint64_t frame_index, cv::Rect roi) const;
  core::Mat3 ned_to_crf(const OwnShipPose& pose) const;

 private:
  struct Layer;
  std::vector<Layer> rasterise(const Scene& scene, const core::Mat3& r_cn,
                               std::vector<IntruderTruth>& truth) const;

  vision::CameraModel camera_;
  SensorModel sensor_;
  std::vector<float> rays_;
  std::vector<float> node_rays_;
  int nodes_x_ = 0, nodes_y_ = 0;
  std::vector<float> kernel_;
};

}  // namespace dsaa::render::reference
