// The true horizon in a camera image, from the own-ship attitude and height above the ground:
// the false-alarm control that rejects edge segments lying on the sky/ground boundary (the
// "horizon/clutter filter" of thesis 6.1.2, made geometric: the IP computer knows where the
// horizon must be, so a segment on it is clutter however intruder-sized it looks).
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <optional>
#include <string>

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

/// The horizon test by shape (issue 13): a segment whose centroid lies within band_px of the
/// true horizon AND that is at least min_elongation elongated along a direction within
/// max_angle_rad of the horizon's is a fragment of the horizon; a compact segment there is an
/// aircraft. A negative min_elongation makes every segment in the band a fragment (the band
/// test); band_px <= 0 switches the test off.
struct HorizonParams {
  double band_px = 3;              // [px]
  double min_elongation = 2.0;     // [-] sqrt of the ratio of the principal moments
  double max_angle_rad = 0.349066; // [rad] 20 deg
  // A candidate no longer than the largest intruder expected at the cue range (max_span_px)
  // must be this elongated to be a horizon fragment: an aircraft seen side-on at co-altitude
  // lies on the horizon, compact within its span yet 2-3 times longer than high. <= min_elongation: off.
  double span_elongation = 0;      // [-]
};

struct HorizonTest {
  HorizonGeometry geometry;        // NaN fields: no test
  HorizonParams params;
};

/// The own-ship pitch [rad] that puts the true horizon through pixel uv at this roll and height
/// (bisection over [-0.5, 0.5] rad); NaN when the horizon cannot pass there. For tests, tools and
/// calibration views.
double pitch_through(const CameraModel& camera, double roll_rad, double height_agl_m, const Eigen::Vector2d& uv);

/// The horizon's direction in the image at uv [rad] (u right, v down), nullopt when unknown.
std::optional<double> horizon_direction_rad(const CameraModel& camera, const HorizonGeometry& g, const Eigen::Vector2d& uv);

/// Why a segment at `uv` with this shape is a horizon fragment ("" when it is not, or when the
/// geometry is unknown). length_px (its extent along the axis) and max_span_px (the largest
/// intruder expected at the cue range) apply HorizonParams::span_elongation; NaN: not known.
std::string horizon_fragment(const CameraModel& camera, const HorizonTest& t, const Eigen::Vector2d& uv,
                             double elongation, double axis_rad, double length_px = std::nan(""),
                             double max_span_px = std::nan(""));

}  // namespace dsaa::vision
