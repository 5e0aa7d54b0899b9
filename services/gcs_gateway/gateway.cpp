#include "dsaa/runtime/msg_convert.hpp"
#include "gateway.hpp"

#include <websocketpp/base64/base64.hpp>

#include <algorithm>
#include <cmath>

#include "dsaa/core/units.hpp"
#include "dsaa_msgs/AvoidPubSubTypes.h"
#include "dsaa_msgs/CameraPubSubTypes.h"
#include "dsaa_msgs/EoPubSubTypes.h"
#include "dsaa_msgs/GcsPubSubTypes.h"
#include "dsaa_msgs/HealthPubSubTypes.h"
#include "dsaa_msgs/NavigationPubSubTypes.h"
#include "dsaa_msgs/SimPubSubTypes.h"
#include "dsaa_msgs/TracksPubSubTypes.h"
#include "json_writer.hpp"

namespace dsaa::gcs {

using core::rad_to_deg;
namespace mv = mavlink;

namespace {
const char* track_status_name(msg::TrackStatus s) {
  switch (s) {
    case msg::TRACK_TENTATIVE: return "TENTATIVE";
    case msg::TRACK_FIRM: return "FIRM";
    case msg::TRACK_COASTING: return "COASTING";
    case msg::TRACK_DELETED: return "DELETED";
  }
  return "?";
}
const char* eo_status_name(msg::EoStatus s) {
  switch (s) {
    case msg::EO_DETECTED: return "DETECTED";
    case msg::EO_NO_DETECTION: return "NO_DETECTION";
    case msg::EO_OUT_OF_FOV: return "OUT_OF_FOV";
    case msg::EO_SUN_GLARE: return "SUN_GLARE";
    case msg::EO_HORIZON_CLUTTER: return "HORIZON_CLUTTER";
    case msg::EO_NO_FRESH_FRAME: return "NO_FRESH_FRAME";
    case msg::EO_BAD_REQUEST: return "BAD_REQUEST";
  }
  return "?";
}
const char* sim_state_name(msg::SimState s) {
  switch (s) {
    case msg::SIM_STATE_LOADED: return "LOADED";
    case msg::SIM_STATE_RUNNING: return "RUNNING";
    case msg::SIM_STATE_PAUSED: return "PAUSED";
    case msg::SIM_STATE_FINISHED: return "FINISHED";
  }
  return "?";
}
const char* alert_name(int level) {
  static const char* kNames[] = {"none", "preventive", "corrective", "warning"};
  return level >= 0 && level <= 3 ? kNames[level] : "?";
}
double age_s(int64_t now, int64_t then) { return then == 0 ? core::kNaN : static_cast<double>(now - then) * 1e-9; }
/// The tracks the ground link shows: FIRM, and COASTING ones (still followed, between plots).
bool shown_on_ground_link(const msg::Track& t) { return t.status() == msg::TRACK_FIRM || t.status() == msg::TRACK_COASTING; }
}  // namespace

bool Gateway::Schedule::due(int64_t now) {
  if (period_s <= 0) return false;
  if (now < next_ns) return false;
  const int64_t p = core::s_to_ns(period_s);
  next_ns = std::max(next_ns + p, now);  // no burst after a stall
  return true;
}

Gateway::Gateway(runtime::Service& svc, GatewayConfig cfg)
    : svc_(svc), cfg_(std::move(cfg)), udp_(cfg_.bind_address, cfg_.bind_port, cfg_.receive_buffer_bytes),
      encoder_(cfg_.system_id, cfg_.component_id), uplink_([this] {
        mv::UplinkOptions o;
        o.sysid = cfg_.system_id;
        o.compid = cfg_.component_id;
        o.commands = cfg_.commands;
        o.allowed_address = cfg_.gcs_address;
        o.key = cfg_.key;
        o.max_commands_per_s = cfg_.max_commands_per_s;
        o.allowed_sysids = cfg_.allowed_sysids;
        o.command_burst = cfg_.command_burst;
        return o;
      }()) {
  if (cfg_.key) encoder_.enable_signing({*cfg_.key, cfg_.link_id});
  boot_ns_ = mono_.now_ns();
  auto per = [](double hz) { return hz > 0 ? 1.0 / hz : 0.0; };
  hb_.period_s = per(cfg_.rates.heartbeat);
  att_.period_s = per(cfg_.rates.attitude);
  gpi_.period_s = per(cfg_.rates.global_position_int);
  adsb_.period_s = per(cfg_.rates.adsb_vehicle);
  col_.period_s = per(cfg_.rates.collision);
  sys_.period_s = per(cfg_.rates.sys_status);
  text_.period_s = per(cfg_.rates.statustext_max);
  web_tick_.period_s = per(cfg_.web_rate_hz);
  command_writer_ = svc_.writer<msg::GcsCommandPubSubType>(svc_.topic("gcs_commands", "dsaa/gcs/commands"), "command");
  subscribe();
  if (cfg_.web_enabled) {
    web_ = std::make_unique<WebServer>(
        WebServerOptions{cfg_.web_address, cfg_.web_port, cfg_.web_root, cfg_.web_allowed_origins}, svc_.logger());
    std::string origins = "same origin";
    for (const auto& o : cfg_.web_allowed_origins) origins += ", " + o;
    svc_.log().info("web monitor on http://{}:{}/ (files from {}; WebSocket from {})", cfg_.web_address, web_->port(),
                    cfg_.web_root, origins);
  }
  svc_.log().info("MAVLink v2 sys {} comp {}: udp {}:{} -> GCS {}:{}, commands only from {}{}", cfg_.system_id,
                  cfg_.component_id, cfg_.bind_address, udp_.local_port(), cfg_.gcs_address, cfg_.gcs_port,
                  cfg_.gcs_address, cfg_.key ? ", signed frames only" : "");
  std::lock_guard<std::mutex> l(m_);
  queue_text(mv::mav_severity::kInfo, "DSAA gcs_gateway up");
}

Gateway::~Gateway() {
  std::lock_guard<std::mutex> l(guard_->m);
  guard_->alive = false;
}

void Gateway::subscribe() {
  auto keep = [this](auto r) { readers_.push_back(std::static_pointer_cast<void>(r)); };
  keep(svc_.reader<msg::NavStatePubSubType>(svc_.topic("nav_state", "dsaa/nav/state"), "sensor_fast",
                                            guarded<msg::NavState>([this](const msg::NavState& n, const runtime::SampleMeta& m) {
                                              std::lock_guard<std::mutex> l(m_);
                                              nav_ = n;
                                              nav_rx_ns_ = m.reception_timestamp_ns;
                                            })));
  keep(svc_.reader<msg::TrackListPubSubType>(svc_.topic("tracks", "dsaa/tracks"), "state_reliable",
                                             guarded<msg::TrackList>([this](const msg::TrackList& t, const runtime::SampleMeta& m) {
                                               std::lock_guard<std::mutex> l(m_);
                                               tracks_ = t;
                                               tracks_rx_ns_ = m.reception_timestamp_ns;
                                             })));
  keep(svc_.reader<msg::ThreatListPubSubType>(svc_.topic("threats", "dsaa/avoid/threats"), "state_reliable",
                                              guarded<msg::ThreatList>([this](const msg::ThreatList& t, const runtime::SampleMeta& m) {
                                                std::lock_guard<std::mutex> l(m_);
                                                note_threats(t);
                                                threats_ = t;
                                                threats_rx_ns_ = m.reception_timestamp_ns;
                                              })));
  keep(svc_.reader<msg::ManeuverCommandPubSubType>(svc_.topic("avoid_command", "dsaa/avoid/command"), "latched",
                                                   guarded<msg::ManeuverCommand>([this](const msg::ManeuverCommand& c, const runtime::SampleMeta&) {
                                                     std::lock_guard<std::mutex> l(m_);
                                                     if (c.active() && (!maneuver_ || !maneuver_->active())) {
                                                       queue_text(mv::mav_severity::kAlert,
                                                                  "DSAA escape vs track " + std::to_string(c.track_id()) +
                                                                      ": " + std::string(c.reason()));
                                                     }
                                                     maneuver_ = c;
                                                   })));
  auto health = svc_.reader<msg::HealthPubSubType>(
      svc_.topic("health", "dsaa/health"), "health",
      guarded<msg::Health>([this](const msg::Health& h, const runtime::SampleMeta& m) {
        std::lock_guard<std::mutex> l(m_);
        const std::string name = h.service().to_string();
        const auto it = health_.find(name);
        if (it != health_.end() && it->second.dead)
          queue_text(mv::mav_severity::kNotice, name + ": alive again (" + runtime::to_string(h.state()) + ")");
        else
          note_health_change(h);
        health_[name] = HealthEntry{h, m.reception_timestamp_ns, m.writer, false};
      }));
  // A service whose health writer stops asserting liveliness (QoS lease, deploy/qos) is dead:
  // killed, hung or cut off. Reported once, at once, as CRITICAL; it lives again with its next
  // sample (a restart is a new writer).
  health->set_liveliness_handler([this](const runtime::LivelinessChange& c) {
    if (!c.lost()) return;
    std::lock_guard<std::mutex> l(m_);
    for (auto& [name, e] : health_) {
      if (e.writer != c.writer || e.dead) continue;
      e.dead = true;
      svc_.counters().add("services_dead");
      queue_text(mv::mav_severity::kCritical, name + ": DEAD (no liveliness for its 0.75 s lease)");
    }
  });
  keep(health);
  keep(svc_.reader<msg::EoMeasurementPubSubType>(svc_.topic("eo_measurements", "dsaa/eo/measurements"), "event_reliable",
                                                 guarded<msg::EoMeasurement>([this](const msg::EoMeasurement& e, const runtime::SampleMeta& m) {
                                                   std::lock_guard<std::mutex> l(m_);
                                                   eo_.push_back(EoAnswer{e, m.reception_timestamp_ns});
                                                   while (eo_.size() > cfg_.max_eo_answers) eo_.pop_front();
                                                 })));
  keep(svc_.reader<msg::EoWindowPubSubType>(svc_.topic("eo_windows", "dsaa/eo/windows"), "image",
                                            guarded<msg::EoWindow>([this](const msg::EoWindow& w, const runtime::SampleMeta&) {
                                              if (static_cast<size_t>(w.width()) * w.height() != w.pixels().size()) {
                                                svc_.counters().add("err.eo_window_size");
                                                return;
                                              }
                                              std::lock_guard<std::mutex> l(m_);
                                              windows_.push_back(w);
                                              while (windows_.size() > cfg_.max_windows) windows_.pop_front();
                                            })));
  keep(svc_.reader<msg::SimStatusPubSubType>(svc_.topic("sim_status", "dsaa/sim/status"), "latched",
                                             guarded<msg::SimStatus>([this](const msg::SimStatus& s, const runtime::SampleMeta&) {
                                               std::lock_guard<std::mutex> l(m_);
                                               if (!sim_ || sim_->state() != s.state()) {
                                                 queue_text(mv::mav_severity::kNotice, "DSAA test " + std::string(s.scenario()) +
                                                                                           ": " + sim_state_name(s.state()));
                                               }
                                               sim_ = s;
                                             })));
  const std::string prefix = svc_.topic("camera_prefix", "dsaa/camera");
  for (const auto& cam : cfg_.cameras) {
    keep(svc_.reader<msg::CameraInfoPubSubType>(prefix + "/" + cam + "/info", "latched",
                                                guarded<msg::CameraInfo>([this](const msg::CameraInfo& c, const runtime::SampleMeta&) {
                                                  std::lock_guard<std::mutex> l(m_);
                                                  cameras_[c.camera_id().to_string()] = c;
                                                })));
  }
}

// Called with m_ held.
void Gateway::queue_text(uint8_t severity, const std::string& text) {
  for (auto& t : mv::make_statustext(severity, text, ++text_id_ == 0 ? ++text_id_ : text_id_)) texts_.push_back(t);
  while (texts_.size() > 64) texts_.pop_front();  // the link is slower than the events: keep the newest
}

void Gateway::note_health_change(const msg::Health& h) {
  const auto it = health_.find(h.service().to_string());
  if (it != health_.end() && it->second.health.state() == h.state()) return;
  const auto s = h.state();
  const uint8_t sev = s == msg::SERVICE_ERROR ? mv::mav_severity::kError
                      : s == msg::SERVICE_DEGRADED ? mv::mav_severity::kWarning
                                                   : mv::mav_severity::kInfo;
  std::string text = h.service().to_string() + ": " + runtime::to_string(s);
  if (h.message().size() != 0) text += ": " + std::string(h.message());
  queue_text(sev, text);
}

void Gateway::note_threats(const msg::ThreatList& tl) {
  std::map<uint32_t, uint8_t> now;
  for (const auto& t : tl.threats()) {
    now[t.track_id()] = t.alert_level();
    const auto it = alert_by_track_.find(t.track_id());
    const uint8_t before = it == alert_by_track_.end() ? 0 : it->second;
    if (t.alert_level() > before) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "DSAA %s alert trk %u tcpa %.0fs dcpa %.0fm", alert_name(t.alert_level()),
                    t.track_id(), t.tcpa_s(), t.dcpa_m());
      queue_text(t.alert_level() >= 3 ? mv::mav_severity::kCritical : mv::mav_severity::kWarning, buf);
    }
  }
  alert_by_track_ = std::move(now);
}

