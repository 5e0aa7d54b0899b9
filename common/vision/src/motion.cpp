#include "dsaa/vision/motion.hpp"

#include <cmath>

#include "dsaa/core/units.hpp"

namespace dsaa::vision {

AttitudeHistory::AttitudeHistory(double keep_s, double max_extrapolation_s)
    : keep_ns_(core::s_to_ns(keep_s)), max_extra_ns_(core::s_to_ns(max_extrapolation_s)) {}

bool AttitudeHistory::add(const AttitudeSample& s) {
  if (!std::isfinite(s.heading_rad) || !std::isfinite(s.pitch_rad) || !std::isfinite(s.roll_rad)) return false;
  if (!samples_.empty() && s.t_ns < samples_.back().t_ns) return false;
  if (!samples_.empty() && s.t_ns == samples_.back().t_ns) samples_.back() = s;  // a repeat: the newest wins
  else samples_.push_back(s);
  while (samples_.size() > 2 && samples_.back().t_ns - samples_[1].t_ns > keep_ns_) samples_.pop_front();
  return true;
}

std::optional<AttitudeSample> AttitudeHistory::at(int64_t t_ns) const {
  if (samples_.empty()) return std::nullopt;
  if (t_ns <= samples_.front().t_ns) {
    if (samples_.front().t_ns - t_ns > max_extra_ns_) return std::nullopt;
    return samples_.front();
  }
  if (t_ns >= samples_.back().t_ns) {
    if (t_ns - samples_.back().t_ns > max_extra_ns_) return std::nullopt;
    return samples_.back();
  }
  std::size_t k = 1;
  while (samples_[k].t_ns < t_ns) ++k;  // samples_[k-1].t < t <= samples_[k].t
  const AttitudeSample& a = samples_[k - 1];
  const AttitudeSample& b = samples_[k];
  const double f = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  AttitudeSample out;
  out.t_ns = t_ns;
  out.heading_rad = core::wrap_two_pi(a.heading_rad + f * core::angle_diff(b.heading_rad, a.heading_rad));
  out.pitch_rad = a.pitch_rad + f * (b.pitch_rad - a.pitch_rad);
  out.roll_rad = core::wrap_pi(a.roll_rad + f * core::angle_diff(b.roll_rad, a.roll_rad));
  return out;
}

core::Vec3 rebase_los(const core::Vec3& los_brf, const AttitudeSample& from, const AttitudeSample& to) {
  return core::m321(to.heading_rad, to.pitch_rad, to.roll_rad) *
         core::m321(from.heading_rad, from.pitch_rad, from.roll_rad).transpose() * los_brf;
}

}  // namespace dsaa::vision
