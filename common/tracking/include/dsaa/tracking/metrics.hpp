// Evaluation against truth: angle errors and OSPA (Schuhmacher, Vo & Vo 2008) between estimated and true intruder sets.
#pragma once

#include "dsaa/tracking/types.hpp"

#include <vector>

namespace dsaa::tracking {

// The NEES is core::nees (dsaa/core/stats.hpp), the one the evaluation scores with.
/// Angle between the estimated and true line of sight [rad] (frame independent).
double angle_error_rad(const Vec3& est_position, const Vec3& truth_position);

/// OSPA distance of order p with cut-off c between two point sets (positions in metres).
/// 0 when both are empty; c when exactly one is empty.
double ospa(const std::vector<Vec3>& estimates, const std::vector<Vec3>& truths, double cutoff_m, double order_p);

}  // namespace dsaa::tracking
