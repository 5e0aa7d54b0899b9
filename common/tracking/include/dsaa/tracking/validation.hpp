// Input types of the tracker and their validation. Every refusal names the field and value.
#pragma once

#include <limits>

#include "dsaa/tracking/measurement_model.hpp"

#include <vector>

namespace dsaa::tracking {

struct RadarPlotInput {
  uint64_t plot_id = 0;
  int64_t t_ns = 0;                 // [ns] detection time
  double range_m = 0, azimuth_rad = 0, elevation_rad = 0;  // BRF
  double range_sigma_m = 0, azimuth_sigma_rad = 0, elevation_sigma_rad = 0;
  // Doppler range rate (positive opening) and its 1-sigma; NaN: the plot has none.
  double range_rate_mps = std::numeric_limits<double>::quiet_NaN();
  double range_rate_sigma_mps = std::numeric_limits<double>::quiet_NaN();
};

struct RadarScanInput {
  uint32_t scan_id = 0;
  int64_t t_ns = 0;  // [ns] end of the scan
  std::vector<RadarPlotInput> plots;
};

struct EoAnswerInput {
  uint64_t request_id = 0;
  uint32_t track_id = 0;
  int64_t t_ns = 0;                 // [ns] frame time
  double azimuth_rad = 0, elevation_rad = 0;  // BRF
  Eigen::Matrix2d covariance_rad2 = Eigen::Matrix2d::Zero();
};

/// Returns the reason class ("range", "azimuth", ...) in `cls` and a readable reason.
Status validate_plot(const RadarPlotInput& p, double min_range_m, double max_range_m, std::string* cls = nullptr);
Status validate_eo(const EoAnswerInput& e, std::string* cls = nullptr);

}  // namespace dsaa::tracking
