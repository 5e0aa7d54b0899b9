// dsaa-report — from a recording, what thesis tables 5.2, 6.1, 6.2 and figures 5.9, 5.10, 6.10,
// 6.11 report: EO correct / missed / false-alarm shares, initial EO detection range, angle
// errors of radar, EO and fused tracks against truth, EO latency, measurement rates, track
// accuracy and NEES, CPA error and the alert timeline; PNG plots (plots.py), index.html and
// summary.json in --out. A missing topic gives "no data" in its section. README.md here.
//
//   dsaa-report --recording FILE --out DIR [--config evaluation.yaml] [--no-plots]
#include <sys/stat.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "dsaa/core/units.hpp"
#include "dsaa/evaluation/definition.hpp"
#include "dsaa/evaluation/metrics.hpp"
#include "dsaa/evaluation/run_score.hpp"
#include "dsaa/recorder/bus_types.hpp"
#include "dsaa/recording/recording.hpp"

using namespace dsaa;
namespace ev = dsaa::evaluation;

namespace {

constexpr double kRad2Deg = 180.0 / M_PI;

struct Args {
  std::string recording, out;
  std::string config = DSAA_DEFAULT_EVALUATION_CONFIG;  // the evaluation definition
  bool plots = true;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    auto need = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(s + " needs a value");
      return argv[++i];
    };
    if (s == "--recording") a.recording = need();
    else if (s == "--out") a.out = need();
    else if (s == "--config") a.config = need();
    else if (s == "--eo-tolerance-deg")
      throw std::invalid_argument("--eo-tolerance-deg was removed: the tolerance is evaluation.eo_tolerance_deg of the "
                                  "evaluation definition (--config FILE, default deploy/config/evaluation.yaml)");
    else if (s == "--no-plots") a.plots = false;
    else if (s == "--help" || s == "-h") {
      std::cout << "usage: dsaa-report --recording FILE --out DIR [--config evaluation.yaml] [--no-plots]\n";
      std::exit(0);
    } else throw std::invalid_argument("unknown argument '" + s + "' (try --help)");
  }
  if (a.recording.empty()) throw std::invalid_argument("--recording FILE is required");
  if (a.out.empty()) throw std::invalid_argument("--out DIR is required");
  return a;
}

double s_of(int64_t ns) { return static_cast<double>(ns) * 1e-9; }
ev::Kinematics kin(const msg::AircraftState& a) {
  ev::Kinematics k;
  k.position_ned_m = {a.position_ned_m().x(), a.position_ned_m().y(), a.position_ned_m().z()};
  k.velocity_ned_mps = {a.velocity_ned_mps().x(), a.velocity_ned_mps().y(), a.velocity_ned_mps().z()};
  k.heading_rad = a.heading_rad();
  k.pitch_rad = a.pitch_rad();
  k.roll_rad = a.roll_rad();
  return k;
}

/// Decodes every sample of `topic` as PubSubType's type; counts undecodable ones.
template <typename PubSubType, typename F>
size_t decode(const recording::Reader& r, const std::string& topic, size_t& bad, F&& f) {
  PubSubType type;
  typename PubSubType::type m;
  size_t n = 0;
  r.for_each({{topic}, recording::Query::Order::Insertion}, [&](const recording::Sample& s) {
    if (bus::deserialize_recorded(type, s.payload, m)) {
      f(m, s);
      ++n;
    } else ++bad;
    return true;
  });
  return n;
}

// ----------------------------------------------------------------------------- JSON output
class Json {
 public:
  Json& key(const std::string& k) {
    sep();
    os_ << '"' << k << "\":";
    fresh_ = true;
    return *this;
  }
  Json& num(double v) {
    sep();
    if (std::isfinite(v)) os_ << std::setprecision(10) << v;
    else os_ << "null";
    return *this;
  }
  Json& boolean(bool v) {
    sep();
    os_ << (v ? "true" : "false");
    return *this;
  }
  Json& str(const std::string& v) {
    sep();
    os_ << '"';
    for (char c : v) {
      if (c == '"' || c == '\\') os_ << '\\' << c;
      else if (static_cast<unsigned char>(c) < 0x20) os_ << ' ';
      else os_ << c;
    }
    os_ << '"';
    return *this;
  }
  Json& open(char c) {
    sep();
    os_ << c;
    fresh_ = true;
    return *this;
  }
  Json& close(char c) {
    os_ << c;
    fresh_ = false;
    return *this;
  }
  std::string text() const { return os_.str(); }

 private:
  void sep() {
    if (!fresh_) os_ << ',';
    fresh_ = false;
  }
  std::ostringstream os_;
  bool fresh_ = true;
};

void json_stats(Json& j, const std::string& k, const ev::ErrorStats& s, double scale) {
  j.key(k).open('{').key("n").num(static_cast<double>(s.n));
  j.key("mean").num(s.n ? s.mean * scale : NAN).key("std").num(s.n > 1 ? s.std * scale : NAN).key("rms").num(s.n ? s.rms * scale : NAN);
  j.close('}');
}

// ----------------------------------------------------------------------------- HTML helpers
std::string fmt(double v, int prec = 3) {
  if (!std::isfinite(v)) return "–";
  std::ostringstream o;
  o << std::fixed << std::setprecision(prec) << v;
  return o.str();
}
std::string stat_cells(const ev::ErrorStats& s, double scale, int prec) {
  if (s.n == 0) return "<td colspan=3>no data</td>";
  return "<td>" + std::to_string(s.n) + "</td><td>" + fmt(s.mean * scale, prec) + "</td><td>" +
         (s.n > 1 ? fmt(s.std * scale, prec) : std::string("–")) + "</td>";
}
const char* kNoData = "<p class=nodata>no data</p>";


