// Inputs of the scene renderer: own-ship pose, intruders, sun, environment and sensor model.
// Luminances of visible scenes are in 8-bit digital numbers [DN] of the sensor at its chosen
// exposure (the clips of ../shared/data/real_aircraft were measured in the same units; see
// docs/renderer.md), thermal scenes are in kelvin and converted to 14-bit counts by the sensor.
#pragma once

#include <cstdint>
#include <vector>

#include "dsaa/config/config.hpp"
#include "dsaa/core/frames.hpp"
#include "dsaa/render/aircraft.hpp"
#include "dsaa/render/atmosphere.hpp"

namespace dsaa::render {

struct OwnShipPose {
  core::Vec3 position_ned_m = core::Vec3::Zero();  // [m] [@frame scenario NED origin]
  double heading_rad = 0;                          // [rad] M321 heading
  double pitch_rad = 0;                            // [rad]
  double roll_rad = 0;                             // [rad]
  double height_agl_m = 1000;                      // [m] height above ground (flat ground at this level)
};

struct Intruder {
  int id = 0;                                      // [-] caller's id, copied to the truth
  AircraftType type = AircraftType::kTecnamP92;
  core::Vec3 position_ned_m = core::Vec3::Zero();  // [m] [@frame scenario NED origin] reference point
  core::Vec3 velocity_ned_mps = core::Vec3::Zero();  // [m/s] orients the mesh
  double heading_rad = 0;                          // [rad] used only below 0.5 m/s (hover)
};

struct Sun {
  bool enabled = true;
  double azimuth_ned_rad = 0;    // [rad] from north, clockwise
  double elevation_rad = 0.6;    // [rad] above the local horizontal
};

enum class Modality { kPanchromatic, kColor, kThermal };

/// Thermal scene (LWIR) parameters.
struct ThermalEnvironment {
  double air_temperature_k = 288.15;   // [K] at own-ship altitude
  double zenith_emissivity = 0.75;     // [-] clear-sky effective emissivity at the zenith
  double ground_delta_k = 6.0;         // [K] ground above air temperature
  double ground_std_k = 1.5;           // [K] ground texture
  double sky_std_k = 0.75;             // [K] sky texture: airframe contrast ~6 sky std (measured)
  double cloud_delta_k = -4.0;         // [K] cloud base relative to air (warmer than clear sky)
  double airframe_delta_k = 5.0;       // [K] airframe skin above air temperature
  double engine_delta_k = 60.0;        // [K] engine nacelle / exhaust above air temperature
  double haze_factor = 0.3;            // [-] LWIR extinction relative to the visible sigma_v
};

struct Environment {
  uint64_t seed = 1;                   // [-] every random value derives from (seed, frame, pixel)
  double sky_mean_dn = 129.0;          // [DN] clear-sky luminance mean (measured, docs/renderer.md)
  double sky_std_dn = 10.3;            // [DN] clear-sky luminance standard deviation (measured)
  double sky_horizon_gain = 0.12;      // [-] relative brightening of the sky towards the horizon
  double ground_mean_dn = 85.6;        // [DN] (measured)
  double ground_std_dn = 22.6;         // [DN] (measured)
  double cloud_cover = 0;              // [-] [@range 0, 1] sky fraction covered by cloud
  double cloud_mean_dn = 158.9;        // [DN] cloud luminance (overcast clip V_AIRPLANE_001)
  double cloud_std_dn = 12.4;          // [DN] (same clip)
  double target_contrast_dn = 23.5;    // [DN] airframe minus background before haze (eq. 6.1 C0;
                                       //      median |target - sky| of the real clips, docs/renderer.md)
  double texture_scale_rad = 0.08;     // [rad] correlation length of the sky texture
  double ground_texture_scale_rad = 0.02;  // [rad] correlation length of ground and cloud texture
  double cloud_scale_rad = 0.15;       // [rad] size of cloud cells
  double glare_saturation_radius_rad = 0.21;  // [rad] radius around the sun where glare saturates
  Haze haze;
  Sun sun;
  ThermalEnvironment thermal;
};

struct SensorModel {
  Modality modality = Modality::kPanchromatic;
  double blur_sigma_px = 0.7;          // [px] Gaussian PSF standard deviation (0 = no blur)
  // Visible sensor (Sony ICX205 CCD of the Marlin F-145, thesis fig. 3.23): 8-bit output.
  double electrons_per_dn = 47;        // [e-/DN] conversion gain (full well / 255)
  double read_noise_e = 12;            // [e-] read noise
  // Thermal sensor: 14-bit counts.
  double counts_at_air = 8000;         // [counts] signal of a scene at air temperature
  double counts_per_kelvin = 40;       // [counts/K] responsivity
  double netd_k = 0.05;                // [K] noise-equivalent temperature difference
  bool noise = true;                   // shot, read and NETD noise on/off (off for geometry tests)
};

/// Loads an environment block. Keys (all optional, defaults as above): seed, sky_mean_dn,
/// sky_std_dn, sky_horizon_gain, ground_mean_dn, ground_std_dn, cloud_cover, cloud_mean_dn,
/// cloud_std_dn, target_contrast_dn, texture_scale_deg, ground_texture_scale_deg, cloud_scale_deg, glare_saturation_radius_deg,
/// haze: {sea_level_visibility_m, scale_height_m}, sun: {enabled, azimuth_deg, elevation_deg},
/// thermal: {air_temperature_k, zenith_emissivity, ground_delta_k, ground_std_k, sky_std_k,
/// cloud_delta_k, airframe_delta_k, engine_delta_k, haze_factor}.
Environment environment_from_config(const config::Config& c);
/// Keys: modality (panchromatic|color|thermal), blur_sigma_px, electrons_per_dn, read_noise_e,
/// counts_at_air, counts_per_kelvin, netd_k, noise.
SensorModel sensor_from_config(const config::Config& c);
Modality modality_from_string(const std::string& s);

/// Throws std::invalid_argument naming the first bad field.
void validate(const Environment& e);
void validate(const SensorModel& s);
void validate(const OwnShipPose& p);
void validate(const Intruder& i);

}  // namespace dsaa::render
