// Geometry and optics of the atmosphere for the renderer: the horizon dip beta0(h) of thesis
// eq. 5.1-5.2, the haze attenuation of thesis eq. 6.1 (C_R = exp(-sigma_v(h) R)) with an
// altitude-dependent coefficient, and the clear-sky thermal radiance model.
#pragma once

namespace dsaa::render {

/// Mean Earth radius (IUGG R1) [m].
constexpr double kEarthRadiusM = 6371008.8;

/// Dip of the true (geometric) horizon below the local horizontal seen from height h above a
/// spherical Earth: beta0(h) = acos(R / (R + h)) [rad]. Throws std::invalid_argument for h < 0
/// or non-finite h.
double horizon_dip_rad(double height_m);

/// Slant distance at which a ray leaving height h with elevation `elevation_rad` meets the Earth's
/// surface, or a negative number if it never does.
double ground_intersection_m(double height_m, double elevation_rad);
/// The same from the sine of the elevation (the down component of the unit ray, negated).
double ground_intersection_sin_m(double height_m, double sin_elevation);

/// Transmittance along straight paths between two fixed altitudes, of any length: the profile
/// integral of Haze::transmittance done once (the renderer's ground nodes all start at the
/// own-ship height and end at the ground).
struct HazePath {
  double sigma0 = 0, mean_profile = 0;  // [1/m], [-]: (1/R) integral of exp(-h/H) ds
  double transmittance(double range_m) const;
};

/// Haze extinction: sigma_v(h) = sigma0 exp(-h / H), sigma0 = 3.912 / V0 (Koschmieder, 2 %
/// contrast threshold, V0 the sea-level meteorological visibility).
struct Haze {
  double sea_level_visibility_m = 8000.0;  // [m] V0; "haze" (thesis 6.2, ref. 55) is 2-10 km
  double scale_height_m = 1200.0;          // [m] H, aerosol scale height

  double sigma_per_m(double altitude_m) const;
  /// Contrast transmittance C_R of eq. 6.1 along a straight path of length range_m between
  /// altitudes h1 and h2: exp(-integral sigma_v ds), exact for the exponential profile (reduces
  /// to exp(-sigma_v(h) R) when h1 = h2). Throws std::invalid_argument on bad input.
  double transmittance(double h1_m, double h2_m, double range_m) const;
  /// The paths from h1 to h2 (transmittance(h1, h2, R) == path(h1, h2).transmittance(R)).
  /// Throws std::invalid_argument on bad input.
  HazePath path(double h1_m, double h2_m) const;
};

/// Clear-sky LWIR brightness temperature at elevation el (> 0): T = T_air eps(z)^(1/4) with the
/// angular emissivity law eps(z) = 1 - (1 - eps_zenith)^(1 / cos z), z the zenith angle (sky is
/// coldest at the zenith, at air temperature at the horizon). At or below 0 elevation returns
/// T_air.
double sky_brightness_temperature_k(double air_temperature_k, double zenith_emissivity,
                                    double elevation_rad);

}  // namespace dsaa::render
