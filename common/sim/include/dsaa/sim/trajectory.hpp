// Aircraft motion for the simulation: scripted (initial state + manoeuvre segments) or sampled
// (recorded flight data, interpolated to any time as thesis 5.1.6 does for 1 Hz GPS data).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "dsaa/core/frames.hpp"

namespace dsaa::sim {

using core::Vec3;

/// Full kinematic state in the scenario NED frame (origin fixed at the encounter origin).
struct KinematicState {
  double time_s = 0;
  Vec3 position_ned_m = Vec3::Zero();
  Vec3 velocity_ned_mps = Vec3::Zero();
  Vec3 accel_ned_mps2 = Vec3::Zero();
  double heading_rad = 0;  // true, [0, 2pi)
  double pitch_rad = 0;
  double roll_rad = 0;
  Vec3 body_rates_radps = Vec3::Zero();  // p, q, r in BRF
};

/// Attitude of a point-mass aircraft flying coordinated with zero incidence and no wind:
/// heading = track, pitch = flight-path angle, roll = atan(V_h * turn_rate / g). Body rates from
/// the Euler-angle rates (finite differences over `dt`). Fills heading/pitch/roll/body_rates.
void derive_attitude(KinematicState& s);

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual KinematicState at(double t_s) const = 0;
  virtual double start_s() const = 0;
  virtual double end_s() const = 0;
};

/// One manoeuvre segment of a scripted trajectory: constant turn rate, climb rate and
/// longitudinal acceleration for a duration.
struct Segment {
  double duration_s = 0;
  double turn_rate_rad_s = 0;  // right positive
  double climb_rate_mps = 0;   // up positive
  double accel_mps2 = 0;       // along the horizontal track
};

/// Initial state + segments, integrated exactly (arcs) on a 10 ms grid, interpolated between.
/// After the last segment the aircraft flies straight and level at its final velocity.
class ScriptedTrajectory final : public Trajectory {
 public:
  ScriptedTrajectory(const Vec3& start_ned_m, double ground_speed_mps, double track_rad, double climb_rate_mps,
                     std::vector<Segment> segments, double end_s);
  KinematicState at(double t_s) const override;
  double start_s() const override { return 0; }
  double end_s() const override { return end_s_; }

 private:
  std::vector<KinematicState> grid_;  // 10 ms
  double step_s_ = 0.01;
  double end_s_;
};

struct Sample {
  double time_s;
  Vec3 position_ned_m;
  Vec3 velocity_ned_mps;
};

/// Recorded samples (strictly ascending times) interpolated by cubic Hermite splines: the
/// position on the recorded positions and velocities, the velocity on the recorded velocities
/// and their central differences, the acceleration (and from it the bank-to-turn attitude) the
/// velocity's derivative. At the sample times position and velocity equal the record; the
/// acceleration never differentiates the positions twice (a real record's positions and
/// velocities disagree by tenths of a m/s, which that would turn into tens of m/s^2). Outside
/// the record the state is extrapolated at constant velocity.
class SampledTrajectory final : public Trajectory {
 public:
  explicit SampledTrajectory(std::vector<Sample> samples);
  KinematicState at(double t_s) const override;
  double start_s() const override { return s_.front().time_s; }
  double end_s() const override { return s_.back().time_s; }

 private:
  std::vector<Sample> s_;
  std::vector<Vec3> accel_;  // at each sample, from the recorded velocities
};

}  // namespace dsaa::sim