uint64_t Gateway::sign_now() const { return mv::signing_timestamp_from_unix_ns(svc_.wall_clock().now_ns()); }

void Gateway::send(const std::string& what, const mv::Bytes& frame) {
  std::string err;
  if (udp_.send_to(frame, cfg_.gcs_address, cfg_.gcs_port, &err)) {
    svc_.counters().add("mav.tx." + what);
  } else {
    svc_.counters().add("mav.err.send");
    svc_.log().debug("send {} to {}:{} failed: {}", what, cfg_.gcs_address, cfg_.gcs_port, err);
  }
}

void Gateway::tick() {
  const int64_t now = svc_.wall_clock().now_ns();
  handle_uplink(now);
  send_telemetry(now);
  if (web_ && web_tick_.due(mono_.now_ns())) web_->publish(snapshot_json(now));
  update_counters();
}

void Gateway::handle_uplink(int64_t now_ns) {
  // Drained each tick up to max_datagrams_per_tick (a junk burst cannot delay a real command
  // by more than the socket buffer holds); refusals logged at a bounded rate with counts.
  for (int i = 0; i < cfg_.max_datagrams_per_tick; ++i) {
    auto d = udp_.receive();
    if (!d) break;
    auto result = uplink_.on_datagram(d->data, d->address, sign_now());
    for (const auto& why : result.refusals)
      if (const auto held = refusal_log_.admit(mono_.now_ns(), "refused"))
        svc_.log().warn("uplink refused: {}{}{}", why, held->empty() ? "" : "; ", *held);
    for (auto& dec : result.decisions) {
      if (dec.command) {
        const auto& a = *dec.command;
        msg::GcsCommand c;
        c.header().sample_time_ns(now_ns);
        c.command(a.action == mv::GcsAction::kStartTest       ? msg::GCS_START_TEST
                  : a.action == mv::GcsAction::kTerminateTest ? msg::GCS_TERMINATE_TEST
                  : a.action == mv::GcsAction::kPauseTest     ? msg::GCS_PAUSE_TEST
                                                              : msg::GCS_SET_AVOID_MODE);
        c.command_id(++command_counter_);
        c.int_param(a.int_param);
        c.float_param(a.float_param);
        std::string origin = "mavlink udp:" + d->address + ":" + std::to_string(d->port) + " sys " +
                             std::to_string(a.source_sysid) + " comp " + std::to_string(a.source_compid);
        c.origin(origin.substr(0, 64));
        if (command_writer_->publish(c)) {
          svc_.log().info("command {} (MAV_CMD {}) from {} accepted, published as #{}", mv::to_string(a.action),
                          a.mav_command, origin, c.command_id());
          std::lock_guard<std::mutex> l(m_);
          queue_text(mv::mav_severity::kNotice, std::string("DSAA cmd ") + mv::to_string(a.action) + " accepted");
        } else {
          dec.ack.result = mv::mav_result::kFailed;
          uplink_.count_failed();
          svc_.log().error("command {} from {} could not be published on DDS: answered FAILED", mv::to_string(a.action),
                           origin);
        }
      }
      std::string err;
      const auto ack = encoder_.encode(dec.ack, sign_now());
      if (udp_.send_to(ack, d->address, d->port, &err)) {
        svc_.counters().add("mav.tx.command_ack");
      } else {
        svc_.counters().add("mav.err.send");
      }
    }
  }
}

