#include "dsaa/tracking/tracker.hpp"

#include <dsaa/core/frames.hpp>
#include <dsaa/core/units.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace dsaa::tracking {

const char* to_string(TrackStatus s) {
  switch (s) {
    case TrackStatus::Tentative: return "tentative";
    case TrackStatus::Firm: return "firm";
    case TrackStatus::Coasting: return "coasting";
    case TrackStatus::Deleted: return "deleted";
  }
  return "?";
}

Tracker::Tracker(const TrackerConfig& cfg)
    : cfg_((cfg.validate(), cfg)),
      motion_(cfg_.make_motion_model()),
      predictor_(*motion_),
      gate_(cfg_.gate_probability),
      nav_(cfg_.nav_history_s, cfg_.nav_max_extrapolation_s) {}

Status Tracker::add_nav(const NavSample& s) {
  Status st = nav_.add(s);
  if (!st) reject("nav");
  return st;
}

std::size_t Tracker::firm_count() const {
  return std::size_t(std::count_if(tracks_.begin(), tracks_.end(), [](const TrackData& t) {
    return t.status == TrackStatus::Firm || t.status == TrackStatus::Coasting;
  }));
}

Tracker::TrackData* Tracker::find(uint32_t id) {
  for (auto& t : tracks_)
    if (t.id == id) return &t;
  return nullptr;
}

void Tracker::initiate(const Detection& d, const Attitude& att) {
  Vec3 p;
  Mat3 pp;
  radar_to_ned(d, att, p, pp);
  GaussianState s;
  s.t_ns = d.t_ns;
  s.x.setZero();
  s.x.segment<3>(0) = p;
  s.P.setZero();
  s.P.topLeftCorner<3, 3>() = pp;
  s.P.block<3, 3>(3, 3) = Mat3::Identity() * (cfg_.init_velocity_sigma_mps * cfg_.init_velocity_sigma_mps);
  s.P.block<3, 3>(6, 6) = Mat3::Identity() * (cfg_.init_accel_sigma_mps2 * cfg_.init_accel_sigma_mps2);
  TrackData t{next_id_++, TrackStatus::Tentative,
              TrackFilter(s, cfg_.oosm_window_s, std::size_t(cfg_.oosm_max_entries)), {}};
  t.window.push_back(true);
  t.created_ns = t.last_radar_ns = d.t_ns;
  t.radar_updates = 1;
  tracks_.push_back(std::move(t));
  ++counters_.tracks_initiated;
}

