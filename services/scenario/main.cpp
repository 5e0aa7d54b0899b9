// scenario — the scenario director: owns simulated time, publishes truth, obeys start/stop/
// pause, and flies the own-ship on avoidance commands in closed loop. README.md in this folder.
#include <atomic>
#include <cmath>
#include <mutex>

#include "dsaa/core/units.hpp"
#include "dsaa/runtime/msg_convert.hpp"
#include "dsaa/runtime/service.hpp"
#include "dsaa/runtime/truth_convert.hpp"
#include "dsaa/sim/engine.hpp"
#include "dsaa_msgs/Avoid.h"
#include "dsaa_msgs/AvoidPubSubTypes.h"
#include "dsaa_msgs/Gcs.h"
#include "dsaa_msgs/GcsPubSubTypes.h"
#include "dsaa_msgs/Sim.h"
#include "dsaa_msgs/SimPubSubTypes.h"

using namespace dsaa;

namespace {


msg::AircraftState to_msg(const sim::AircraftDef& def, const sim::KinematicState& k, const core::LocalNed& frame) {
  msg::AircraftState a;
  a.id(def.id);
  a.name(def.name.substr(0, 31));
  a.aircraft_type(runtime::to_msg(def.spec.type));
  const core::Geodetic g = frame.to_geodetic(k.position_ned_m);
  a.lat_rad(g.lat_rad);
  a.lon_rad(g.lon_rad);
  a.alt_m(g.alt_m);
  a.position_ned_m(runtime::to_msg(k.position_ned_m));
  a.velocity_ned_mps(runtime::to_msg(k.velocity_ned_mps));
  a.accel_ned_mps2(runtime::to_msg(k.accel_ned_mps2));
  a.heading_rad(k.heading_rad);
  a.pitch_rad(k.pitch_rad);
  a.roll_rad(k.roll_rad);
  a.body_rates_radps(runtime::to_msg(k.body_rates_radps));
  a.wingspan_m(def.spec.wingspan_m);
  a.length_m(def.spec.length_m);
  a.height_m(def.spec.height_m);
  return a;
}

enum class RunState { Loaded, Running, Paused, Finished };

}  // namespace