// ----------------------------------------------------------------------------- the steps

ev::TrackState track_state(msg::TrackStatus s) {
  switch (s) {
    case msg::TRACK_FIRM: return ev::TrackState::Firm;
    case msg::TRACK_COASTING: return ev::TrackState::Coasting;
    case msg::TRACK_DELETED: return ev::TrackState::Deleted;
    default: return ev::TrackState::Tentative;
  }
}

/// What the recording holds, decoded: the evaluation's samples and what only the report shows.
struct Recorded {
  ev::RunSamples samples;
  size_t bad = 0;    // undecodable samples
  size_t scans = 0;  // radar scans
  std::vector<double> req_hop_s;   // request publish -> recorder receive
  std::vector<double> meas_hop_s;  // measurement publish -> recorder receive
  std::map<uint64_t, int64_t> req_rx_at_ip_ns;  // request id -> eo_detection's reception stamp
  std::map<std::string, size_t> eo_status;
  std::map<uint64_t, std::pair<int64_t, std::string>> frame_ns_by_req;  // request id -> time and camera of the frame answered from
  std::map<std::string, ev::ServedFrameStats> served;  // per simulated camera
  std::vector<std::tuple<double, bool, int, std::string>> commands;
  std::map<std::string, std::pair<int, std::string>> health;  // last report per service
};

/// Gaps in the periodic streams, by reception time (the recorder's clock); each printed on stderr.
std::vector<ev::TopicGap> stream_gaps(const recording::Reader& rec) {
  // Reception times of every topic (the recorder's clock), relative to the first sample.
  std::map<std::string, std::vector<double>> rx_s;
  int64_t rx0 = 0, rx_end = 0;
  rec.for_each({{}, recording::Query::Order::Insertion}, [&](const recording::Sample& s) {
    if (rx0 == 0 || s.receive_time_ns < rx0) rx0 = s.receive_time_ns;
    rx_end = std::max(rx_end, s.receive_time_ns);
    rx_s[s.topic].push_back(static_cast<double>(s.receive_time_ns));
    return true;
  });
  // Only the streams published whatever the situation (docs/topics.md): EO requests and
  // answers exist only while a firm track is cued, commands and camera info are events.
  for (auto it = rx_s.begin(); it != rx_s.end();) {
    const std::string& n = it->first;
    const bool event = n.find("/eo/") != std::string::npos || n.find("avoid/command") != std::string::npos ||
                       n.find("/gcs/") != std::string::npos || n.find("/info") != std::string::npos;
    it = event ? rx_s.erase(it) : std::next(it);
  }
  for (auto& [topic, v] : rx_s)
    for (double& x : v) x = (x - static_cast<double>(rx0)) * 1e-9;
  // The run ends with the scenario's truth (the services then stop at their own pace).
  double end_s = static_cast<double>(rx_end - rx0) * 1e-9;
  if (const auto t = rx_s.find("dsaa/sim/truth"); t != rx_s.end() && !t->second.empty())
    end_s = *std::max_element(t->second.begin(), t->second.end());
  const auto gaps = ev::topic_gaps(rx_s, end_s);
  for (const auto& g : gaps)
    std::cerr << "dsaa-report: GAP in " << g.topic << ": no sample from " << g.from_s << " s to " << g.to_s << " s"
              << (g.until_end ? " (the end of the recording)" : "") << ", median period " << g.median_period_s << " s\n";
  return gaps;
}