ScanResult Tracker::process_scan(const RadarScanInput& scan) {
  ScanResult res;
  if (scan.t_ns <= 0 || scan.t_ns <= last_scan_ns_) {
    res.status = Status::bad("radar scan not newer than the previous scan");
    reject("scan_order");
    return res;
  }
  last_scan_ns_ = scan.t_ns;
  ++counters_.scans;
  counters_.plots += scan.plots.size();

  // 1. Validate plots, attach the attitude at their sample time, correct the estimated bias.
  const BiasEstimate bias = radar_bias();
  const bool correct = cfg_.correct_radar_bias && bias.valid;
  std::vector<Detection> dets;
  std::vector<Attitude> atts;
  dets.reserve(scan.plots.size());
  atts.reserve(scan.plots.size());
  int64_t max_dt = 0;
  for (const RadarPlotInput& p : scan.plots) {
    std::string cls;
    if (Status s = validate_plot(p, cfg_.min_range_m, cfg_.max_range_m, &cls); !s) {
      reject("plot_" + cls);
      ++res.plots_rejected;
      continue;
    }
    Attitude att;
    if (!nav_.attitude_at(p.t_ns, att)) {
      reject("plot_no_nav");
      ++res.plots_rejected;
      continue;
    }
    const double az = correct ? core::wrap_pi(p.azimuth_rad - bias.azimuth_rad) : p.azimuth_rad;
    const double el = correct ? p.elevation_rad - bias.elevation_rad : p.elevation_rad;
    dets.push_back(make_radar_detection(p.t_ns, p.range_m, az, el, p.range_sigma_m, p.azimuth_sigma_rad,
                                        p.elevation_sigma_rad, p.plot_id));
    atts.push_back(att);
    max_dt = std::max<int64_t>(max_dt, std::abs(p.t_ns - scan.t_ns));
  }
  res.plots_valid = dets.size();

  // 2. Gate: a coarse range band from the prediction at the scan time, then the exact
  //    chi-square gate at each candidate plot's own time.
  std::vector<int> by_range(dets.size());
  std::iota(by_range.begin(), by_range.end(), 0);
  std::sort(by_range.begin(), by_range.end(), [&](int a, int b) { return dets[std::size_t(a)].z(0) < dets[std::size_t(b)].z(0); });
  std::vector<double> sorted_range(dets.size());
  double max_rr = 0;
  for (std::size_t k = 0; k < by_range.size(); ++k) {
    sorted_range[k] = dets[std::size_t(by_range[k])].z(0);
    max_rr = std::max(max_rr, dets[std::size_t(by_range[k])].R(0, 0));
  }
  const double k_gate = std::sqrt(gate_.threshold(3));
  const double max_dt_s = core::ns_to_s(max_dt);
  std::vector<GatedPair> pairs;
  std::vector<Innovation> innovations;  // parallel to pairs
  std::vector<GaussianState> predicted(tracks_.size());
  Attitude scan_att;
  const bool have_scan_att = bool(nav_.attitude_at(scan.t_ns, scan_att));
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const TrackData& t = tracks_[i];
    const GaussianState& s = t.filter.state();
    const GaussianState& ps = predicted[i] = s.t_ns < scan.t_ns ? predictor_.predict(s, scan.t_ns, nav_) : s;
    const Vec3 p = ps.position();
    const double r = p.norm();
    if (!(r > 0)) continue;
    const Vec3 u = p / r;
    const double var_r = u.dot(ps.P.topLeftCorner<3, 3>() * u) + max_rr;
    const double speed = ps.velocity().norm() + 3.0 * std::sqrt(ps.P.block<3, 3>(3, 3).trace());
    const double band = k_gate * std::sqrt(var_r) + speed * max_dt_s + 1.0;
    auto lo = std::lower_bound(sorted_range.begin(), sorted_range.end(), r - band);
    auto hi = std::upper_bound(sorted_range.begin(), sorted_range.end(), r + band);
    for (auto it = lo; it != hi; ++it) {
      const int j = by_range[std::size_t(it - sorted_range.begin())];
      const Detection& d = dets[std::size_t(j)];
      Innovation inn = (have_scan_att && d.t_ns == ps.t_ns)
                           ? t.filter.innovate(d, predictor_, nav_, ps, atts[std::size_t(j)])
                           : t.filter.innovate(d, predictor_, nav_);
      if (!gate_.accepts(inn)) continue;
      const double logdet = std::log(inn.S.determinant());
      pairs.push_back({int(i), j, inn.d2 + logdet});
      innovations.push_back(std::move(inn));
    }
  }

  // 3. Associate (GNN).
  const std::vector<int> assign = associate_gnn(pairs, int(tracks_.size()), int(dets.size()));
  std::vector<int> pair_of(tracks_.size(), -1);  // the gated pair behind each assignment
  for (std::size_t k = 0; k < pairs.size(); ++k)
    if (assign[std::size_t(pairs[k].track)] == pairs[k].plot) pair_of[std::size_t(pairs[k].track)] = int(k);
  std::vector<char> used(dets.size(), 0);

  // 4. Update hits, count misses.
  const std::size_t n_existing = tracks_.size();
  for (std::size_t i = 0; i < n_existing; ++i) {
    TrackData& t = tracks_[i];
    const int j = assign[i];
    bool hit = false;
    if (j >= 0) {
      const Detection& d = dets[std::size_t(j)];
      const Innovation& inn = innovations[std::size_t(pair_of[i])];
      if (t.filter.fuse_gated(d, inn, predicted[i], predictor_, nav_)) {
        hit = true;
        used[std::size_t(j)] = 1;
        ++res.associated;
        ++counters_.plots_associated;
        ++t.radar_updates;
        t.last_radar_ns = std::max(t.last_radar_ns, d.t_ns);
        // Radar-minus-EO residual: the prediction of a track fused with recent EO answers
        // carries the EO angles; the raw plot angles differ from it by the radar bias.
        if (cfg_.estimate_radar_bias && t.eo_updates >= uint32_t(cfg_.bias_min_eo_updates) && t.last_eo_ns > 0 &&
            std::abs(d.t_ns - t.last_eo_ns) <= core::s_to_ns(cfg_.bias_max_eo_age_s)) {
          bias_az_.add(inn.nu(1) + (correct ? bias.azimuth_rad : 0.0));
          bias_el_.add(inn.nu(2) + (correct ? bias.elevation_rad : 0.0));
        }
      }
    }
    t.window.push_back(hit);
    while (int(t.window.size()) > cfg_.confirm_window_scans) t.window.pop_front();
    t.consecutive_misses = hit ? 0 : t.consecutive_misses + 1;
    const int hits = int(std::count(t.window.begin(), t.window.end(), true));
    if (t.status == TrackStatus::Tentative && hits >= cfg_.confirm_hits) {
      t.status = TrackStatus::Firm;
      ++counters_.tracks_confirmed;
      ++res.confirmed;
    } else if (t.status != TrackStatus::Tentative) {
      t.status = t.consecutive_misses == 0 ? TrackStatus::Firm : TrackStatus::Coasting;
    }
  }

  // 5. Delete: tentative tracks that can no longer make M of N; firm tracks after too many
  //    misses or when the predicted position uncertainty has grown too large.
  for (std::size_t i = 0; i < tracks_.size();) {
    TrackData& t = tracks_[i];
    bool drop = false;
    const int hits = int(std::count(t.window.begin(), t.window.end(), true));
    if (t.status == TrackStatus::Tentative) {
      drop = int(t.window.size()) >= cfg_.confirm_window_scans && hits < cfg_.confirm_hits;
    } else if (int(t.consecutive_misses) >= cfg_.max_misses_firm) {
      drop = true;
    }
    if (!drop && t.consecutive_misses > 0) {
      const GaussianState ps = predictor_.predict(t.filter.state(), std::max(scan.t_ns, t.filter.state().t_ns), nav_);
      const double sig = std::sqrt(ps.P.topLeftCorner<3, 3>().selfadjointView<Eigen::Lower>().eigenvalues().maxCoeff());
      drop = sig > cfg_.max_position_sigma_m;
    }
    if (drop) {
      TrackReport r = make_report(t, std::max(scan.t_ns, t.filter.state().t_ns));
      r.status = TrackStatus::Deleted;
      deleted_.push_back(r);
      ++counters_.tracks_deleted;
      ++res.deleted;
      tracks_.erase(tracks_.begin() + std::ptrdiff_t(i));
    } else {
      ++i;
    }
  }

  // 6. Initiate tentative tracks on the plots no track took.
  for (std::size_t j = 0; j < dets.size(); ++j)
    if (!used[j]) {
      initiate(dets[j], atts[j]);
      ++res.initiated;
    }
  return res;
}