int main(int argc, char** argv) {
  return runtime::run_service(argc, argv, "scenario", [](runtime::Service& svc) {
    const auto& cfg = svc.config();
    const auto sc = cfg.child("scenario");
    sc.check_keys({"encounter", "rate_hz", "time_scale", "autostart", "start_delay_s", "exit_when_finished", "linger_s", "avoid_mode"});
    const std::string which = sc.get<std::string>("encounter");
    sim::Encounter enc;
    bool builtin = false;
    for (const auto& n : sim::builtin_encounter_names()) builtin |= n == which;
    enc = builtin ? sim::builtin_encounter(which) : sim::load_encounter(svc.resolve_path(which));
    const double rate_hz = sc.get_range("rate_hz", 50, 1000, 50);
    double time_scale = sc.get_range("time_scale", 0.01, 100, 1.0);
    const bool autostart = sc.get<bool>("autostart", true);
    const double start_delay_s = sc.get_range("start_delay_s", 0, 600, 2.0);
    const bool exit_when_finished = sc.get<bool>("exit_when_finished", true);
    const double linger_s = sc.get_range("linger_s", 0, 3600, 2.0);
    // The own-ship obeys manoeuvre commands only in AUTO; "from_command" follows the mode the
    // avoidance service reports in each command.
    const std::string avoid_mode = sc.get_enum("avoid_mode", {"off", "auto", "from_command"}, "from_command");

    sim::ScenarioEngine engine(enc);
    const core::LocalNed frame(enc.origin);
    std::mutex m;
    std::atomic<RunState> state{RunState::Loaded};
    svc.log().info("encounter '{}': {} intruder(s), {:.1f} s, {} Hz truth, time scale {}", enc.name, enc.intruders.size(),
                   enc.duration_s, rate_hz, time_scale);

    auto truth_w = svc.writer<msg::SimTruthPubSubType>(svc.topic("truth", "dsaa/sim/truth"), "truth");
    auto status_w = svc.writer<msg::SimStatusPubSubType>(svc.topic("status", "dsaa/sim/status"), "latched");

    auto apply = [&](msg::SimCommandType c, double rate) {
      std::lock_guard<std::mutex> l(m);
      switch (c) {
        case msg::SIM_START:
        case msg::SIM_RESUME:
          if (state != RunState::Finished) state = RunState::Running;
          break;
        case msg::SIM_PAUSE:
          if (state == RunState::Running) state = RunState::Paused;
          break;
        case msg::SIM_STOP: state = RunState::Finished; break;
        case msg::SIM_SET_RATE:
          if (std::isfinite(rate) && rate >= 0.01 && rate <= 100) time_scale = rate;
          else svc.counters().add("err.bad_rate");
          break;
      }
      svc.log().info("command {} -> state {}", static_cast<int>(c), static_cast<int>(state.load()));
    };
    auto ctl_r = svc.reader<msg::SimControlPubSubType>(svc.topic("control", "dsaa/sim/control"), "command",
                                                      [&](const msg::SimControl& c, const runtime::SampleMeta&) { apply(c.command(), c.rate()); });
    auto gcs_r = svc.reader<msg::GcsCommandPubSubType>(
        svc.topic("gcs_commands", "dsaa/gcs/commands"), "command", [&](const msg::GcsCommand& c, const runtime::SampleMeta&) {
          if (c.command() == msg::GCS_START_TEST) apply(msg::SIM_START, 0);
          else if (c.command() == msg::GCS_TERMINATE_TEST) apply(msg::SIM_STOP, 0);
          else if (c.command() == msg::GCS_PAUSE_TEST) apply(msg::SIM_PAUSE, 0);
        });
    uint8_t last_mode = 0;
    auto cmd_r = svc.reader<msg::ManeuverCommandPubSubType>(
        svc.topic("avoid_command", "dsaa/avoid/command"), "latched", [&](const msg::ManeuverCommand& c, const runtime::SampleMeta&) {
          std::lock_guard<std::mutex> l(m);
          last_mode = static_cast<uint8_t>(c.mode());
          const bool obey = avoid_mode == "auto" || (avoid_mode == "from_command" && c.mode() == msg::AVOID_AUTO);
          if (c.active() && obey) {
            if (!core::all_finite(c.demanded_speed_mps(), c.demanded_flight_path_rad(), c.demanded_track_rad())) {
              svc.counters().add("err.bad_command");
              svc.log().warn("manoeuvre command with non-finite references refused");
              return;
            }
            engine.command({c.demanded_speed_mps(), c.demanded_flight_path_rad(), c.demanded_track_rad()});
            svc.counters().add("maneuvers");
            svc.log().info("own-ship manoeuvre: speed {:.1f} m/s, flight path {:.1f} deg, track {:.1f} deg ({})",
                           c.demanded_speed_mps(), core::rad_to_deg(c.demanded_flight_path_rad()),
                           core::rad_to_deg(c.demanded_track_rad()), c.reason());
          } else if (!c.active() && engine.on_autopilot()) {
            engine.release();
            svc.log().info("own-ship manoeuvre released");
          }
        });

    auto publish_status = [&]() {
      msg::SimStatus s;
      std::lock_guard<std::mutex> l(m);
      s.header().sample_time_ns(core::s_to_ns(engine.time_s()));
      switch (state.load()) {
        case RunState::Loaded: s.state(msg::SIM_STATE_LOADED); break;
        case RunState::Running: s.state(msg::SIM_STATE_RUNNING); break;
        case RunState::Paused: s.state(msg::SIM_STATE_PAUSED); break;
        case RunState::Finished: s.state(msg::SIM_STATE_FINISHED); break;
      }
      s.scenario(enc.name.substr(0, 63));
      s.sim_time_s(engine.time_s());
      s.duration_s(enc.duration_s);
      s.rate(time_scale);
      s.avoid_mode(last_mode);
      status_w->publish(s);
    };
    auto publish_truth = [&](const sim::Snapshot& snap) {
      msg::SimTruth t;
      t.header().sample_time_ns(core::s_to_ns(snap.time_s));
      t.sim_time_s(snap.time_s);
      t.origin_lat_rad(enc.origin.lat_rad);
      t.origin_lon_rad(enc.origin.lon_rad);
      t.origin_alt_m(enc.origin.alt_m);
      t.ownship(to_msg(enc.ownship, snap.ownship, frame));
      std::vector<msg::AircraftState> in;
      for (size_t i = 0; i < snap.intruders.size() && i < 32; ++i) in.push_back(to_msg(enc.intruders[i], snap.intruders[i], frame));
      t.intruders(in);
      t.sun_azimuth_rad(enc.sun_azimuth_rad);
      t.sun_elevation_rad(enc.sun_elevation_rad);
      t.ground_alt_m(enc.ground_alt_m);  // the one ground of every service (docs/scenarios.md)
      truth_w->publish(t);
    };

    svc.set_state(runtime::State::Running, "loaded " + enc.name);
    // Give subscribers time to discover us before time starts.
    if (autostart) {
      if (!svc.sleep_for(start_delay_s)) return;
      apply(msg::SIM_START, 0);
    }
    publish_status();
    const double dt_wall = 1.0 / rate_hz;
    int ticks = 0;
    double finished_for = 0;
    svc.run_at(rate_hz, [&] {
      sim::Snapshot snap;
      {
        std::lock_guard<std::mutex> l(m);
        if (state == RunState::Running) {
          snap = engine.step(dt_wall * time_scale);
          if (engine.finished()) state = RunState::Finished;
        } else {
          snap = engine.snapshot();
        }
      }
      // Truth flows while loaded or paused too (sensors see a frozen world); time does not.
      publish_truth(snap);
      svc.counters().set("sim_time_ms", static_cast<uint64_t>(snap.time_s * 1000));
      if (++ticks % static_cast<int>(rate_hz) == 0) publish_status();
      if (state == RunState::Finished) {
        if (finished_for == 0) {
          publish_status();
          svc.log().info("encounter finished at t = {:.2f} s", snap.time_s);
        }
        finished_for += dt_wall;
        if (exit_when_finished && finished_for >= linger_s) svc.request_stop();
      }
    });
  });
}
