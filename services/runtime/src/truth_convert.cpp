#include "dsaa/runtime/truth_convert.hpp"

#include "dsaa/runtime/msg_convert.hpp"

namespace dsaa::runtime {

msg::AircraftType to_msg(sim::AircraftType t) {
  switch (t) {
    case sim::AircraftType::Vla: return msg::AIRCRAFT_VLA;
    case sim::AircraftType::Airliner: return msg::AIRCRAFT_AIRLINER;
    case sim::AircraftType::Helicopter: return msg::AIRCRAFT_HELICOPTER;
    default: return msg::AIRCRAFT_GENERIC;
  }
}

sim::AircraftType from_msg(msg::AircraftType t) {
  switch (t) {
    case msg::AIRCRAFT_VLA: return sim::AircraftType::Vla;
    case msg::AIRCRAFT_AIRLINER: return sim::AircraftType::Airliner;
    case msg::AIRCRAFT_HELICOPTER: return sim::AircraftType::Helicopter;
    default: return sim::AircraftType::Generic;
  }
}

namespace {
sim::TruthAircraft aircraft(const msg::AircraftState& a) {
  sim::TruthAircraft t;
  t.id = a.id();
  t.type = from_msg(a.aircraft_type());
  t.state.time_s = 0;
  t.state.position_ned_m = from_msg(a.position_ned_m());
  t.state.velocity_ned_mps = from_msg(a.velocity_ned_mps());
  t.state.accel_ned_mps2 = from_msg(a.accel_ned_mps2());
  t.state.heading_rad = a.heading_rad();
  t.state.pitch_rad = a.pitch_rad();
  t.state.roll_rad = a.roll_rad();
  t.state.body_rates_radps = from_msg(a.body_rates_radps());
  t.alt_m = a.alt_m();
  return t;
}
msg::AircraftState aircraft_msg(const sim::TruthAircraft& a) {
  msg::AircraftState m;
  m.id(a.id);
  m.aircraft_type(to_msg(a.type));
  m.alt_m(a.alt_m);
  m.position_ned_m(to_msg(a.state.position_ned_m));
  m.velocity_ned_mps(to_msg(a.state.velocity_ned_mps));
  m.accel_ned_mps2(to_msg(a.state.accel_ned_mps2));
  m.heading_rad(a.state.heading_rad);
  m.pitch_rad(a.state.pitch_rad);
  m.roll_rad(a.state.roll_rad);
  m.body_rates_radps(to_msg(a.state.body_rates_radps));
  return m;
}
}  // namespace

msg::SimTruth truth_to_msg(const sim::TruthSample& t) {
  msg::SimTruth m;
  m.header().sample_time_ns(t.t_ns);
  m.sim_time_s(t.sim_time_s);
  m.origin_alt_m(t.origin_alt_m);
  m.ownship(aircraft_msg(t.ownship));
  std::vector<msg::AircraftState> in;
  for (const auto& a : t.intruders) in.push_back(aircraft_msg(a));
  m.intruders(in);
  m.sun_azimuth_rad(t.sun_azimuth_rad);
  m.sun_elevation_rad(t.sun_elevation_rad);
  m.ground_alt_m(t.ground_alt_m);
  return m;
}

sim::TruthSample truth_from_msg(const msg::SimTruth& m) {
  sim::TruthSample t;
  t.t_ns = m.header().sample_time_ns();
  t.sim_time_s = m.sim_time_s();
  t.ownship = aircraft(m.ownship());
  t.ownship.state.time_s = t.sim_time_s;
  for (const auto& a : m.intruders()) {
    t.intruders.push_back(aircraft(a));
    t.intruders.back().state.time_s = t.sim_time_s;
  }
  t.sun_azimuth_rad = m.sun_azimuth_rad();
  t.sun_elevation_rad = m.sun_elevation_rad();
  t.origin_alt_m = m.origin_alt_m();
  t.ground_alt_m = m.ground_alt_m();
  return t;
}

}  // namespace dsaa::runtime