Status Tracker::process_eo(const EoAnswerInput& eo) {
  ++counters_.eo_received;
  std::string cls;
  if (Status s = validate_eo(eo, &cls); !s) {
    reject("eo_" + cls);
    return s;
  }
  if (!cfg_.fuse_eo) {
    reject("eo_disabled");
    return Status::bad("eo fusion disabled by configuration");
  }
  TrackData* t = find(eo.track_id);
  if (!t) {
    reject("eo_unknown_track");
    return Status::bad("eo: track " + std::to_string(eo.track_id) + " does not exist (deleted?)");
  }
  const Detection d = make_eo_detection(eo.t_ns, eo.azimuth_rad, eo.elevation_rad, eo.covariance_rad2, eo.track_id,
                                        eo.request_id);
  Status s = t->filter.fuse(d, predictor_, nav_, &gate_);
  if (!s) {
    if (s.reason.rfind("outside the gate", 0) == 0) {
      ++counters_.eo_outside_gate;
      reject("eo_gate");
    } else {
      reject("eo_filter");
    }
    s.reason = "eo: " + s.reason;
    return s;
  }
  ++counters_.eo_fused;
  ++t->eo_updates;
  t->last_eo_ns = std::max(t->last_eo_ns, eo.t_ns);
  return s;
}

