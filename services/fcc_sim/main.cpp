// fcc_sim — the flight control computer's side of the CAN catalogue, for simulation and
// tests (docs/can.md). Sends one navigation solution (nine NAV frames) at 50 Hz from
//   source truth:   dsaa/sim/truth through the AHRS/GPS error models (as the navigation service)
//   source circuit: a built-in level circle flown at constant speed (no simulator needed)
// and receives what the RTT sends (status, manoeuvre command, threats, tracks): every frame
// checked, counted per message, rejected ones counted and logged by reason. README.md here.
#include <cmath>
#include <map>
#include <memory>

#include "../can_bridge/can_service.hpp"
#include "../navigation/simulator_source.hpp"
#include "dsaa/can/codec.hpp"
#include "dsaa/core/frames.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/runtime/service.hpp"

using namespace dsaa;

namespace {

can::NavData from_solution(int64_t sample_ns, const sim::NavSolution& s) {
  can::NavData n;
  n.sample_time_us = sample_ns / 1000;
  n.valid = true;
  n.lat_rad = s.geodetic.lat_rad;
  n.lon_rad = s.geodetic.lon_rad;
  n.alt_m = s.geodetic.alt_m;
  n.declination_rad = s.magnetic_declination_rad;
  for (int i = 0; i < 3; ++i) {
    n.vel_ned_mps[i] = s.velocity_ned_mps[i];
    n.rates_radps[i] = s.body_rates_radps[i];
    n.accel_mps2[i] = s.accel_body_mps2[i];
    n.att_sigma_rad[i] = s.attitude_sigma_rad[i];
    n.pos_sigma_m[i] = s.position_sigma_ned_m[i];
    n.vel_sigma_mps[i] = s.velocity_sigma_ned_mps[i];
  }
  n.heading_rad = core::wrap_two_pi(s.heading_rad);
  n.pitch_rad = s.pitch_rad;
  n.roll_rad = s.roll_rad;
  return n;
}

/// Level circle of radius r at speed v around `centre`, clockwise seen from above.
struct Circuit {
  core::LocalNed frame;
  double radius_m, speed_mps;
  can::NavData at(int64_t wall_ns, double t_s) const {
    constexpr double g = 9.80665;
    const double w = speed_mps / radius_m, a = w * t_s;
    const core::Vec3 ned(radius_m * std::cos(a), radius_m * std::sin(a), 0.0);
    const auto geo = frame.to_geodetic(ned);
    const double roll = std::atan(speed_mps * w / g);
    can::NavData n;
    n.sample_time_us = wall_ns / 1000;
    n.valid = true;
    n.lat_rad = geo.lat_rad;
    n.lon_rad = geo.lon_rad;
    n.alt_m = geo.alt_m;
    n.vel_ned_mps = {-speed_mps * std::sin(a), speed_mps * std::cos(a), 0.0};
    n.heading_rad = core::wrap_two_pi(a + core::kPi / 2);
    n.roll_rad = roll;
    n.rates_radps = {0.0, w * std::sin(roll), w * std::cos(roll)};
    n.accel_mps2 = {0.0, 0.0, -g / std::cos(roll)};
    n.att_sigma_rad = {0.0035, 0.0017, 0.0017};
    n.pos_sigma_m = {1.5, 1.5, 3.0};
    n.vel_sigma_mps = {0.05, 0.05, 0.1};
    return n;
  }
};

}  // namespace

