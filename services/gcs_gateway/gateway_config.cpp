// Loading and validating the gcs_gateway section of the service config.
#include <fstream>
#include <sstream>

#include "dsaa/core/units.hpp"
#include "gateway.hpp"

#ifndef DSAA_GCS_WEB_ROOT
#define DSAA_GCS_WEB_ROOT ""
#endif

namespace dsaa::gcs {

namespace {
uint16_t port_of(const config::Config& c, const std::string& key, double fallback) {
  return static_cast<uint16_t>(c.get_range(key, 0, 65535, fallback));
}
uint16_t command_of(const config::Config& c, const std::string& key, uint16_t fallback) {
  return static_cast<uint16_t>(c.get_range(key, 1, 65535, fallback));
}
std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return s;
}
}  // namespace

GatewayConfig load_gateway_config(const runtime::Service& svc) {
  GatewayConfig g;
  const auto c = svc.config().child("gcs_gateway");
  c.check_keys({"system_id", "component_id", "mav_type", "link", "commands", "rates_hz", "tick_hz", "stale_after_s",
                "home_alt_m", "sys_status_sensors", "web", "cameras"});
  g.system_id = static_cast<uint8_t>(c.get_range("system_id", 1, 255, 1));
  g.component_id = static_cast<uint8_t>(c.get_range("component_id", 1, 255, 1));
  const std::string type = c.get_enum("mav_type", {"FIXED_WING", "GENERIC", "ONBOARD_CONTROLLER"}, "FIXED_WING");
  g.mav_type = type == "FIXED_WING" ? mavlink::mav_type::kFixedWing
               : type == "GENERIC"  ? mavlink::mav_type::kGeneric
                                    : mavlink::mav_type::kOnboardController;
  g.tick_hz = c.get_range("tick_hz", 5, 500, 50);
  g.stale_after_s = c.get_range("stale_after_s", 0.1, 60, 2.0);
  if (c.has("home_alt_m")) g.home_alt_m = c.get_range("home_alt_m", -500, 20000);

  if (!c.optional_child("link"))
    c.fail("link", "missing: the link is signed by default and needs link.signing_passphrase_file (or require_signing: false)");
  if (auto l = c.optional_child("link")) {
    l->check_keys({"bind_address", "bind_port", "gcs_address", "gcs_port", "signing_passphrase_file", "link_id",
                   "receive_buffer_bytes", "max_datagrams_per_tick", "max_commands_per_s", "command_burst",
                   "allowed_sysids", "require_signing"});
    if (l->has("allowed_sysids")) {
      g.allowed_sysids.clear();
      for (const auto& v : l->get<std::vector<int64_t>>("allowed_sysids")) {
        if (v < 1 || v > 255) l->fail("allowed_sysids", "each must be a MAVLink system id 1..255 (got " + std::to_string(v) + ")");
        g.allowed_sysids.push_back(static_cast<uint8_t>(v));
      }
    }
    g.receive_buffer_bytes = static_cast<int>(l->get_int("receive_buffer_bytes", 65536, 256 << 20, g.receive_buffer_bytes));
    g.max_datagrams_per_tick = static_cast<int>(l->get_int("max_datagrams_per_tick", 1, 1000000, g.max_datagrams_per_tick));
    g.max_commands_per_s = l->get_range("max_commands_per_s", 0, 1000, g.max_commands_per_s);
    g.command_burst = l->get_range("command_burst", 1, 1000, g.command_burst);
    g.bind_address = l->get<std::string>("bind_address", g.bind_address);
    g.bind_port = port_of(*l, "bind_port", g.bind_port);
    g.gcs_address = l->get<std::string>("gcs_address", g.gcs_address);
    g.gcs_port = port_of(*l, "gcs_port", g.gcs_port);
    for (const auto& [key, addr] : {std::pair{"bind_address", g.bind_address}, std::pair{"gcs_address", g.gcs_address}}) {
      try {
        parse_ipv4(addr);
      } catch (const std::exception& e) {
        l->fail(key, e.what());
      }
    }
    if (g.gcs_port == 0) l->fail("gcs_port", "must be 1..65535");
    g.link_id = static_cast<uint8_t>(l->get_range("link_id", 0, 255, 0));
    const std::string key_file = l->get<std::string>("signing_passphrase_file", "");
    if (!key_file.empty()) {
      std::ifstream in(svc.resolve_path(key_file));
      if (!in) l->fail("signing_passphrase_file", "cannot read '" + svc.resolve_path(key_file) + "'");
      std::stringstream ss;
      ss << in.rdbuf();
      const std::string phrase = trim(ss.str());
      if (phrase.empty()) l->fail("signing_passphrase_file", "file is empty");
      g.key = mavlink::key_from_passphrase(phrase);
    }
    // Signed by default: an unsigned link (anyone on the network may command the aircraft) must
    // be asked for explicitly.
    if (!g.key && l->get<bool>("require_signing", true))
      l->fail("signing_passphrase_file", "empty: the link is signed by default; give a passphrase file, or set "
                                         "require_signing: false for an unsigned link");
  }
  if (auto m = c.optional_child("commands")) {
    m->check_keys({"start_test", "terminate_test", "set_avoid_mode", "pause_test"});
    g.commands.start_test = command_of(*m, "start_test", g.commands.start_test);
    g.commands.terminate_test = command_of(*m, "terminate_test", g.commands.terminate_test);
    g.commands.set_avoid_mode = command_of(*m, "set_avoid_mode", g.commands.set_avoid_mode);
    g.commands.pause_test = command_of(*m, "pause_test", g.commands.pause_test);
    const std::set<uint16_t> ids{g.commands.start_test, g.commands.terminate_test, g.commands.set_avoid_mode,
                                 g.commands.pause_test};
    if (ids.size() != 4) m->fail("start_test", "the four command ids must differ");
  }
  if (auto r = c.optional_child("rates_hz")) {
    r->check_keys({"heartbeat", "attitude", "global_position_int", "adsb_vehicle", "collision", "sys_status",
                   "statustext_max"});
    g.rates.heartbeat = r->get_range("heartbeat", 0.2, 10, g.rates.heartbeat);
    g.rates.attitude = r->get_range("attitude", 0, 50, g.rates.attitude);
    g.rates.global_position_int = r->get_range("global_position_int", 0, 50, g.rates.global_position_int);
    g.rates.adsb_vehicle = r->get_range("adsb_vehicle", 0, 20, g.rates.adsb_vehicle);
    g.rates.collision = r->get_range("collision", 0, 20, g.rates.collision);
    g.rates.sys_status = r->get_range("sys_status", 0, 10, g.rates.sys_status);
    g.rates.statustext_max = r->get_range("statustext_max", 0, 50, g.rates.statustext_max);
  }
  if (auto s = c.optional_child("sys_status_sensors")) {
    for (const auto& service : s->keys()) {
      uint32_t bits = 0;
      for (const auto& name : s->get<std::vector<std::string>>(service)) {
        const uint32_t b = mavlink::sys_status_sensor_bit(name);
        if (b == 0) s->fail(service, "'" + name + "' is not a MAV_SYS_STATUS_SENSOR name (e.g. AHRS, GPS, PROXIMITY)");
        bits |= b;
      }
      g.sensor_bits[service] = bits;
    }
  } else {
    g.sensor_bits = {{"navigation", 0x200020}, {"radar", 0x4000000}, {"fusion", 0x4000000},
                     {"eo_detection", 0x80}, {"avoidance", 0x20000000}};
  }
  if (auto w = c.optional_child("web")) {
    w->check_keys({"enabled", "address", "port", "root", "allowed_origins", "rate_hz", "max_eo_answers", "max_windows",
                   "range_rings_m"});
    g.web_enabled = w->get<bool>("enabled", true);
    g.web_address = w->get<std::string>("address", g.web_address);
    g.web_port = port_of(*w, "port", g.web_port);
    g.web_root = w->has("root") ? svc.resolve_path(w->get<std::string>("root")) : "";
    if (w->has("allowed_origins")) {
      g.web_allowed_origins = w->get<std::vector<std::string>>("allowed_origins");
      for (const auto& o : g.web_allowed_origins) {
        if (!parse_origin(o)) w->fail("allowed_origins", "'" + o + "' is not an origin: http[s]://host[:port], no path");
      }
    }
    g.web_rate_hz = w->get_range("rate_hz", 0.5, 30, g.web_rate_hz);
    g.max_eo_answers = static_cast<size_t>(w->get_range("max_eo_answers", 1, 500, 40));
    g.max_windows = static_cast<size_t>(w->get_range("max_windows", 1, 16, 4));
    if (w->has("range_rings_m")) {
      g.range_rings_m = w->get_numbers("range_rings_m");
      for (double r : g.range_rings_m) {
        if (!(r > 0 && r <= 50000)) w->fail("range_rings_m", "each ring must be in (0, 50000] m");
      }
      if (g.range_rings_m.empty()) w->fail("range_rings_m", "needs at least one ring");
    }
  }
  if (g.web_root.empty()) g.web_root = DSAA_GCS_WEB_ROOT;
  if (c.has("cameras")) g.cameras = c.get<std::vector<std::string>>("cameras");
  return g;
}

}  // namespace dsaa::gcs
