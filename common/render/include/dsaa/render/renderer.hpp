// The scene renderer: what one camera of the own-ship sees (thesis 5.1.4: sky and ground with
// the luminance statistics of real images, the horizon from height, pitch and roll, the intruder
// shape) plus clouds, the sun, haze (eq. 6.1) and the sensor (distortion, PSF, noise, quantisation).
//
// Geometry is exact for any camera alignment and lens: every pixel's line of sight comes from
// CameraModel::pixel_to_crf_ray (distortion included), the horizon is the cone at the dip
// beta0(h) below the local horizontal, and intruder vertices go through CameraModel::project_crf.
// Determinism: every random value is a hash of (seed, frame index, pixel index), so
// render_window(roi) returns exactly the pixels of render() inside roi.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <opencv2/core.hpp>
#include <memory>
#include <vector>

#include "dsaa/render/scene.hpp"
#include "dsaa/vision/camera_model.hpp"

namespace dsaa::render {

struct Scene {
  OwnShipPose pose;
  std::vector<Intruder> intruders;
  Environment environment;
};

/// Ground truth of one intruder in one frame (always for the full frame, also in a window).
struct IntruderTruth {
  int id = 0;
  AircraftType type = AircraftType::kTecnamP92;
  double range_m = 0;                      // [m] own-ship to intruder reference point
  double azimuth_brf_rad = 0;              // [rad] [@frame BRF]
  double elevation_brf_rad = 0;            // [rad] [@frame BRF]
  Eigen::Vector2d projected_px{NAN, NAN};  // [px] camera-model projection of the truth position
  Eigen::Vector2d centroid_px{NAN, NAN};   // [px] coverage-weighted centroid of the drawn silhouette
  cv::Rect bbox;                           // [px] pixels the silhouette touches (empty if none)
  double area_px = 0;                      // [px] silhouette area (coverage sum)
  double contrast_transmittance = 0;       // [-] C_R of eq. 6.1 applied to its contrast
  bool in_fov = false;                     // projected position inside the image
  bool behind_ground = false;              // the line of sight meets the Earth first
  double unoccluded_fraction = 0;          // [-] silhouette share not hidden by nearer intruders
  bool visible = false;                    // in_fov && !behind_ground && unoccluded >= 0.5 && area > 0
};

struct RenderResult {
  cv::Mat image;                      // CV_8UC1 (Mono8, Bayer RG8) or CV_16UC1 (14-bit counts)
  cv::Rect roi;                       // [px] the rendered region in full-frame coordinates
  std::vector<IntruderTruth> truth;   // one per scene intruder, same order
  double horizon_dip_rad = 0;         // [rad] beta0(h) used
};

class Renderer {
 public:
  /// Precomputes every pixel's line of sight. Throws std::invalid_argument on a bad sensor model.
  Renderer(vision::CameraModel camera, SensorModel sensor);

  const vision::CameraModel& camera() const { return camera_; }
  const SensorModel& sensor() const { return sensor_; }

  /// The full frame. Throws std::invalid_argument naming a bad scene field.
  RenderResult render(const Scene& scene, uint64_t frame_index) const;
  /// Exactly the pixels of render() inside roi (clipped to the image; an empty intersection
  /// throws std::invalid_argument). Reads a blur margin around roi.
  RenderResult render_window(const Scene& scene, uint64_t frame_index, cv::Rect roi) const;

  /// Rotation NED -> CRF for a pose (M321 then the camera alignment).
  core::Mat3 ned_to_crf(const OwnShipPose& pose) const;

 private:
  struct Layer;  // per-intruder rasterised silhouette
  std::vector<Layer> rasterise(const Scene& scene, const core::Mat3& r_cn,
                               std::vector<IntruderTruth>& truth) const;
  // render_window's steps, in order, on the state they share (renderer.cpp).
  struct Window;
  void frame_constants(Window& w, cv::Rect roi_in) const;
  void blur_region(Window& w) const;
  void node_fields(Window& w) const;
  void background_rows(Window& w) const;
  void sensor_columns(Window& w, uint64_t frame_index) const;

  vision::CameraModel camera_;
  SensorModel sensor_;
  std::vector<float> rays_;       // planes x, y, z: CRF unit line of sight of each pixel centre
  std::vector<float> node_rays_;  // planes x, y, z: CRF line of sight of each texture node (every kNodeStep pixels)
  int nodes_x_ = 0, nodes_y_ = 0;
  std::vector<float> kernel_;     // blur kernel, 2 r + 1 taps
  struct NodeCache;               // the texture nodes of the last frame (renderer.cpp)
  std::shared_ptr<NodeCache> node_cache_;
};

/// Everything a renderer for one camera needs, from one YAML block:
///   camera: {CameraModel::from_config keys}   sensor: {sensor_from_config keys}
///   environment: {environment_from_config keys}  (optional, defaults measured from real clips)
/// Throws config::ConfigError naming the file and key.
struct RenderSetup {
  vision::CameraModel camera;
  SensorModel sensor;
  Environment environment;
};
RenderSetup render_setup_from_config(const config::Config& c);

}  // namespace dsaa::render