int main(int argc, char** argv) {
  return runtime::run_service(argc, argv, "fcc_sim", [](runtime::Service& svc) {
    const auto c = svc.config().child("fcc_sim");
    c.check_keys({"interface", "reconnect_s", "error_frames", "filters", "source", "rate_hz", "seed", "errors", "circuit",
                  "log_first_rejects"});
    // Default filters: the RTT's identifiers (0x000-0x0FF and 0x200-0x2FF).
    can::CanLink link(canlink::link_options(c, {{0x000, 0x700}, {0x200, 0x700}}));
    const std::string source = c.get_enum("source", {"truth", "circuit"}, "truth");
    const double rate_hz = c.get_range("rate_hz", 1, 200, 1000.0 / can::find_frame(can::id::kNavTime)->period_ms);
    const int log_first = static_cast<int>(c.get_range("log_first_rejects", 0, 1e6, 20));
    const std::string truth_topic = svc.topic("truth", "dsaa/sim/truth");  // read by SimulatorSource (source truth)
    std::unique_ptr<navigation::NavSource> truth;
    std::optional<Circuit> circuit;
    if (source == "truth") {
      sim::NavErrorConfig errors;
      if (auto e = c.optional_child("errors")) errors = sim::load_nav_errors(*e);
      truth = std::make_unique<navigation::SimulatorSource>(svc, errors, c.get<uint64_t>("seed", 1));
    } else {
      const auto k = c.child("circuit");
      k.check_keys({"lat_deg", "lon_deg", "alt_m", "radius_m", "speed_mps"});
      circuit = Circuit{core::LocalNed({core::deg_to_rad(k.get_range("lat_deg", -89, 89)), core::deg_to_rad(k.get_range("lon_deg", -180, 180)),
                                        k.get_range("alt_m", -500, 20000)}),
                        k.get_range("radius_m", 100, 1e5), k.get_range("speed_mps", 1, 400)};
    }

    // RTT -> FCC: count every message; log the manoeuvre command when it changes.
    std::mutex m;
    std::map<std::string, uint64_t> per_frame;
    std::optional<can::Decoded> mnvr_cmd;
    std::optional<can::ManeuverData> last_cmd;
    canlink::Receiver rx(svc, link, can::Node::kFcc, log_first, [&](const can::Decoded& d, const can::RxFrame&) {
      std::lock_guard<std::mutex> l(m);
      ++per_frame[d.def->name];
      svc.counters().add(std::string("rx.frame.") + d.def->name);
      if (d.def->id == can::id::kManeuverCmd) mnvr_cmd = d;
      if (d.def->id == can::id::kManeuverInfo && mnvr_cmd && mnvr_cmd->counter == d.counter) {
        const auto cmd = can::decode_maneuver(*mnvr_cmd, d);
        if (!last_cmd || cmd.active != last_cmd->active || cmd.mode != last_cmd->mode || cmd.track_id != last_cmd->track_id)
          svc.log().info("manoeuvre command: mode {}, active {}, track {}, speed {:.1f} m/s, flight path {:.3f} rad, track {:.3f} rad",
                         cmd.mode, cmd.active, cmd.track_id, cmd.speed_mps, cmd.flight_path_rad, cmd.track_rad);
        last_cmd = cmd;
      }
    });

    canlink::Sender tx(svc, link);
    can::CounterSource counters;
    uint64_t nav_sent = 0;
    core::MonotonicClock mono;
    const int64_t t0 = mono.now_ns();
    std::optional<can::NavData> latest;
    svc.log().info("CAN {}, navigation from {} at {} Hz", link.options().interface, source == "truth" ? truth_topic : source, rate_hz);
    svc.set_state(runtime::State::Running);
    svc.run_at(rate_hz, [&] {
      if (circuit) {
        latest = circuit->at(svc.wall_clock().now_ns(), core::ns_to_s(mono.now_ns() - t0));
      } else if (auto s = truth->take()) {
        latest = from_solution(s->first, s->second);
      }
      if (!latest) return;
      can::NavFrames frames;
      if (auto e = can::encode_nav(*latest, counters.next(can::id::kNavTime), frames); !e.empty()) {
        tx.encode_error(e);
        return;
      }
      bool all = true;
      for (const auto& f : frames) all = tx.send(f) && all;
      if (all) ++nav_sent;
    });
    rx.stop();
    std::lock_guard<std::mutex> l(m);
    std::string pf;
    for (const auto& [n, k] : per_frame) pf += (pf.empty() ? "" : ", ") + n + ": " + std::to_string(k);
    svc.log().info("summary: nav sent {}; tx frames {}; rx {}; per message {{{}}}", nav_sent, tx.sent(), rx.summary(), pf);
  });
}
