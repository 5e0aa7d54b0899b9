// radar_sim — stands in for the Ka-band radar: turns simulation truth into plots with the
// radar model of common/radar and serves them over TCP in the radar plot protocol
// (docs/radar_protocol.md), with a status heartbeat. README.md in this folder.
#include <cmath>
#include <deque>
#include <mutex>

#include "dsaa/core/clock.hpp"
#include "dsaa/core/units.hpp"
#include "dsaa/radar/protocol.hpp"
#include "dsaa/radar/radar_model.hpp"
#include "dsaa/radar/tcp.hpp"
#include "dsaa/runtime/service.hpp"
#include "dsaa/runtime/truth_convert.hpp"
#include "dsaa/sim/radar_truth.hpp"
#include "dsaa_msgs/Sim.h"
#include "dsaa_msgs/SimPubSubTypes.h"

using namespace dsaa;

int main(int argc, char** argv) {
  return runtime::run_service(argc, argv, "radar_sim", [](runtime::Service& svc) {
    const auto cfg = svc.config().child("radar_sim");
    sim::refuse_ground_key(cfg, "ground_alt_m");
    cfg.check_keys({"listen_address", "listen_port", "status_period_s", "seed", "rcs_m2", "model",
                    "max_client_queue_bytes"});
    const std::string address = cfg.get<std::string>("listen_address", "127.0.0.1");
    const auto port = static_cast<uint16_t>(cfg.get_range("listen_port", 1, 65535, 47100));
    const double status_period_s = cfg.get_range("status_period_s", 0.05, 10, 0.5);
    const uint64_t seed = cfg.get<uint64_t>("seed", 1);
    const auto queue_bytes = static_cast<std::size_t>(cfg.get_range("max_client_queue_bytes", 1e4, 1e8, 1e6));
    sim::RcsTable rcs;
    if (auto r = cfg.optional_child("rcs_m2")) rcs = sim::load_rcs_table(*r);
    radar::RadarModelConfig model_cfg;
    if (auto m = cfg.optional_child("model")) model_cfg = radar::RadarModelConfig::from_config(*m);
    radar::RadarModel model(model_cfg, seed);

    radar::TcpServer server(address, port, queue_bytes);
    svc.log().info("serving radar plots on {}:{} (scan {} s, seed {})", address, server.port(), model_cfg.scan_period_s, seed);

    // Truth arrives on the DDS thread; the main loop drains it in order.
    std::mutex m;
    std::deque<radar::Scene> scenes;
    uint64_t bad_intruders = 0;
    auto truth_r = svc.reader<msg::SimTruthPubSubType>(
        svc.topic("truth", "dsaa/sim/truth"), "truth", [&](const msg::SimTruth& t, const runtime::SampleMeta&) {
          std::lock_guard<std::mutex> l(m);
          auto s = sim::radar_scene(runtime::truth_from_msg(t), rcs, bad_intruders);
          if (!s) {
            svc.counters().add("err.truth_not_finite");
            return;
          }
          if (scenes.size() >= 256) {
            scenes.pop_front();
            svc.counters().add("err.truth_queue_full");
          }
          scenes.push_back(std::move(*s));
        });

    uint32_t seq = 0;
    uint32_t scans = 0;
    int64_t radar_time_ns = 0;
    bool have_truth = false;
    core::MonotonicClock mono;
    int64_t next_status_ns = mono.now_ns();
    svc.set_state(runtime::State::Degraded, "waiting for truth");

    svc.run_at(100.0, [&] {
      if (server.poll(0) > 0) svc.log().info("client connected ({} now)", server.client_count());
      std::deque<radar::Scene> batch;
      {
        std::lock_guard<std::mutex> l(m);
        batch.swap(scenes);
        svc.counters().set("err.truth_bad_intruder", bad_intruders);
      }
      for (const radar::Scene& s : batch) {
        if (!have_truth) {
          have_truth = true;
          svc.set_state(runtime::State::Running);
        }
        if (s.time_ns + core::kNsPerSecond < radar_time_ns) {
          svc.log().warn("truth time went back from {} to {} ns: scenario restarted, radar model restarts", radar_time_ns,
                         s.time_ns);
          model = radar::RadarModel(model_cfg, seed);
          radar_time_ns = s.time_ns;
        }
        radar_time_ns = std::max(radar_time_ns, s.time_ns);
        auto scan = model.update(s);
        if (!scan) continue;
        ++scans;
        uint64_t clutter = 0;
        for (const auto& tag : model.last_tags()) clutter += tag.clutter ? 1 : 0;
        svc.counters().add("plots.target", scan->plots.size() - clutter);
        svc.counters().add("plots.clutter", clutter);
        server.broadcast(radar::encode(*scan, ++seq));
        svc.counters().add("out.tcp.scans");
      }
      if (mono.now_ns() >= next_status_ns) {
        next_status_ns += core::s_to_ns(status_period_s);
        radar::Status st;
        st.radar_time_ns = radar_time_ns;
        st.state = have_truth ? radar::RadarState::Scanning : radar::RadarState::Standby;
        st.transmitting = have_truth;
        st.scan_period_s = model_cfg.scan_period_s;
        st.scans_completed = scans;
        server.broadcast(radar::encode(st, ++seq));
        svc.counters().add("out.tcp.status");
      }
      svc.counters().set("tcp.clients", server.client_count());
      svc.counters().set("tcp.clients_dropped", server.clients_dropped());
    });
  });
}
