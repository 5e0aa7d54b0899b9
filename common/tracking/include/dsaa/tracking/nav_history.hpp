// A short history of own-ship navigation samples: attitude (with its uncertainty) at any
// measurement's sample time, and the own-ship kinematic input of the relative dynamics.
//
// The relative state obeys p' = v, v' = a_int - a_own. Over [t0, t1] the own-ship part adds
//   dv = -int_{t0}^{t1} a_own(s) ds,   dp = -int_{t0}^{t1} (t1 - s) a_own(s) ds
// with a_own held constant from each navigation sample to the next (zero-order hold). These
// integrals are additive over sub-intervals, so a prediction split in two equals one step.
#pragma once

#include "dsaa/tracking/types.hpp"

#include <deque>
#include <limits>

namespace dsaa::tracking {

struct NavSample {
  int64_t t_ns = 0;             // [ns] sample time
  Attitude attitude;            // NED -> BRF is core::m321(heading, pitch, roll)
  Vec3 accel_ned_mps2 = Vec3::Zero();  // [m/s^2] own-ship inertial acceleration (not specific force)
  // Own-ship position and velocity in the scenario NED frame (GPS / INS). Optional: NaN when the
  // source gives none. The relative-state Tracker needs neither; the reference tracker's state
  // is absolute, and the intruder-velocity prior of a new track needs the own-ship velocity.
  Vec3 position_ned_m = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());    // [m]
  Vec3 velocity_ned_mps = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());  // [m/s]
};

/// The tracker's navigation input from a navigation solution (the fusion service's NavState,
/// the batch chain's sim::NavSolution): the inertial acceleration in NED is the specific force
/// measured in body axes rotated to NED plus gravity (NED down positive); attitude, position
/// and velocity as they are.
NavSample make_nav_sample(int64_t t_ns, const Attitude& attitude, const Vec3& specific_force_body_mps2,
                          const Vec3& position_ned_m, const Vec3& velocity_ned_mps);

/// Own-ship contribution to the relative position and velocity over an interval.
struct OwnshipDelta {
  Vec3 dp = Vec3::Zero();  // [m]
  Vec3 dv = Vec3::Zero();  // [m/s]
};

class NavHistory {
 public:
  /// keep_s: how much history to keep; max_extrapolation_s: how far outside the kept samples
  /// attitude_at() may hold the nearest sample.
  NavHistory(double keep_s = 10.0, double max_extrapolation_s = 0.2);

  /// Adds a sample; refuses non-finite values, negative sigmas and samples older than the
  /// newest one.
  Status add(const NavSample& s);

  bool empty() const { return samples_.empty(); }
  std::size_t size() const { return samples_.size(); }
  int64_t newest_ns() const { return samples_.empty() ? 0 : samples_.back().s.t_ns; }

  /// Attitude at t by linear interpolation (heading wrapped); fails when t lies further than
  /// max_extrapolation_s outside the history. With a white heading sigma set
  /// (set_white_heading_sigma) the heading's `sigma_rad` is only its white part.
  Status attitude_at(int64_t t_ns, Attitude& out) const;

  /// Splits the navigation's heading sigma into a white part (new at every sample: what a
  /// measurement's R takes) of at most `white_rad` and the correlated rest, sqrt(sigma^2 -
  /// white^2) (bias and slow drift, common to all of a track's measurements). A heading error
  /// turns the whole scene about the NED down axis, the same way whatever the own-ship's
  /// attitude (pitch and roll errors turn it about body axes, differently as the own-ship
  /// manoeuvres: they stay whole in attitude_at). Negative: no split (the default).
  void set_white_heading_sigma(double white_rad) { white_sigma_rad_ = white_rad; }
  bool splits_attitude_sigma() const { return white_sigma_rad_ >= 0; }

  /// The correlated part of the attitude sigma at t (heading, pitch, roll; zero without a split,
  /// only the heading with it).
  Status correlated_attitude_sigma_at(int64_t t_ns, Vec3& out) const;

  /// Own-ship position and velocity at t: linear interpolation; outside the history (within
  /// the extrapolation margin) the nearest sample moved along its velocity. Fails when t is out
  /// of reach or the samples carry none (NaN).
  Status ownship_at(int64_t t_ns, Vec3& position_ned_m, Vec3& velocity_ned_mps) const;

  /// Own-ship delta over [t0, t1] (t1 >= t0). Zero without samples.
  OwnshipDelta delta(int64_t t0_ns, int64_t t1_ns) const;

 private:
  struct Entry {
    NavSample s;
    Vec3 cum_v;  // int_{ref}^{t} a ds         (running sums from the first sample ever,
    Vec3 cum_w;  // int_{ref}^{t} (s - ref) a ds  so a delta costs two look-ups)
  };
  std::size_t index_at(int64_t t_ns) const;  // last entry with time <= t (0 if before all)
  Status reach(int64_t t_ns) const;          // t within the history (with the extrapolation margin)
  void integrals(int64_t t_ns, Vec3& v, Vec3& w) const;

  std::deque<Entry> samples_;
  int64_t ref_ns_ = 0;
  int64_t keep_ns_;
  int64_t max_extrap_ns_;
  double white_sigma_rad_ = -1;
  Status total_attitude_at(int64_t t_ns, Attitude& out) const;
};

}  // namespace dsaa::tracking
