#include "dsaa/tracking/nav_history.hpp"

#include <dsaa/core/units.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace dsaa::tracking {

using core::ns_to_s;

NavHistory::NavHistory(double keep_s, double max_extrapolation_s)
    : keep_ns_(core::s_to_ns(keep_s)), max_extrap_ns_(core::s_to_ns(max_extrapolation_s)) {}

Status NavHistory::add(const NavSample& s) {
  const Attitude& a = s.attitude;
  if (s.t_ns <= 0) return Status::bad("nav: sample time not set");
  if (!core::all_finite(a.heading_rad, a.pitch_rad, a.roll_rad)) return Status::bad("nav: attitude not finite");
  if (!a.sigma_rad.allFinite() || (a.sigma_rad.array() < 0).any() || (a.sigma_rad.array() > 1).any())
    return Status::bad("nav: attitude sigma not finite or outside [0, 1] rad");
  if (std::abs(a.pitch_rad) > core::kPi / 2) return Status::bad("nav: pitch outside [-pi/2, pi/2]");
  if (!s.accel_ned_mps2.allFinite() || s.accel_ned_mps2.norm() > 200)
    return Status::bad("nav: acceleration not finite or above 200 m/s^2");
  if (!samples_.empty() && s.t_ns <= samples_.back().t_ns) return Status::bad("nav: sample not newer than the last one");
  samples_.push_back(s);
  while (samples_.size() > 2 && samples_.front().t_ns < s.t_ns - keep_ns_) samples_.pop_front();
  return Status::good();
}

Status NavHistory::attitude_at(int64_t t, Attitude& out) const {
  if (samples_.empty()) return Status::bad("no navigation data");
  if (t < samples_.front().t_ns - max_extrap_ns_ || t > samples_.back().t_ns + max_extrap_ns_) {
    std::ostringstream os;
    os << "no navigation data at t=" << ns_to_s(t) << " s (history " << ns_to_s(samples_.front().t_ns) << " .. "
       << ns_to_s(samples_.back().t_ns) << " s)";
    return Status::bad(os.str());
  }
  if (t <= samples_.front().t_ns) { out = samples_.front().attitude; return Status::good(); }
  if (t >= samples_.back().t_ns) { out = samples_.back().attitude; return Status::good(); }
  auto it = std::lower_bound(samples_.begin(), samples_.end(), t,
                             [](const NavSample& s, int64_t v) { return s.t_ns < v; });
  const NavSample& b = *it;
  const NavSample& a = *(it - 1);
  const double f = double(t - a.t_ns) / double(b.t_ns - a.t_ns);
  out.heading_rad = core::wrap_two_pi(a.attitude.heading_rad +
                                      f * core::angle_diff(b.attitude.heading_rad, a.attitude.heading_rad));
  out.pitch_rad = a.attitude.pitch_rad + f * (b.attitude.pitch_rad - a.attitude.pitch_rad);
  out.roll_rad = a.attitude.roll_rad + f * core::angle_diff(b.attitude.roll_rad, a.attitude.roll_rad);
  out.sigma_rad = a.attitude.sigma_rad + f * (b.attitude.sigma_rad - a.attitude.sigma_rad);
  return Status::good();
}

OwnshipDelta NavHistory::delta(int64_t t0, int64_t t1) const {
  OwnshipDelta d;
  if (samples_.empty() || t1 <= t0) return d;
  // Piecewise-constant acceleration: sample k holds on [t_k, t_{k+1}); the first sample also
  // holds before it, the last one after it.
  auto it = std::upper_bound(samples_.begin(), samples_.end(), t0,
                             [](int64_t v, const NavSample& s) { return v < s.t_ns; });
  std::size_t k = (it == samples_.begin()) ? 0 : std::size_t(it - samples_.begin()) - 1;
  int64_t a = t0;
  while (a < t1) {
    int64_t b = (k + 1 < samples_.size()) ? std::min<int64_t>(t1, samples_[k + 1].t_ns) : t1;
    if (b <= a) { ++k; continue; }
    const Vec3& acc = samples_[k].accel_ned_mps2;
    const double ra = ns_to_s(t1 - a), rb = ns_to_s(t1 - b);  // times before t1 (keeps digits)
    // int_a^b (t1 - s) ds = ((t1-a)^2 - (t1-b)^2) / 2
    d.dv -= acc * (ra - rb);
    d.dp -= acc * (0.5 * (ra * ra - rb * rb));
    a = b;
    if (k + 1 < samples_.size()) ++k;
  }
  return d;
}

}  // namespace dsaa::tracking
