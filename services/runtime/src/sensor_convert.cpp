#include "dsaa/runtime/sensor_convert.hpp"

#include <array>
#include <vector>

#include "dsaa/runtime/msg_convert.hpp"

namespace dsaa::runtime {

msg::NavState nav_state_to_msg(int64_t sample_ns, const sim::NavSolution& s, msg::NavSource kind) {
  msg::NavState n;
  n.header().sample_time_ns(sample_ns);
  n.nav_source(kind);
  n.valid(true);
  n.lat_rad(s.geodetic.lat_rad);
  n.lon_rad(s.geodetic.lon_rad);
  n.alt_m(s.geodetic.alt_m);
  n.position_ned_m(to_msg(s.position_ned_m));
  n.velocity_ned_mps(to_msg(s.velocity_ned_mps));
  n.heading_rad(s.heading_rad);
  n.pitch_rad(s.pitch_rad);
  n.roll_rad(s.roll_rad);
  n.magnetic_declination_rad(s.magnetic_declination_rad);
  n.body_rates_radps(to_msg(s.body_rates_radps));
  n.accel_body_mps2(to_msg(s.accel_body_mps2));
  n.position_sigma_ned_m(to_msg(s.position_sigma_ned_m));
  n.velocity_sigma_ned_mps(to_msg(s.velocity_sigma_ned_mps));
  n.attitude_sigma_rad(to_msg(s.attitude_sigma_rad));
  n.ground_alt_m(s.ground_alt_m);
  return n;
}

msg::RadarScan scan_to_msg(const radar::PlotBatch& b) {
  msg::RadarScan s;
  s.header().sample_time_ns(b.scan_end_ns);
  s.scan_id(b.scan_id);
  s.scan_start_ns(b.scan_start_ns);
  std::vector<msg::RadarPlot> plots;
  plots.reserve(b.plots.size());
  for (const radar::Plot& p : b.plots) {
    msg::RadarPlot q;
    q.plot_id(p.plot_id);
    q.sample_time_ns(p.sample_time_ns);
    q.range_m(p.range_m);
    q.azimuth_rad(p.azimuth_rad);
    q.elevation_rad(p.elevation_rad);
    q.range_rate_mps(p.range_rate_mps);
    q.snr_db(p.snr_db);
    q.range_sigma_m(p.range_sigma_m);
    q.azimuth_sigma_rad(p.azimuth_sigma_rad);
    q.elevation_sigma_rad(p.elevation_sigma_rad);
    q.range_rate_sigma_mps(p.range_rate_sigma_mps);
    plots.push_back(q);
  }
  s.plots(plots);
  return s;
}

msg::TrackStatus to_msg(tracking::TrackStatus s) {
  switch (s) {
    case tracking::TrackStatus::Tentative: return msg::TRACK_TENTATIVE;
    case tracking::TrackStatus::Firm: return msg::TRACK_FIRM;
    case tracking::TrackStatus::Coasting: return msg::TRACK_COASTING;
    case tracking::TrackStatus::Deleted: return msg::TRACK_DELETED;
  }
  return msg::TRACK_DELETED;
}

tracking::TrackStatus from_msg(msg::TrackStatus s) {
  switch (s) {
    case msg::TRACK_FIRM: return tracking::TrackStatus::Firm;
    case msg::TRACK_COASTING: return tracking::TrackStatus::Coasting;
    case msg::TRACK_DELETED: return tracking::TrackStatus::Deleted;
    default: return tracking::TrackStatus::Tentative;
  }
}

msg::Track track_to_msg(const tracking::TrackReport& r) {
  msg::Track t;
  t.track_id(r.id);
  t.status(to_msg(r.status));
  t.sensors(r.sensors);
  std::array<double, 9> x{};
  std::array<double, 81> p{};
  for (int i = 0; i < 9; ++i) {
    x[std::size_t(i)] = r.state.x(i);
    for (int j = 0; j < 9; ++j) p[std::size_t(9 * i + j)] = r.state.P(i, j);
  }
  t.state_ned(x);
  t.covariance_ned(p);
  t.range_m(r.range_m);
  t.azimuth_rad(r.azimuth_rad);
  t.elevation_rad(r.elevation_rad);
  t.range_rate_mps(r.range_rate_mps);
  t.range_sigma_m(r.range_sigma_m);
  t.azimuth_sigma_rad(r.azimuth_sigma_rad);
  t.elevation_sigma_rad(r.elevation_sigma_rad);
  t.last_radar_update_ns(r.last_radar_ns);
  t.last_eo_update_ns(r.last_eo_ns);
  t.radar_updates(r.radar_updates);
  t.eo_updates(r.eo_updates);
  t.consecutive_misses(r.consecutive_misses);
  t.created_ns(r.created_ns);
  return t;
}

}  // namespace dsaa::runtime
