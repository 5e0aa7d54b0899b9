#include "dsaa/sim/engine.hpp"

#include <cmath>
#include <stdexcept>

namespace dsaa::sim {

ScenarioEngine::ScenarioEngine(Encounter e) : enc_(std::move(e)) {
  if (!enc_.ownship.trajectory) throw std::invalid_argument("scenario: own-ship has no trajectory");
}

KinematicState ScenarioEngine::ownship_state() const {
  if (!autopilot_) return enc_.ownship.trajectory->at(t_);
  const auto& a = autopilot_->state();
  KinematicState k;
  k.time_s = t_;
  k.position_ned_m = a.position_ned_m;
  k.velocity_ned_mps = a.velocity_ned_mps;
  // Acceleration of the followed arc: centripetal from the turn rate.
  const double trk = a.track_rad;
  const double vh = a.speed_mps * std::cos(a.flight_path_rad);
  k.accel_ned_mps2 = core::Vec3(-vh * a.turn_rate_rad_s * std::sin(trk), vh * a.turn_rate_rad_s * std::cos(trk), 0);
  k.heading_rad = a.heading_rad;
  k.pitch_rad = a.pitch_rad;
  k.roll_rad = a.roll_rad;
  k.body_rates_radps = core::Vec3(0, 0, a.turn_rate_rad_s * std::cos(a.roll_rad));
  return k;
}

Snapshot ScenarioEngine::snapshot() const {
  Snapshot s;
  s.time_s = t_;
  s.ownship = ownship_state();
  s.ownship_on_autopilot = autopilot_.has_value();
  s.intruders.reserve(enc_.intruders.size());
  for (const auto& i : enc_.intruders) s.intruders.push_back(i.trajectory->at(t_));
  return s;
}

Snapshot ScenarioEngine::step(double dt) {
  if (!(dt > 0) || !std::isfinite(dt)) throw std::invalid_argument("scenario: step must be > 0");
  if (autopilot_) autopilot_->step(dt);
  t_ += dt;
  return snapshot();
}

void ScenarioEngine::command(const autopilot::ReferenceSignals& ref) {
  if (!autopilot_) {
    const KinematicState k = enc_.ownship.trajectory->at(t_);
    autopilot_.emplace(enc_.ownship_limits);
    autopilot_->reset(t_, k.position_ned_m, k.velocity_ned_mps);
  }
  autopilot_->command(ref);
}

void ScenarioEngine::release() {
  if (autopilot_) autopilot_->release();
}

}  // namespace dsaa::sim