void Gateway::send_telemetry(int64_t now_ns) {
  const int64_t mono = mono_.now_ns();
  const uint32_t boot_ms = static_cast<uint32_t>((mono - boot_ns_) / 1000000);
  const int64_t stale = core::s_to_ns(cfg_.stale_after_s);
  std::lock_guard<std::mutex> l(m_);
  const bool nav_fresh = nav_ && nav_->valid() && now_ns - nav_rx_ns_ < stale &&
                         core::all_finite(nav_->lat_rad(), nav_->lon_rad(), nav_->alt_m(), nav_->heading_rad());
  mv::OwnShip own;
  if (nav_) {
    own.lat_rad = nav_->lat_rad();
    own.lon_rad = nav_->lon_rad();
    own.alt_m = nav_->alt_m();
    own.vel_ned_mps[0] = nav_->velocity_ned_mps().x();
    own.vel_ned_mps[1] = nav_->velocity_ned_mps().y();
    own.vel_ned_mps[2] = nav_->velocity_ned_mps().z();
    own.heading_rad = nav_->heading_rad();
    own.pitch_rad = nav_->pitch_rad();
    own.roll_rad = nav_->roll_rad();
    own.body_rates_radps[0] = nav_->body_rates_radps().x();
    own.body_rates_radps[1] = nav_->body_rates_radps().y();
    own.body_rates_radps[2] = nav_->body_rates_radps().z();
    if (nav_fresh && !cfg_.home_alt_m) cfg_.home_alt_m = own.alt_m;
  }
  if (hb_.due(mono)) {
    mv::Heartbeat hb;
    hb.type = cfg_.mav_type;
    hb.autopilot = mv::mav_autopilot::kGeneric;
    hb.base_mode = mv::mav_mode_flag::kCustomModeEnabled;
    hb.custom_mode = maneuver_ ? static_cast<uint32_t>(maneuver_->mode()) : 0;  // AvoidMode
    bool any_error = false;
    for (const auto& [name, e] : health_) any_error |= e.dead || e.health.state() == msg::SERVICE_ERROR;
    hb.system_status = any_error ? mv::mav_state::kCritical : nav_fresh ? mv::mav_state::kActive : mv::mav_state::kStandby;
    send("heartbeat", encoder_.encode(hb, sign_now()));
  }
  if (nav_fresh && att_.due(mono)) send("attitude", encoder_.encode(mv::make_attitude(own, boot_ms), sign_now()));
  if (nav_fresh && gpi_.due(mono)) {
    send("global_position_int",
         encoder_.encode(mv::make_global_position_int(own, boot_ms, cfg_.home_alt_m.value_or(own.alt_m)), sign_now()));
  }
  if (tracks_ && now_ns - tracks_rx_ns_ < stale && adsb_.due(mono)) {
    mv::OwnShip anchor = own;  // tracks hang on the own-ship position the tracker used
    anchor.lat_rad = tracks_->ownship_lat_rad();
    anchor.lon_rad = tracks_->ownship_lon_rad();
    anchor.alt_m = tracks_->ownship_alt_m();
    const bool anchor_ok = core::all_finite(anchor.lat_rad, anchor.lon_rad, anchor.alt_m);
    for (const auto& t : tracks_->tracks()) {
      if (!shown_on_ground_link(t) || !anchor_ok) continue;
      mv::TrackReport r;
      r.track_id = t.track_id();
      for (int i = 0; i < 3; ++i) {
        r.pos_ned_m[i] = t.state_ned()[i];
        r.vel_ned_mps[i] = t.state_ned()[3 + i] + (nav_ ? own.vel_ned_mps[i] : 0.0);  // relative -> absolute
      }
      if (!core::all_finite(r.pos_ned_m[0], r.pos_ned_m[1], r.pos_ned_m[2], r.vel_ned_mps[0], r.vel_ned_mps[1],
                            r.vel_ned_mps[2])) {
        svc_.counters().add("err.track_not_finite");
        continue;
      }
      const int64_t last = std::max(t.last_radar_update_ns(), t.last_eo_update_ns());
      r.age_s = last > 0 ? std::max(0.0, static_cast<double>(tracks_->header().sample_time_ns() - last) * 1e-9) : 0.0;
      send("adsb_vehicle", encoder_.encode(mv::make_adsb_vehicle(anchor, r), sign_now()));
    }
  }
  if (threats_ && now_ns - threats_rx_ns_ < stale && col_.due(mono)) {
    for (const auto& t : threats_->threats()) {
      if (t.alert_level() == 0) continue;
      mv::ThreatReport r;
      r.track_id = t.track_id();
      r.alert_level = t.alert_level();
      r.tcpa_s = t.tcpa_s();
      r.dcpa_m = t.dcpa_m();
      r.vcpa_m = t.vcpa_m();
      if (maneuver_ && maneuver_->active() && maneuver_->track_id() == t.track_id()) {
        r.maneuver_active = true;
        r.demanded_flight_path_rad = maneuver_->demanded_flight_path_rad();
      }
      send("collision", encoder_.encode(mv::make_collision(r), sign_now()));
    }
  }
  if (sys_.due(mono)) {
    std::vector<mv::ServiceStatus> st;
    for (const auto& [service, bits] : cfg_.sensor_bits) {
      mv::ServiceStatus s;
      s.sensor_bits = bits;
      // A service name matches itself and its instances ("camera" matches "camera.pan").
      for (const auto& [name, e] : health_) {
        if (name != service && name.rfind(service + ".", 0) != 0) continue;
        const bool fresh = now_ns - e.received_ns < stale;
        const auto state = e.health.state();
        s.present = true;
        s.enabled = fresh && !e.dead && (state == msg::SERVICE_RUNNING || state == msg::SERVICE_DEGRADED);
        s.healthy = fresh && !e.dead && state == msg::SERVICE_RUNNING;
        s.cpu_percent = e.health.cpu_percent();
      }
      st.push_back(s);
    }
    const auto& c = uplink_.counters();
    send("sys_status", encoder_.encode(mv::make_sys_status(st, mv::LinkStats{c.frames, c.parse_errors}), sign_now()));
  }
  if (!texts_.empty() && text_.due(mono)) {
    send("statustext", encoder_.encode(texts_.front(), sign_now()));
    texts_.pop_front();
  }
}

