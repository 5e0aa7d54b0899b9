#include "dsaa/tracking/nav_history.hpp"

#include <dsaa/core/frames.hpp>
#include <dsaa/core/units.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace dsaa::tracking {

using core::ns_to_s;

NavSample make_nav_sample(int64_t t_ns, const Attitude& attitude, const Vec3& specific_force_body_mps2,
                          const Vec3& position_ned_m, const Vec3& velocity_ned_mps) {
  NavSample s;
  s.t_ns = t_ns;
  s.attitude = attitude;
  s.accel_ned_mps2 = core::m321(attitude.heading_rad, attitude.pitch_rad, attitude.roll_rad).transpose() *
                         specific_force_body_mps2 +
                     Vec3(0, 0, core::kStandardGravity);
  s.position_ned_m = position_ned_m;
  s.velocity_ned_mps = velocity_ned_mps;
  return s;
}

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
  // Position and velocity are optional, but whole: all three components or none (NaN).
  if (!s.position_ned_m.allFinite() && !s.position_ned_m.array().isNaN().all())
    return Status::bad("nav: position partly set (all three components finite, or all NaN)");
  if (!s.velocity_ned_mps.allFinite() && !s.velocity_ned_mps.array().isNaN().all())
    return Status::bad("nav: velocity partly set (all three components finite, or all NaN)");
  if (!samples_.empty() && s.t_ns <= samples_.back().s.t_ns) return Status::bad("nav: sample not newer than the last one");
  Entry e{s, Vec3::Zero(), Vec3::Zero()};
  if (samples_.empty()) {
    ref_ns_ = s.t_ns;
  } else {
    const Entry& p = samples_.back();
    const double a0 = ns_to_s(p.s.t_ns - ref_ns_), a1 = ns_to_s(s.t_ns - ref_ns_);
    e.cum_v = p.cum_v + p.s.accel_ned_mps2 * (a1 - a0);
    e.cum_w = p.cum_w + p.s.accel_ned_mps2 * (0.5 * (a1 - a0) * (a1 + a0));
  }
  samples_.push_back(e);
  while (samples_.size() > 2 && samples_.front().s.t_ns < s.t_ns - keep_ns_) samples_.pop_front();
  return Status::good();
}

std::size_t NavHistory::index_at(int64_t t) const {
  auto it = std::upper_bound(samples_.begin(), samples_.end(), t,
                             [](int64_t v, const Entry& e) { return v < e.s.t_ns; });
  return it == samples_.begin() ? 0 : std::size_t(it - samples_.begin()) - 1;
}

Status NavHistory::reach(int64_t t) const {
  if (samples_.empty()) return Status::bad("no navigation data");
  const int64_t first = samples_.front().s.t_ns, last = samples_.back().s.t_ns;
  if (t < first - max_extrap_ns_ || t > last + max_extrap_ns_) {
    std::ostringstream os;
    os << "no navigation data at t=" << ns_to_s(t) << " s (history " << ns_to_s(first) << " .. " << ns_to_s(last) << " s)";
    return Status::bad(os.str());
  }
  return Status::good();
}

Status NavHistory::attitude_at(int64_t t, Attitude& out) const {
  if (Status s = total_attitude_at(t, out); !s) return s;
  if (white_sigma_rad_ >= 0) out.sigma_rad(0) = std::min(out.sigma_rad(0), white_sigma_rad_);
  return Status::good();
}

Status NavHistory::correlated_attitude_sigma_at(int64_t t, Vec3& out) const {
  out.setZero();
  if (white_sigma_rad_ < 0) return reach(t);
  Attitude a;
  if (Status s = total_attitude_at(t, a); !s) return s;
  out(0) = std::sqrt(std::max(0.0, a.sigma_rad(0) * a.sigma_rad(0) - white_sigma_rad_ * white_sigma_rad_));
  return Status::good();
}

Status NavHistory::total_attitude_at(int64_t t, Attitude& out) const {
  if (Status s = reach(t); !s) return s;
  const int64_t first = samples_.front().s.t_ns, last = samples_.back().s.t_ns;
  if (t <= first) { out = samples_.front().s.attitude; return Status::good(); }
  if (t >= last) { out = samples_.back().s.attitude; return Status::good(); }
  const std::size_t k = index_at(t);
  const Attitude& a = samples_[k].s.attitude;
  const Attitude& b = samples_[k + 1].s.attitude;
  const double f = double(t - samples_[k].s.t_ns) / double(samples_[k + 1].s.t_ns - samples_[k].s.t_ns);
  out.heading_rad = core::wrap_two_pi(a.heading_rad + f * core::angle_diff(b.heading_rad, a.heading_rad));
  out.pitch_rad = a.pitch_rad + f * (b.pitch_rad - a.pitch_rad);
  out.roll_rad = a.roll_rad + f * core::angle_diff(b.roll_rad, a.roll_rad);
  out.sigma_rad = a.sigma_rad + f * (b.sigma_rad - a.sigma_rad);
  return Status::good();
}

Status NavHistory::ownship_at(int64_t t, Vec3& p, Vec3& v) const {
  if (Status s = reach(t); !s) return s;
  const std::size_t k = index_at(t);
  const NavSample& a = samples_[k].s;
  if (t > a.t_ns && k + 1 < samples_.size()) {  // between two samples: linear
    const NavSample& b = samples_[k + 1].s;
    const double f = double(t - a.t_ns) / double(b.t_ns - a.t_ns);
    p = a.position_ned_m + f * (b.position_ned_m - a.position_ned_m);
    v = a.velocity_ned_mps + f * (b.velocity_ned_mps - a.velocity_ned_mps);
  } else {  // outside the history: the nearest sample, moved along its velocity
    v = a.velocity_ned_mps;
    p = a.position_ned_m + v * ns_to_s(t - a.t_ns);
  }
  if (!p.allFinite() || !v.allFinite()) return Status::bad("nav: no own-ship position or velocity at this time");
  return Status::good();
}

void NavHistory::integrals(int64_t t, Vec3& v, Vec3& w) const {
  // Sample k holds its acceleration on [t_k, t_{k+1}); the first one also before it.
  const Entry& e = samples_[index_at(t)];
  const double sk = ns_to_s(e.s.t_ns - ref_ns_), st = ns_to_s(t - ref_ns_);
  v = e.cum_v + e.s.accel_ned_mps2 * (st - sk);
  w = e.cum_w + e.s.accel_ned_mps2 * (0.5 * (st - sk) * (st + sk));
}

OwnshipDelta NavHistory::delta(int64_t t0, int64_t t1) const {
  OwnshipDelta d;
  if (samples_.empty() || t1 <= t0) return d;
  // dv = -int a,  dp = -int (t1 - s) a = -(t1 dV - dW), times measured from ref.
  Vec3 v0, w0, v1, w1;
  integrals(t0, v0, w0);
  integrals(t1, v1, w1);
  const double s1 = ns_to_s(t1 - ref_ns_);
  d.dv = -(v1 - v0);
  d.dp = -(s1 * (v1 - v0) - (w1 - w0));
  return d;
}

}  // namespace dsaa::tracking
