// Own-ship rotation between a cue and the frame it is searched in. A cue is the track's line of
// sight in BRF at the request time; the frame was exposed at another time (the HIL projector's
// frames are 0.3-0.75 s old when a request comes; a real camera's a few tens of ms), and a
// manoeuvring own-ship turns the whole image in between: a helicopter pitching 7 deg in 0.4 s
// moves the intruder out of a 150 x 100 px window. The IP side keeps the navigation attitude
// for a few seconds and rotates the cue into the frame's BRF before placing the window.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>

#include "dsaa/core/frames.hpp"

namespace dsaa::vision {

struct AttitudeSample {
  int64_t t_ns = 0;
  double heading_rad = 0, pitch_rad = 0, roll_rad = 0;
};

/// A short history of the own-ship attitude, in time order.
class AttitudeHistory {
 public:
  /// keep_s: span kept; max_extrapolation_s: how far beyond the newest / before the oldest
  /// sample at() still holds the nearest one.
  explicit AttitudeHistory(double keep_s = 5.0, double max_extrapolation_s = 0.1);
  /// false (and nothing stored) for a non-finite angle or a sample older than the newest.
  bool add(const AttitudeSample& s);
  /// Attitude at t: linear between the bracketing samples (heading and roll wrapped);
  /// nullopt without samples or further than max_extrapolation_s outside them.
  std::optional<AttitudeSample> at(int64_t t_ns) const;
  std::size_t size() const { return samples_.size(); }

 private:
  std::deque<AttitudeSample> samples_;
  int64_t keep_ns_, max_extra_ns_;
};

/// A BRF direction at attitude `from` expressed in the BRF at attitude `to` (same NED
/// direction): M321(to) * M321(from)^T * los.
core::Vec3 rebase_los(const core::Vec3& los_brf, const AttitudeSample& from, const AttitudeSample& to);

}  // namespace dsaa::vision