void Gateway::update_counters() {
  const auto& c = uplink_.counters();
  auto& k = svc_.counters();
  k.set("up.datagrams", c.datagrams);
  k.set("up.frames", c.frames);
  k.set("up.err.parse", c.parse_errors);
  k.set("up.refused.source", c.refused_source);
  k.set("up.refused.unsigned", c.refused_unsigned);
  k.set("up.refused.signature", c.refused_signature);
  k.set("up.gcs_heartbeats", c.gcs_heartbeats);
  k.set("up.cmd.accepted", c.cmd_accepted);
  k.set("up.cmd.denied", c.cmd_denied);
  k.set("up.cmd.unsupported", c.cmd_unsupported);
  k.set("up.cmd.failed", c.cmd_failed);
  k.set("up.cmd.rate_limited", c.cmd_rate_limited);
  k.set("up.refused.sysid", c.refused_sysid);
  k.set("up.rx_dropped_kernel", udp_.kernel_drops());
  if (web_) {
    k.set("web.clients", web_->clients());
    k.set("web.ws_sent", web_->ws_messages_sent());
    k.set("web.http", web_->http_requests());
    const auto refused = web_->refusals();
    for (size_t i = 1; i < refused.size(); ++i) {
      if (refused[i] > 0) k.set(std::string("web.refused.") + refusal_name(static_cast<Refusal>(i)), refused[i]);
    }
  }
}

