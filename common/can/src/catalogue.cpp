#include "dsaa/can/catalogue.hpp"

#include <algorithm>
#include <stdexcept>

namespace dsaa::can {

const char* to_string(Node n) { return n == Node::kFcc ? "FCC" : "RTT"; }

namespace {

constexpr double kPi = 3.14159265358979;

// Unsigned / signed signal without "no value" and without clamping.
Signal u(const char* n, unsigned start, unsigned len, double scale, double offset, double lo, double hi, const char* unit,
         const char* c) {
  return Signal{n, start, len, false, scale, offset, lo, hi, unit, false, false, c};
}
Signal s(const char* n, unsigned start, unsigned len, double scale, double lo, double hi, const char* unit, const char* c) {
  return Signal{n, start, len, true, scale, 0.0, lo, hi, unit, false, false, c};
}
Signal clamped(Signal x) {
  x.clamp = true;
  return x;
}
Signal with_none(Signal x) {
  x.has_none = true;
  return x;
}

std::vector<Signal> with_trailer(std::vector<Signal> v) {
  v.push_back(u("Counter", kCounterStart, kCounterLength, 1, 0, 0, 15, "", "rolling counter, +1 per frame on this identifier"));
  v.push_back(u("CRC", kCrcStart, kCrcLength, 1, 0, 0, 255, "",
                "CRC-8 SAE J1850 (poly 0x1D, init 0xFF, xor 0xFF) over the identifier (2 bytes LE) and bytes 0..6"));
  return v;
}

std::vector<FrameDef> build() {
  std::vector<FrameDef> c;
  auto add = [&](const char* name, uint32_t id, unsigned period, Node sender, std::vector<Signal> sig, const char* comment) {
    c.push_back(FrameDef{name, id, period, sender, with_trailer(std::move(sig)), comment});
  };
  // RTT -> FCC: the avoidance manoeuvre command (thesis 2.1: speed, flight path, track references).
  add("MNVR_CMD", id::kManeuverCmd, 100, Node::kRtt,
      {u("Mode", 0, 2, 1, 0, 0, 2, "", "0 off, 1 advisory, 2 auto (AvoidMode)"),
       u("Active", 2, 1, 1, 0, 0, 1, "", "1 while an escape is commanded"),
       u("AlertLevel", 3, 2, 1, 0, 0, 3, "", "DO-365 alert level of the causing threat"),
       u("Speed", 5, 12, 0.1, 0, 0, 400, "m/s", "demanded ground speed"),
       s("FlightPath", 17, 15, 1e-4, -1.5708, 1.5708, "rad", "demanded flight-path angle, climb positive"),
       u("Track", 32, 16, 1e-4, 0, 0, 6.2832, "rad", "demanded track angle from true north")},
      "Avoidance manoeuvre command, frame 1 of 2 (with MNVR_INFO, same Counter)");
  add("MNVR_INFO", id::kManeuverInfo, 100, Node::kRtt,
      {u("TrackId", 0, 32, 1, 0, 0, 4294967295.0, "", "threat that caused the command, 0 for none"),
       clamped(with_none(u("PredictedMiss", 32, 16, 1, 0, 0, 65534, "m", "predicted 3-D miss distance with the manoeuvre")))},
      "Avoidance manoeuvre command, frame 2 of 2");
  add("DAA_STATUS", id::kDaaStatus, 100, Node::kRtt,
      {u("TrackCount", 0, 8, 1, 0, 0, 128, "", "tracks held by fusion"),
       u("ThreatCount", 8, 8, 1, 0, 0, 128, "", "threats assessed by avoidance"),
       u("MaxAlert", 16, 2, 1, 0, 0, 3, "", "highest alert level"),
       u("AvoidMode", 18, 2, 1, 0, 0, 2, "", "mode of the latest command"),
       u("CmdActive", 20, 1, 1, 0, 0, 1, "", "an escape is commanded"),
       u("NavOk", 21, 1, 1, 0, 0, 1, "", "the RTT receives complete navigation from the FCC")},
      "DSAA status heartbeat");
  // FCC -> RTT: one navigation solution in nine frames sharing one Counter value.
  add("NAV_TIME", id::kNavTime, 20, Node::kFcc,
      {u("SampleTime", 0, 52, 1, 0, 0, 4503599627370495.0, "us", "time the solution was sampled (UNIX epoch, or scenario time in simulation)")},
      "Navigation 1/9: sample time");
  add("NAV_LAT", id::kNavLat, 20, Node::kFcc,
      {s("Latitude", 0, 32, 1e-9, -kPi / 2, kPi / 2, "rad", "WGS84 latitude"),
       u("Altitude", 32, 20, 0.1, -1000, -500, 20000, "m", "WGS84 ellipsoid height")},
      "Navigation 2/9: latitude, altitude");
  add("NAV_LON", id::kNavLon, 20, Node::kFcc,
      {s("Longitude", 0, 33, 1e-9, -kPi, kPi, "rad", "WGS84 longitude"),
       u("Valid", 33, 1, 1, 0, 0, 1, "", "1 when the FCC has a solution"),
       s("Declination", 34, 16, 2e-5, -0.6, 0.6, "rad", "magnetic declination, positive east, already in Heading")},
      "Navigation 3/9: longitude, validity, declination");
  add("NAV_VEL", id::kNavVel, 20, Node::kFcc,
      {s("VelN", 0, 16, 0.0125, -400, 400, "m/s", "NED velocity north"),
       s("VelE", 16, 16, 0.0125, -400, 400, "m/s", "NED velocity east"),
       s("VelD", 32, 16, 0.0125, -400, 400, "m/s", "NED velocity down")},
      "Navigation 4/9: NED velocity");
  add("NAV_ATT", id::kNavAtt, 20, Node::kFcc,
      {u("Heading", 0, 16, 1e-4, 0, 0, 6.2832, "rad", "true heading"),
       s("Pitch", 16, 16, 5e-5, -1.5708, 1.5708, "rad", "pitch"),
       s("Roll", 32, 16, 1e-4, -3.1416, 3.1416, "rad", "roll")},
      "Navigation 5/9: AHRS attitude");
  add("NAV_RATES", id::kNavRates, 20, Node::kFcc,
      {s("RateP", 0, 16, 2e-4, -6.5, 6.5, "rad/s", "body rate p"),
       s("RateQ", 16, 16, 2e-4, -6.5, 6.5, "rad/s", "body rate q"),
       s("RateR", 32, 16, 2e-4, -6.5, 6.5, "rad/s", "body rate r")},
      "Navigation 6/9: body rates");
  add("NAV_ACCEL", id::kNavAccel, 20, Node::kFcc,
      {s("AccX", 0, 16, 0.01, -300, 300, "m/s2", "body specific force x"),
       s("AccY", 16, 16, 0.01, -300, 300, "m/s2", "body specific force y"),
       s("AccZ", 32, 16, 0.01, -300, 300, "m/s2", "body specific force z")},
      "Navigation 7/9: body accelerations");
  add("NAV_ATT_SIGMA", id::kNavAttSigma, 20, Node::kFcc,
      {u("SigmaHeading", 0, 16, 2e-5, 0, 0, 1, "rad", "1-sigma heading"),
       u("SigmaPitch", 16, 16, 2e-5, 0, 0, 1, "rad", "1-sigma pitch"),
       u("SigmaRoll", 32, 16, 2e-5, 0, 0, 1, "rad", "1-sigma roll")},
      "Navigation 8/9: attitude accuracy");
  add("NAV_SIGMA", id::kNavSigma, 20, Node::kFcc,
      {u("PosSigmaN", 0, 11, 0.5, 0, 0, 1000, "m", "1-sigma position north"),
       u("PosSigmaE", 11, 11, 0.5, 0, 0, 1000, "m", "1-sigma position east"),
       u("PosSigmaD", 22, 11, 0.5, 0, 0, 1000, "m", "1-sigma position down"),
       u("VelSigmaN", 33, 6, 0.05, 0, 0, 3, "m/s", "1-sigma velocity north"),
       u("VelSigmaE", 39, 6, 0.05, 0, 0, 3, "m/s", "1-sigma velocity east"),
       u("VelSigmaD", 45, 6, 0.05, 0, 0, 3, "m/s", "1-sigma velocity down")},
      "Navigation 9/9: position and velocity accuracy");
  // RTT -> FCC: one THREAT + THREAT_GEOM pair per assessed threat (most severe first).
  add("THREAT", id::kThreat, 100, Node::kRtt,
      {u("Slot", 0, 3, 1, 0, 0, kMaxThreatSlots - 1, "", "threat slot this cycle, 0 the most severe"),
       u("AlertLevel", 3, 2, 1, 0, 0, 3, "", "DO-365 alert level"),
       u("Bubble", 5, 1, 1, 0, 0, 1, "", "relative velocity crosses the 500 ft bubble"),
       u("TrackId", 6, 20, 1, 0, 0, 1048575, "", "track id"),
       clamped(with_none(u("TimeToViolation", 26, 12, 0.1, 0, 0, 409.4, "s", "time to the most severe volume, none: no violation"))),
       clamped(u("Hmd", 38, 14, 1, 0, 0, 16383, "m", "horizontal miss distance"))},
      "Threat, frame 1 of 2 (per slot)");
  add("THREAT_GEOM", id::kThreatGeom, 100, Node::kRtt,
      {u("Slot", 0, 3, 1, 0, 0, kMaxThreatSlots - 1, "", "threat slot (as in THREAT)"),
       clamped(u("Hsep", 3, 16, 1, 0, 0, 65535, "m", "current horizontal separation")),
       clamped(s("Vsep", 19, 16, 0.5, -16383.5, 16383.5, "m", "current vertical separation, intruder above positive")),
       clamped(u("Tcpa", 35, 12, 0.1, 0, 0, 409.5, "s", "horizontal time to CPA"))},
      "Threat, frame 2 of 2 (per slot)");
  // RTT -> FCC: one TRACK + TRACK_ANGLES pair per track.
  add("TRACK", id::kTrack, 100, Node::kRtt,
      {u("Slot", 0, 3, 1, 0, 0, kMaxTrackSlots - 1, "", "track slot this cycle"),
       u("Status", 3, 2, 1, 0, 0, 3, "", "0 tentative, 1 firm, 2 coasting, 3 deleted"),
       u("Sensors", 5, 2, 1, 0, 0, 3, "", "bit 0 radar, bit 1 EO"),
       u("TrackId", 7, 20, 1, 0, 0, 1048575, "", "track id"),
       clamped(u("Range", 27, 16, 0.5, 0, 0, 32767.5, "m", "range (BRF)")),
       clamped(u("RangeSigma", 43, 9, 1, 0, 0, 511, "m", "1-sigma range"))},
      "Intruder track, frame 1 of 2 (per slot)");
  add("TRACK_ANGLES", id::kTrackAngles, 100, Node::kRtt,
      {u("Slot", 0, 3, 1, 0, 0, kMaxTrackSlots - 1, "", "track slot (as in TRACK)"),
       s("Azimuth", 3, 16, 1e-4, -3.1416, 3.1416, "rad", "azimuth (BRF)"),
       s("Elevation", 19, 16, 1e-4, -1.5708, 1.5708, "rad", "elevation (BRF), positive up"),
       clamped(s("RangeRate", 35, 14, 0.1, -819.1, 819.1, "m/s", "range rate, positive opening"))},
      "Intruder track, frame 2 of 2 (per slot)");
  std::sort(c.begin(), c.end(), [](const FrameDef& a, const FrameDef& b) { return a.id < b.id; });
  return c;
}

}  // namespace

const std::vector<FrameDef>& catalogue() {
  static const std::vector<FrameDef> c = build();
  return c;
}

const FrameDef* find_frame(uint32_t frame_id) {
  static const std::vector<const FrameDef*> by_id = [] {
    std::vector<const FrameDef*> t(0x800, nullptr);
    for (const auto& f : catalogue()) t[f.id] = &f;
    return t;
  }();
  return frame_id < by_id.size() ? by_id[frame_id] : nullptr;
}

size_t signal_index(const FrameDef& f, const std::string& name) {
  for (size_t i = 0; i < f.signals.size(); ++i)
    if (name == f.signals[i].name) return i;
  throw std::out_of_range(std::string("CAN frame ") + f.name + " has no signal " + name);
}

}  // namespace dsaa::can