TrackReport Tracker::make_report(const TrackData& t, int64_t t_ns) const {
  TrackReport r;
  r.id = t.id;
  r.status = t.status;
  r.sensors = uint8_t((t.radar_updates ? uint8_t(Sensor::Radar) : 0) | (t.eo_updates ? uint8_t(Sensor::Eo) : 0));
  const GaussianState& s = t.filter.state();
  r.state = t_ns > s.t_ns ? predictor_.predict(s, t_ns, nav_) : s;
  Attitude att;
  if (!nav_.attitude_at(r.state.t_ns, att) && !nav_.empty()) nav_.attitude_at(nav_.newest_ns(), att);
  const Vec3 p = r.state.position();
  const MeasurementModel& m = radar_model();
  const MeasVec z = m.predict(p, att);
  r.range_m = z(0);
  r.azimuth_rad = z(1);
  r.elevation_rad = z(2);
  r.range_rate_mps = p.norm() > 0 ? p.dot(r.state.velocity()) / p.norm() : 0.0;
  const MeasJac3 h = m.jacobian_position(p, att);
  const MeasMat c = m.inflated_noise(MeasMat::Zero(3, 3), p, att) + h * r.state.P.topLeftCorner<3, 3>() * h.transpose();
  r.range_sigma_m = std::sqrt(c(0, 0));
  r.azimuth_sigma_rad = std::sqrt(c(1, 1));
  r.elevation_sigma_rad = std::sqrt(c(2, 2));
  r.last_radar_ns = t.last_radar_ns;
  r.last_eo_ns = t.last_eo_ns;
  r.created_ns = t.created_ns;
  r.radar_updates = t.radar_updates;
  r.eo_updates = t.eo_updates;
  r.consecutive_misses = t.consecutive_misses;
  return r;
}

std::vector<TrackReport> Tracker::report(int64_t t_ns) {
  std::vector<TrackReport> out;
  out.reserve(tracks_.size() + deleted_.size());
  for (const auto& t : tracks_) out.push_back(make_report(t, t_ns));
  for (auto& d : deleted_) out.push_back(std::move(d));
  deleted_.clear();
  return out;
}

std::vector<EoCue> Tracker::eo_cues(int64_t t_ns) {
  std::vector<EoCue> out;
  const int64_t period = core::s_to_ns(1.0 / cfg_.eo_request_rate_hz);
  const int64_t slack = period / 20;  // tolerate 5 % scheduling jitter
  for (auto& t : tracks_) {
    if (t.status != TrackStatus::Firm && t.status != TrackStatus::Coasting) continue;
    if (t.last_cue_ns != 0 && t_ns - t.last_cue_ns < period - slack) continue;
    const TrackReport r = make_report(t, t_ns);
    EoCue c;
    c.request_id = next_request_++;
    c.track_id = t.id;
    c.t_ns = r.state.t_ns;
    c.range_m = r.range_m;
    c.azimuth_rad = r.azimuth_rad;
    c.elevation_rad = r.elevation_rad;
    c.range_sigma_m = r.range_sigma_m;
    c.azimuth_sigma_rad = r.azimuth_sigma_rad;
    c.elevation_sigma_rad = r.elevation_sigma_rad;
    t.last_cue_ns = t_ns;
    out.push_back(c);
  }
  return out;
}

BiasEstimate Tracker::radar_bias() const {
  BiasEstimate b;
  b.samples = bias_az_.count();
  if (b.samples == 0) return b;
  b.azimuth_rad = bias_az_.mean();
  b.elevation_rad = bias_el_.mean();
  const double n = double(b.samples);
  b.azimuth_sigma_rad = b.samples > 1 ? bias_az_.stddev() / std::sqrt(n) : core::kPi;
  b.elevation_sigma_rad = b.samples > 1 ? bias_el_.stddev() / std::sqrt(n) : core::kPi;
  b.valid = int(b.samples) >= cfg_.bias_min_samples;
  return b;
}

}  // namespace dsaa::tracking
