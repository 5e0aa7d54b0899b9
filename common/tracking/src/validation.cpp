#include "dsaa/tracking/validation.hpp"

#include <dsaa/core/units.hpp>

#include <cmath>
#include <sstream>

namespace dsaa::tracking {

namespace {
Status fail(std::string* cls, const char* c, const std::string& what, double v) {
  if (cls) *cls = c;
  std::ostringstream os;
  os << what << " (got " << v << ")";
  return Status::bad(os.str());
}
bool in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }
}  // namespace

Status validate_plot(const RadarPlotInput& p, double min_r, double max_r, std::string* cls) {
  using core::kPi;
  if (p.t_ns <= 0) return fail(cls, "time", "radar plot: sample time not set", double(p.t_ns));
  if (!in(p.range_m, min_r, max_r)) return fail(cls, "range", "radar plot: range outside [min, max] or NaN", p.range_m);
  if (!in(p.azimuth_rad, -kPi, kPi)) return fail(cls, "azimuth", "radar plot: azimuth outside [-pi, pi] or NaN", p.azimuth_rad);
  if (!in(p.elevation_rad, -kPi / 2, kPi / 2))
    return fail(cls, "elevation", "radar plot: elevation outside [-pi/2, pi/2] or NaN", p.elevation_rad);
  if (!(in(p.range_sigma_m, 0, 1000) && p.range_sigma_m > 0))
    return fail(cls, "sigma", "radar plot: range sigma outside (0, 1000] m or NaN", p.range_sigma_m);
  if (!(in(p.azimuth_sigma_rad, 0, 0.5) && p.azimuth_sigma_rad > 0))
    return fail(cls, "sigma", "radar plot: azimuth sigma outside (0, 0.5] rad or NaN", p.azimuth_sigma_rad);
  if (!(in(p.elevation_sigma_rad, 0, 0.5) && p.elevation_sigma_rad > 0))
    return fail(cls, "sigma", "radar plot: elevation sigma outside (0, 0.5] rad or NaN", p.elevation_sigma_rad);
  // Range rate is optional (NaN: not measured); when given it must be whole and plausible.
  if (!std::isnan(p.range_rate_mps) || !std::isnan(p.range_rate_sigma_mps)) {
    if (!in(p.range_rate_mps, -600, 600))
      return fail(cls, "range_rate", "radar plot: range rate outside [-600, 600] m/s", p.range_rate_mps);
    if (!(in(p.range_rate_sigma_mps, 0, 100) && p.range_rate_sigma_mps > 0))
      return fail(cls, "sigma", "radar plot: range rate sigma outside (0, 100] m/s or NaN", p.range_rate_sigma_mps);
  }
  return Status::good();
}

Status validate_eo(const EoAnswerInput& e, std::string* cls) {
  using core::kPi;
  if (e.t_ns <= 0) return fail(cls, "time", "eo: frame time not set", double(e.t_ns));
  if (e.track_id == 0) return fail(cls, "track", "eo: no cueing track id", 0);
  if (!in(e.azimuth_rad, -kPi, kPi)) return fail(cls, "azimuth", "eo: azimuth outside [-pi, pi] or NaN", e.azimuth_rad);
  if (!in(e.elevation_rad, -kPi / 2, kPi / 2))
    return fail(cls, "elevation", "eo: elevation outside [-pi/2, pi/2] or NaN", e.elevation_rad);
  const Eigen::Matrix2d& c = e.covariance_rad2;
  if (!c.allFinite()) return fail(cls, "covariance", "eo: covariance not finite", c(0, 0));
  if (std::abs(c(0, 1) - c(1, 0)) > 1e-12 * (std::abs(c(0, 0)) + std::abs(c(1, 1))))
    return fail(cls, "covariance", "eo: covariance not symmetric", c(0, 1) - c(1, 0));
  if (!(c(0, 0) > 0 && c(1, 1) > 0 && c.determinant() > 0))
    return fail(cls, "covariance", "eo: covariance not positive definite", c.determinant());
  if (c(0, 0) > 0.25 || c(1, 1) > 0.25) return fail(cls, "covariance", "eo: sigma above 0.5 rad", std::sqrt(c.diagonal().maxCoeff()));
  return Status::good();
}

}  // namespace dsaa::tracking
