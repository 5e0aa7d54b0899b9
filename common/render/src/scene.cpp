#include "dsaa/render/scene.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace dsaa::render {
namespace {

void require(bool ok, const std::string& what, double value) {
  if (!ok) {
    std::ostringstream os;
    os << what << " (got " << value << ")";
    throw std::invalid_argument(os.str());
  }
}
bool finite_nonneg(double v) { return std::isfinite(v) && v >= 0; }
bool finite_pos(double v) { return std::isfinite(v) && v > 0; }

}  // namespace

Modality modality_from_string(const std::string& s) {
  if (s == "panchromatic") return Modality::kPanchromatic;
  if (s == "color") return Modality::kColor;
  if (s == "thermal") return Modality::kThermal;
  throw std::invalid_argument("unknown modality '" + s + "' (expected panchromatic, color or thermal)");
}

Environment environment_from_config(const config::Config& c) {
  c.check_keys({"seed", "sky_mean_dn", "sky_std_dn", "sky_horizon_gain", "ground_mean_dn", "ground_std_dn",
                "cloud_cover", "cloud_mean_dn", "cloud_std_dn", "target_contrast_dn", "texture_scale_deg", "ground_texture_scale_deg",
                "cloud_scale_deg", "glare_saturation_radius_deg", "haze", "sun", "thermal"});
  Environment e;
  e.seed = c.get<uint64_t>("seed", e.seed);
  e.sky_mean_dn = c.get_range("sky_mean_dn", 0, 255, e.sky_mean_dn);
  e.sky_std_dn = c.get_range("sky_std_dn", 0, 128, e.sky_std_dn);
  e.sky_horizon_gain = c.get_range("sky_horizon_gain", 0, 1, e.sky_horizon_gain);
  e.ground_mean_dn = c.get_range("ground_mean_dn", 0, 255, e.ground_mean_dn);
  e.ground_std_dn = c.get_range("ground_std_dn", 0, 128, e.ground_std_dn);
  e.cloud_cover = c.get_range("cloud_cover", 0, 1, e.cloud_cover);
  e.cloud_mean_dn = c.get_range("cloud_mean_dn", 0, 255, e.cloud_mean_dn);
  e.cloud_std_dn = c.get_range("cloud_std_dn", 0, 128, e.cloud_std_dn);
  e.target_contrast_dn = c.get_range("target_contrast_dn", -255, 255, e.target_contrast_dn);
  e.texture_scale_rad = c.get_angle("texture_scale_deg", e.texture_scale_rad);
  e.ground_texture_scale_rad = c.get_angle("ground_texture_scale_deg", e.ground_texture_scale_rad);
  e.cloud_scale_rad = c.get_angle("cloud_scale_deg", e.cloud_scale_rad);
  e.glare_saturation_radius_rad = c.get_angle("glare_saturation_radius_deg", e.glare_saturation_radius_rad);
  if (auto h = c.optional_child("haze")) {
    h->check_keys({"sea_level_visibility_m", "scale_height_m"});
    e.haze.sea_level_visibility_m = h->get_positive("sea_level_visibility_m", e.haze.sea_level_visibility_m);
    e.haze.scale_height_m = h->get_positive("scale_height_m", e.haze.scale_height_m);
  }
  if (auto s = c.optional_child("sun")) {
    s->check_keys({"enabled", "azimuth_deg", "elevation_deg"});
    e.sun.enabled = s->get<bool>("enabled", e.sun.enabled);
    e.sun.azimuth_ned_rad = s->get_angle("azimuth_deg", e.sun.azimuth_ned_rad);
    e.sun.elevation_rad = s->get_angle("elevation_deg", e.sun.elevation_rad);
  }
  if (auto t = c.optional_child("thermal")) {
    t->check_keys({"air_temperature_k", "zenith_emissivity", "ground_delta_k", "ground_std_k", "sky_std_k",
                   "cloud_delta_k", "airframe_delta_k", "engine_delta_k", "haze_factor"});
    auto& th = e.thermal;
    th.air_temperature_k = t->get_range("air_temperature_k", 180, 340, th.air_temperature_k);
    th.zenith_emissivity = t->get_range("zenith_emissivity", 0.05, 1, th.zenith_emissivity);
    th.ground_delta_k = t->get_range("ground_delta_k", -40, 60, th.ground_delta_k);
    th.ground_std_k = t->get_range("ground_std_k", 0, 30, th.ground_std_k);
    th.sky_std_k = t->get_range("sky_std_k", 0, 30, th.sky_std_k);
    th.cloud_delta_k = t->get_range("cloud_delta_k", -60, 20, th.cloud_delta_k);
    th.airframe_delta_k = t->get_range("airframe_delta_k", -30, 100, th.airframe_delta_k);
    th.engine_delta_k = t->get_range("engine_delta_k", 0, 600, th.engine_delta_k);
    th.haze_factor = t->get_range("haze_factor", 0, 2, th.haze_factor);
  }
  try {
    validate(e);
  } catch (const std::invalid_argument& ex) {
    c.fail("", ex.what());
  }
  return e;
}

SensorModel sensor_from_config(const config::Config& c) {
  c.check_keys({"modality", "blur_sigma_px", "electrons_per_dn", "read_noise_e", "counts_at_air",
                "counts_per_kelvin", "netd_k", "noise"});
  SensorModel s;
  s.modality = modality_from_string(c.get_enum("modality", {"panchromatic", "color", "thermal"}));
  s.blur_sigma_px = c.get_range("blur_sigma_px", 0, 5, s.blur_sigma_px);
  s.electrons_per_dn = c.get_positive("electrons_per_dn", s.electrons_per_dn);
  s.read_noise_e = c.get_range("read_noise_e", 0, 1000, s.read_noise_e);
  s.counts_at_air = c.get_range("counts_at_air", 0, 16383, s.counts_at_air);
  s.counts_per_kelvin = c.get_positive("counts_per_kelvin", s.counts_per_kelvin);
  s.netd_k = c.get_range("netd_k", 0, 10, s.netd_k);
  s.noise = c.get<bool>("noise", s.noise);
  return s;
}