/// Every topic the report reads, decoded (the definition decides which tracks are scored).
Recorded decode_recording(const recording::Reader& rec, const ev::EvaluationDefinition& def) {
  Recorded r;
  size_t& bad = r.bad;
  auto& plots = r.samples.plots;
  auto& scans = r.scans;
  auto& reqs = r.samples.eo_requests;
  auto& req_hop_s = r.req_hop_s;
  auto& answers = r.samples.eo_answers;
  auto& meas_hop_s = r.meas_hop_s;
  auto& req_rx_at_ip_ns = r.req_rx_at_ip_ns;
  auto& eo_status = r.eo_status;
  auto& frame_ns_by_req = r.frame_ns_by_req;
  auto& served = r.served;
  auto& tracks = r.samples.tracks;
  auto& threats = r.samples.threats;
  auto& max_level = r.samples.max_alert_levels;
  auto& commands = r.commands;
  auto& health = r.health;
  // ---------------------------------------------------------------- decode
  decode<msg::SimTruthPubSubType>(rec, "dsaa/sim/truth", bad, [&](const msg::SimTruth& t, const recording::Sample&) {
    ev::TruthFrame f;
    f.t_s = s_of(t.header().sample_time_ns());
    f.ownship = kin(t.ownship());
    for (const auto& i : t.intruders()) f.intruders[i.id()] = kin(i);
    r.samples.truth.push_back(std::move(f));
  });

  decode<msg::RadarScanPubSubType>(rec, "dsaa/radar/plots", bad, [&](const msg::RadarScan& s, const recording::Sample&) {
    ++scans;
    for (const auto& p : s.plots()) plots.push_back({s_of(p.sample_time_ns()), p.range_m(), p.azimuth_rad(), p.elevation_rad()});
  });

  decode<msg::EoRequestPubSubType>(rec, "dsaa/eo/requests", bad, [&](const msg::EoRequest& q, const recording::Sample& s) {
    reqs.push_back({q.request_id(), q.track_id(), s_of(q.header().sample_time_ns()), s_of(s.publish_time_ns),
                    q.azimuth_rad(), q.elevation_rad()});
    req_hop_s.push_back(s_of(s.receive_time_ns - s.publish_time_ns));
  });
  decode<msg::EoMeasurementPubSubType>(rec, "dsaa/eo/measurements", bad, [&](const msg::EoMeasurement& m, const recording::Sample& s) {
    ev::EoAnswerSample a;
    a.request_id = m.request_id();
    a.t_s = s_of(m.header().sample_time_ns());
    a.publish_time_s = s_of(s.publish_time_ns);  // the recorded header.publish_time_ns
    a.receive_time_s = s_of(s.receive_time_ns);
    a.detected = m.status() == msg::EO_DETECTED;
    a.scoreable = m.status() != msg::EO_OUT_OF_FOV && m.status() != msg::EO_BAD_REQUEST;
    a.azimuth_rad = m.azimuth_rad();
    a.elevation_rad = m.elevation_rad();
    static const char* names[] = {"DETECTED", "NO_DETECTION", "OUT_OF_FOV", "SUN_GLARE", "HORIZON_CLUTTER", "NO_FRESH_FRAME", "BAD_REQUEST"};
    const auto st = static_cast<size_t>(m.status());
    a.status = st < 7 ? names[st] : "UNKNOWN";
    ++eo_status[a.status];
    answers.push_back(a);
    meas_hop_s.push_back(s_of(s.receive_time_ns - s.publish_time_ns));
    if (m.request_received_ns() > 0) req_rx_at_ip_ns[m.request_id()] = m.request_received_ns();
    if (m.frame_time_ns() > 0) frame_ns_by_req[m.request_id()] = {m.frame_time_ns(), m.camera_id().c_str()};
  });
  // What each simulated camera device served (scene projector truth, one sample per frame):
  // a frame carrying the render of the frame before it is a repeated (stale) image.
  for (const auto& t : rec.topics()) {
    const std::string prefix = "dsaa/sim/camera/", suffix = "/truth";
    if (t.name.size() <= prefix.size() + suffix.size() || t.name.compare(0, prefix.size(), prefix) != 0 ||
        t.name.compare(t.name.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    std::vector<ev::ServedFrame> frames;
    decode<msg::CameraFrameTruthPubSubType>(rec, t.name, bad, [&](const msg::CameraFrameTruth& f, const recording::Sample&) {
      frames.push_back({f.frame_id(), f.render_index()});
    });
    served[t.name.substr(prefix.size(), t.name.size() - prefix.size() - suffix.size())] = ev::served_frame_stats(frames);
  }

  decode<msg::TrackListPubSubType>(rec, "dsaa/tracks", bad, [&](const msg::TrackList& tl, const recording::Sample&) {
    for (const auto& t : tl.tracks()) {
      ev::TrackSample ts;
      ts.t_s = s_of(tl.header().sample_time_ns());
      ts.track_id = t.track_id();
      ts.firm = def.scored(track_state(t.status()));  // the definition's scored tracks (FIRM only by default)
      ts.azimuth_rad = t.azimuth_rad();
      ts.elevation_rad = t.elevation_rad();
      ts.range_m = t.range_m();
      if (t.last_eo_update_ns() != 0) ts.last_eo_s = s_of(t.last_eo_update_ns());
      for (int i = 0; i < 6; ++i) {
        ts.state_ned[i] = t.state_ned()[i];
        for (int j = 0; j < 6; ++j) ts.covariance_ned[i * 6 + j] = t.covariance_ned()[i * 9 + j];
      }
      tracks.push_back(ts);
    }
  });

  decode<msg::ThreatListPubSubType>(rec, "dsaa/avoid/threats", bad, [&](const msg::ThreatList& tl, const recording::Sample&) {
    const double t = s_of(tl.header().sample_time_ns());
    max_level.push_back({t, tl.max_alert_level()});
    for (const auto& th : tl.threats()) threats.push_back({t, th.track_id(), th.alert_level(), th.tcpa_s(), th.dcpa_m()});
  });
  decode<msg::ManeuverCommandPubSubType>(rec, "dsaa/avoid/command", bad, [&](const msg::ManeuverCommand& c, const recording::Sample&) {
    commands.emplace_back(s_of(c.header().sample_time_ns()), c.active(), c.alert_level(), std::string(c.reason().c_str()));
  });
  decode<msg::HealthPubSubType>(rec, "dsaa/health", bad, [&](const msg::Health& h, const recording::Sample&) {
    health[h.service().c_str()] = {static_cast<int>(h.state()), h.message().c_str()};
  });
  return r;
}

/// The report's figures beyond the run score: latencies, frame ages, rates.
struct Figures {
  ev::LatencyStats l_rx, l_pub, l_req_hop, l_meas_hop, l_req_hop_ip, l_frame_age;
  std::vector<double> lat_rx;  // request publish -> measurement received [s]
  std::map<std::string, std::vector<double>> frame_age_by_camera_s;
  size_t over_5ms = 0;  // IP <-> RTT messages over 5 ms
  double duration_s = NAN, radar_rate = NAN, eo_rate = NAN;
};

Figures latency_and_rates(const Recorded& r, const ev::RunScore& score) {
  Figures f;
  const auto& reqs = r.samples.eo_requests;
  const auto& answers = r.samples.eo_answers;
  const auto& req_rx_at_ip_ns = r.req_rx_at_ip_ns;
  const auto& frame_ns_by_req = r.frame_ns_by_req;
  const auto& req_hop_s = r.req_hop_s;
  const auto& meas_hop_s = r.meas_hop_s;
  const auto& truth = score.truth;
  const auto& radar = score.radar;
  const auto& eo = score.eo;
  auto& lat_rx = f.lat_rx;
  auto& frame_age_by_camera_s = f.frame_age_by_camera_s;
  std::map<uint64_t, const ev::EoRequestSample*> req_by_id;
  for (const auto& q : reqs) req_by_id.emplace(q.request_id, &q);
  std::vector<double> lat_pub;
  for (const auto& a : answers) {
    auto it = req_by_id.find(a.request_id);
    if (it == req_by_id.end()) continue;
    lat_rx.push_back(a.receive_time_s - it->second->publish_time_s);
    lat_pub.push_back(a.publish_time_s - it->second->publish_time_s);
  }
  // The request hop as the IP side saw it: its own DDS reception stamp, not the recorder's.
  std::vector<double> req_hop_ip_s;
  for (const auto& q : reqs)
    if (auto it = req_rx_at_ip_ns.find(q.request_id); it != req_rx_at_ip_ns.end())
      req_hop_ip_s.push_back(s_of(it->second) - q.publish_time_s);
  const auto l_req_hop_ip = ev::latency_stats(req_hop_ip_s);
  // Frame age at detection: the request's time minus the sample time of the frame eo_detection
  // answered from (the scene time the frame shows), for every answer that used a frame.
  std::vector<double> frame_age_s;
  for (const auto& q : reqs)
    if (auto it = frame_ns_by_req.find(q.request_id); it != frame_ns_by_req.end()) {
      frame_age_s.push_back(q.t_s - s_of(it->second.first));
      frame_age_by_camera_s[it->second.second].push_back(frame_age_s.back());
    }
  const auto l_frame_age = ev::latency_stats(frame_age_s);
  const auto l_rx = ev::latency_stats(lat_rx), l_pub = ev::latency_stats(lat_pub);
  const auto l_req_hop = ev::latency_stats(req_hop_s), l_meas_hop = ev::latency_stats(meas_hop_s);
  size_t over_5ms = 0;
  for (double v : req_hop_s) over_5ms += v > 5e-3;
  for (double v : meas_hop_s) over_5ms += v > 5e-3;
  const double duration_s = truth.empty() ? NAN : truth.t_end() - truth.t_begin();
  const double radar_rate = duration_s > 0 ? radar.useful.size() / duration_s : NAN;
  const double eo_rate = duration_s > 0 ? (eo.correct + eo.false_alarms) / duration_s : NAN;
  f.l_req_hop_ip = l_req_hop_ip;
  f.l_frame_age = l_frame_age;
  f.l_rx = l_rx;
  f.l_pub = l_pub;
  f.l_req_hop = l_req_hop;
  f.l_meas_hop = l_meas_hop;
  f.over_5ms = over_5ms;
  f.duration_s = duration_s;
  f.radar_rate = radar_rate;
  f.eo_rate = eo_rate;
  return f;
}

/// The outputs of one report: series.csv (and latency.csv, alerts.csv), the plots, summary.json
/// and index.html, from the decoded recording, its score and the report's own figures.
class Report {
 public:
  Report(const Args& a, const recording::Reader& reader, const std::vector<ev::TopicGap>& g, const Recorded& rc,
         const ev::RunScore& s, const Figures& fg)
      : args(a), rec(reader), out(a.out), gaps(g), bad(rc.bad), scans(rc.scans), plots(rc.samples.plots),
        reqs(rc.samples.eo_requests), answers(rc.samples.eo_answers), tracks(rc.samples.tracks),
        max_level(rc.samples.max_alert_levels), req_hop_s(rc.req_hop_s), meas_hop_s(rc.meas_hop_s),
        eo_status(rc.eo_status), served(rc.served), commands(rc.commands), health(rc.health), truth(s.truth), eo(s.eo),
        radar(s.radar), acc(s.tracks), cpa_err(s.cpa), timeline(s.alerts), lat_rx(fg.lat_rx),
        frame_age_by_camera_s(fg.frame_age_by_camera_s), l_rx(fg.l_rx), l_pub(fg.l_pub), l_req_hop(fg.l_req_hop),
        l_meas_hop(fg.l_meas_hop), l_req_hop_ip(fg.l_req_hop_ip), l_frame_age(fg.l_frame_age), over_5ms(fg.over_5ms),
        duration_s(fg.duration_s), radar_rate(fg.radar_rate), eo_rate(fg.eo_rate),
        angle_rows({{"radar", "radar only (raw plots)", s.radar_angles},
                    {"eo", "EO (correct detections)", s.eo_angles},
                    {"fused", "fused (scored tracks)", s.fused_angles},
                    {"fused_eo_aided", "fused, EO-aided (an EO update within the EO-aided window)", s.fused_eo_aided_angles}}) {}

  /// series.csv, latency.csv, alerts.csv: the plots' input.
  void write_series() const {
      std::ofstream f(out + "/series.csv");
      f << "source,id,t_s,range_m,azimuth_deg,elevation_deg\n";
      f << std::setprecision(9);
      for (uint32_t id : truth.intruder_ids())
        for (const auto& fr : truth.frames())
          if (auto l = truth.los(id, fr.t_s))
            f << "truth," << id << ',' << fr.t_s << ',' << l->range_m << ',' << l->azimuth_rad * kRad2Deg << ',' << l->elevation_rad * kRad2Deg << '\n';
      for (const auto& p : radar.useful)
        f << "radar,0," << p.t_s << ',' << p.range_m << ',' << p.azimuth_rad * kRad2Deg << ',' << p.elevation_rad * kRad2Deg << '\n';
      for (const auto& p : plots) f << "radar_all,0," << p.t_s << ',' << p.range_m << ',' << p.azimuth_rad * kRad2Deg << ',' << p.elevation_rad * kRad2Deg << '\n';
      for (const auto& a : eo.answers)
        if (a.answer && a.answer->detected)
          f << (a.outcome == ev::EoOutcome::Correct ? "eo," : "eo_false,") << a.request.track_id << ','
            << (a.truth ? a.answer->t_s : a.request.t_s) << ",," << a.answer->azimuth_rad * kRad2Deg << ',' << a.answer->elevation_rad * kRad2Deg << '\n';
      for (const auto& t : tracks)
        if (t.firm) f << "fused," << t.track_id << ',' << t.t_s << ',' << t.range_m << ',' << t.azimuth_rad * kRad2Deg << ',' << t.elevation_rad * kRad2Deg << '\n';
      std::ofstream l(out + "/latency.csv");
      l << "kind,latency_ms\n";
      for (double v : lat_rx) l << "request_to_received," << v * 1e3 << '\n';
      for (double v : req_hop_s) l << "request_hop," << v * 1e3 << '\n';
      for (double v : meas_hop_s) l << "measurement_hop," << v * 1e3 << '\n';
      std::ofstream a(out + "/alerts.csv");
      a << "t_s,max_alert_level\n";
      for (const auto& [t, lvl] : max_level) a << t << ',' << lvl << '\n';
  }

  /// Runs plots.py on the series (unless --no-plots); failures are reported, not fatal.
  void draw_plots() {
    if (args.plots) {
      const char* env = std::getenv("DSAA_REPORT_PLOTS");
      const std::string script = env && *env ? env : DSAA_REPORT_PLOTS_PY;
      const std::string cmd = "/usr/bin/python3 '" + script + "' '" + out + "' > '" + out + "/plots.log' 2>&1";
      const int rc = std::system(cmd.c_str());
      have_plots = rc != -1 && WIFEXITED(rc) && WEXITSTATUS(rc) == 0;
      plot_status = have_plots ? "" : "plots failed (see plots.log): " + cmd;
      if (!have_plots) std::cerr << "dsaa-report: warning: " << plot_status << "\n";
    }
  }

  void write_summary(const ev::EvaluationDefinition& def) const {
      Json j;
      j.open('{');
      j.key("recording").str(args.recording).key("duration_s").num(duration_s).key("undecodable_samples").num(static_cast<double>(bad));
      j.key("topics").open('{');
      for (const auto& t : rec.topics()) j.key(t.name).num(static_cast<double>(t.count));
      j.close('}');
      j.key("gaps").open('[');
      for (const auto& g : gaps) {
        j.open('{').key("topic").str(g.topic).key("from_s").num(g.from_s).key("to_s").num(g.to_s);
        j.key("median_period_s").num(g.median_period_s).key("until_end").boolean(g.until_end).close('}');
      }
      j.close(']');
      j.key("definition").open('{').key("radar_range_gate_m").num(def.radar_range_gate_m);
      j.key("radar_angle_gate_deg").num(def.radar_angle_gate_rad * kRad2Deg).key("track_gate_m").num(def.track_gate_m);
      j.key("score_coasting").boolean(def.score_coasting).key("eo_aided_window_s").num(def.eo_aided_window_s);
      j.key("eo_tolerance_deg").num(def.eo.tolerance_rad * kRad2Deg).key("eo_cue_gate_deg").num(def.eo.cue_gate_rad * kRad2Deg);
      j.close('}');
      j.key("eo").open('{').key("tolerance_deg").num(def.eo.tolerance_rad * kRad2Deg).key("requests").num(static_cast<double>(reqs.size()));
      j.key("correct").num(static_cast<double>(eo.correct)).key("missed").num(static_cast<double>(eo.missed));
      j.key("false_alarms").num(static_cast<double>(eo.false_alarms)).key("not_scored").num(static_cast<double>(eo.not_scored));
      j.key("unanswered").num(static_cast<double>(eo.unanswered));
      j.key("correct_pct").num(eo.correct_pct()).key("missed_pct").num(eo.missed_pct()).key("false_alarm_pct").num(eo.false_alarm_pct());
      j.key("first_detection_range_m").num(eo.first_detection_range_m.value_or(NAN));
      j.key("first_detection_time_s").num(eo.first_detection_time_s.value_or(NAN));
      j.close('}');
      j.key("angle_errors_deg").open('{');
      for (const auto& row : angle_rows) {
        j.key(row.key).open('{');
        json_stats(j, "azimuth", row.e.azimuth, kRad2Deg);
        json_stats(j, "elevation", row.e.elevation, kRad2Deg);
        j.close('}');
      }
      j.close('}');
      auto lat = [&](const std::string& k, const ev::LatencyStats& s) {
        j.key(k).open('{').key("n").num(static_cast<double>(s.n));
        j.key("p50_ms").num(s.n ? s.p50 * 1e3 : NAN).key("p90_ms").num(s.n ? s.p90 * 1e3 : NAN);
        j.key("p99_ms").num(s.n ? s.p99 * 1e3 : NAN).key("max_ms").num(s.n ? s.max * 1e3 : NAN).key("mean_ms").num(s.n ? s.mean * 1e3 : NAN);
        j.close('}');
      };
      j.key("eo_latency").open('{');
      lat("request_to_measurement_received", l_rx);
      lat("request_to_measurement_published", l_pub);
      lat("request_hop", l_req_hop);
      lat("measurement_hop", l_meas_hop);
      lat("request_hop_at_eo_detection", l_req_hop_ip);
      j.key("ip_rtt_messages_over_5ms").num(static_cast<double>(over_5ms));
      j.close('}');
      lat("eo_frame_age", l_frame_age);
      j.key("eo_frame_age_by_camera").open('{');
      for (const auto& [cam, v] : frame_age_by_camera_s) lat(cam, ev::latency_stats(v));
      j.close('}');
      j.key("served_frames").open('{');
      for (const auto& [cam, st] : served)
        j.key(cam).open('{').key("frames").num(static_cast<double>(st.frames)).key("repeated").num(static_cast<double>(st.repeated))
            .key("skipped").num(static_cast<double>(st.skipped)).close('}');
      j.close('}');
      j.key("rates").open('{').key("radar_scans").num(static_cast<double>(scans)).key("radar_plots").num(static_cast<double>(plots.size()));
      j.key("radar_useful_plots").num(static_cast<double>(radar.useful.size())).key("radar_useful_plots_per_s").num(radar_rate);
      j.key("eo_detections_per_s").num(eo_rate).close('}');
      j.key("tracks").open('{');
      json_stats(j, "position_error_m", acc.position_error_m, 1.0);
      json_stats(j, "velocity_error_mps", acc.velocity_error_mps, 1.0);
      json_stats(j, "nees", acc.nees, 1.0);
      j.key("nees_95_band").open('[').num(acc.nees.n ? acc.nees_lo : NAN).num(acc.nees.n ? acc.nees_hi : NAN).close(']');
      j.key("unassociated_firm_samples").num(static_cast<double>(acc.unassociated)).close('}');
      j.key("cpa").open('{');
      for (uint32_t id : truth.intruder_ids())
        if (auto c = ev::true_cpa(truth, id))
          j.key("intruder_" + std::to_string(id)).open('{').key("t_s").num(c->t_s).key("hmd_m").num(c->hmd_m).key("vsep_m").num(c->vsep_m).key("min_3d_m").num(c->min_3d_m).close('}');
      json_stats(j, "dcpa_error_m", cpa_err.dcpa_error_m, 1.0);
      json_stats(j, "tcpa_error_s", cpa_err.tcpa_error_s, 1.0);
      j.close('}');
      j.key("alert_timeline").open('[');
      for (const auto& s : timeline) j.open('{').key("t_s").num(s.t_s).key("level").num(s.level).close('}');
      j.close(']');
      j.close('}');
      std::ofstream(out + "/summary.json") << j.text() << "\n";
  }

  void write_index(const ev::EvaluationDefinition& def) const {
    std::ostringstream h;
    h << "<!doctype html><html><head><meta charset=utf-8><title>DSAA evaluation report</title><style>"
         "body{font-family:sans-serif;max-width:1100px;margin:auto}table{border-collapse:collapse;margin:8px 0}"
         "td,th{border:1px solid #999;padding:3px 8px;text-align:right}th{background:#eee}.nodata{color:#a00;font-style:italic}"
         "img{max-width:100%}</style></head><body>\n<h1>DSAA evaluation report</h1>\n";
    h << "<p>Recording <code>" << args.recording << "</code>; truth span " << fmt(duration_s, 1) << " s; "
      << bad << " undecodable samples. Times are sample times on the run's time base (scenario time).</p>\n";
    h << "<h2>Topics recorded</h2><table><tr><th>topic</th><th>type</th><th>samples</th></tr>";
    for (const auto& t : rec.topics()) h << "<tr><td>" << t.name << "</td><td>" << t.type_name << "</td><td>" << t.count << "</td></tr>";
    h << "</table>\n";
    h << "<h2>Gaps in the streams</h2>";
    if (gaps.empty()) {
      h << "<p>None: every periodic topic kept its rate (a gap: silent for more than 5 x its median period and 2 s).</p>\n";
    } else {
      h << "<p class=nodata>" << gaps.size() << " gap(s): a periodic topic silent for more than 5 x its median period and 2 s "
        << "(reception times from the first sample).</p><table><tr><th>topic</th><th>from [s]</th><th>to [s]</th><th>median period [s]</th></tr>";
      for (const auto& g : gaps)
        h << "<tr><td>" << g.topic << "</td><td>" << fmt(g.from_s, 1) << "</td><td>" << fmt(g.to_s, 1) << (g.until_end ? " (end)" : "")
          << "</td><td>" << fmt(g.median_period_s, 3) << "</td></tr>";
      h << "</table>\n";
    }

    h << "<h2>EO detection (thesis table 6.2)</h2>";
    if (reqs.empty()) h << kNoData;
    else {
      h << "<p>A DETECTED answer is correct when within " << fmt(def.eo.tolerance_rad * kRad2Deg, 2)
        << " deg of the truth line of sight (BRF) of the intruder it was cued for; OUT_OF_FOV and BAD_REQUEST answers are not scored.</p>";
      h << "<table><tr><th>requests</th><th>correct</th><th>missed</th><th>false alarms</th><th>not scored</th><th>unanswered</th></tr><tr><td>"
        << reqs.size() << "</td><td>" << eo.correct << " (" << fmt(eo.correct_pct(), 1) << " %)</td><td>" << eo.missed << " ("
        << fmt(eo.missed_pct(), 1) << " %)</td><td>" << eo.false_alarms << " (" << fmt(eo.false_alarm_pct(), 1) << " %)</td><td>"
        << eo.not_scored << "</td><td>" << eo.unanswered << "</td></tr></table>";
      h << "<p>Initial EO detection range: "
        << (eo.first_detection_range_m ? fmt(*eo.first_detection_range_m, 0) + " m at t = " + fmt(*eo.first_detection_time_s, 2) + " s" : std::string("no correct detection"))
        << "</p><table><tr><th>status</th><th>answers</th></tr>";
      for (const auto& [s, n] : eo_status) h << "<tr><td>" << s << "</td><td>" << n << "</td></tr>";
      h << "</table>";
    }

    h << "<h2>Angle errors against truth (thesis tables 5.2, 6.1)</h2><table><tr><th></th><th>n</th><th>az mean [deg]</th><th>az std [deg]</th>"
         "<th>n</th><th>el mean [deg]</th><th>el std [deg]</th></tr>";
    for (const auto& row : angle_rows)
      h << "<tr><td>" << row.label << "</td>" << stat_cells(row.e.azimuth, kRad2Deg, 3) << stat_cells(row.e.elevation, kRad2Deg, 3) << "</tr>";
    h << "</table>\n";

    h << "<h2>EO latency</h2>";
    if (l_rx.n == 0) h << kNoData;
    else {
      h << "<table><tr><th></th><th>n</th><th>p50 [ms]</th><th>p90 [ms]</th><th>p99 [ms]</th><th>max [ms]</th><th>mean [ms]</th></tr>";
      for (const auto& [name, s] : std::vector<std::pair<std::string, ev::LatencyStats>>{
               {"request published → measurement received", l_rx}, {"request published → measurement published", l_pub},
               {"eo/requests hop (RTT→IP), at the recorder", l_req_hop},
               {"eo/measurements hop (IP→RTT), at the recorder", l_meas_hop},
               {"eo/requests hop (RTT→IP), at eo_detection (its reception stamp)", l_req_hop_ip}})
        h << "<tr><td>" << name << "</td><td>" << s.n << "</td><td>" << fmt(s.p50 * 1e3) << "</td><td>" << fmt(s.p90 * 1e3) << "</td><td>"
          << fmt(s.p99 * 1e3) << "</td><td>" << fmt(s.max * 1e3) << "</td><td>" << fmt(s.mean * 1e3) << "</td></tr>";
      h << "</table><p>IP↔RTT messages over 5 ms (thesis table 2.3): " << over_5ms << " of " << req_hop_s.size() + meas_hop_s.size()
        << ". Goal: request → measurement received p99 ≤ 2 ms. \"Received\" and the hops \"at the recorder\" are the "
           "recorder's DDS reception stamps (the main topology runs the recorder SCHED_FIFO 10, below the IP/RTT pair, "
           "so they time the bus, not the recorder's wait for a CPU); the row \"at eo_detection\" is the "
           "IP service's own stamp of the request (EoMeasurement.request_received_ns).</p>";
      if (have_plots) h << "<img src=latency_hist.png>";
    }

    h << "<h2>Camera frames</h2><h3>Frame age at detection</h3>";
    if (l_frame_age.n == 0) h << kNoData;
    else
      h << "<p>Frame age at detection (request time − time of the scene in the frame answered from, " << l_frame_age.n
        << " answers): p50 " << fmt(l_frame_age.p50 * 1e3, 1) << " ms, p90 " << fmt(l_frame_age.p90 * 1e3, 1) << " ms, p99 "
        << fmt(l_frame_age.p99 * 1e3, 1) << " ms, max " << fmt(l_frame_age.max * 1e3, 1) << " ms.</p>";
    h << "<h3>Frames served by the simulated cameras (scene projector truth)</h3>";
    if (served.empty()) h << kNoData;
    else {
      h << "<table><tr><th>camera</th><th>frames served</th><th>repeated (the render of the frame before)</th><th>frame ids skipped</th></tr>";
      for (const auto& [cam, st] : served)
        h << "<tr><td>" << cam << "</td><td>" << st.frames << "</td><td>" << st.repeated << "</td><td>" << st.skipped << "</td></tr>";
      h << "</table>\n";
    }

    h << "<h2>Measurement rates</h2><table><tr><th>radar scans</th><th>radar plots</th><th>useful plots</th><th>useful plots/s</th><th>EO detections/s</th></tr><tr><td>"
      << scans << "</td><td>" << plots.size() << "</td><td>" << radar.useful.size() << "</td><td>" << fmt(radar_rate, 2) << "</td><td>"
      << fmt(eo_rate, 2) << "</td></tr></table>\n";

    h << "<h2>Track accuracy and consistency</h2>";
    if (acc.angles.empty()) h << kNoData;
    else
      h << "<table><tr><th></th><th>n</th><th>mean</th><th>std</th></tr><tr><td>position error [m]</td>" << stat_cells(acc.position_error_m, 1, 1)
        << "</tr><tr><td>velocity error [m/s]</td>" << stat_cells(acc.velocity_error_mps, 1, 2) << "</tr><tr><td>NEES (6 dof, p and v)</td>"
        << stat_cells(acc.nees, 1, 2) << "</tr></table><p>A consistent filter has mean NEES 6; the 95 % band of the mean for this sample count is ["
        << fmt(acc.nees_lo, 2) << ", " << fmt(acc.nees_hi, 2) << "] (samples are correlated in time, so the band is optimistic). "
        << acc.unassociated << " firm-track samples matched no intruder.</p>";

    h << "<h2>CPA</h2>";
    if (truth.empty()) h << kNoData;
    else {
      h << "<table><tr><th>intruder</th><th>true CPA time [s]</th><th>horizontal miss [m]</th><th>vertical sep. [m]</th><th>min 3-D sep. [m]</th></tr>";
      for (uint32_t id : truth.intruder_ids())
        if (auto c = ev::true_cpa(truth, id))
          h << "<tr><td>" << id << "</td><td>" << fmt(c->t_s, 2) << "</td><td>" << fmt(c->hmd_m, 1) << "</td><td>" << fmt(c->vsep_m, 1) << "</td><td>" << fmt(c->min_3d_m, 1) << "</td></tr>";
      h << "</table>";
      if (cpa_err.n == 0) h << "<p>Predicted CPA: " << kNoData << "</p>";
      else
        h << "<table><tr><th>predicted − true (before CPA)</th><th>n</th><th>mean</th><th>std</th></tr><tr><td>DCPA [m]</td>" << stat_cells(cpa_err.dcpa_error_m, 1, 1)
          << "</tr><tr><td>time of CPA [s]</td>" << stat_cells(cpa_err.tcpa_error_s, 1, 2) << "</tr></table>";
    }

    h << "<h2>Alert timeline</h2>";
    if (timeline.empty()) h << kNoData;
    else {
      h << "<table><tr><th>t [s]</th><th>max alert level</th></tr>";
      for (const auto& s : timeline) h << "<tr><td>" << fmt(s.t_s, 2) << "</td><td>" << s.level << "</td></tr>";
      h << "</table>";
      if (have_plots) h << "<img src=alerts.png>";
    }
    if (!commands.empty()) {
      h << "<h3>Manoeuvre commands</h3><table><tr><th>t [s]</th><th>active</th><th>level</th><th>reason</th></tr>";
      for (const auto& [t, a, l, r] : commands) h << "<tr><td>" << fmt(t, 2) << "</td><td>" << (a ? "yes" : "no") << "</td><td>" << l << "</td><td style='text-align:left'>" << r << "</td></tr>";
      h << "</table>";
    }

    h << "<h2>Range, azimuth and elevation against time (thesis figures 5.9, 5.10, 6.10, 6.11)</h2>";
    if (truth.empty() && plots.empty() && tracks.empty()) h << kNoData;
    else if (!have_plots) h << "<p class=nodata>" << plot_status << "</p>";
    else h << "<img src=range.png><img src=azimuth.png><img src=elevation.png><img src=angle_errors.png>";

    h << "<h2>Service health (last report)</h2>";
    if (health.empty()) h << kNoData;
    else {
      static const char* st[] = {"STARTING", "RUNNING", "DEGRADED", "ERROR", "STOPPING"};
      h << "<table><tr><th>service</th><th>state</th><th>message</th></tr>";
      for (const auto& [n, s] : health)
        h << "<tr><td>" << n << "</td><td>" << (s.first >= 0 && s.first < 5 ? st[s.first] : "?") << "</td><td style='text-align:left'>" << s.second << "</td></tr>";
      h << "</table>";
    }
    h << "<p>Machine-readable: <a href=summary.json>summary.json</a>; series: <a href=series.csv>series.csv</a>.</p></body></html>\n";
    std::ofstream(out + "/index.html") << h.str();
  }

 private:
  const Args& args;
  const recording::Reader& rec;
  const std::string& out;
  const std::vector<ev::TopicGap>& gaps;
  const size_t bad, scans;
  const std::vector<ev::RadarPlotSample>& plots;
  const std::vector<ev::EoRequestSample>& reqs;
  const std::vector<ev::EoAnswerSample>& answers;
  const std::vector<ev::TrackSample>& tracks;
  const std::vector<std::pair<double, int>>& max_level;
  const std::vector<double>& req_hop_s;
  const std::vector<double>& meas_hop_s;
  const std::map<std::string, size_t>& eo_status;
  const std::map<std::string, ev::ServedFrameStats>& served;
  const std::vector<std::tuple<double, bool, int, std::string>>& commands;
  const std::map<std::string, std::pair<int, std::string>>& health;
  const ev::TruthTrack& truth;
  const ev::EoScore& eo;
  const ev::RadarAssociation& radar;
  const ev::TrackAccuracy& acc;
  const ev::CpaError& cpa_err;
  const std::vector<ev::AlertStep>& timeline;
  const std::vector<double>& lat_rx;
  const std::map<std::string, std::vector<double>>& frame_age_by_camera_s;
  const ev::LatencyStats l_rx, l_pub, l_req_hop, l_meas_hop, l_req_hop_ip, l_frame_age;
  const size_t over_5ms;
  const double duration_s, radar_rate, eo_rate;
  struct AngleRow {
    const char* key;    // summary.json
    const char* label;  // index.html
    const ev::AngleErrors& e;
  };
  const std::vector<AngleRow> angle_rows;
  std::string plot_status = "plots not requested (--no-plots)";
  bool have_plots = false;
};

}  // namespace

int main(int argc, char** argv) {
  Args args;
  try {
    args = parse(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "dsaa-report: error: " << e.what() << "\n";
    return 2;
  }
  try {
    const ev::EvaluationDefinition def = ev::load_evaluation_definition_file(args.config);
    recording::Reader rec(args.recording);
    std::filesystem::create_directories(args.out);
    const auto gaps = stream_gaps(rec);
    Recorded recorded = decode_recording(rec, def);
    const ev::RunScore score = ev::score_run(recorded.samples, def);
    const Figures figures = latency_and_rates(recorded, score);
    Report report(args, rec, gaps, recorded, score, figures);
    report.write_series();
    report.draw_plots();
    report.write_summary(def);
    report.write_index(def);
    const auto& eo = score.eo;
    std::cout << "dsaa-report: " << args.out << "/index.html (EO " << eo.correct << "/" << eo.missed << "/" << eo.false_alarms
              << " correct/missed/false, " << score.radar.useful.size() << " useful radar plots, " << recorded.samples.tracks.size()
              << " track samples" << (gaps.empty() ? "" : ", " + std::to_string(gaps.size()) + " GAP(S) in the streams") << ")\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "dsaa-report: error: " << e.what() << "\n";
    return 2;
  }
}