std::string Gateway::snapshot_json(int64_t now) {
  std::lock_guard<std::mutex> l(m_);
  JsonWriter j;
  j.begin_object();
  j.kv("time_ns", now).kv("service", svc_.name());
  j.key("rings_m").begin_array();
  for (double r : cfg_.range_rings_m) j.value(r);
  j.end_array();
  j.key("sim");
  if (sim_) {
    j.begin_object().kv("state", sim_state_name(sim_->state())).kv("scenario", std::string(sim_->scenario()));
    j.kv("sim_time_s", sim_->sim_time_s()).kv("duration_s", sim_->duration_s()).kv("rate", sim_->rate());
    j.kv("avoid_mode", static_cast<int>(sim_->avoid_mode())).end_object();
  } else {
    j.raw("null");
  }
  j.key("own");
  if (nav_) {
    j.begin_object().kv("valid", nav_->valid()).kv("lat_deg", rad_to_deg(nav_->lat_rad()));
    j.kv("lon_deg", rad_to_deg(nav_->lon_rad())).kv("alt_m", nav_->alt_m());
    j.kv("heading_deg", rad_to_deg(nav_->heading_rad())).kv("pitch_deg", rad_to_deg(nav_->pitch_rad()));
    j.kv("roll_deg", rad_to_deg(nav_->roll_rad()));
    j.kv("vn", nav_->velocity_ned_mps().x()).kv("ve", nav_->velocity_ned_mps().y()).kv("vd", nav_->velocity_ned_mps().z());
    j.kv("age_s", age_s(now, nav_rx_ns_)).end_object();
  } else {
    j.raw("null");
  }
  std::map<uint32_t, const msg::Threat*> threat_of;
  if (threats_) {
    for (const auto& t : threats_->threats()) threat_of[t.track_id()] = &t;
  }
  j.key("tracks").begin_array();
  if (tracks_) {
    for (const auto& t : tracks_->tracks()) {
      const auto& s = t.state_ned();
      const auto it = threat_of.find(t.track_id());
      j.begin_object().kv("id", t.track_id()).kv("status", track_status_name(t.status()));
      j.kv("radar", (t.sensors() & msg::SENSOR_RADAR) != 0).kv("eo", (t.sensors() & msg::SENSOR_EO) != 0);
      j.kv("n", s[0]).kv("e", s[1]).kv("d", s[2]).kv("vn", s[3]).kv("ve", s[4]).kv("vd", s[5]);
      j.kv("range_m", t.range_m()).kv("az_deg", rad_to_deg(t.azimuth_rad())).kv("el_deg", rad_to_deg(t.elevation_rad()));
      j.kv("az_sigma_deg", rad_to_deg(t.azimuth_sigma_rad())).kv("el_sigma_deg", rad_to_deg(t.elevation_sigma_rad()));
      j.kv("radar_updates", t.radar_updates()).kv("eo_updates", t.eo_updates());
      j.kv("alert", it == threat_of.end() ? 0 : static_cast<int>(it->second->alert_level()));
      j.end_object();
    }
  }
  j.end_array();
  j.kv("tracks_age_s", age_s(now, tracks_rx_ns_));
  j.kv("max_alert", threats_ ? static_cast<int>(threats_->max_alert_level()) : 0);
  j.key("threats").begin_array();
  if (threats_) {
    for (const auto& t : threats_->threats()) {
      j.begin_object().kv("id", t.track_id()).kv("alert", static_cast<int>(t.alert_level()));
      j.kv("alert_name", alert_name(t.alert_level())).kv("alerter", std::string(t.alerter()));
      j.kv("bubble", t.bubble_threat()).kv("tcpa_s", t.tcpa_s()).kv("dcpa_m", t.dcpa_m()).kv("vcpa_m", t.vcpa_m());
      j.kv("hsep_m", t.hsep_m()).kv("vsep_m", t.vsep_m()).kv("taumod_s", t.taumod_s());
      j.kv("ttv_s", t.time_to_violation_s()).kv("dcpa_sigma_m", t.dcpa_sigma_m()).end_object();
    }
  }
  j.end_array();
  j.key("command");
  if (maneuver_) {
    static const char* kModes[] = {"OFF", "ADVISORY", "AUTO"};
    const int mode = static_cast<int>(maneuver_->mode());
    j.begin_object().kv("mode", mode >= 0 && mode <= 2 ? kModes[mode] : "?").kv("active", maneuver_->active());
    j.kv("track_id", maneuver_->track_id()).kv("alert", static_cast<int>(maneuver_->alert_level()));
    j.kv("speed_mps", maneuver_->demanded_speed_mps());
    j.kv("flight_path_deg", rad_to_deg(maneuver_->demanded_flight_path_rad()));
    j.kv("track_deg", rad_to_deg(maneuver_->demanded_track_rad())).kv("miss_m", maneuver_->predicted_miss_m());
    j.kv("reason", std::string(maneuver_->reason())).end_object();
  } else {
    j.raw("null");
  }
  j.key("health").begin_array();
  for (const auto& [name, e] : health_) {
    const auto& h = e.health;
    j.begin_object().kv("service", name).kv("state", e.dead ? "DEAD" : runtime::to_string(h.state()));
    j.kv("message", std::string(h.message())).kv("dead", e.dead);
    j.kv("cpu", h.cpu_percent()).kv("rss_mb", static_cast<double>(h.rss_bytes()) / 1048576.0);
    j.kv("uptime_s", h.uptime_s()).kv("age_s", age_s(now, e.received_ns));
    j.key("counters").begin_array();
    for (const auto& c : h.counters()) {
      j.begin_object().kv("name", std::string(c.name())).kv("value", c.value()).kv("rate_hz", c.rate_hz()).end_object();
    }
    j.end_array().end_object();
  }
  j.end_array();
  j.key("eo").begin_array();
  for (const auto& a : eo_) {
    const auto& m = a.m;
    j.begin_object().kv("request_id", m.request_id()).kv("track_id", m.track_id());
    j.kv("camera", std::string(m.camera_id())).kv("status", eo_status_name(m.status()));
    j.kv("az_deg", rad_to_deg(m.azimuth_rad())).kv("el_deg", rad_to_deg(m.elevation_rad()));
    j.kv("reason", std::string(m.reason())).kv("age_s", age_s(now, a.received_ns)).end_object();
  }
  j.end_array();
  j.key("windows").begin_array();
  for (const auto& w : windows_) {
    j.begin_object().kv("request_id", w.request_id()).kv("track_id", w.track_id());
    j.kv("camera", std::string(w.camera_id())).kv("status", eo_status_name(w.status()));
    j.kv("x", static_cast<int64_t>(w.window_x())).kv("y", static_cast<int64_t>(w.window_y()));
    j.kv("width", static_cast<unsigned>(w.width())).kv("height", static_cast<unsigned>(w.height()));
    j.kv("cu", w.centroid_u_px()).kv("cv", w.centroid_v_px());
    const auto& px = w.pixels();
    j.kv("pixels_b64", websocketpp::base64_encode(px.data(), static_cast<unsigned>(px.size()))).end_object();
  }
  j.end_array();
  j.key("cameras").begin_array();
  for (const auto& [id, c] : cameras_) {
    // Boresight = CRF x axis in BRF = first row of the BRF->CRF rotation.
    const auto& r = c.alignment_brf_to_crf();
    j.begin_object().kv("id", id).kv("az_deg", rad_to_deg(std::atan2(r[1], r[0])));
    j.kv("el_deg", rad_to_deg(std::atan2(-r[2], std::hypot(r[0], r[1]))));
    j.kv("hfov_deg", rad_to_deg(c.fov_horizontal_rad())).kv("vfov_deg", rad_to_deg(c.fov_vertical_rad())).end_object();
  }
  j.end_array();
  const auto& u = uplink_.counters();
  j.key("link").begin_object().kv("gcs", cfg_.gcs_address + ":" + std::to_string(cfg_.gcs_port));
  j.kv("signed", cfg_.key.has_value()).kv("datagrams", u.datagrams).kv("frames", u.frames);
  j.kv("parse_errors", u.parse_errors).kv("refused_source", u.refused_source);
  j.kv("refused_unsigned", u.refused_unsigned).kv("refused_signature", u.refused_signature).kv("refused_sysid", u.refused_sysid);
  j.kv("gcs_heartbeats", u.gcs_heartbeats).kv("cmd_accepted", u.cmd_accepted).kv("cmd_denied", u.cmd_denied);
  j.kv("cmd_unsupported", u.cmd_unsupported).kv("cmd_failed", u.cmd_failed).kv("cmd_rate_limited", u.cmd_rate_limited);
  j.kv("rx_dropped_kernel", udp_.kernel_drops()).end_object();
  j.end_object();
  return j.str();
}

}  // namespace dsaa::gcs