void validate(const Environment& e) {
  require(finite_nonneg(e.sky_mean_dn), "environment.sky_mean_dn must be finite and >= 0", e.sky_mean_dn);
  require(finite_nonneg(e.sky_std_dn), "environment.sky_std_dn must be finite and >= 0", e.sky_std_dn);
  require(finite_nonneg(e.sky_horizon_gain), "environment.sky_horizon_gain must be >= 0", e.sky_horizon_gain);
  require(finite_nonneg(e.ground_mean_dn), "environment.ground_mean_dn must be finite and >= 0", e.ground_mean_dn);
  require(finite_nonneg(e.ground_std_dn), "environment.ground_std_dn must be finite and >= 0", e.ground_std_dn);
  require(std::isfinite(e.cloud_cover) && e.cloud_cover >= 0 && e.cloud_cover <= 1,
          "environment.cloud_cover must lie in [0, 1]", e.cloud_cover);
  require(finite_nonneg(e.cloud_mean_dn), "environment.cloud_mean_dn must be finite and >= 0", e.cloud_mean_dn);
  require(finite_nonneg(e.cloud_std_dn), "environment.cloud_std_dn must be finite and >= 0", e.cloud_std_dn);
  require(std::isfinite(e.target_contrast_dn) && std::abs(e.target_contrast_dn) <= 255,
          "environment.target_contrast_dn must be finite and within [-255, 255]", e.target_contrast_dn);
  require(finite_pos(e.texture_scale_rad), "environment.texture_scale must be > 0", e.texture_scale_rad);
  require(finite_pos(e.ground_texture_scale_rad), "environment.ground_texture_scale must be > 0",
          e.ground_texture_scale_rad);
  require(finite_pos(e.cloud_scale_rad), "environment.cloud_scale must be > 0", e.cloud_scale_rad);
  require(finite_pos(e.glare_saturation_radius_rad), "environment.glare_saturation_radius must be > 0",
          e.glare_saturation_radius_rad);
  require(finite_pos(e.haze.sea_level_visibility_m), "environment.haze.sea_level_visibility_m must be > 0",
          e.haze.sea_level_visibility_m);
  require(finite_pos(e.haze.scale_height_m), "environment.haze.scale_height_m must be > 0", e.haze.scale_height_m);
  require(std::isfinite(e.sun.azimuth_ned_rad), "environment.sun.azimuth must be finite", e.sun.azimuth_ned_rad);
  require(std::isfinite(e.sun.elevation_rad) && std::abs(e.sun.elevation_rad) <= 1.5707963267948966,
          "environment.sun.elevation must lie in [-90, 90] deg", e.sun.elevation_rad);
  const auto& t = e.thermal;
  require(finite_pos(t.air_temperature_k), "environment.thermal.air_temperature_k must be > 0", t.air_temperature_k);
  require(std::isfinite(t.zenith_emissivity) && t.zenith_emissivity > 0 && t.zenith_emissivity <= 1,
          "environment.thermal.zenith_emissivity must lie in (0, 1]", t.zenith_emissivity);
  for (double v : {t.ground_delta_k, t.ground_std_k, t.sky_std_k, t.cloud_delta_k, t.airframe_delta_k,
                   t.engine_delta_k, t.haze_factor})
    require(std::isfinite(v), "environment.thermal values must be finite", v);
}

void validate(const SensorModel& s) {
  require(finite_nonneg(s.blur_sigma_px) && s.blur_sigma_px <= 5, "sensor.blur_sigma_px must lie in [0, 5]",
          s.blur_sigma_px);
  require(finite_pos(s.electrons_per_dn), "sensor.electrons_per_dn must be > 0", s.electrons_per_dn);
  require(finite_nonneg(s.read_noise_e), "sensor.read_noise_e must be >= 0", s.read_noise_e);
  require(std::isfinite(s.counts_at_air) && s.counts_at_air >= 0 && s.counts_at_air <= 16383,
          "sensor.counts_at_air must lie in [0, 16383]", s.counts_at_air);
  require(finite_pos(s.counts_per_kelvin), "sensor.counts_per_kelvin must be > 0", s.counts_per_kelvin);
  require(finite_nonneg(s.netd_k), "sensor.netd_k must be >= 0", s.netd_k);
}

void validate(const OwnShipPose& p) {
  require(p.position_ned_m.allFinite(), "pose.position_ned_m must be finite", p.position_ned_m.norm());
  require(std::isfinite(p.heading_rad), "pose.heading_rad must be finite", p.heading_rad);
  require(std::isfinite(p.pitch_rad), "pose.pitch_rad must be finite", p.pitch_rad);
  require(std::isfinite(p.roll_rad), "pose.roll_rad must be finite", p.roll_rad);
  require(finite_nonneg(p.height_agl_m), "pose.height_agl_m must be finite and >= 0", p.height_agl_m);
}

void validate(const Intruder& i) {
  require(i.position_ned_m.allFinite(), "intruder.position_ned_m must be finite", i.id);
  require(i.velocity_ned_mps.allFinite(), "intruder.velocity_ned_mps must be finite", i.id);
  require(std::isfinite(i.heading_rad), "intruder.heading_rad must be finite", i.heading_rad);
}

}  // namespace dsaa::render
