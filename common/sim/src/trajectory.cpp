#include "dsaa/sim/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dsaa/core/units.hpp"

namespace dsaa::sim {

using core::kStandardGravity;

void derive_attitude(KinematicState& s) {
  const Vec3& v = s.velocity_ned_mps;
  const Vec3& a = s.accel_ned_mps2;
  const double vh2 = v.x() * v.x() + v.y() * v.y();
  const double vh = std::sqrt(vh2);
  if (vh < 1e-6) {
    s.heading_rad = core::wrap_two_pi(s.heading_rad);
    s.pitch_rad = 0;
    s.roll_rad = 0;
    s.body_rates_radps.setZero();
    return;
  }
  const double turn_rate = (v.x() * a.y() - v.y() * a.x()) / vh2;          // d(track)/dt
  const double vdot_h = (v.x() * a.x() + v.y() * a.y()) / vh;              // d(vh)/dt
  const double gamma_rate = (-a.z() * vh + v.z() * vdot_h) / (vh2 + v.z() * v.z());  // d(atan2(-vz, vh))/dt
  s.heading_rad = core::wrap_two_pi(std::atan2(v.y(), v.x()));
  s.pitch_rad = std::atan2(-v.z(), vh);
  s.roll_rad = std::atan(vh * turn_rate / kStandardGravity);
  // Body rates from Euler rates (roll rate neglected: segments change bank instantly).
  const double phi = s.roll_rad, theta = s.pitch_rad;
  const double psi_dot = turn_rate, theta_dot = gamma_rate;
  s.body_rates_radps = Vec3(-std::sin(theta) * psi_dot,
                            std::cos(phi) * theta_dot + std::sin(phi) * std::cos(theta) * psi_dot,
                            -std::sin(phi) * theta_dot + std::cos(phi) * std::cos(theta) * psi_dot);
}

ScriptedTrajectory::ScriptedTrajectory(const Vec3& start, double gs, double track, double climb,
                                       std::vector<Segment> segments, double end_s)
    : end_s_(end_s) {
  if (!(end_s > 0) || !std::isfinite(end_s)) throw std::invalid_argument("trajectory: end time must be > 0");
  if (!(gs >= 0) || !core::all_finite(gs, track, climb, start.x(), start.y(), start.z()))
    throw std::invalid_argument("trajectory: initial state must be finite with speed >= 0");
  for (const auto& s : segments)
    if (!(s.duration_s > 0) || !core::all_finite(s.turn_rate_rad_s, s.climb_rate_mps, s.accel_mps2))
      throw std::invalid_argument("trajectory: segment durations must be > 0 and rates finite");
  const auto n = static_cast<size_t>(std::ceil(end_s / step_s_)) + 1;
  grid_.reserve(n);
  Vec3 p = start;
  double speed = gs, trk = track, vz_up = 0;
  size_t seg = 0;
  double seg_t0 = 0;
  for (size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * step_s_;
    while (seg < segments.size() && t >= seg_t0 + segments[seg].duration_s - 1e-12) {
      seg_t0 += segments[seg].duration_s;
      ++seg;
    }
    // The active segment; after the script, straight and level; without a script, the
    // initial climb rate is held.
    Segment cur;
    if (seg < segments.size()) cur = segments[seg];
    else if (segments.empty()) cur.climb_rate_mps = climb;
    vz_up = cur.climb_rate_mps;
    KinematicState k;
    k.time_s = t;
    k.position_ned_m = p;
    k.velocity_ned_mps = Vec3(speed * std::cos(trk), speed * std::sin(trk), -vz_up);
    const double omega = cur.turn_rate_rad_s;
    k.accel_ned_mps2 = Vec3(cur.accel_mps2 * std::cos(trk) - speed * omega * std::sin(trk),
                            cur.accel_mps2 * std::sin(trk) + speed * omega * std::cos(trk), 0.0);
    derive_attitude(k);
    grid_.push_back(k);
    // Exact arc for constant turn rate over the step (speed change integrated by midpoint).
    const double dt = step_s_;
    const double v_mid = std::max(0.0, speed + 0.5 * cur.accel_mps2 * dt);
    if (std::abs(omega) > 1e-9) {
      p.x() += v_mid / omega * (std::sin(trk + omega * dt) - std::sin(trk));
      p.y() += v_mid / omega * (-std::cos(trk + omega * dt) + std::cos(trk));
    } else {
      p.x() += v_mid * std::cos(trk) * dt;
      p.y() += v_mid * std::sin(trk) * dt;
    }
    p.z() -= vz_up * dt;
    trk = core::wrap_two_pi(trk + omega * dt);
    speed = std::max(0.0, speed + cur.accel_mps2 * dt);
  }
}

KinematicState ScriptedTrajectory::at(double t) const {
  if (!std::isfinite(t)) throw std::invalid_argument("trajectory: time is not finite");
  if (t <= 0) {
    KinematicState k = grid_.front();
    k.position_ned_m += k.velocity_ned_mps * t;
    k.time_s = t;
    return k;
  }
  if (t >= static_cast<double>(grid_.size() - 1) * step_s_) {
    KinematicState k = grid_.back();
    k.position_ned_m += k.velocity_ned_mps * (t - k.time_s);
    k.accel_ned_mps2.setZero();
    k.time_s = t;
    derive_attitude(k);
    return k;
  }
  const auto i = static_cast<size_t>(t / step_s_);
  const KinematicState& a = grid_[i];
  const KinematicState& b = grid_[std::min(i + 1, grid_.size() - 1)];
  const double f = (t - a.time_s) / step_s_;
  KinematicState k = a;
  k.time_s = t;
  // Hermite on position with the grid velocities (C1, exact to O(dt^4) on arcs).
  const double h = step_s_;
  const double f2 = f * f, f3 = f2 * f;
  k.position_ned_m = (2 * f3 - 3 * f2 + 1) * a.position_ned_m + (f3 - 2 * f2 + f) * h * a.velocity_ned_mps +
                     (-2 * f3 + 3 * f2) * b.position_ned_m + (f3 - f2) * h * b.velocity_ned_mps;
  k.velocity_ned_mps = (1 - f) * a.velocity_ned_mps + f * b.velocity_ned_mps;
  k.accel_ned_mps2 = (1 - f) * a.accel_ned_mps2 + f * b.accel_ned_mps2;
  k.heading_rad = a.heading_rad;
  derive_attitude(k);
  return k;
}

SampledTrajectory::SampledTrajectory(std::vector<Sample> samples) : s_(std::move(samples)) {
  if (s_.size() < 2) throw std::invalid_argument("sampled trajectory: needs at least two samples");
  for (size_t i = 0; i < s_.size(); ++i) {
    const auto& s = s_[i];
    if (!core::all_finite(s.time_s, s.position_ned_m.x(), s.position_ned_m.y(), s.position_ned_m.z(),
                          s.velocity_ned_mps.x(), s.velocity_ned_mps.y(), s.velocity_ned_mps.z()))
      throw std::invalid_argument("sampled trajectory: sample " + std::to_string(i) + " is not finite");
    if (i > 0 && !(s.time_s > s_[i - 1].time_s))
      throw std::invalid_argument("sampled trajectory: times must be strictly ascending (sample " + std::to_string(i) + ")");
  }
  // Acceleration at each sample from the recorded velocities (central difference inside, one
  // sided at the ends). Never from the positions: a real record's positions and velocities
  // disagree by a few tenths of a m/s (quantised coordinates, separate sensors), and the second
  // derivative of a spline through both turns that into tens of m/s^2 at 10 Hz, which the
  // bank-to-turn attitude makes a roll whipping +-45 deg from one sample to the next.
  accel_.resize(s_.size());
  for (size_t i = 0; i < s_.size(); ++i) {
    const size_t lo = i == 0 ? 0 : i - 1, hi = i + 1 == s_.size() ? i : i + 1;
    accel_[i] = (s_[hi].velocity_ned_mps - s_[lo].velocity_ned_mps) / (s_[hi].time_s - s_[lo].time_s);
  }
}

KinematicState SampledTrajectory::at(double t) const {
  if (!std::isfinite(t)) throw std::invalid_argument("trajectory: time is not finite");
  KinematicState k;
  k.time_s = t;
  if (t <= s_.front().time_s || t >= s_.back().time_s) {
    const Sample& e = t <= s_.front().time_s ? s_.front() : s_.back();
    k.position_ned_m = e.position_ned_m + e.velocity_ned_mps * (t - e.time_s);
    k.velocity_ned_mps = e.velocity_ned_mps;
    derive_attitude(k);
    return k;
  }
  const auto it = std::upper_bound(s_.begin(), s_.end(), t, [](double v, const Sample& s) { return v < s.time_s; });
  const size_t ib = static_cast<size_t>(it - s_.begin()), ia = ib - 1;
  const Sample& b = s_[ib];
  const Sample& a = s_[ia];
  const double h = b.time_s - a.time_s;
  const double f = (t - a.time_s) / h, f2 = f * f, f3 = f2 * f;
  const double h00 = 2 * f3 - 3 * f2 + 1, h10 = f3 - 2 * f2 + f, h01 = -2 * f3 + 3 * f2, h11 = f3 - f2;
  // Position: Hermite on the recorded positions and velocities.
  k.position_ned_m = h00 * a.position_ned_m + h10 * h * a.velocity_ned_mps + h01 * b.position_ned_m +
                     h11 * h * b.velocity_ned_mps;
  // Velocity: Hermite on the recorded velocities and the sample accelerations; acceleration
  // its derivative (so the two agree, and neither depends on the positions' noise).
  const Vec3 &v0 = a.velocity_ned_mps, &v1 = b.velocity_ned_mps;
  const Vec3 m0 = accel_[ia] * h, m1 = accel_[ib] * h;
  k.velocity_ned_mps = h00 * v0 + h10 * m0 + h01 * v1 + h11 * m1;
  k.accel_ned_mps2 = ((6 * f2 - 6 * f) * v0 + (3 * f2 - 4 * f + 1) * m0 + (-6 * f2 + 6 * f) * v1 + (3 * f2 - 2 * f) * m1) / h;
  derive_attitude(k);
  return k;
}

}  // namespace dsaa::sim
