// The scenario engine: advances an encounter in simulated time, and lets the own-ship leave its
// scripted path to fly avoidance reference signals through the autopilot model (closed loop,
// issue 6). Shared by the scenario service and the single-process batch mode.
#pragma once

#include <optional>
#include <vector>

#include "dsaa/autopilot/ownship_autopilot.hpp"
#include "dsaa/sim/encounter.hpp"

namespace dsaa::sim {

struct Snapshot {
  double time_s = 0;
  KinematicState ownship;
  std::vector<KinematicState> intruders;  // same order as Encounter::intruders
  bool ownship_on_autopilot = false;
};

class ScenarioEngine {
 public:
  explicit ScenarioEngine(Encounter e);
  const Encounter& encounter() const { return enc_; }
  double time_s() const { return t_; }
  bool finished() const { return t_ >= enc_.duration_s; }

  /// State at the current time.
  Snapshot snapshot() const;
  /// Advances by dt (> 0) and returns the new snapshot.
  Snapshot step(double dt_s);

  /// An avoidance manoeuvre: from now on the own-ship flies `ref` with the autopilot.
  void command(const autopilot::ReferenceSignals& ref);
  /// The manoeuvre ends: the autopilot resumes the heading/speed the own-ship had when the
  /// first command arrived.
  void release();
  bool on_autopilot() const { return autopilot_.has_value(); }

 private:
  KinematicState ownship_state() const;
  Encounter enc_;
  double t_ = 0;
  std::optional<autopilot::OwnshipAutopilot> autopilot_;
};

}  // namespace dsaa::sim
