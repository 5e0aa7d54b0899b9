#include "dsaa/tracking/metrics.hpp"

#include "dsaa/tracking/assignment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dsaa::tracking {

double angle_error_rad(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

double ospa(const std::vector<Vec3>& x, const std::vector<Vec3>& y, double c, double p) {
  if (!(c > 0) || !(p >= 1)) throw std::invalid_argument("ospa: need cutoff > 0 and order >= 1");
  const std::size_t m = x.size(), n = y.size();
  if (m == 0 && n == 0) return 0.0;
  if (m == 0 || n == 0) return c;
  // Optimal sub-pattern assignment of the smaller set into the larger one, with d^(c) = min(d, c).
  const bool swap = m > n;
  const std::vector<Vec3>& a = swap ? y : x;
  const std::vector<Vec3>& b = swap ? x : y;
  std::vector<double> cost(a.size() * b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j)
      cost[i * b.size() + j] = std::pow(std::min((a[i] - b[j]).norm(), c), p);
  const std::vector<int> as = solve_assignment(cost, a.size(), b.size(), std::numeric_limits<double>::max());
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += cost[i * b.size() + std::size_t(as[i])];
  sum += std::pow(c, p) * double(b.size() - a.size());
  return std::pow(sum / double(b.size()), 1.0 / p);
}

}  // namespace dsaa::tracking
