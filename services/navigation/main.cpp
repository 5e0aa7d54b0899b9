// navigation — own-ship navigation state at 50 Hz from a source. Source "simulator": truth
// plus the AHRS/GPS error models of thesis 3.2.2 (simulator_source.hpp). Navigation from the
// flight control computer over CAN is published by can_bridge instead. README.md in this folder.
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>

#include "dsaa/core/units.hpp"
#include "dsaa/runtime/msg_convert.hpp"
#include "dsaa/runtime/sensor_convert.hpp"
#include "dsaa/runtime/service.hpp"
#include "dsaa/sim/nav_errors.hpp"
#include "dsaa_msgs/Navigation.h"
#include "dsaa_msgs/NavigationPubSubTypes.h"
#include "simulator_source.hpp"

using namespace dsaa;
using navigation::NavSource;
using navigation::SimulatorSource;

int main(int argc, char** argv) {
  return runtime::run_service(argc, argv, "navigation", [](runtime::Service& svc) {
    const auto nav = svc.config().child("navigation");
    nav.check_keys({"source", "rate_hz", "seed", "stale_after_s", "errors"});
    const std::string source = nav.get_enum("source", {"simulator"}, "simulator");
    const double rate_hz = nav.get_range("rate_hz", 1, 200, 50);
    const double stale_after_s = nav.get_range("stale_after_s", 0.05, 10, 0.5);
    sim::NavErrorConfig errors;
    if (auto e = nav.optional_child("errors")) errors = sim::load_nav_errors(*e);
    const uint64_t seed = nav.get<uint64_t>("seed", 1);

    auto writer = svc.writer<msg::NavStatePubSubType>(svc.topic("state", "dsaa/nav/state"), "sensor_fast");
    std::unique_ptr<NavSource> src = std::make_unique<SimulatorSource>(svc, errors, seed);
    svc.log().info("source {}, {} Hz", source, rate_hz);

    core::MonotonicClock mono;
    int64_t last_fresh_ns = mono.now_ns();
    std::optional<std::pair<int64_t, sim::NavSolution>> last;
    svc.set_state(runtime::State::Degraded, "waiting for the navigation source");
    svc.run_at(rate_hz, [&] {
      if (auto s = src->take()) {
        last = s;
        last_fresh_ns = mono.now_ns();
        if (svc.state() != runtime::State::Running) svc.set_state(runtime::State::Running);
      } else if (svc.state() == runtime::State::Running && core::ns_to_s(mono.now_ns() - last_fresh_ns) > stale_after_s) {
        svc.set_state(runtime::State::Degraded, "navigation source silent for more than " + std::to_string(stale_after_s) + " s");
      }
      if (!last) return;
      // Publish at the configured rate with the solution's own sample time; a repeated
      // sample (source slower than rate_hz, or paused) keeps its time so consumers can tell.
      auto n = runtime::nav_state_to_msg(last->first, last->second, src->kind());
      n.valid(svc.state() == runtime::State::Running);
      writer->publish(n);
    });
  });
}
