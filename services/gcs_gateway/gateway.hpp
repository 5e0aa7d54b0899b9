// gcs_gateway's node: keeps the latest DDS samples, turns them into MAVLink telemetry at the
// configured rates, answers GCS commands, and builds the web monitor's JSON snapshots. The
// MAVLink codec and the command rules are in common/mavlink; this class only converts.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "dsaa/core/log_limiter.hpp"
#include "dsaa/mavlink/frame.hpp"
#include "dsaa/mavlink/telemetry.hpp"
#include "dsaa/mavlink/uplink.hpp"
#include "dsaa/runtime/service.hpp"
#include "dsaa_msgs/Avoid.h"
#include "dsaa_msgs/Camera.h"
#include "dsaa_msgs/Eo.h"
#include "dsaa_msgs/Gcs.h"
#include "dsaa_msgs/Health.h"
#include "dsaa_msgs/Navigation.h"
#include "dsaa_msgs/Sim.h"
#include "dsaa_msgs/Tracks.h"
#include "udp_link.hpp"
#include "web_server.hpp"

namespace dsaa::gcs {

struct Rates {  // [Hz], 0 disables a message
  double heartbeat = 1, attitude = 10, global_position_int = 5, adsb_vehicle = 2, collision = 2, sys_status = 1,
         statustext_max = 5;
};

struct GatewayConfig {
  uint8_t system_id = 1, component_id = 1, mav_type = mavlink::mav_type::kFixedWing;
  std::string bind_address = "127.0.0.1", gcs_address = "127.0.0.1";
  uint16_t bind_port = 14551, gcs_port = 14550;
  int receive_buffer_bytes = 4 << 20;  // uplink socket receive buffer asked of the kernel
  int max_datagrams_per_tick = 4096;   // uplink datagrams handled per tick at most
  double max_commands_per_s = 5, command_burst = 5;  // uplink command rate limit
  std::vector<uint8_t> allowed_sysids{255};  // GCS system ids commands are taken from (empty: any)
  std::optional<mavlink::SecretKey> key;
  uint8_t link_id = 0;
  mavlink::CommandMap commands;
  Rates rates;
  double tick_hz = 50;
  double stale_after_s = 2.0;
  std::optional<double> home_alt_m;
  std::map<std::string, uint32_t> sensor_bits;  // service name -> MAV_SYS_STATUS_SENSOR bits
  bool web_enabled = true;
  std::string web_address = "127.0.0.1", web_root;
  std::vector<std::string> web_allowed_origins;  // besides the same origin
  uint16_t web_port = 8080;
  double web_rate_hz = 5;
  size_t max_eo_answers = 40, max_windows = 4;
  std::vector<double> range_rings_m{1000, 2000, 5000, 10000};
  std::vector<std::string> cameras{"pan", "color", "ir_left", "ir_right"};
};

/// Reads the `gcs_gateway` section; throws config errors naming file, key and reason.
GatewayConfig load_gateway_config(const runtime::Service& svc);

class Gateway {
 public:
  Gateway(runtime::Service& svc, GatewayConfig cfg);
  /// Detaches the DDS callbacks: the runtime keeps readers (and may deliver a last sample, e.g.
  /// its own STOPPING health) after this object is gone.
  ~Gateway();
  /// One pass of the main loop: uplink datagrams, due telemetry, web snapshot, counters.
  void tick();

 private:
  struct HealthEntry {
    msg::Health health;
    int64_t received_ns = 0;
    runtime::WriterId writer{};  // its health writer
    bool dead = false;           // that writer lost its liveliness, no sample since
  };
  struct EoAnswer {
    msg::EoMeasurement m;
    int64_t received_ns = 0;
  };
  struct Schedule {
    double period_s = 0;
    int64_t next_ns = 0;
    bool due(int64_t now);
  };

  /// Lifetime guard shared with the DDS callbacks.
  struct Guard {
    std::mutex m;
    bool alive = true;
  };
  template <class Msg>
  std::function<void(const Msg&, const runtime::SampleMeta&)> guarded(
      std::function<void(const Msg&, const runtime::SampleMeta&)> fn) {
    return [g = guard_, fn = std::move(fn)](const Msg& m, const runtime::SampleMeta& meta) {
      std::lock_guard<std::mutex> l(g->m);
      if (g->alive) fn(m, meta);
    };
  }
  void subscribe();
  void handle_uplink(int64_t now_ns);
  void send_telemetry(int64_t now_ns);
  void send(const std::string& what, const mavlink::Bytes& frame);
  void queue_text(uint8_t severity, const std::string& text);
  void note_health_change(const msg::Health& h);
  void note_threats(const msg::ThreatList& t);
  std::string snapshot_json(int64_t now_ns);
  void update_counters();
  uint64_t sign_now() const;

  runtime::Service& svc_;
  GatewayConfig cfg_;
  std::shared_ptr<Guard> guard_ = std::make_shared<Guard>();
  UdpLink udp_;
  mavlink::Encoder encoder_;
  mavlink::Uplink uplink_;
  std::unique_ptr<WebServer> web_;
  std::shared_ptr<runtime::Writer<msg::GcsCommand>> command_writer_;
  std::vector<std::shared_ptr<void>> readers_;
  core::MonotonicClock mono_;
  core::LogLimiter refusal_log_{2.0, 20.0};  // uplink refusals: 20 lines at once, 2/s, with counts
  int64_t boot_ns_ = 0;
  uint64_t command_counter_ = 0;
  uint16_t text_id_ = 0;

  std::mutex m_;  // guards everything below (written by DDS listener threads)
  std::optional<msg::NavState> nav_;
  int64_t nav_rx_ns_ = 0;
  std::optional<msg::TrackList> tracks_;
  int64_t tracks_rx_ns_ = 0;
  std::optional<msg::ThreatList> threats_;
  int64_t threats_rx_ns_ = 0;
  std::optional<msg::ManeuverCommand> maneuver_;
  std::optional<msg::SimStatus> sim_;
  std::map<std::string, HealthEntry> health_;
  std::deque<EoAnswer> eo_;
  std::deque<msg::EoWindow> windows_;
  std::map<std::string, msg::CameraInfo> cameras_;
  std::map<uint32_t, uint8_t> alert_by_track_;
  std::deque<mavlink::Statustext> texts_;

  Schedule hb_, att_, gpi_, adsb_, col_, sys_, text_, web_tick_;
};

}  // namespace dsaa::gcs
