// The true horizon in a camera image, from the own-ship attitude and height above the ground:
// the false-alarm control that rejects edge segments lying on the sky/ground boundary (the
// "horizon/clutter filter" of thesis 6.1.2, made geometric: the IP computer knows where the
// horizon must be, so a segment on it is clutter however intruder-sized it looks).
#pragma once

#include <Eigen/Core>
#include <optional>

#include "dsaa/vision/camera_model.hpp"

namespace dsaa::vision {

/// Own-ship attitude (M321 pitch and roll; heading does not move the horizon in BRF) and
/// height above a flat ground.
struct HorizonGeometry {
  double pitch_rad = 0;     // [rad]
  double roll_rad = 0;      // [rad]
  double height_agl_m = 0;  // [m] >= 0
};

/// Dip of the geometric horizon below the local horizontal: acos(R / (R + h)) [rad]
/// (spherical Earth, R = 6371008.8 m). NaN for h < 0 or non-finite h.
double horizon_dip_rad(double height_agl_m);

/// Signed image distance [px] of pixel uv from the true horizon: positive on the sky side.
/// nullopt when the geometry is not finite or the horizon's direction is degenerate at uv
/// (the camera looking straight up or down).
std::optional<double> horizon_offset_px(const CameraModel& camera, const HorizonGeometry& g,
                                        const Eigen::Vector2d& uv);

/// The horizon clutter filter: uv's offset from the true horizon when it lies within band_px of
/// it (the detection is clutter), nullopt otherwise, when band_px <= 0 (filter off) or when the
/// geometry is unknown (NaN).
std::optional<double> on_horizon(const CameraModel& camera, const HorizonGeometry& g, const Eigen::Vector2d& uv,
                                 double band_px);

}  // namespace dsaa::vision
