// The navigation sources the navigation service (and the FCC simulator, services/fcc_sim)
// take solutions from. Header-only, shared by both mains.
#pragma once

#include <cmath>
#include <memory>
#include <mutex>
#include <optional>

#include "dsaa/core/units.hpp"
#include "dsaa/runtime/msg_convert.hpp"
#include "dsaa/runtime/service.hpp"
#include "dsaa/sim/nav_errors.hpp"
#include "dsaa_msgs/Navigation.h"
#include "dsaa_msgs/Sim.h"
#include "dsaa_msgs/SimPubSubTypes.h"

namespace dsaa::navigation {

/// Where navigation solutions come from. The service publishes whatever latest() holds.
class NavSource {
 public:
  virtual ~NavSource() = default;
  /// The newest solution and its sample time, if one arrived since the last call.
  virtual std::optional<std::pair<int64_t, sim::NavSolution>> take() = 0;
  virtual msg::NavSource kind() const = 0;
};

/// Simulator source: subscribes to truth and applies the error model to every truth sample.
class SimulatorSource final : public NavSource {
 public:
  SimulatorSource(runtime::Service& svc, const sim::NavErrorConfig& errors, uint64_t seed)
      : model_(errors, seed), declination_(errors.magnetic_declination_rad) {
    reader_ = svc.reader<msg::SimTruthPubSubType>(svc.topic("truth", "dsaa/sim/truth"), "truth",
                                                  [this, &svc](const msg::SimTruth& t, const runtime::SampleMeta&) { on_truth(svc, t); });
  }
  std::optional<std::pair<int64_t, sim::NavSolution>> take() override {
    std::lock_guard<std::mutex> l(m_);
    auto out = latest_;
    latest_.reset();
    return out;
  }
  msg::NavSource kind() const override { return msg::NAV_SOURCE_SIMULATOR; }

 private:
  void on_truth(runtime::Service& svc, const msg::SimTruth& t) {
    const auto& o = t.ownship();
    sim::KinematicState k;
    k.time_s = t.sim_time_s();
    k.position_ned_m = runtime::from_msg(o.position_ned_m());
    k.velocity_ned_mps = runtime::from_msg(o.velocity_ned_mps());
    k.accel_ned_mps2 = runtime::from_msg(o.accel_ned_mps2());
    k.heading_rad = o.heading_rad();
    k.pitch_rad = o.pitch_rad();
    k.roll_rad = o.roll_rad();
    k.body_rates_radps = runtime::from_msg(o.body_rates_radps());
    if (!core::all_finite(k.time_s, k.position_ned_m.x(), k.position_ned_m.y(), k.position_ned_m.z(), k.heading_rad,
                          k.pitch_rad, k.roll_rad)) {
      svc.counters().add("err.truth_not_finite");
      return;
    }
    std::lock_guard<std::mutex> l(m_);
    const core::Geodetic origin{t.origin_lat_rad(), t.origin_lon_rad(), t.origin_alt_m()};
    if (!frame_ || frame_->origin().lat_rad != origin.lat_rad || frame_->origin().lon_rad != origin.lon_rad) frame_.emplace(origin);
    const double dt = last_t_ ? std::max(0.0, k.time_s - *last_t_) : 0.0;
    if (last_t_ && dt == 0.0 && latest_) return;  // paused: nothing new
    last_t_ = k.time_s;
    const auto meas = model_.measure(k, dt);
    sim::NavSolution s = sim::form_solution(meas, *frame_, declination_);
    s.ground_alt_m = t.ground_alt_m();  // the simulated terrain database: the encounter's ground
    latest_ = std::make_pair(t.header().sample_time_ns(), s);
  }

  sim::NavErrorModel model_;
  double declination_;
  std::mutex m_;
  std::optional<core::LocalNed> frame_;
  std::optional<double> last_t_;
  std::optional<std::pair<int64_t, sim::NavSolution>> latest_;
  std::shared_ptr<runtime::Reader<msg::SimTruth>> reader_;
};

}  // namespace dsaa::navigation
